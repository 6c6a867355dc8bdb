/* Misbehaving nodes and faults against the OBU's public API, over memq://
 * with fake time: one test per finding of the over-the-air review. An
 * "attacker" publishes forged over-the-air packets straight onto a victim's
 * OTA_RX channel (the air is not authenticated: any sender id can be
 * claimed). Each test states what must hold: the cycle goes on, the protocol
 * binds, the tables stay bounded, restarts are recognised. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>

#include "cp_beacon_t.h"
#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_ego_cycle_t.h"
#include "cp_grant_t.h"
#include "cp_help_request_t.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_rng.h"
#include "jpeg_codec.h"
#include "link_est.h"
#include "obu_testbed.h"
#include "obu_tx.h"
#include "ota.h"
#include "reassembly.h"
#include "stripes.h"

/* ---- the bed: ego 0 (and optionally ego 5), helpers 1, 2, 3 ------------ */

static obu_t ego, ego2, h1, h2, h3;
static testbed_t tb;
static obu_config_t cfg;
static cp_ego_cycle_t last_cycle[2];      /* [0]: ego 0, [1]: ego 5 */
static int n_cycles[2];
static int64_t last_request_id[2] = {-1, -1};   /* heard on the air */
static int64_t last_grant_seq[2];
static int frames_at[2][8];               /* frames published at ego [e] from helper [h] */
#define MAX_IDS 256
static int64_t frame_ids_at[2][8][MAX_IDS]; /* their frame ids, first MAX_IDS */
static uint8_t pkt_buf[4096];
static stripe_set_t stripes;
static jpeg_codec_t codec;

static int eix(int32_t ego_id) { return ego_id == 0 ? 0 : 1; }

static void on_cycle(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)u;
    int e = strcmp(ch, CP_CH_EGO_CYCLE "0") == 0 ? 0 : 1;
    if (cp_ego_cycle_t_decode(rb->data, 0, (int)rb->data_size, &last_cycle[e]) > 0)
        n_cycles[e]++;
}

static void on_frame(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)u;
    int e = strcmp(ch, CP_CH_HELPER_FRAME "0") == 0 ? 0 : 1;
    cp_helper_frame_t f;
    const uint8_t *jpeg;
    if (cp_helper_frame_t_decode_view(rb->data, (int)rb->data_size, &f, &jpeg) < 0)
        return;
    if (f.helper_id >= 0 && f.helper_id < 8) {
        int n = frames_at[e][f.helper_id]++;
        if (n < MAX_IDS)
            frame_ids_at[e][f.helper_id][n] = f.frame_id;
    }
}

/* Fragments each helper put on the air: (src, frame id) -> dst. */
#define MAX_SENT 512
static struct {
    int32_t src, dst;
    int64_t frame_id;
} sent[MAX_SENT];
static int n_sent;
static int split_frames;   /* frames whose fragments went to two egos */

static void note_fragment(const cp_frame_fragment_t *f)
{
    for (int i = 0; i < n_sent; i++)
        if (sent[i].src == f->src_id && sent[i].frame_id == f->frame_id) {
            if (sent[i].dst != f->dst_id)
                split_frames++;
            return;
        }
    if (n_sent < MAX_SENT) {
        sent[n_sent].src = f->src_id;
        sent[n_sent].dst = f->dst_id;
        sent[n_sent].frame_id = f->frame_id;
        n_sent++;
    }
}

static void on_air(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    static cp_ota_packet_t p;
    static cp_frame_fragment_t f;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0)
        return;
    switch (ota_kind(p.data, p.len)) {
    case OTA_HELP_REQUEST: {
        cp_help_request_t r;
        if (cp_help_request_t_decode(p.data, 0, p.len, &r) > 0)
            last_request_id[eix(r.ego_id)] = r.request_id;
        break;
    }
    case OTA_GRANT: {
        cp_grant_t g;
        if (cp_grant_t_decode(p.data, 0, p.len, &g) > 0)
            last_grant_seq[eix(g.ego_id)] = g.seq;
        break;
    }
    case OTA_FRAGMENT:
        if (cp_frame_fragment_t_decode(p.data, 0, p.len, &f) > 0)
            note_fragment(&f);
        break;
    default:
        break;
    }
}

static void drain(void)
{
    for (int guard = 0; guard < 100000; guard++) {
        obu_time_t t = {tb.mono_ns, tb.wall_us};
        for (int i = 0; i < tb.n; i++)
            obu_set_time(tb.obus[i], t);
        if (lcm_handle_timeout(tb.lc, 0) <= 0)
            return;
    }
}

static void states(int two_egos)
{
    tb_publish_state(&tb, 0, 0.0, 0, 15.0, 1);
    tb_publish_state(&tb, 1, 30.0, 0, 14.0, 0);
    tb_publish_state(&tb, 2, 45.0, 1, 12.0, 0);
    tb_publish_state(&tb, 3, 120.0, 0, 10.0, 0);
    if (two_egos)
        tb_publish_state(&tb, 5, 10.0, 1, 15.0, 1);
}

static void bed_up(int two_egos)
{
    cp_log_init("test", CP_LOG_ERROR);
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &cfg), 0);
    cfg.visibility_from_gt = 0;
    cfg.max_helpers = 2;
    cfg.cycle_ms = 1000;
    cfg.ack_window_ms = 200;
    cfg.grant_validity_ms = 1500;
    cfg.silent_ms = 400;
    /* the protocol under the paper objective, which always fills M (the need
     * objective leaves out a helper that adds nothing: test_obu_need.c) */
    (void)snprintf(cfg.objective, sizeof cfg.objective, "paper");
    memset(last_cycle, 0, sizeof last_cycle);
    memset(n_cycles, 0, sizeof n_cycles);
    memset(frames_at, 0, sizeof frames_at);
    last_request_id[0] = last_request_id[1] = -1;
    n_sent = split_frames = 0;
    tb_init(&tb);
    assert_int_equal(tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h1, 1, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h2, 2, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h3, 3, OBU_ROLE_HELPER, &cfg), 0);
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE ".*", on_cycle, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_HELPER_FRAME ".*", on_frame, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_OTA_TX, on_air, NULL);
    states(two_egos);
    if (!codec.enc)
        assert_int_equal(jpeg_codec_init(&codec), 0);
}

