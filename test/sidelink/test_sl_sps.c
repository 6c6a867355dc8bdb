/* The SPS procedure step by step on hand-built sensing histories
 * (docs/sidelink.md): candidates, RSRP exclusion, the 3 dB raise
 * until 20 % remain, the lowest-RSSI 20 %, half-duplex exclusion, the
 * avoid list, the counter ranges and the keep decision. */
#include "sl_test.h"

#include "cp_err.h"
#include "grid.h"
#include "sps.h"

#define N0 5000   /* the trigger subframe n of every case */

static sl_grid_t grid;
static sl_sps_cfg_t cfg;
static sl_sps_work_t work;
static sl_sense_t hist[2000];

static int setup(void **state)
{
    (void)state;
    assert_int_equal(sl_grid_init(&grid, 10, 4), 0);
    sl_sps_cfg_default(&cfg, &grid, -90.5);
    return 0;
}

static sl_sps_req_t req100(void)
{
    return (sl_sps_req_t){.now = N0, .l_subch = 1, .rri_ms = 100, .prio = 4, .c_resel = 100};
}

static sl_sense_t entry(int64_t sf, int subch, float dbm, int rri, int decoded)
{
    return (sl_sense_t){.subframe = sf, .rx_dbm = dbm, .rri_ms = (int16_t)rri,
                        .subch = (int8_t)subch, .n_subch = 1, .prio = 4, .decoded = (int8_t)decoded};
}

static void test_empty_history(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 1);
    sl_sps_req_t q = req100();
    sl_sps_pick_t p;
    for (int i = 0; i < 500; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), 0);
        assert_int_equal(p.m_total, 400);   /* [n+1, n+100] x 4 sub-channels */
        assert_int_equal(p.n_sa, 400);
        assert_int_equal(p.n_sb, 80);       /* ceil(0.2 * 400) */
        assert_int_equal(p.raises, 0);
        assert_true(p.subframe >= N0 + 1 && p.subframe <= N0 + 100);
        assert_true(p.subch >= 0 && p.subch <= 3);
    }
    /* L = 2 sub-channels: 3 start positions per subframe */
    q.l_subch = 2;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.m_total, 300);
    assert_true(p.subch <= 2);
    /* RRI 50: T2 = 50 */
    q = req100();
    q.rri_ms = 50;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.m_total, 200);
}

static void test_rsrp_exclusion(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 2);
    sl_sps_req_t q = req100();
    sl_sps_pick_t p;
    /* A strong SCI at n-50 on sub-channel 2 reserving +100 ms: (n+50, 2) is out. */
    hist[0] = entry(N0 - 50, 2, -80.0f, 100, 1);
    for (int i = 0; i < 3000; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, hist, 1, NULL, 0, &work, &r, &p), 0);
        assert_int_equal(p.n_sa, 399);
        assert_int_equal(p.n_rsrp0, 1);
        assert_false(p.subframe == N0 + 50 && p.subch == 2);
    }
    /* Below the threshold, not decoded, released (RRI 0), or outside the
     * window: nothing is excluded. */
    hist[0] = entry(N0 - 50, 2, -95.0f, 100, 1);
    hist[1] = entry(N0 - 40, 1, -70.0f, 100, 0);
    hist[2] = entry(N0 - 30, 0, -70.0f, 0, 1);
    hist[3] = entry(N0 - 1001, 3, -70.0f, 100, 1);
    hist[4] = entry(N0, 3, -70.0f, 100, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, 5, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.n_sa, 400);
    /* An SCI older than one period does not reach the window. */
    hist[0] = entry(N0 - 150, 2, -70.0f, 100, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, 1, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.n_sa, 400);
    /* A 1000 ms reservation seen 950 ms ago lands at n+50, and our own
     * C_resel = 100 repetitions every 100 ms also hit later: excluded. */
    hist[0] = entry(N0 - 950, 1, -70.0f, 1000, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, 1, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.n_sa, 399);
    /* A 20 ms reservation seen 10 ms ago: Q = 5 repetitions n+10..n+90. */
    hist[0] = entry(N0 - 10, 0, -70.0f, 20, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, 1, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.n_sa, 395);
    /* A two-sub-channel SCI overlaps two single-sub-channel candidates. */
    hist[0] = entry(N0 - 20, 1, -70.0f, 100, 1);
    hist[0].n_subch = 2;
    assert_int_equal(sl_sps_select(&cfg, &q, hist, 1, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.n_sa, 398);
}

