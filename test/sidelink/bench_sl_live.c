/* Benchmark (label bench): the live daemon's added delivery latency with 10
 * OBUs beaconing at 10 Hz (190 B) plus frame traffic (helpers 2-4 each send
 * an 8-fragment frame of 1200 B fragments to the ego every 100 ms, with a
 * 56-slot reservation), 0.1 veh/m background. Added latency is measured at
 * the receivers as (arrival wall time - deliver_utime), and by the daemon
 * itself (LINK_STATS late_p50/p99/max per period). Target: p99 <= 2 ms.
 * Runs inside tools/netns.sh; BENCH_S sets the duration (default 20 s),
 * BENCH_RT the daemon's SCHED_FIFO priority (default 0: normal scheduling). */
#define _POSIX_C_SOURCE 200809L
#include "sl_test.h"

#include "cp_link_stats_t.h"
#include "sl_live_util.h"

#define N_OBU 10
#define MAX_SAMPLES 400000
#define MAX_PERIODS 600

static int64_t lat_us[MAX_SAMPLES];
static int n_lat;
static float per_p50[MAX_PERIODS], per_p99[MAX_PERIODS], per_max[MAX_PERIODS], per_cbr[MAX_PERIODS];
static int n_per;
static int64_t n_rx_beacon, n_rx_frag;
static int64_t lost[4], l_sent, l_deliv;

static void on_rx(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    int64_t t = live_now_us();
    static cp_ota_packet_t p;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0)
        return;
    if (n_lat < MAX_SAMPLES)
        lat_us[n_lat++] = t - p.deliver_utime;
    if (p.air_bytes > 200)
        n_rx_frag++;
    else
        n_rx_beacon++;
}

static void on_stats(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    static cp_link_stats_t s;
    if (cp_link_stats_t_decode(rb->data, 0, (int)rb->data_size, &s) < 0 || n_per >= MAX_PERIODS)
        return;
    per_p50[n_per] = s.late_p50_us;
    per_p99[n_per] = s.late_p99_us;
    per_max[n_per] = s.late_max_us;
    per_cbr[n_per] = s.cbr;
    for (int i = 0; i < s.n_links; i++) {
        l_sent += s.links[i].sent;
        l_deliv += s.links[i].delivered;
        lost[0] += s.links[i].lost_hd;
        lost[1] += s.links[i].lost_sen;
        lost[2] += s.links[i].lost_pro;
        lost[3] += s.links[i].lost_col;
    }
    n_per++;
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static int cmp_f(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

static void test_bench(void **state)
{
    (void)state;
    const char *bs = getenv("BENCH_S");
    double seconds = bs ? atof(bs) : 20.0;
    const char *rt = getenv("BENCH_RT");   /* SCHED_FIFO priority for cp-chemu, 0 = off */
    char rt_set[64];
    snprintf(rt_set, sizeof rt_set, "rt_priority=%s", rt ? rt : "0");
    const char *sets[] = {"log_level=warn", "bg_density=0.1", rt_set, NULL};
    pid_t pid = live_start_chemu(sets);
    assert_true(pid > 0);
    lcm_t *lc = lcm_create(NULL);
    assert_non_null(lc);
    lcm_subscribe(lc, "OTA_RX_.*", on_rx, NULL);
    lcm_subscribe(lc, "LINK_STATS", on_stats, NULL);
    live_sleep_ms(300);

    int64_t start = live_now_us(), tick = start;
    int64_t k = 0, n_beacon = 0, n_frag = 0;
    while (live_now_us() - start < (int64_t)(seconds * 1e6)) {
        if (live_now_us() >= tick) {   /* every 10 ms: one tenth of the OBUs */
            for (int id = 1; id <= N_OBU; id++) {
                if (id % 10 != (int)(k % 10))
                    continue;
                live_state(lc, id, id == 1 ? CP_VEHICLE_STATE_T_ROLE_EGO : CP_VEHICLE_STATE_T_ROLE_HELPER,
                           30.0 * (id - 1), (id % 3) * 4.0, k);
                if (live_now_us() - start < 500000)
                    continue;
                live_ota(lc, id, -1, k, 4, 190, 0, 100);
                n_beacon++;
                /* helpers 2-4: a frame of 8 x 1200 B fragments to the ego;
                 * 60 slots = 8 x 7 fragment slots + the beacon */
                for (int f = 0; id >= 2 && id <= 4 && f < 8; f++) {
                    live_ota(lc, id, 1, k * 8 + f, 5, 1200, 60, 1200);
                    n_frag++;
                }
            }
            k++;
            tick += 10000;
        }
        lcm_handle_timeout(lc, 2);
    }
    int64_t end = live_now_us();
    while (live_now_us() - end < 1500000)
        lcm_handle_timeout(lc, 10);
    int status = live_stop_chemu(pid);
    lcm_destroy(lc);

    assert_true(n_lat > 100);
    qsort(lat_us, (size_t)n_lat, sizeof lat_us[0], cmp_i64);
    int64_t p50 = lat_us[n_lat / 2], p99 = lat_us[(int)((n_lat - 1) * 0.99)],
            mx = lat_us[n_lat - 1];
    /* skip the first period (start-up) in the daemon's own numbers */
    int first = n_per > 2 ? 1 : 0;
    float dmax = 0, d99 = 0;
    for (int i = first; i < n_per; i++) {
        d99 = per_p99[i] > d99 ? per_p99[i] : d99;
        dmax = per_max[i] > dmax ? per_max[i] : dmax;
    }
    float cbr = n_per ? per_cbr[n_per - 1] : 0;
    qsort(per_p50 + first, (size_t)(n_per - first), sizeof(float), cmp_f);
    printf("bench_sl_live: %.0f s, %d OBUs, sent %lld beacons + %lld fragments, received %lld "
           "beacon and %lld fragment deliveries\n", seconds, N_OBU, (long long)n_beacon,
           (long long)n_frag, (long long)n_rx_beacon, (long long)n_rx_frag);
    printf("bench_sl_live: receiver-side added latency (arrival - deliver_utime) over %d "
           "deliveries: p50 %lld us, p99 %lld us, max %lld us\n", n_lat, (long long)p50,
           (long long)p99, (long long)mx);
    printf("bench_sl_live: daemon lateness over %d periods: median p50 %.0f us, worst p99 %.0f "
           "us, max %.0f us; CBR %.3f\n", n_per - first, (double)per_p50[first + (n_per - first) / 2],
           (double)d99, (double)dmax, (double)cbr);
    printf("bench_sl_live: LINK_STATS: sent %lld delivered %lld lost hd %lld sen %lld pro %lld "
           "col %lld\n", (long long)l_sent, (long long)l_deliv, (long long)lost[0],
           (long long)lost[1], (long long)lost[2], (long long)lost[3]);
    printf("bench_sl_live: target p99 <= 2000 us: %s\n", p99 <= 2000 ? "met" : "MISSED");
    assert_int_equal(status, 0);
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_bench)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