static int setup_one(void **state)
{
    (void)state;
    bed_up(0);
    return 0;
}

static int setup_two(void **state)
{
    (void)state;
    bed_up(1);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tb_fini(&tb);
    return 0;
}

static obu_t *helper_obu(int id) { return id == 1 ? &h1 : id == 2 ? &h2 : &h3; }

/* Runs ms of fake time, republishing the vehicle states every 100 ms. */
static void run(int ms, int two_egos)
{
    for (int t = 0; t < ms; t += 100) {
        states(two_egos);
        tb_run(&tb, ms - t < 100 ? ms - t : 100);
    }
}

/* ---- the attacker ------------------------------------------------------ */

/* Publishes an encoded inner message as if src had sent it, on dst's OTA_RX. */
static void forge(int32_t src, int32_t dst, const void *inner, int len)
{
    static cp_ota_packet_t p;
    static int64_t seq;
    assert_int_equal(ota_wrap(&p, src, -1, seq++, inner, len, len, 0, 100, tb.wall_us), 0);
    p.deliver_utime = tb.wall_us;
    char ch[CP_CHANNEL_MAX];
    assert_true(CP_PUBLISH(tb.lc, cp_channel(ch, CP_CH_OTA_RX, dst), cp_ota_packet_t, &p, pkt_buf,
                           sizeof pkt_buf) == 0);
    drain();
}

static cp_beacon_t plausible_beacon(int32_t id, double x, int lane)
{
    cp_beacon_t b;
    memset(&b, 0, sizeof b);
    b.utime = tb.wall_us;
    b.vehicle_id = id;
    b.request_id = -1;
    b.x = x;
    b.y = 3.5 * lane;
    b.speed_mps = 12.0;
    b.lane = lane;
    b.visual_range_m = 200.0;
    b.tx_power_dbm = 23.0;
    b.cbr = -1.0;
    b.rx_pdr = -1.0;
    b.mean_delay_ms = 20.0;
    b.demand_bits = 80000;
    b.exposure_s = 0.01;
    return b;
}

static void forge_beacon(int32_t dst, const cp_beacon_t *b)
{
    uint8_t inner[512];
    int len = cp_beacon_t_encode(inner, 0, (int)sizeof inner, b);
    assert_true(len > 0);
    forge(b->vehicle_id, dst, inner, len);
}

static void forge_request(int32_t src_ego, int32_t dst, int64_t request_id)
{
    cp_help_request_t r;
    memset(&r, 0, sizeof r);
    r.utime = tb.wall_us;
    r.request_id = request_id;
    r.ego_id = src_ego;
    r.ack_window_ms = 200;
    r.max_helpers = 2;
    r.visibility_m = 20.0;
    uint8_t inner[512];
    int len = cp_help_request_t_encode(inner, 0, (int)sizeof inner, &r);
    assert_true(len > 0);
    forge(src_ego, dst, inner, len);
}

static void forge_grant(int32_t src_ego, int32_t dst, int32_t helper, int32_t slots, int64_t request_id,
                        int64_t seq, int64_t valid_us)
{
    cp_grant_t g;
    memset(&g, 0, sizeof g);
    g.utime = tb.wall_us;
    g.seq = seq;
    g.ego_id = src_ego;
    g.request_id = request_id;
    g.n_helpers = 1;
    g.helper_ids[0] = helper;
    g.slots[0] = slots;
    g.slot_bits = 1544;
    g.period_ms = 100;
    g.valid_from_utime = tb.wall_us;
    g.valid_until_utime = tb.wall_us + valid_us;
    uint8_t inner[512];
    int len = cp_grant_t_encode(inner, 0, (int)sizeof inner, &g);
    assert_true(len > 0);
    forge(src_ego, dst, inner, len);
}

/* Real stripe fragments of a w x h pattern (abbreviated JPEG, as helpers send). */
static void build_stripes(int w, int h)
{
    static uint8_t rgb[OBU_MAX_FRAME_W * OBU_MAX_FRAME_H * 3];
    tb_pattern(rgb, w, h, 3);
    assert_int_equal(stripes_build(&stripes, &codec, rgb, w, h, 16, 60), 0);
}

static void fill_fragment(cp_frame_fragment_t *f, int32_t src, int32_t dst, int64_t frame_id, int k)
{
    memset(f, 0, sizeof *f);
    f->utime = tb.wall_us;
    f->src_id = src;
    f->dst_id = dst;
    f->frame_id = frame_id;
    f->capture_utime = tb.wall_us;
    f->camera.width = stripes.width;
    f->camera.height = stripes.height;
    f->camera.fx = f->camera.fy = 300;
    f->frag_index = (int16_t)k;
    f->frag_count = (int16_t)stripes.n;
    f->width = (int16_t)stripes.width;
    f->height = (int16_t)stripes.height;
    f->stripe_y = stripes.y[k];
    f->stripe_h = stripes.h[k];
    f->jpeg_quality = stripes.quality[k];
    f->payload_len = stripes.len[k];
    memcpy(f->payload, stripes.data[k], (size_t)stripes.len[k]);
}

static void forge_fragment(int32_t src, int32_t dst, int64_t frame_id, int k)
{
    static cp_frame_fragment_t f;
    static uint8_t inner[CP_OTA_MAX_BYTES];
    fill_fragment(&f, src, dst, frame_id, k);
    int len = cp_frame_fragment_t_encode(inner, 0, (int)sizeof inner, &f);
    assert_true(len > 0);
    forge(src, dst, inner, len);
}