static void test_threshold_raise(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 3);
    sl_sps_req_t q = req100();
    sl_sps_pick_t p;
    /* Every candidate reserved at -80 dBm (an SCI 100 ms before each):
     * excluded at -90.5, -87.5, -84.5 and -81.5 dBm; the fourth raise
     * (-78.5 dBm) frees everything. Candidate c is (n+1+c/4, c%4); the
     * last subframe n+100 could only be reserved by an SCI sent at n, which
     * is not sensed yet, so 396 are reachable. */
    int n = 0;
    for (int c = 0; c < 400; c++)
        hist[n++] = entry(N0 - 99 + c / 4, c % 4, -80.0f, 100, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, n, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.raises, 4);
    assert_int_equal(p.n_rsrp0, 396);
    assert_int_equal(p.n_sa, 400);
    /* 330 of 400 at -80 dBm, 70 free: 70 < 80 (20 %), so raise until -80
     * no longer counts (4 raises). With 320 reserved, 80 remain: no raise. */
    n = 0;
    for (int c = 0; c < 330; c++)
        hist[n++] = entry(N0 - 99 + c / 4, c % 4, -80.0f, 100, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, n, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.raises, 4);
    n = 0;
    for (int c = 0; c < 320; c++)
        hist[n++] = entry(N0 - 99 + c / 4, c % 4, -80.0f, 100, 1);
    for (int i = 0; i < 200; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, hist, n, NULL, 0, &work, &r, &p), 0);
        assert_int_equal(p.raises, 0);
        assert_int_equal(p.n_sa, 80);
        assert_true((p.subframe - (N0 + 1)) * 4 + p.subch >= 320);   /* among the free ones */
    }
    /* A mix: -85 dBm entries go at the second raise, -75 dBm would need five. */
    n = 0;
    for (int c = 0; c < 400; c++)
        hist[n++] = entry(N0 - 99 + c / 4, c % 4, c < 300 ? -75.0f : -85.0f, 100, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, n, NULL, 0, &work, &r, &p), 0);
    assert_int_equal(p.raises, 2);
    assert_int_equal(p.n_sa, 100);
}

static void test_lowest_rssi(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 4);
    sl_sps_req_t q = req100();
    sl_sps_pick_t p;
    /* Undecoded energy (-95 dBm) 200 ms before 320 of the 400 candidates:
     * none is excluded, but S_B must be the 80 quiet ones. */
    int n = 0;
    for (int c = 80; c < 400; c++)
        hist[n++] = entry(N0 - 199 + c / 4, c % 4, -95.0f, 100, 0);
    int seen[400] = {0};
    for (int i = 0; i < 2000; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, hist, n, NULL, 0, &work, &r, &p), 0);
        assert_int_equal(p.n_sa, 400);
        assert_int_equal(p.n_sb, 80);
        int c = (int)(p.subframe - (N0 + 1)) * 4 + p.subch;
        assert_true(c < 80);
        seen[c]++;
    }
    /* the final pick is uniform over S_B: every quiet one is used */
    for (int c = 0; c < 80; c++)
        assert_true(seen[c] > 5);
    /* Energy averaged over the window: 10 weak occurrences outweigh one
     * strong old one of a neighbour candidate less than 10 strong ones. */
    n = 0;
    for (int j = 1; j <= 10; j++)
        hist[n++] = entry(N0 + 1 - 100 * j, 0, -92.0f, 100, 0);   /* candidate (n+1, 0) */
    hist[n++] = entry(N0 + 1 - 1000, 1, -85.0f, 100, 0);          /* candidate (n+1, 1) */
    cfg.min_frac = 1.0 / 400.0;   /* S_B of one: the quietest of the two plus the empty ones */
    assert_int_equal(sl_sps_select(&cfg, &q, hist, n, NULL, 0, &work, &r, &p), 0);
    assert_false(p.subframe == N0 + 1 && p.subch <= 1);
    cfg.min_frac = 0.2;
}

