/* The live daemon's main: config table + small CLI, LCM subscriptions, the
 * 1 ms subframe clock on CLOCK_MONOTONIC with absolute sleeps, and a clean
 * stop on SIGINT/SIGTERM. Everything else is emu.c. */
#define _GNU_SOURCE
#include <errno.h>
#include <lcm/lcm.h>
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cp_channels.h"
#include "cp_cli.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_service.h"
#include "cp_signal.h"
#include "cp_time.h"
#include "emu.h"
#include "sl_events.h"

int sl_daemon_main(int argc, char **argv);

/* One emulator per process (several MB): static, not on the stack. */
static sl_emu_t emu;

typedef struct {
    lcm_t *lc;
    int64_t pub_fail;
} pub_ctx_t;

static void publish(void *ctx, const char *channel, const void *buf, int len)
{
    pub_ctx_t *p = ctx;
    if (cp_lcm_publish_encoded(p->lc, channel, buf, len) < 0)
        p->pub_fail++;
}

static void on_state(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    sl_emu_t *e = user;
    cp_vehicle_state_t s;
    if (cp_vehicle_state_t_decode(rbuf->data, 0, (int)rbuf->data_size, &s) < 0) {
        e->rx_malformed++;
        CP_WARN(EV_MALFORMED, "malformed vehicle state on %s", channel);
        return;
    }
    sl_emu_on_vehicle_state(e, &s, cp_mono_now());
}

static void on_ota(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    (void)sl_emu_on_ota_tx(user, rbuf->data, (int)rbuf->data_size);
}

/* The live daemon's command line: the runtime's (cp_cli.h) over the config
 * table; --seed and --perfect are named settings. */
static int check(void *ctx, char *err, size_t errlen)
{
    const sl_emu_cfg_t *cfg = ctx;
    const char *why = NULL;
    if (sl_emu_cfg_check(cfg, &why) < 0) {
        (void)snprintf(err, errlen, "%s", why);
        return -1;
    }
    if (cp_log_parse_level(cfg->log_level) < 0) {
        (void)snprintf(err, errlen, "log_level: '%s' is not error, warn, info or debug", cfg->log_level);
        return -1;
    }
    return 0;
}

static int parse_args(int argc, char **argv, sl_emu_cfg_t *cfg)
{
    static const cp_cli_opt_t opts[] = {
        {"--seed", "seed", "N", "the same as --set seed=N"},
        {"--perfect", "perfect", NULL, "the same as --set perfect=true"},
    };
    sl_emu_cfg_default(cfg);
    cp_cli_t cli = {.prog = "cp-chemu", .synopsis = "[options]   (the offline highway is cp-slsim)",
                    .about = "Live LTE-V2X Mode 4 sidelink emulator: OTA_TX -> OTA_RX_<id>, LINK_STATS.",
                    .table = sl_emu_cfg_table, .n_table = sl_emu_cfg_table_n, .cfg = cfg, .opts = opts,
                    .n_opts = sizeof opts / sizeof opts[0], .check = check, .ctx = cfg};
    return cp_cli_parse(&cli, argc, argv);
}

/* A subframe handled this late means the clock has fallen behind: the
 * service watchdog is not fed until it catches up. */
#define SL_WATCHDOG_LAG_NS (100 * CP_NS_PER_MS)

/* Handles LCM traffic until the absolute monotonic deadline, then sleeps to
 * it exactly. */
static int wait_until(lcm_t *lc, int64_t deadline)
{
    const int fd = lcm_get_fileno(lc);
    for (;;) {
        int64_t left = deadline - cp_mono_now();
        if (left <= 0 || cp_stop_signal)
            return 0;
        if (left < 30000)   /* last 30 us: absolute sleep, no poll granularity */
            return cp_sleep_until(deadline, &cp_stop_signal);
        struct timespec ts = {.tv_sec = (left - 20000) / CP_NS_PER_S,
                              .tv_nsec = (left - 20000) % CP_NS_PER_S};
        struct pollfd pfd = {.fd = fd, .events = POLLIN, .revents = 0};
        int rc = ppoll(&pfd, 1, &ts, NULL);
        if (rc < 0 && errno != EINTR)
            return -1;
        if (rc > 0 && lcm_handle(lc) != 0)
            return -1;
    }
}