static int selected_in(const cp_ego_cycle_t *c, int id)
{
    for (int k = 0; k < c->n_selected; k++)
        if (c->selected_ids[k] == id)
            return 1;
    return 0;
}

static int candidate_in(const cp_ego_cycle_t *c, int id)
{
    for (int k = 0; k < c->n_candidates; k++)
        if (c->candidate_ids[k] == id)
            return 1;
    return 0;
}

/* The ego's estimate of the packet error rate from id (the prior when it
 * has no entry for it). */
static double per_of(const obu_t *e, int32_t id, double dist_m)
{
    const nbr_entry_t *n = obu_neighbour(e, id);
    return link_est_per(&e->ctx.nb.est, n ? &n->link : NULL, sl_analytical_table_per(&e->ego.prior, dist_m));
}

/* ---- D1: one implausible beacon must not break every decision ---------- */

/* Vehicle 50, established by four plausible beacons (so it is in the
 * instance as an occluder), then sends bad; the cycle must go on without
 * it and the beacon be counted under its reason. */
static void check_cycle_survives(const char *what, cp_beacon_t bad, plaus_reason_t why)
{
    bed_up(0);
    run(600, 0);
    for (int k = 0; k < 4; k++) {              /* 12 m/s: 1.2 m a beacon */
        cp_beacon_t good = plausible_beacon(50, 60.0 + 1.2 * k, 0);
        forge_beacon(0, &good);
        run(100, 0);
    }
    run(100, 0);                               /* request at 1000 ms, window until 1200 ms */
    bad.utime = tb.wall_us;
    forge_beacon(0, &bad);
    run(200, 0);
    int64_t counted = 0;
    for (int r = 0; r < PLAUS_N_REASONS; r++)
        counted += ego.ctx.cnt.implausible[r];
    printf("D1 %-28s: %d candidates, %d selected; counted implausible %lld (as its reason %lld)\n", what,
           last_cycle[0].n_candidates, last_cycle[0].n_selected, (long long)counted,
           (long long)ego.ctx.cnt.implausible[why]);
    assert_non_null(obu_neighbour(&ego, 50));    /* established: the liar was in the instance's reach */
    assert_int_equal(n_cycles[0], 1);
    assert_int_equal(last_cycle[0].n_selected, 2);
    assert_false(selected_in(&last_cycle[0], 50));
    assert_int_equal(ego.ctx.cnt.implausible[why], 1);
    assert_int_equal(counted, 1);
    tb_fini(&tb);
}

static void test_d1_implausible_beacon_excluded(void **state)
{
    (void)state;
    static const struct {
        const char *what;
        int field;
        double value;
        plaus_reason_t why;
    } bad[] = {
        {"x NaN", 0, NAN, PLAUS_NOT_FINITE},
        {"x Inf", 0, INFINITY, PLAUS_NOT_FINITE},
        {"|x| > 1e12", 0, 2e12, PLAUS_POSITION},
        {"tx power 61 dBm", 1, 61.0, PLAUS_TX_POWER},
        {"delay Inf", 2, INFINITY, PLAUS_NOT_FINITE},
        {"visual range > 1e12", 3, 2e12, PLAUS_VISUAL_RANGE},
        {"heading NaN", 4, NAN, PLAUS_NOT_FINITE},
        {"lane -2e9", 5, -2e9, PLAUS_LANE},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        cp_beacon_t b = plausible_beacon(50, 60.0 + 1.2 * 5, 0);
        double *fields[] = {&b.x, &b.tx_power_dbm, &b.mean_delay_ms, &b.visual_range_m, &b.heading_rad};
        if (bad[i].field < 5)
            *fields[bad[i].field] = bad[i].value;
        else
            b.lane = (int32_t)bad[i].value;
        check_cycle_survives(bad[i].what, b, bad[i].why);
    }
}

/* The ego's own state slightly out of range (speed -0.01 m/s). */
static void test_d1_own_speed_negative(void **state)
{
    (void)state;
    for (int t = 0; t < 1300; t += 100) {           /* the ego stands, its speed read as -0.01 m/s */
        states(0);
        tb_publish_state(&tb, 0, 0.0, 0, -0.01, 1);
        tb_run(&tb, 100);
    }
    assert_int_equal(n_cycles[0], 1);
    assert_int_equal(last_cycle[0].n_selected, 2);
}

/* ---- D2: link_est is finite in [0, 1] for every int64 input ------------- */

static void test_d2_link_est_extreme_sequences(void **state)
{
    (void)state;
    link_est_t le;
    link_est_init(&le, 10.0, 200.0);
    const int64_t vals[] = {INT64_MIN, INT64_MIN + 1, -1, 0, 1, 63, 64, 65, INT64_MAX - 64, INT64_MAX - 1,
                            INT64_MAX, 1LL << 62, -(1LL << 62)};
    const int nv = (int)(sizeof vals / sizeof vals[0]);
    int64_t t = 0;
    for (int a = 0; a < nv; a++)
        for (int b = 0; b < nv; b++)
            for (int c = 0; c < nv; c++) {
                link_est_link_t l;
                const int64_t seq[3] = {vals[a], vals[b], vals[c]};
                for (int k = 0; k < 3; k++) {
                    t += 100000000;
                    if (k == 0)
                        link_est_start(&l, seq[k], t, LINK_EST_UNCOUNTED);
                    else
                        link_est_observe(&le, &l, seq[k], t, LINK_EST_UNCOUNTED);
                    double per = link_est_per(&le, &l, 0.1);
                    assert_true(isfinite(per) && per >= 0.0 && per <= 1.0);
                    int exp_n = -1, rcv = -1;
                    link_est_counts(&l, &exp_n, &rcv);
                    assert_true(exp_n >= 1 && exp_n <= OBU_SEQ_WINDOW && rcv >= 0 && rcv <= exp_n);
                }
            }
}