static void test_half_duplex(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 5);
    sl_sps_req_t q = req100();
    sl_sps_pick_t p;
    /* Own transmission at n-90 (not monitored): with every allowed period
     * (20, 50, 100) only the 100 ms one reaches the window: n+10. */
    int64_t own[4] = {N0 - 90};
    for (int i = 0; i < 1000; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, own, 1, &work, &r, &p), 0);
        assert_int_equal(p.n_hd, 4);
        assert_int_equal(p.n_sa, 396);
        assert_true(p.subframe != N0 + 10);
    }
    /* Own transmission 5 ms ago: 20 ms (Q = 5) -> n+15, 35, 55, 75, 95;
     * 50 ms (Q = 2) -> n+45, n+95; 100 ms -> n+95: six subframes. */
    own[0] = N0 - 5;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, own, 1, &work, &r, &p), 0);
    assert_int_equal(p.n_hd, 24);
    /* What the UE sensed in a subframe it sent in is ignored. */
    own[0] = N0 - 50;
    hist[0] = entry(N0 - 50, 2, -70.0f, 100, 1);
    assert_int_equal(sl_sps_select(&cfg, &q, hist, 1, own, 1, &work, &r, &p), 0);
    assert_int_equal(p.n_hd, 4);
    assert_int_equal(p.n_rsrp0, 0);
    /* The avoid list (the UE's other resources) removes whole subframes. */
    int64_t avoid[2] = {N0 + 3, N0 + 7};
    q.avoid = avoid;
    q.n_avoid = 2;
    for (int i = 0; i < 500; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), 0);
        assert_true(p.subframe != N0 + 3 && p.subframe != N0 + 7);
    }
    /* Every subframe avoided: nothing to pick. */
    int64_t many[100];
    for (int i = 0; i < 100; i++)
        many[i] = N0 + 1 + i;
    q.avoid = many;
    q.n_avoid = 100;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), CP_ERR_FULL);
}

static void test_retransmission_resource(void **state)
{
    (void)state;
    /* The blind retransmission: 1..15 subframes after the chosen resource,
     * inside the window, from S_B while it has one there; none asked, none
     * given. A strong reservation on every subframe after n + 20 leaves
     * the retransmission of an early pick inside the free stretch. */
    cp_rng_t r;
    cp_rng_seed(&r, 9);
    sl_sps_req_t q = req100();
    sl_sps_pick_t p;
    int with = 0;
    for (int i = 0; i < 400; i++) {
        q.retx = 1;
        assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), 0);
        if (p.subframe < N0 + 100) {
            assert_true(p.retx_gap >= 1 && p.retx_gap <= SL_SPS_RETX_MAX_GAP);
            assert_true(p.subframe + p.retx_gap <= N0 + 100);
            assert_true(p.retx_subch >= 0 && p.retx_subch <= 3);
            with++;
        }
        q.retx = 0;
        assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), 0);
        assert_int_equal(p.retx_gap, 0);
    }
    assert_true(with > 390);
    /* reserved, strong: every subframe n+21 .. n+99 on all sub-channels */
    int nh = 0;
    for (int64_t sf = N0 - 79; sf <= N0; sf++)
        for (int x = 0; x < 4; x++)
            if (sf < N0)
                hist[nh++] = entry(sf, x, -60.0f, 100, 1);
    q = req100();
    q.retx = 1;
    for (int i = 0; i < 200; i++) {
        assert_int_equal(sl_sps_select(&cfg, &q, hist, nh, NULL, 0, &work, &r, &p), 0);
        /* free: n+1 .. n+20, and n+100, whose SCI (at n) is not sensed yet */
        assert_true(p.subframe <= N0 + 20 || p.subframe == N0 + 100);
        if (p.subframe <= N0 + 20 && p.retx_gap > 0)
            assert_true(p.subframe + p.retx_gap <= N0 + 20);   /* never on a reserved one */
    }
}

