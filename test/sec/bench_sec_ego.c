/* bench-sec-ego: the ego's decision time while its receive path verifies
 * 1,000 signatures per second (tools/bench/sec.sh). An ego and three helpers
 * with security on run over memq:// (test/obu/obu_testbed.h) with the real
 * monotonic clock timing each decision; a load node sends the ego one signed
 * beacon per millisecond of bench time, in the name of one of 20 certified
 * vehicles, each with a signature that fails (so every one costs a full
 * ECDSA verification and changes no state). Prints decision p50/p99/max
 * with and without the load and the deadline, and the receive path's cost.
 *   bench-sec-ego [--seconds S] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_channels.h"
#include "cp_ego_cycle_t.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_time.h"
#include "obu_testbed.h"
#include "sec_testpki.h"

#define N_LOAD 20
#define MAX_CYC 4096

static obu_t obus[4];
static testbed_t tb;
static sec_ctx_t load[N_LOAD];
static int32_t totals[MAX_CYC];
static int n_tot, misses;

static int64_t real_clock(void *ctx)
{
    (void)ctx;
    return cp_mono_now();
}

static void on_cycle(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    cp_ego_cycle_t r;
    if (cp_ego_cycle_t_decode(rb->data, 0, (int)rb->data_size, &r) > 0 && r.needed_help && n_tot < MAX_CYC) {
        totals[n_tot++] = r.total_us;
        misses += r.missed;
    }
}

static int cmp(const void *a, const void *b) { return *(const int32_t *)a - *(const int32_t *)b; }

static void send_load(int k, int64_t *verify_ns)
{
    static uint8_t b[1600], env[CP_OTA_MAX_BYTES + 256];
    static cp_ota_packet_t p;
    sec_ctx_t *s = &load[k % N_LOAD];
    cp_beacon_t x;
    memset(&x, 0, sizeof x);
    x.utime = tb.wall_us;
    x.vehicle_id = s->self_id;
    x.seq = k;
    x.request_id = -1;
    x.x = 500;
    int n = cp_beacon_t_encode(b, 0, 1500, &x);
    n = sec_sign(s, -1, b, n, 1500, tb.wall_us, 0);
    b[n - 20] ^= 1;                      /* inside the signature: the verify fails */
    memset(&p, 0, sizeof p);
    p.utime = tb.wall_us;
    p.src_id = s->self_id;
    p.dst_id = -1;
    p.len = (int16_t)n;
    memcpy(p.data, b, (size_t)n);
    int64_t t0 = cp_mono_now();
    (void)CP_PUBLISH(tb.lc, CP_CH_OTA_RX "0", cp_ota_packet_t, &p, env, sizeof env);
    (void)lcm_handle_timeout(tb.lc, 0);
    *verify_ns += cp_mono_now() - t0;
}

static void run(const char *dir, int seconds, int loaded)
{
    obu_config_t cfg;
    if (cp_config_defaults(obu_config_table, obu_config_table_len, &cfg) != 0)
        exit(1);
    cfg.visibility_from_gt = 0;
    cfg.sec_enable = 1;
    snprintf(cfg.sec_dir, sizeof cfg.sec_dir, "%.*s", (int)sizeof cfg.sec_dir - 1, dir);
    n_tot = misses = 0;
    tb_init(&tb);
    for (int i = 0; i < 4; i++)
        if (tb_start(&tb, &obus[i], i, i == 0 ? OBU_ROLE_EGO : OBU_ROLE_HELPER, &cfg) != 0)
            exit(1);
    obu_set_clock(&obus[0], real_clock, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE "0", on_cycle, NULL);
    int64_t verify_ns = 0, sent = 0, rej0 = obus[0].ctx.sec.ctx.cnt.rejected[SEC_REJ_BAD_SIGNATURE];
    /* The certificates first, so the load costs one verification each. */
    if (loaded)
        for (int k = 0; k < N_LOAD; k++) {
            load[k].last_cert_us = INT64_MIN;
            send_load(k, &verify_ns);
        }
    verify_ns = 0;
    rej0 = obus[0].ctx.sec.ctx.cnt.rejected[SEC_REJ_BAD_SIGNATURE];
    for (int ms = 0; ms < seconds * 1000; ms++) {
        if (ms % 100 == 0)
            for (int i = 0; i < 4; i++)
                tb_publish_state(&tb, i, 30.0 * i, i % 2, 10.0, i == 0);
        if (loaded) {
            send_load(ms, &verify_ns);
            sent++;
        }
        tb_run(&tb, 1);
    }
    qsort(totals, (size_t)n_tot, sizeof totals[0], cmp);
    int64_t rejected = obus[0].ctx.sec.ctx.cnt.rejected[SEC_REJ_BAD_SIGNATURE] - rej0;
    printf("%-28s cycles %4d  decision p50 %5d us  p99 %5d us  max %5d us  deadline %lld us  misses %d",
           loaded ? "1,000 verifications/s:" : "no load:", n_tot, n_tot ? totals[n_tot / 2] : -1,
           n_tot ? totals[(n_tot * 99) / 100 < n_tot ? (n_tot * 99) / 100 : n_tot - 1] : -1,
           n_tot ? totals[n_tot - 1] : -1, (long long)cfg.deadline_us, misses);
    if (loaded)
        printf("  (%lld load messages, %lld rejected as bad signatures, receive path %.1f us each)",
               (long long)sent, (long long)rejected, sent ? (double)verify_ns / 1000.0 / (double)sent : 0.0);
    printf("\n");
    tb_fini(&tb);
}

int main(int argc, char **argv)
{
    int seconds = 60;
    for (int i = 1; i + 1 < argc; i += 2)
        if (strcmp(argv[i], "--seconds") == 0)
            seconds = atoi(argv[i + 1]);
    if (seconds < 5 || seconds > 3600) {
        fprintf(stderr, "usage: bench-sec-ego [--seconds S >= 5]\n");
        return 2;
    }
    cp_log_init("bench", CP_LOG_ERROR);
    sec_testpki_t pki;
    int32_t ids[4 + N_LOAD];
    for (int i = 0; i < 4 + N_LOAD; i++)
        ids[i] = i < 4 ? i : 100 + i;
    if (sec_testpki_make(&pki, ids, 4 + N_LOAD, 1700000000u, 1900000000u) != 0)
        return 1;
    char err[256];
    sec_config_t c = {.dir = pki.dir, .freshness_us = 200000, .cert_period_us = 1000000};
    for (int k = 0; k < N_LOAD; k++)
        if (sec_init(&load[k], &c, ids[4 + k], 1800000000LL * 1000000LL, err, sizeof err) != 0)
            return 1;
    printf("# %d s of bench time per run, ego + 3 helpers, security on, decisions timed by CLOCK_MONOTONIC\n", seconds);
    run(pki.dir, seconds, 0);
    run(pki.dir, seconds, 1);
    for (int k = 0; k < N_LOAD; k++)
        sec_fini(&load[k]);
    sec_testpki_remove(&pki);
    return 0;
}