/* The same through the ego: extreme sequence numbers in helper 1's name. */
static void test_d2_extreme_seq_through_ego(void **state)
{
    (void)state;
    run(1050, 0);
    const int64_t seqs[] = {INT64_MIN, INT64_MAX, INT64_MIN + 1, 0};
    for (int i = 0; i < 4; i++) {
        cp_beacon_t b = plausible_beacon(1, 30.0, 0);
        b.seq = seqs[i];
        forge_beacon(0, &b);
    }
    run(250, 0);
    printf("D2: helper 1 PER %.3f after extreme sequence numbers in its name\n", per_of(&ego, 1, 30.0));
    assert_int_equal(n_cycles[0], 1);
    assert_int_equal(last_cycle[0].n_selected, 2);
    assert_true(per_of(&ego, 1, 30.0) < 0.5);      /* no phantom losses from the jumps */
    for (int k = 0; k < last_cycle[0].n_candidates; k++)
        assert_true(isfinite(last_cycle[0].per_est[k]) && last_cycle[0].per_est[k] >= 0.0f &&
                    last_cycle[0].per_est[k] <= 1.0f);
}

/* ---- D3: one spoofed beacon must not poison a link for good ------------- */

static void test_d3_spoofed_seq_does_not_poison(void **state)
{
    (void)state;
    run(3000, 0);
    double before = per_of(&ego, 1, 30.0);
    const nbr_entry_t *n = obu_neighbour(&ego, 1);
    assert_non_null(n);
    int64_t resets0 = n->link.resets;
    cp_beacon_t b = plausible_beacon(1, 30.0, 0);
    b.seq = INT64_MAX;
    forge_beacon(0, &b);
    /* the jump is taken for a restart of the numbering, not for phantom
     * losses: the link starts over at the forged number */
    assert_int_equal(n->link.resets, resets0 + 1);
    assert_true(n->link.last_seq == INT64_MAX && n->link.window == 1u);
    run(5000, 0);                                    /* 50 genuine beacons, no loss */
    double after = per_of(&ego, 1, 30.0);
    printf("D3: PER of helper 1 before %.3f, 50 beacons after a seq INT64_MAX spoof %.3f; restarts %lld\n", before,
           after, (long long)(n->link.resets - resets0));
    assert_true(after < 0.2);
    assert_int_equal(n->link.resets, resets0 + 2);   /* the genuine numbers, going back, a second one */
}

/* ---- D4: requests cannot be pre-empted or re-point a helper ------------- */

static void test_d4_request_preemption(void **state)
{
    (void)state;
    run(900, 0);
    /* The attacker predicts the ego's next request id from the last one and
     * sends it first, in the ego's name. */
    for (int32_t h = 1; h <= 3; h++)
        forge_request(0, h, ego.ego.request_id + 1);
    run(400, 0);
    printf("D4: %d candidates after pre-emptive requests\n", last_cycle[0].n_candidates);
    assert_int_equal(last_cycle[0].n_candidates, 3);
    assert_int_equal(last_cycle[0].n_selected, 2);
}

static void test_d4_foreign_request_does_not_repoint(void **state)
{
    (void)state;
    run(1300, 0);
    assert_int_equal(last_cycle[0].n_selected, 2);
    int id = last_cycle[0].selected_ids[0];
    forge_request(7, id, 1);                 /* another "ego" asks our streaming helper */
    forge_request(7, id, 99);
    int before = frames_at[0][id];
    tb_publish_camera(&tb, id, 1, 320, 240, 0);
    run(400, 0);
    printf("D4: helper %d frames at ego 0 after a foreign request: %d\n", id, frames_at[0][id] - before);
    assert_int_equal(frames_at[0][id] - before, 1);
}

/* ---- D5: only the Acked ego's grant, capped, for a bounded time ---------- */

static void test_d5_forged_grant_ignored(void **state)
{
    (void)state;
    run(1300, 0);
    int unselected = 0;
    for (int id = 1; id <= 3; id++)
        if (!selected_in(&last_cycle[0], id))
            unselected = id;
    assert_true(unselected > 0);
    /* A grant in the ego's name for a request the helper never Acked, with
     * a slot count inside the pool so only the binding can refuse it. */
    forge_grant(0, unselected, unselected, 50, 123456789, last_grant_seq[0] + 1, 1000000);
    assert_false(helper_obu(unselected)->helper.granted);
    /* Over the pool and for 60 s, for the same unacked request. */
    forge_grant(0, unselected, unselected, 397, 123456789, last_grant_seq[0] + 2, 60000000);
    assert_false(helper_obu(unselected)->helper.granted);
    /* A grant from a vehicle the helper never Acked. */
    forge_grant(9, unselected, unselected, 50, last_request_id[0], 1000, 1000000);
    assert_false(helper_obu(unselected)->helper.granted);
}

static void test_d5_grant_capped_by_pool(void **state)
{
    (void)state;
    run(1300, 0);
    int id = last_cycle[0].selected_ids[0];
    obu_t *h = helper_obu(id);
    const int32_t huge[] = {397, 2000, INT32_MAX};
    for (int i = 0; i < 3; i++) {
        forge_grant(0, id, id, huge[i], last_request_id[0], last_grant_seq[0] + 1 + i, 1000000);
        int rsv, rri;
        obu_tx_reservation(&h->ctx, &rsv, &rri);
        printf("D5: forged grant of %d slots -> helper holds %d, reserves %d\n", huge[i],
               h->helper.granted ? h->helper.slots : 0, rsv);
        /* cp-chemu accepts at most S sub-channels times its resources per RRI */
        assert_true(rsv > 0 && rsv <= (int)cfg.sl_subchannels * CP_SL_MAX_RESOURCES);
        assert_true(!h->helper.granted || h->helper.slots <= cfg.rb_slots);
    }
}