static void test_bad_requests(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 6);
    sl_sps_pick_t p;
    sl_sps_req_t q = req100();
    q.l_subch = 5;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), CP_ERR_RANGE);
    q = req100();
    q.rri_ms = 10;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), CP_ERR_RANGE);
    q = req100();
    q.prio = 9;
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 0, NULL, 0, &work, &r, &p), CP_ERR_RANGE);
    q = req100();
    assert_int_equal(sl_sps_select(&cfg, &q, NULL, 3, NULL, 0, &work, &r, &p), CP_ERR_ARG);
    /* threshold index table of 36.213 */
    assert_true(isinf(sl_sps_rsrp_index_dbm(0)) && sl_sps_rsrp_index_dbm(0) < 0);
    assert_near(sl_sps_rsrp_index_dbm(1), -128.0, 0);
    assert_near(sl_sps_rsrp_index_dbm(10), -110.0, 0);
    assert_near(sl_sps_rsrp_index_dbm(65), 0.0, 0);
    assert_true(isinf(sl_sps_rsrp_index_dbm(66)) && sl_sps_rsrp_index_dbm(66) > 0);
}

static void test_counter_and_keep(void **state)
{
    (void)state;
    cp_rng_t r;
    cp_rng_seed(&r, 7);
    const int rri[3] = {100, 50, 20}, lo[3] = {5, 10, 25}, hi[3] = {15, 30, 75};
    for (int k = 0; k < 3; k++) {
        int mn = 1000, mx = 0;
        for (int i = 0; i < 5000; i++) {
            int c = sl_sps_counter_draw(&r, rri[k]);
            mn = c < mn ? c : mn;
            mx = c > mx ? c : mx;
        }
        assert_int_equal(mn, lo[k]);
        assert_int_equal(mx, hi[k]);
    }
    /* Counter 3, keep 0: two announced reservations, the third releases. */
    sl_sps_mac_t m;
    sl_sps_mac_reset(&m);
    sl_sps_pick_t pick = {.subframe = 100, .subch = 1};
    sl_sps_mac_grant(&m, &pick, 1, 100, 3);
    cfg.prob_keep = 0.0;
    assert_int_equal(sl_sps_mac_on_tx(&m, &cfg, &r), 100);
    assert_int_equal(m.next_tx, 200);
    assert_int_equal(sl_sps_mac_on_tx(&m, &cfg, &r), 100);
    assert_int_equal(m.reselect, 0);
    assert_int_equal(sl_sps_mac_on_tx(&m, &cfg, &r), 0);
    assert_int_equal(m.reselect, 1);
    assert_int_equal(m.next_tx, 400);
    /* Keep 1: the last transmission keeps the resource with a new counter. */
    sl_sps_mac_grant(&m, &pick, 1, 100, 1);
    cfg.prob_keep = 1.0;
    assert_int_equal(sl_sps_mac_on_tx(&m, &cfg, &r), 100);
    assert_int_equal(m.reselect, 0);
    assert_true(m.counter >= 5 && m.counter <= 15);
    assert_int_equal(m.keeps, 1);
    /* Keep 0.4: about 40 % of expiries keep. */
    int keeps = 0;
    cfg.prob_keep = 0.4;
    for (int i = 0; i < 10000; i++) {
        sl_sps_mac_grant(&m, &pick, 1, 100, 1);
        keeps += sl_sps_mac_on_tx(&m, &cfg, &r) != 0;
    }
    assert_near(keeps / 10000.0, 0.4, 0.02);
    cfg.prob_keep = 0.0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty_history),  cmocka_unit_test(test_rsrp_exclusion),
        cmocka_unit_test(test_threshold_raise), cmocka_unit_test(test_lowest_rssi),
        cmocka_unit_test(test_half_duplex),    cmocka_unit_test(test_bad_requests),
        cmocka_unit_test(test_counter_and_keep), cmocka_unit_test(test_retransmission_resource),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