int sl_daemon_main(int argc, char **argv)
{
    sl_emu_cfg_t cfg;
    int prc = parse_args(argc, argv, &cfg);
    if (prc != CP_CLI_RUN)
        return prc;
    cp_log_init("cp-chemu", cp_log_parse_level(cfg.log_level));
    if (cp_signal_install() < 0) {
        fprintf(stderr, "cp-chemu: cannot install signal handlers\n");
        return 1;
    }
    if (cfg.rt_priority > 0) {
        struct sched_param sp = {.sched_priority = (int)cfg.rt_priority};
        if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0 || mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
            CP_WARN(EV_START, "rt_priority %lld not applied (%s); normal scheduling",
                    cfg.rt_priority, strerror(errno));
    }
    lcm_t *lc = lcm_create(cfg.lcm_url[0] ? cfg.lcm_url : NULL);
    if (!lc) {
        fprintf(stderr, "cp-chemu: cannot create LCM (%s)\n", cfg.lcm_url[0] ? cfg.lcm_url : "default");
        return 1;
    }
    /* Subframe 0 starts on the next whole millisecond of CLOCK_MONOTONIC. */
    int64_t now = cp_mono_now();
    int64_t t0 = (now / CP_NS_PER_MS + 2) * CP_NS_PER_MS;
    int rc = sl_emu_init(&emu, &cfg, t0, cp_wall_now() + (t0 - now) / 1000);
    if (rc < 0) {
        fprintf(stderr, "cp-chemu: cannot initialise the emulator: %s\n", cp_strerror(rc));
        lcm_destroy(lc);
        return 2;
    }
    char re[64];
    (void)snprintf(re, sizeof re, "%s[0-9]+", CP_CH_VEH_STATE);
    lcm_subscription_t *s1 = lcm_subscribe(lc, re, on_state, &emu);
    lcm_subscription_t *s2 = lcm_subscribe(lc, CP_CH_OTA_TX, on_ota, &emu);
    if (!s1 || !s2) {
        fprintf(stderr, "cp-chemu: cannot subscribe\n");
        lcm_destroy(lc);
        return 1;
    }
    CP_INFO(EV_START, "start: seed=%lld bandwidth=%lld MHz S=%lld sub-channels=%d slot=%d bits "
            "bg_density=%g perfect=%d tx=%g dBm rt_priority=%lld", cfg.seed, cfg.bandwidth_mhz, cfg.subchannels,
            emu.grid.n_subch, emu.grid.slot_bits, cfg.bg_density, cfg.perfect, cfg.tx_power_dbm,
            cfg.rt_priority);
    pub_ctx_t pc = {.lc = lc, .pub_fail = 0};
    static cp_service_t svc;
    cp_service_init(&svc, cp_mono_now());
    (void)cp_service_ready(&svc, "subframe clock running");
    int64_t sf = 0, slips = 0, last_logged = 0, tick_max = 0;
    while (!cp_stop_signal) {
        int64_t due = sl_emu_subframe_ns(&emu, sf);
        if (wait_until(lc, due) < 0) {
            CP_ERROR(EV_LCM, "LCM handling failed; stopping");
            break;
        }
        if (cp_stop_signal)
            break;
        int64_t t = cp_mono_now();
        if (t - due > CP_NS_PER_MS)
            slips++;
        sl_emu_tick(&emu, sf, t, publish, &pc);
        /* Healthy while the subframe clock keeps up (within SL_WATCHDOG_LAG). */
        cp_service_kick(&svc, t, t - due < SL_WATCHDOG_LAG_NS);
        int64_t work = cp_mono_now() - t;
        if (work > tick_max)
            tick_max = work;
        if (emu.stats_seq != last_logged) {
            last_logged = emu.stats_seq;
            CP_INFO(EV_STATS, "period %lld: sent=%lld delivered=%lld cbr=%.3f malformed=%lld unknown=%lld "
                    "overflow=%lld bus_lost=%lld slips=%lld publish_failures=%lld tick_max=%lld us "
                    "late p50/p99/max=%.0f/%.0f/%.0f us",
                    (long long)emu.stats_msg.seq, (long long)emu.sent_total,
                    (long long)emu.delivered_total, (double)emu.stats_msg.cbr,
                    (long long)emu.rx_malformed, (long long)emu.rx_unknown,
                    (long long)emu.q_overflow, (long long)emu.bus_lost, (long long)slips,
                    (long long)pc.pub_fail,
                    (long long)(tick_max / 1000),
                    (double)emu.stats_msg.late_p50_us, (double)emu.stats_msg.late_p99_us,
                    (double)emu.stats_msg.late_max_us);
            tick_max = 0;
        }
        sf++;
    }
    cp_service_stopping(&svc);
    CP_INFO(EV_STOP, "stop (signal %d) after %lld subframes: sent=%lld delivered=%lld slips=%lld; "
            "OTA_TX lost on the bus %lld (in %lld gaps), sequence restarts %lld",
            (int)cp_stop_signal, (long long)sf, (long long)emu.sent_total,
            (long long)emu.delivered_total, (long long)slips, (long long)emu.bus_lost,
            (long long)emu.bus_gaps, (long long)emu.bus_restarts);
    lcm_unsubscribe(lc, s1);
    lcm_unsubscribe(lc, s2);
    lcm_destroy(lc);
    return 0;
}