static void test_d5_grant_lifetime_bounded(void **state)
{
    (void)state;
    run(1300, 0);
    int id = last_cycle[0].selected_ids[0];
    obu_t *h = helper_obu(id);
    forge_grant(0, id, id, 50, last_request_id[0], last_grant_seq[0] + 1, 60000000);
    tb.muted[0] = 1;                          /* the ego falls silent */
    run(3 * (int)cfg.grant_validity_ms, 0);
    tb.muted[0] = 0;
    printf("D5: helper %d granted %d s after its ego went silent (forged 60 s validity)\n", id,
           3 * (int)cfg.grant_validity_ms / 1000);
    assert_false(h->helper.granted);
}

/* ---- D6: one fragment with frame id INT64_MAX must not blackhole H ------ */

static void test_d6_frame_id_blackhole(void **state)
{
    (void)state;
    run(1300, 0);
    int id = last_cycle[0].selected_ids[0];
    build_stripes(320, 240);
    forge_fragment(id, 0, INT64_MAX, 0);
    run(400, 0);
    int before = frames_at[0][id];
    for (int f = 1; f <= 3; f++) {
        tb_publish_camera(&tb, id, f, 320, 240, f);
        run(300, 0);
    }
    printf("D6: %d of 3 frames of helper %d after a frame-id INT64_MAX fragment\n", frames_at[0][id] - before,
           id);
    assert_true(frames_at[0][id] - before >= 2);
}

/* ---- D7: fragments of helpers never granted are not reassembled -------- */

static void test_d7_ungranted_fragments_dropped(void **state)
{
    (void)state;
    run(1300, 0);
    int unselected = 0;
    for (int id = 1; id <= 3; id++)
        if (!selected_in(&last_cycle[0], id))
            unselected = id;
    build_stripes(320, 240);
    for (int k = 0; k < stripes.n; k++) {
        forge_fragment(unselected, 0, 77, k);   /* a real helper that was not granted */
        forge_fragment(40, 0, 77, k);           /* an id nobody granted */
    }
    run(1500, 0);
    printf("D7: frames published from ungranted %d: %d, from 40: %d\n", unselected, frames_at[0][unselected],
           0);
    assert_int_equal(frames_at[0][unselected], 0);
    assert_int_equal(ego.ego.frames_published, 0);
}

/* ---- D8: a flood of new frames costs bounded CPU ------------------------ */

static int64_t thread_cpu_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (int64_t)t.tv_sec * 1000000000LL + t.tv_nsec;
}

static void test_d8_new_frame_flood(void **state)
{
    (void)state;
    run(1300, 0);
    int id = last_cycle[0].selected_ids[0];
    build_stripes(1280, 960);                 /* the largest frame: the costliest to open */
    /* What opening and closing one frame costs: the grey fill and the re-encode. */
    static uint8_t rgb[OBU_MAX_FRAME_W * OBU_MAX_FRAME_H * 3], out[CP_MAX_JPEG_BYTES];
    int64_t c0 = thread_cpu_ns();
    for (int i = 0; i < 5; i++) {
        memset(rgb, 128, sizeof rgb);
        assert_true(jpeg_encode(&codec, rgb, 1280, 1280 * 3, 960, (int)cfg.out_jpeg_quality, out, sizeof out) > 0);
    }
    int64_t one_frame_ns = (thread_cpu_ns() - c0) / 5;
    /* 1000 fragments in one second, each opening a new frame of helper id. */
    int64_t t0 = thread_cpu_ns();
    for (int i = 0; i < 1000; i++) {
        forge_fragment(id, 0, 1000 + i, 0);
        tb_run(&tb, 1);
    }
    int64_t flood_ns = thread_cpu_ns() - t0;
    printf("D8: 1000-fragment flood took %.1f ms CPU; one frame open+close costs %.2f ms; %lld frames published\n",
           (double)flood_ns / 1e6, (double)one_frame_ns / 1e6, (long long)ego.ego.frames_published);
    /* at most about 100 frames' worth of work (the flood asks for 1000) */
    assert_true(flood_ns < 100 * one_frame_ns);
    run(1000, 0);
    assert_int_equal(last_cycle[0].misses, 0);
}

/* ---- D9: Sybil identities do not crowd out genuine helpers -------------- */

static void test_d9_sybil_acks(void **state)
{
    (void)state;
    run(1002, 0);                             /* request 1000 ms; the Sybils answer at once */
    assert_true(last_request_id[0] >= 0);
    for (int i = 0; i < 64; i++) {
        cp_beacon_t b = plausible_beacon(100 + i, 20.0 + i, i % 2);
        b.request_id = last_request_id[0];
        b.volunteer = 1;
        b.seq = 0;
        forge_beacon(0, &b);
    }
    /* Each Sybil the neighbour table took answered unestablished; the Acks
     * are refused and counted (the instance's own check would also drop
     * them, so the count is what shows the Ack check at work). */
    assert_int_equal(ego.ego.acks_unestablished, 64 - ego.ctx.nb.refused);
    assert_true(ego.ctx.nb.refused < 64);
    run(300, 0);
    printf("D9: %d candidates, selected %d and %d; %lld Acks refused as unestablished, %lld Sybils not tracked\n",
           last_cycle[0].n_candidates, last_cycle[0].selected_ids[0], last_cycle[0].selected_ids[1],
           (long long)ego.ego.acks_unestablished, (long long)ego.ctx.nb.refused);
    for (int id = 1; id <= 3; id++) {
        assert_true(candidate_in(&last_cycle[0], id));
        assert_non_null(obu_neighbour(&ego, id));
    }
    assert_int_equal(last_cycle[0].n_selected, 2);
    for (int k = 0; k < 2; k++)
        assert_true(last_cycle[0].selected_ids[k] >= 1 && last_cycle[0].selected_ids[k] <= 3);
}

/* ---- D10: two honest egos, each helper serves one at a time ------------- */

