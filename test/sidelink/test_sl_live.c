/* The live daemon inside tools/netns.sh: two OBU-like publishers (vehicle
 * states on VEH_STATE_<id>, 10 Hz broadcast beacons on OTA_TX) exchange
 * packets through a real cp-chemu process. Perfect mode must deliver every
 * packet; the emulated channel at 450 m must deliver the fraction the
 * model's HD, SEN and PRO terms predict (within binomial noise); with
 * background traffic the channel must be loaded; every run must agree with
 * its own LINK_STATS and stop cleanly on SIGTERM. (Collision losses are
 * correlated over a reservation's life, so a 12 s two-OBU run cannot test
 * the full PDR tightly; test_sl_validation does that offline.) */
#define _POSIX_C_SOURCE 200809L
#include "sl_test.h"

#include "cp_link_stats_t.h"
#include "sl_analytical.h"
#include "sl_live_util.h"

typedef struct {
    int rx[3];                 /* deliveries to OBU 1 and 2 */
    int stats;
    int link_sent, link_delivered;   /* summed over LINK_STATS, 1 <-> 2 */
    float late_p99_max, late_max, cbr;
    int64_t deliver_before_tx; /* deliver_utime earlier than utime: wrong */
} live_t;

static void on_rx(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    live_t *l = u;
    static cp_ota_packet_t p;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0)
        return;
    int id = ch[7] - '0';
    if (id >= 1 && id <= 2)
        l->rx[id]++;
    if (p.deliver_utime < p.utime)
        l->deliver_before_tx++;
}

static void on_stats(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    live_t *l = u;
    static cp_link_stats_t s;
    if (cp_link_stats_t_decode(rb->data, 0, (int)rb->data_size, &s) < 0)
        return;
    l->stats++;
    for (int i = 0; i < s.n_links; i++) {
        l->link_sent += s.links[i].sent;
        l->link_delivered += s.links[i].delivered;
    }
    l->cbr = s.cbr;
    if (s.late_p99_us > l->late_p99_max)
        l->late_p99_max = s.late_p99_us;
    if (s.late_max_us > l->late_max)
        l->late_max = s.late_max_us;
}

/* Publishes states and beacons of OBUs 1 (ego, x = 0) and 2 (helper, x = d)
 * for seconds s; returns the beacons sent per OBU. */
static int exchange(lcm_t *lc, double d, double seconds)
{
    int sent = 0;
    int64_t start = live_now_us(), next = start, seq = 0;
    while (live_now_us() - start < (int64_t)(seconds * 1e6)) {
        if (live_now_us() >= next) {
            for (int id = 1; id <= 2; id++) {
                live_state(lc, id, id == 1 ? CP_VEHICLE_STATE_T_ROLE_EGO : CP_VEHICLE_STATE_T_ROLE_HELPER,
                           id == 1 ? 0.0 : d, 0.0, seq);
                /* skip the first 0.5 s so the daemon knows both positions */
                if (live_now_us() - start > 500000) {
                    live_ota(lc, id, -1, seq, 4, 190, 0, 50);
                    sent += id == 1;
                }
            }
            seq++;
            next += 100000;
        }
        lcm_handle_timeout(lc, 10);
    }
    /* drain: deliveries in flight (one RRI) and the last LINK_STATS */
    int64_t end = live_now_us();
    while (live_now_us() - end < 1300000)
        lcm_handle_timeout(lc, 10);
    return sent;
}

static void test_perfect_and_channel(void **state)
{
    (void)state;
    lcm_t *lc = lcm_create(NULL);
    assert_non_null(lc);
    static live_t l;
    lcm_subscribe(lc, "OTA_RX_[12]", on_rx, &l);
    lcm_subscribe(lc, "LINK_STATS", on_stats, &l);

    /* 1. perfect mode, far apart: everything arrives */
    const char *perfect[] = {"log_level=warn", "seed=11", "perfect=true", NULL};
    pid_t pid = live_start_chemu(perfect);
    assert_true(pid > 0);
    live_sleep_ms(300);
    memset(&l, 0, sizeof l);
    int sent = exchange(lc, 2000.0, 4.0);
    assert_int_equal(live_stop_chemu(pid), 0);
    print_message("perfect: sent %d per OBU, delivered %d and %d, stats %d, late p99 %.0f us "
                  "max %.0f us\n", sent, l.rx[1], l.rx[2], l.stats, (double)l.late_p99_max,
                  (double)l.late_max);
    assert_true(sent >= 30);
    assert_int_equal(l.rx[2], sent);
    assert_int_equal(l.rx[1], sent);
    assert_true(l.stats >= 3);
    assert_int_equal(l.deliver_before_tx, 0);

    /* 2. the emulated channel at 450 m without background: losses are
     * independent per packet (shadowing draws), so the delivered fraction
     * must match 1 - HD - SEN - PRO of the model within binomial noise. */
    const double d = 450.0;
    const char *quiet[] = {"log_level=warn", "seed=11", "bg_density=0", NULL};
    pid = live_start_chemu(quiet);
    assert_true(pid > 0);
    live_sleep_ms(300);
    memset(&l, 0, sizeof l);
    sent = exchange(lc, d, 12.0);
    assert_int_equal(live_stop_chemu(pid), 0);
    sl_analytical_cfg_t ac;
    sl_analytical_cfg_default(&ac);
    sl_analytical_point_t p;
    assert_int_equal(sl_analytical_eval(&ac, d, &p), 0);
    double expect = 1.0 - p.p_hd - p.p_sen - p.p_pro;   /* no interferers */
    double frac = (l.rx[1] + l.rx[2]) / (2.0 * sent);
    double sigma = sqrt(expect * (1 - expect) / (2.0 * sent));
    print_message("channel at %.0f m, no background: sent %d per OBU, delivered %d + %d = %.3f, "
                  "expected %.3f (binomial sigma %.3f); LINK_STATS sent %d delivered %d\n", d,
                  sent, l.rx[1], l.rx[2], frac, expect, sigma, l.link_sent, l.link_delivered);
    assert_near(frac, expect, 3.0 * sigma + 0.02);
    assert_int_equal(l.link_delivered, l.rx[1] + l.rx[2]);
    assert_true(l.link_sent >= 2 * sent - 4 && l.link_sent <= 2 * sent);

    /* 3. with 0.1 veh/m background at 300 m: the channel is loaded (CBR),
     * and what arrives is what LINK_STATS says was delivered. */
    const char *busy[] = {"log_level=warn", "seed=11", "bg_density=0.1", NULL};
    pid = live_start_chemu(busy);
    assert_true(pid > 0);
    live_sleep_ms(300);
    memset(&l, 0, sizeof l);
    sent = exchange(lc, 300.0, 5.0);
    assert_int_equal(live_stop_chemu(pid), 0);
    frac = (l.rx[1] + l.rx[2]) / (2.0 * sent);
    print_message("channel at 300 m, 0.1 veh/m background: delivered %.3f, CBR %.3f; LINK_STATS "
                  "sent %d delivered %d\n", frac, (double)l.cbr, l.link_sent, l.link_delivered);
    assert_true(l.cbr > 0.1f && l.cbr < 0.5f);
    assert_true(frac > 0.6);
    assert_int_equal(l.link_delivered, l.rx[1] + l.rx[2]);
    lcm_destroy(lc);
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_perfect_and_channel)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
