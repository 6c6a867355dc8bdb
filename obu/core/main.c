/* cp-obu: one vehicle's OBU daemon, helper or ego. A thin main over the OBU
 * library: parse (cp_cli.h), init, loop, fini. The loop waits for LCM
 * traffic until the next timer (absolute monotonic time), stamps the time,
 * dispatches and runs the timers, until SIGINT/SIGTERM. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_cli.h"
#include "cp_err.h"
#include "cp_log.h"
#include "cp_service.h"
#include "cp_signal.h"
#include "cp_time.h"
#include "obu.h"

static obu_t obu;
static obu_frames_t frames;   /* tens of MB of frame buffers: static, never on the stack */

typedef struct {
    long id;
    int role;                 /* obu_role_t, -1 until given */
    const obu_config_t *cfg;
    obu_resolved_t rs;
    char url[256];
} args_t;

static int on_option(void *ctx, const char *flag, const char *v, char *err, size_t errlen)
{
    args_t *a = ctx;
    if (!strcmp(flag, "--id")) {
        char *end;
        a->id = strtol(v, &end, 10);
        if (*end || end == v || a->id < 0 || a->id > 1000000) {
            (void)snprintf(err, errlen, "'%s' is not a vehicle id (0..1000000)", v);
            return -1;
        }
        return 0;
    }
    a->role = !strcmp(v, "ego") ? OBU_ROLE_EGO : !strcmp(v, "helper") ? OBU_ROLE_HELPER : -1;
    if (a->role < 0) {
        (void)snprintf(err, errlen, "'%s' is not helper or ego", v);
        return -1;
    }
    return 0;
}

static int check(void *ctx, char *err, size_t errlen)
{
    args_t *a = ctx;
    if (a->id < 0 || a->role < 0) {
        (void)snprintf(err, errlen, "--id and --role are required (see --help)");
        return -1;
    }
    return obu_config_resolve(a->cfg, &a->rs, err, errlen) == CP_OK ? 0 : -1;
}

static int parse(int argc, char **argv, obu_config_t *cfg, args_t *a)
{
    static const cp_cli_opt_t opts[] = {
        {"--id", NULL, "N", "vehicle id (required)"},
        {"--role", NULL, "helper|ego", "the role this OBU plays (required)"},
    };
    a->id = -1;
    a->role = -1;
    a->cfg = cfg;
    if (cp_config_defaults(obu_config_table, obu_config_table_len, cfg) != CP_OK)
        return 1;
    cp_cli_t cli = {.prog = "cp-obu", .synopsis = "--id N --role helper|ego [options]",
                    .about = "One vehicle's on-board unit over LCM (obu/README.md).",
                    .table = obu_config_table, .n_table = obu_config_table_len, .cfg = cfg,
                    .opts = opts, .n_opts = sizeof opts / sizeof opts[0], .on_option = on_option,
                    .check = check, .ctx = a, .lcm_url = a->url, .lcm_url_size = sizeof a->url};
    return cp_cli_parse(&cli, argc, argv);
}

static obu_time_t now_pair(void)
{
    obu_time_t t = {cp_mono_now(), cp_wall_now()};
    return t;
}

/* A loop whose LCM socket failed this many passes in a row is not healthy:
 * the service watchdog stops being fed and the manager restarts it. */
#define OBU_MAX_ERROR_STREAK 50

/* Until a signal: returns the LCM errors seen. */
static int64_t run(lcm_t *lc, cp_service_t *svc)
{
    struct pollfd pfd = {.fd = lcm_get_fileno(lc), .events = POLLIN, .revents = 0};
    int64_t lcm_errors = 0;
    int streak = 0;
    const int64_t max_wait = cp_service_max_wait_ns(svc);
    while (!cp_stop_signal) {
        int64_t wake = obu_next_wakeup(&obu), now = cp_mono_now();
        if (max_wait > 0 && wake > now + max_wait)
            wake = now + max_wait;
        int timeout_ms = wake <= now ? 0 : (int)((wake - now + CP_NS_PER_MS - 1) / CP_NS_PER_MS);
        if (timeout_ms > 1000)
            timeout_ms = 1000;
        int n = poll(&pfd, 1, timeout_ms);
        obu_set_time(&obu, now_pair());
        int failed = (n > 0 && lcm_handle(lc) != 0) || (n < 0 && errno != EINTR);
        lcm_errors += failed;
        streak = failed ? streak + 1 : 0;
        obu_set_time(&obu, now_pair());
        obu_tick(&obu);
        cp_service_kick(svc, cp_mono_now(), streak < OBU_MAX_ERROR_STREAK);
    }
    return lcm_errors;
}

int main(int argc, char **argv)
{
    static obu_config_t cfg;
    static args_t a;
    int rc = parse(argc, argv, &cfg, &a);
    if (rc != CP_CLI_RUN)
        return rc;
    static char component[32];
    (void)snprintf(component, sizeof component, "cp-obu.%ld", a.id);
    cp_log_init(component, a.rs.log_level);
    if (cp_signal_install() != 0) {
        CP_ERROR(OBU_EV_START, "cannot install signal handlers");
        return 1;
    }
    lcm_t *lc = lcm_create(a.url[0] ? a.url : NULL);
    if (!lc) {
        CP_ERROR(OBU_EV_START, "lcm_create(%s) failed (multicast needs tools/netns.sh)", a.url[0] ? a.url : "default");
        return 1;
    }
    rc = obu_init(&obu, (int32_t)a.id, (obu_role_t)a.role, &cfg, lc, now_pair(), &frames);
    if (rc != CP_OK) {
        CP_ERROR(OBU_EV_START, "init failed: %s", cp_strerror(rc));
        lcm_destroy(lc);
        return 1;
    }
    static cp_service_t svc;
    cp_service_init(&svc, cp_mono_now());
    (void)cp_service_ready(&svc, a.role == OBU_ROLE_EGO ? "ego" : "helper");
    int64_t lcm_errors = run(lc, &svc);
    cp_service_stopping(&svc);
    obu_log_counters(&obu, (int)cp_stop_signal, lcm_errors);
    obu_fini(&obu);
    lcm_destroy(lc);
    return 0;
}