static void test_d10_two_egos(void **state)
{
    (void)state;
    run(2500, 1);                              /* the second ego starts 2.5 cycles after the first */
    assert_int_equal(tb_start(&tb, &ego2, 5, OBU_ROLE_EGO, &cfg), 0);
    for (int t = 2500; t < 10000; t += 100) {
        if (t % 100 == 0 && t >= 1200)
            for (int id = 1; id <= 3; id++)
                tb_publish_camera(&tb, id, t / 100, 160, 120, id);
        run(100, 1);
    }
    /* Per helper: frames sent to each ego, and how many of them that ego published. */
    int sent_to[8][2] = {{0}}, reached[8][2] = {{0}};
    for (int i = 0; i < n_sent; i++) {
        int h = sent[i].src, e = sent[i].dst == 0 ? 0 : 1;
        if (sent[i].frame_id < 40 || sent[i].frame_id > 95)
            continue;                          /* both egos asking, before the end */
        sent_to[h][e]++;
        for (int k = 0; k < frames_at[e][h] && k < MAX_IDS; k++)
            if (frame_ids_at[e][h][k] == sent[i].frame_id) {
                reached[h][e]++;
                break;
            }
    }
    printf("D10: split frames %d; per helper frames to ego 0 / ego 5 (published there):", split_frames);
    for (int h = 1; h <= 3; h++)
        printf(" %d: %d (%d) / %d (%d)", h, sent_to[h][0], reached[h][0], sent_to[h][1], reached[h][1]);
    printf("; cycles %d/%d\n", n_cycles[0], n_cycles[1]);
    assert_int_equal(split_frames, 0);
    int serving = 0;
    for (int h = 1; h <= 3; h++) {
        int total = sent_to[h][0] + sent_to[h][1];
        if (total < 10)
            continue;
        serving++;
        int e = sent_to[h][0] >= sent_to[h][1] ? 0 : 1;   /* the ego it serves */
        assert_true(sent_to[h][e] * 100 >= 95 * total);  /* one ego at a time */
        assert_true(reached[h][e] * 100 >= 95 * sent_to[h][e]);
    }
    assert_true(serving >= 2);
    assert_true(n_cycles[1] >= 5);
}

/* ---- D11: silent entries are evicted ------------------------------------ */

static void test_d11_link_table_evicts(void **state)
{
    (void)state;
    /* 10 x the table's capacity of distinct ids, 64 at a time, each heard once. */
    for (int batch = 0; batch < 10; batch++) {
        for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++) {
            cp_beacon_t b = plausible_beacon(1000 + batch * OBU_MAX_NEIGHBOURS + i, 200.0 + i, i % 2);
            forge_beacon(0, &b);
        }
        run(500, 0);                              /* longer than silent_ms */
    }
    cp_beacon_t b = plausible_beacon(9999, 60.0, 0);
    forge_beacon(0, &b);
    printf("D11: after %d ids, new neighbour tracked %d\n", 10 * OBU_MAX_NEIGHBOURS, obu_neighbour(&ego, 9999) != NULL);
    assert_non_null(obu_neighbour(&ego, 9999));
    for (int id = 1; id <= 3; id++)                 /* the genuine helpers stay tracked */
        assert_non_null(obu_neighbour(&ego, id));
}

static int done_count;
static void count_done(void *ctx, const reasm_frame_t *f, int64_t now_ns)
{
    (void)ctx;
    (void)f;
    (void)now_ns;
    done_count++;
}

static void test_d11_reassembly_helper_table_evicts(void **state)
{
    (void)state;
    static reasm_t r;
    static cp_frame_fragment_t f;
    build_stripes(64, 16);                        /* one stripe: a frame is one fragment */
    assert_int_equal(stripes.n, 1);
    reasm_init(&r, &codec, 1000 * CP_NS_PER_MS, 250 * CP_NS_PER_MS, count_done, NULL);
    int64_t now = 0;
    for (int i = 0; i < 10 * CP_MAX_VEHICLES; i++) {
        fill_fragment(&f, 1000 + i, 0, 5, 0);
        now += 20 * CP_NS_PER_MS;
        assert_int_equal(reasm_fragment(&r, &f, now), REASM_ACCEPTED);
    }
    /* a newcomer's frame 5 closes; its repeat is stale, not a second frame */
    fill_fragment(&f, 9999, 0, 5, 0);
    now += 20 * CP_NS_PER_MS;
    assert_int_equal(reasm_fragment(&r, &f, now), REASM_ACCEPTED);
    int closed = done_count;
    assert_int_equal(reasm_fragment(&r, &f, now + CP_NS_PER_MS), REASM_STALE);
    assert_int_equal(done_count, closed);
}

/* ---- D12: restarts are recognised --------------------------------------- */

static cp_rng_t drop_rng;
static int drop_half_of = -1;
static int drop_half(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    return dst == 0 && p->src_id == drop_half_of && ota_kind(p->data, p->len) == OTA_BEACON &&
           cp_rng_uniform(&drop_rng) < 0.5;
}

static void test_d12_helper_restart_followed(void **state)
{
    (void)state;
    run(4000, 0);                                  /* 40 beacons of helper 1, no loss */
    double before = per_of(&ego, 1, 30.0);
    obu_fini(&h1);                                 /* restart: its beacon sequence starts over */
    static obu_frames_t frames;
    obu_time_t t = {tb.mono_ns, tb.wall_us};
    assert_int_equal(obu_init(&h1, 1, OBU_ROLE_HELPER, &cfg, tb.lc, t, &frames), 0);
    cp_rng_seed(&drop_rng, 12);
    drop_half_of = 1;
    tb.drop = drop_half;
    run(5000, 0);                                  /* 50 beacons under 50 % loss */
    tb.drop = NULL;
    double after = per_of(&ego, 1, 30.0);
    printf("D12: helper 1 PER %.3f before its restart, %.3f after 50 beacons at 50 %% loss\n", before, after);
    assert_true(after > 0.3 && after < 0.7);
}

static void test_d12_camera_restart_accepted(void **state)
{
    (void)state;
    run(1300, 0);
    int id = last_cycle[0].selected_ids[0];
    for (int f = 100; f < 105; f++) {
        tb_publish_camera(&tb, id, f, 160, 120, f);
        run(200, 0);
    }
    int before = frames_at[0][id];
    printf("D12: %d of 5 frames before the camera restart\n", before);
    for (int f = 0; f < 10; f++) {                 /* the camera restarted: ids from 0 */
        tb_publish_camera(&tb, id, f, 160, 120, f);
        run(200, 0);
    }
    printf("D12: %d of 10 frames accepted after a camera restart\n", frames_at[0][id] - before);
    assert_true(frames_at[0][id] - before >= 9);
}

/* ---- D13: limits are checked across components at start-up -------------- */

/* ---- bus loss: told from the air's loss by the receiver's numbering ----- */

static int every_7th_to_ego(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    return dst == 0 && p->rx_seq % 7 == 0;
}

static int air_loses_a_fifth(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    (void)dst;
    return p->seq % 5 == 2;
}

/* Twice the nominal load is what fills a socket buffer; here the bus drops
 * every 7th numbered delivery to the ego, the air a fifth of all packets
 * (never numbered): the ego counts exactly the bus's losses, helpers none,
 * and a numbering restart (cp-chemu restarted) is no loss. */
static void test_bus_loss_counted_apart(void **state)
{
    (void)state;
    tb.number_rx = 1;
    tb.drop = air_loses_a_fifth;
    tb.bus_drop = every_7th_to_ego;
    run(4000, 0);
    const cp_seq_track_t *bus = &ego.ctx.cnt.bus_rx;
    printf("bus: %lld deliveries to the ego dropped, %lld counted lost (%lld gaps); air dropped %lld\n",
           (long long)tb.bus_dropped[0], (long long)bus->lost, (long long)bus->gaps,
           (long long)tb.dropped);
    assert_true(tb.bus_dropped[0] >= 10 && tb.dropped >= 10);
    /* the last delivery may be the dropped one, not yet followed by a number */
    assert_true(bus->lost == tb.bus_dropped[0] || bus->lost == tb.bus_dropped[0] - 1);
    assert_int_equal(bus->gaps, bus->lost);   /* one at a time */
    assert_int_equal(bus->restarts, 0);
    assert_int_equal(h1.ctx.cnt.bus_rx.lost, 0);
    assert_true(h1.ctx.cnt.bus_rx.seen > 20);
    int64_t lost = bus->lost;
    tb.bus_drop = NULL;
    memset(tb.rx_seq, 0, sizeof tb.rx_seq);   /* numbering starts over */
    run(1000, 0);
    assert_int_equal(bus->lost, lost);
    assert_int_equal(bus->restarts, 1);
}

/* Helper 1's beacons to the ego: the air loses a quarter of them, the bus
 * every third delivery (of any sender) to the ego. */
static struct {
    int64_t air, bus, delivered;
    int64_t last_bus_seq;   /* beacon seq of the last one the bus dropped */
    int64_t last_seq;       /* beacon seq of the last one that reached the ego */
} h1_beacons;

static int64_t beacon_seq_to_ego(const cp_ota_packet_t *p, int32_t dst)
{
    cp_beacon_t b;
    if (dst != 0 || p->src_id != 1 || ota_kind(p->data, p->len) != OTA_BEACON ||
        cp_beacon_t_decode(p->data, 0, p->len, &b) < 0)
        return -1;
    return b.seq;
}

static int air_loses_a_quarter_of_h1(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    int64_t seq = beacon_seq_to_ego(p, dst);
    if (seq < 0 || seq % 4 != 1)
        return 0;
    h1_beacons.air++;
    return 1;
}

static int bus_loses_a_third(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    int64_t seq = beacon_seq_to_ego(p, dst);
    int drop = dst == 0 && p->rx_seq % 3 == 0;
    if (seq >= 0) {
        if (drop) {
            h1_beacons.bus++;
            h1_beacons.last_bus_seq = seq;
        } else {
            h1_beacons.delivered++;
            h1_beacons.last_seq = seq;
        }
    }
    return drop;
}

/* A beacon the bus lost is no evidence about the link: with cp-chemu's
 * numbers in each envelope, the ego's estimate of helper 1 is the air's
 * loss (a quarter), not the air's and the bus's together (half). */
static void test_bus_loss_not_in_link_estimate(void **state)
{
    (void)state;
    memset(&h1_beacons, 0, sizeof h1_beacons);
    tb.number_rx = 1;
    tb.drop = air_loses_a_quarter_of_h1;
    tb.bus_drop = bus_loses_a_third;
    run(30000, 0);
    const nbr_entry_t *n = nbr_find(&ego.ctx.nb, 1);
    assert_non_null(n);
    const link_est_link_t *l = &n->link;
    /* the bus's drops after the last delivered beacon are not yet seen */
    int64_t bus_seen = h1_beacons.bus - (h1_beacons.last_bus_seq > h1_beacons.last_seq);
    double air_rate = (double)h1_beacons.air / (double)(h1_beacons.air + h1_beacons.bus + h1_beacons.delivered);
    double est = 1.0 - l->received_eff / l->expected_eff;
    printf("helper 1's beacons to the ego: %lld delivered, %lld lost on the air, %lld on the bus; "
           "%lld counted received by the radio; estimated loss %.3f (air %.3f)\n", (long long)h1_beacons.delivered,
           (long long)h1_beacons.air, (long long)h1_beacons.bus, (long long)l->bus_lost, est, air_rate);
    assert_true(h1_beacons.delivered >= 100 && h1_beacons.bus >= 30);
    assert_int_equal(l->received, h1_beacons.delivered);
    assert_int_equal(l->bus_lost, bus_seen);
    assert_int_equal(l->unobserved, 0);
    assert_int_equal(l->resets, 0);
    assert_true(fabs(est - 0.25) < 0.08);
    /* uncounted (no cp-chemu in between): every missed number is a loss */
    cp_beacon_t b = n->last;
    link_est_link_t raw = *l;
    b.seq += 3;
    link_est_observe(&ego.ctx.nb.est, &raw, b.seq, n->last_rx_ns + 300 * 1000000LL, LINK_EST_UNCOUNTED);
    double f3 = pow(ego.ctx.nb.est.forget, 3.0);
    assert_true(fabs(raw.expected_eff - (f3 * l->expected_eff + 3.0)) < 1e-9);
    assert_true(fabs(raw.received_eff - (f3 * l->received_eff + 1.0)) < 1e-9);
    assert_int_equal(raw.bus_lost, l->bus_lost);
}

/* The simulator's local channels to one OBU: the bus loses every 5th state
 * to the ego and every 3rd camera frame of helper 1. */
static int local_losses(void *ctx, const char *channel, int64_t seq)
{
    (void)ctx;
    return (strcmp(channel, "VEH_STATE_0") == 0 && seq % 5 == 4) ||
           (strcmp(channel, "CAM_1") == 0 && seq % 3 == 2);
}

static void test_local_channel_loss_counted(void **state)
{
    (void)state;
    tb.number_rx = 1;
    tb.local_drop = local_losses;
    run(2000, 0);
    int64_t cam_dropped = 0;
    for (int64_t f = 0; f < 12; f++) {
        cam_dropped += f % 3 == 2;
        tb_publish_camera(&tb, 1, f, 160, 120, (int)f);
        run(100, 0);
    }
    tb_publish_camera(&tb, 1, 12, 160, 120, 12);   /* not dropped: closes the last gap */
    run(100, 0);
    int64_t state_dropped = tb.local_dropped - cam_dropped;
    const obu_counters_t *e = &ego.ctx.cnt, *h = &h1.ctx.cnt;
    printf("local: ego's states %lld dropped, %lld counted lost (%lld gaps); helper 1's camera %lld dropped, "
           "%lld counted lost\n", (long long)state_dropped, (long long)e->state_rx.lost, (long long)e->state_rx.gaps,
           (long long)cam_dropped, (long long)h->cam_rx.lost);
    assert_true(state_dropped >= 5);
    /* the last state may be the dropped one, not yet followed by a number */
    assert_true(e->state_rx.lost == state_dropped || e->state_rx.lost == state_dropped - 1);
    assert_int_equal(e->state_rx.gaps, e->state_rx.lost);
    assert_int_equal(h->cam_rx.lost, cam_dropped);
    assert_int_equal(h->cam_rx.gaps, cam_dropped);
    assert_int_equal(h->cam_rx.seen, 13 - cam_dropped);
    /* nothing else lost: not the helper's states, not the OTA deliveries */
    assert_int_equal(h->state_rx.lost, 0);
    assert_true(h->state_rx.seen >= 30);
    assert_int_equal(e->bus_rx.lost, 0);
    assert_int_equal(e->state_rx.restarts + h->cam_rx.restarts + h->state_rx.restarts, 0);
}

static void test_d13_cross_daemon_limits(void **state)
{
    (void)state;
    obu_config_t c;
    obu_resolved_t rs;
    char err[200];
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &c), 0);
    assert_int_equal(obu_config_resolve(&c, &rs, err, sizeof err), 0);
    /* each value inside cp-obu's range, together more than the sidelink takes */
    c.rb_slots = 2000;
    c.demand_bits = 1000000;
    assert_true(obu_config_resolve(&c, &rs, err, sizeof err) < 0);
    printf("D13: refused: %s\n", err);
    /* the largest pool the sidelink takes is accepted, one more is not */
    c.rb_slots = c.sl_subchannels * (CP_SL_MAX_RESOURCES - 1);
    assert_int_equal(obu_config_resolve(&c, &rs, err, sizeof err), 0);
    c.rb_slots++;
    assert_true(obu_config_resolve(&c, &rs, err, sizeof err) < 0);
}

/* Optional arguments: name prefixes of the tests to run (all by default). */
static int chosen(const char *name, int argc, char **argv)
{
    if (argc < 2)
        return 1;
    for (int i = 1; i < argc; i++)
        if (strncmp(name, argv[i], strlen(argv[i])) == 0)
            return 1;
    return 0;
}

int main(int argc, char **argv)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_d1_implausible_beacon_excluded),
        cmocka_unit_test_setup_teardown(test_d1_own_speed_negative, setup_one, teardown),
        cmocka_unit_test(test_d2_link_est_extreme_sequences),
        cmocka_unit_test_setup_teardown(test_d2_extreme_seq_through_ego, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d3_spoofed_seq_does_not_poison, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d4_request_preemption, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d4_foreign_request_does_not_repoint, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d5_forged_grant_ignored, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d5_grant_capped_by_pool, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d5_grant_lifetime_bounded, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d6_frame_id_blackhole, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d7_ungranted_fragments_dropped, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d8_new_frame_flood, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d9_sybil_acks, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d10_two_egos, setup_two, teardown),
        cmocka_unit_test_setup_teardown(test_d11_link_table_evicts, setup_one, teardown),
        cmocka_unit_test(test_d11_reassembly_helper_table_evicts),
        cmocka_unit_test_setup_teardown(test_d12_helper_restart_followed, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_d12_camera_restart_accepted, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_bus_loss_counted_apart, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_bus_loss_not_in_link_estimate, setup_one, teardown),
        cmocka_unit_test_setup_teardown(test_local_channel_loss_counted, setup_one, teardown),
        cmocka_unit_test(test_d13_cross_daemon_limits),
    };
    struct CMUnitTest run[sizeof tests / sizeof tests[0]];
    size_t n = 0;
    for (size_t i = 0; i < sizeof tests / sizeof tests[0]; i++)
        if (chosen(tests[i].name, argc, argv))
            run[n++] = tests[i];
    return _cmocka_run_group_tests("obu_faults", run, n, NULL, NULL);
}
