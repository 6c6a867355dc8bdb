/* The request / Ack / grant protocol and frame streaming, end to end over
 * memq:// with fake time: an ego and three helpers, a test "air" that can
 * mute a vehicle or drop chosen fragments. Every test builds its own bench
 * (bed_up) and reaches the state it needs, so the tests run in any order.
 *
 * What is checked against values worked out here, not taken from the code:
 * the instance the ego built (the published positions); decision timings
 * against the testbed clock (every read advances it); a late decision is a
 * miss; reassembled frames equal, pixel for pixel, the image rebuilt from
 * the helper's stripes (tb_expected_image) re-encoded at the ego's output
 * quality; a helper's air bits per grant period stay within its slots; a
 * helper stops at the grant's valid_until and when a newer grant leaves it
 * out. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cp_beacon_t.h"
#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_ego_cycle_t.h"
#include "cp_grant_t.h"
#include "cp_log.h"
#include "cp_time.h"
#include "jpeg_codec.h"
#include "obu_testbed.h"
#include "obu_tx.h"
#include "ota.h"

#define W 320
#define H 240
#define MAX_TX 20000

static obu_t ego, h1, h2, h3;
static testbed_t tb;
static int bed_is_up;
static obu_config_t cfg;
static cp_ego_cycle_t last_cycle;
static int n_cycles;
static cp_helper_frame_t last_frame;
static uint8_t last_jpeg[512 * 1024];
static int n_frames;
static int drop_frags_of;        /* helper whose fragments 2 and 5 are dropped */
static int drop_requests;        /* the air loses every help request */
static jpeg_codec_t codec;
static uint8_t got_rgb[W * H * 3], want_rgb[W * H * 3], want_jpeg[512 * 1024];

/* Every OTA_TX packet, with the bench time it went out at. */
typedef struct {
    int64_t t_ns;
    int32_t src;
    ota_kind_t kind;
    int air_bytes;
    int64_t frame_id;
    int64_t request_id;      /* a beacon that is an Ack: the request it answers, else -1 */
} tx_t;
static tx_t txs[MAX_TX];
static int n_tx;
static cp_grant_t last_grant;

static void on_cycle(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (cp_ego_cycle_t_decode(rb->data, 0, (int)rb->data_size, &last_cycle) > 0)
        n_cycles++;
}

static void on_frame(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    cp_helper_frame_t f;
    if (cp_helper_frame_t_decode_safe(rb->data, (int)rb->data_size, &f) < 0)
        return;
    memcpy(last_jpeg, f.jpeg, (size_t)f.jpeg_size);
    last_frame = f;
    last_frame.jpeg = last_jpeg;
    cp_helper_frame_t_decode_cleanup(&f);
    n_frames++;
}

static void on_tx(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    static cp_ota_packet_t p;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0 || n_tx >= MAX_TX)
        return;
    tx_t *t = &txs[n_tx++];
    t->t_ns = tb.mono_ns;
    t->src = p.src_id;
    t->kind = ota_kind(p.data, p.len);
    t->air_bytes = p.air_bytes;
    t->frame_id = -1;
    t->request_id = -1;
    if (t->kind == OTA_BEACON) {
        cp_beacon_t b;
        if (cp_beacon_t_decode(p.data, 0, p.len, &b) > 0)
            t->request_id = b.request_id;
    } else if (t->kind == OTA_FRAGMENT) {
        static cp_frame_fragment_t f;
        if (cp_frame_fragment_t_decode(p.data, 0, p.len, &f) > 0)
            t->frame_id = f.frame_id;
    } else if (t->kind == OTA_GRANT) {
        (void)cp_grant_t_decode(p.data, 0, p.len, &last_grant);
    }
}

static int drop_fn(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    (void)dst;
    if (drop_requests && ota_kind(p->data, p->len) == OTA_HELP_REQUEST)
        return 1;
    if (p->src_id != drop_frags_of || ota_kind(p->data, p->len) != OTA_FRAGMENT)
        return 0;
    static cp_frame_fragment_t f;
    if (cp_frame_fragment_t_decode(p->data, 0, p->len, &f) < 0)
        return 0;
    return f.frag_index == 2 || f.frag_index == 5;
}

static void publish_states(void)
{
    tb_publish_state(&tb, 0, 0.0, 0, 15.0, 1);
    tb_publish_state(&tb, 1, 30.0, 0, 14.0, 0);
    tb_publish_state(&tb, 2, 45.0, 1, 12.0, 0);
    tb_publish_state(&tb, 3, 120.0, 0, 10.0, 0);
}

static void base_config(void)
{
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
}

/* The bench with the configuration in cfg: ego 0, helpers 1-3, states sent. */
static void bed_up(void)
{
    tb_init(&tb);
    bed_is_up = 1;
    n_cycles = n_frames = n_tx = 0;
    drop_frags_of = -1;
    drop_requests = 0;
    memset(&last_cycle, 0, sizeof last_cycle);
    memset(&last_grant, 0, sizeof last_grant);
    assert_int_equal(tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h1, 1, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h2, 2, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h3, 3, OBU_ROLE_HELPER, &cfg), 0);
    tb.drop = drop_fn;
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE "0", on_cycle, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_HELPER_FRAME "0", on_frame, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_OTA_TX, on_tx, NULL);
    publish_states();
}

static int setup(void **state)
{
    (void)state;
    cp_log_init("test", CP_LOG_WARN);
    assert_int_equal(jpeg_codec_init(&codec), 0);
    base_config();
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (bed_is_up)
        tb_fini(&tb);
    bed_is_up = 0;
    jpeg_codec_fini(&codec);
    return 0;
}

static obu_t *helper_by_id(int id) { return id == 1 ? &h1 : id == 2 ? &h2 : &h3; }
static obu_t *selected(int k) { return helper_by_id(last_cycle.selected_ids[k]); }

/* Runs to the first decision (cycle 1 at t = 1 s, window 200 ms). */
static void first_decision(void)
{
    tb_run(&tb, 1000 + 200 + 20);
    assert_int_equal(n_cycles, 1);
    assert_int_equal(last_cycle.n_selected, 2);
}

/* Time the ego's grant went out (the last one). */
static int64_t last_grant_time(int32_t ego_id)
{
    for (int i = n_tx - 1; i >= 0; i--)
        if (txs[i].src == ego_id && txs[i].kind == OTA_GRANT)
            return txs[i].t_ns;
    fail_msg("no grant sent");
    return 0;
}

static int fragments_of(int32_t src, int64_t from_ns, int64_t to_ns)
{
    int n = 0;
    for (int i = 0; i < n_tx; i++)
        n += txs[i].src == src && txs[i].kind == OTA_FRAGMENT && txs[i].t_ns >= from_ns && txs[i].t_ns < to_ns;
    return n;
}

/* Cycle 1: request, Acks within the window, a decision within the deadline
 * on the instance of what was published, naming two helpers, and the two
 * named ones hold the grant with its slots. */
static void test_request_ack_grant(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    assert_true(last_cycle.needed_help);
    assert_int_equal(last_cycle.n_candidates, 3);
    assert_false(last_cycle.missed);
    /* the timings are real reads of the bench clock (1 us a read) */
    assert_true(last_cycle.total_us > 0);
    assert_true(last_cycle.total_us < last_cycle.deadline_us);
    assert_true(last_cycle.solve_us > 0 && last_cycle.solve_us <= last_cycle.total_us);
    assert_int_equal(last_cycle.collect_us, 200 * 1000);
    for (int k = 0; k < 2; k++)
        assert_true(last_cycle.slots[k] > 0);
    assert_true(last_cycle.slots[0] + last_cycle.slots[1] <= cfg.rb_slots);
    int granted = h1.helper.granted + h2.helper.granted + h3.helper.granted;
    assert_int_equal(granted, 2);
    for (int k = 0; k < 2; k++) {
        const obu_t *h = selected(k);
        assert_true(h->helper.granted);
        assert_int_equal(h->helper.slots, last_cycle.slots[k]);
    }
    /* the instance holds the published vehicles, relative to the ego */
    const sel_instance_t *in = &ego.ego.inst;
    assert_int_equal(in->n_vehicles, 3);
    const double want_x[] = {0, 30.0, 45.0, 120.0};
    const int want_lane[] = {0, 0, 1, 0};
    for (int i = 0; i < in->n_vehicles; i++) {
        const sel_vehicle_t *v = &in->vehicles[i];
        assert_true(v->id >= 1 && v->id <= 3);
        assert_true(v->x > want_x[v->id] - 1e-9 && v->x < want_x[v->id] + 1e-9);
        assert_int_equal(v->lane, want_lane[v->id]);
        assert_true(v->candidate);
    }
    assert_int_equal(in->M, 2);
    /* the ego's decision is the selector's on that instance */
    sel_result_t r;
    static sel_workspace_t ws;
    sel_params_t p = ego.ego.params;
    p.now_ns = NULL;
    assert_int_equal(sel_solve(in, &p, &ws, &r), 0);
    assert_int_equal(r.n_selected, last_cycle.n_selected);
    for (int k = 0; k < r.n_selected; k++) {
        assert_int_equal(r.selected[k], last_cycle.selected_ids[k]);
        assert_int_equal(r.slots[k], last_cycle.slots[k]);
    }
}

/* A decision that takes longer than the deadline (the bench clock made slow:
 * 4 ms a read, so the four phase stamps alone span 12 ms against 10 ms) is
 * reported and counted as a miss. */
static void test_late_decision_is_missed(void **state)
{
    (void)state;
    bed_up();
    tb_run(&tb, 1000 + 200 - 1);            /* the window closes on the next step */
    assert_int_equal(n_cycles, 0);
    tb.read_step_ns = 4 * 1000000LL;
    tb_run(&tb, 2);
    tb.read_step_ns = 1000;
    assert_int_equal(n_cycles, 1);
    printf("slow clock: decision %d us against %d us\n", last_cycle.total_us, last_cycle.deadline_us);
    assert_true(last_cycle.total_us >= 12000);
    assert_true(last_cycle.total_us > last_cycle.deadline_us);
    assert_true(last_cycle.missed);
    assert_int_equal(last_cycle.misses, 1);
    assert_true(last_cycle.max_total_us == last_cycle.total_us);
    /* the next cycle, on a normal clock, is on time; the count stays */
    tb_run(&tb, 1000);
    assert_int_equal(n_cycles, 2);
    assert_false(last_cycle.missed);
    assert_int_equal(last_cycle.misses, 1);
}

/* The frame the ego published equals, pixel for pixel after decoding, the
 * image rebuilt from helper h's stripes (drop marks the lost ones) and
 * encoded at the ego's output quality. */
static void expect_frame_equals_stripes(const obu_t *h, const uint8_t *missing)
{
    const stripe_set_t *s = &h->helper.fr->stripes;
    assert_int_equal(s->width, W);
    assert_int_equal(s->height, H);
    assert_int_equal(last_frame.frag_count, s->n);
    assert_int_equal(tb_expected_image(&codec, s, h->helper.fr->rgb, missing, want_rgb), 0);
    int len = jpeg_encode(&codec, want_rgb, W, W * 3, H, (int)cfg.out_jpeg_quality, want_jpeg,
                          (int)sizeof want_jpeg);
    assert_true(len > 0);
    int w, hh;
    assert_int_equal(jpeg_decode(&codec, want_jpeg, len, 1, want_rgb, W, H, &w, &hh), 0);
    assert_int_equal(jpeg_decode(&codec, last_frame.jpeg, last_frame.jpeg_size, 1, got_rgb, W, H, &w, &hh), 0);
    assert_int_equal(w, W);
    assert_int_equal(hh, H);
    for (int y = 0; y < H; y++)
        if (memcmp(got_rgb + (size_t)y * W * 3, want_rgb + (size_t)y * W * 3, W * 3) != 0)
            fail_msg("row %d of the reassembled frame differs from its stripe", y);
}

/* Granted helpers stream frames; they arrive whole and exact. */
static void test_frames_stream_whole(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    obu_t *h = selected(0);
    tb_publish_camera(&tb, h->ctx.id, 1, W, H, 0);
    tb_run(&tb, 300);
    assert_int_equal(n_frames, 1);
    assert_int_equal(last_frame.helper_id, h->ctx.id);
    assert_int_equal(last_frame.frame_id, 1);
    assert_int_equal(last_frame.n_missing, 0);
    assert_true(last_frame.frag_count >= H / 16);        /* 240 rows in <= 16-row stripes */
    assert_true(last_frame.missing_fraction == 0.0f);
    assert_int_equal(last_frame.camera.width, W);
    for (int k = 0; k < last_frame.frag_count; k++) {
        assert_int_equal(last_frame.stripe_y[k], h->helper.fr->stripes.y[k]);
        assert_int_equal(last_frame.stripe_h[k], h->helper.fr->stripes.h[k]);
    }
    expect_frame_equals_stripes(h, NULL);
}

/* Lost fragments leave holes exactly where their stripes were: their rows
 * are the fill value, their geometry is inferred from the neighbours. */
static void test_lost_fragments_leave_holes(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    obu_t *h = selected(1);
    drop_frags_of = h->ctx.id;
    tb_publish_camera(&tb, h->ctx.id, 2, W, H, 1);
    tb_run(&tb, 1500);                                    /* past the reassembly timeout */
    assert_int_equal(n_frames, 1);
    assert_int_equal(last_frame.helper_id, h->ctx.id);
    assert_int_equal(last_frame.n_missing, 2);
    uint8_t missing[CP_MAX_FRAGMENTS] = {0};
    missing[2] = missing[5] = 1;
    for (int k = 0; k < last_frame.frag_count; k++) {
        assert_int_equal(last_frame.missing[k], missing[k]);
        assert_int_equal(last_frame.stripe_y[k], h->helper.fr->stripes.y[k]);
        assert_int_equal(last_frame.stripe_h[k], h->helper.fr->stripes.h[k]);
    }
    float want = (float)(h->helper.fr->stripes.h[2] + h->helper.fr->stripes.h[5]) / (float)H;
    assert_true(last_frame.missing_fraction > want - 1e-6f && last_frame.missing_fraction < want + 1e-6f);
    expect_frame_equals_stripes(h, missing);
}

/* With few slots a frame takes several grant periods; in no period does the
 * helper put more bits on the air than its grant (slots x slot_bits), and
 * the frame still arrives whole. */
static void test_helper_keeps_slot_budget(void **state)
{
    (void)state;
    cfg.rb_slots = 40;
    bed_up();
    first_decision();
    obu_t *h = selected(0);
    const int64_t g = last_grant_time(0), period = cfg.grant_period_ms * CP_NS_PER_MS;
    const int64_t budget = (int64_t)h->helper.slots * h->helper.slot_bits;
    assert_true(budget > 0);
    tb_publish_camera(&tb, h->ctx.id, 1, W, H, 2);
    tb_run(&tb, 700);
    int64_t bits[8] = {0};
    int periods_used = 0, frags = 0;
    for (int i = 0; i < n_tx; i++) {
        if (txs[i].src != h->ctx.id || txs[i].kind != OTA_FRAGMENT)
            continue;
        int64_t k = (txs[i].t_ns - g) / period;
        assert_true(k >= 0 && k < 8);
        if (bits[k] == 0)
            periods_used++;
        bits[k] += (int64_t)txs[i].air_bytes * 8;
        frags++;
    }
    for (int k = 0; k < 8; k++) {
        if (bits[k])
            printf("period %d: %lld of %lld bits\n", k, (long long)bits[k], (long long)budget);
        assert_true(bits[k] <= budget);
    }
    assert_true(periods_used >= 2);
    assert_int_equal(n_frames, 1);
    assert_int_equal(last_frame.n_missing, 0);
    assert_int_equal(frags, last_frame.frag_count);
}

/* A helper whose ego falls silent streams until the grant's valid_until and
 * not a fragment after, though its camera keeps sending frames. */
static void test_helper_stops_at_valid_until(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    obu_t *h = selected(0);
    const int64_t g = last_grant_time(0);
    const int64_t until = g + (last_grant.valid_until_utime - last_grant.valid_from_utime) * CP_NS_PER_US;
    assert_true(until - g == cfg.grant_validity_ms * CP_NS_PER_MS);
    tb.muted[0] = 1;                                      /* no more requests or grants */
    for (int f = 1; f <= 25; f++) {                       /* 2.5 s of 10 Hz camera */
        tb_publish_camera(&tb, h->ctx.id, f, W, H, f);
        tb_run(&tb, 100);
    }
    int before = fragments_of(h->ctx.id, g, until), after = fragments_of(h->ctx.id, until, INT64_MAX);
    printf("fragments before valid_until %d, after %d\n", before, after);
    assert_true(before > 0);
    assert_int_equal(after, 0);
    assert_false(h->helper.granted);
}

/* A granted helper that falls silent is left out of the next grant, and
 * stops streaming on that grant (not at its old grant's valid_until); the
 * cycles after replace it and keep the other helper. */
static void test_left_out_helper_stops_and_is_replaced(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    const int gone = last_cycle.selected_ids[0], kept = last_cycle.selected_ids[1];
    obu_t *h = helper_by_id(gone);
    const int64_t g1 = last_grant_time(0);
    tb.muted[gone] = 1;                                   /* tb.obus[id] is OBU id */
    int cam = 1;
    while (tb.mono_ns < g1 + 1000 * CP_NS_PER_MS + 20 * CP_NS_PER_MS) {   /* past the next grant */
        if (cam % 5 == 1)
            publish_states();
        tb_publish_camera(&tb, gone, cam++, W, H, 4);
        tb_run(&tb, 100);
    }
    const int64_t g2 = last_grant_time(0);
    assert_true(g2 > g1);
    for (int k = 0; k < last_grant.n_helpers; k++)
        assert_int_not_equal(last_grant.helper_ids[k], gone);
    assert_false(h->helper.granted);
    int later = fragments_of(gone, g2 + 1, INT64_MAX);
    assert_true(fragments_of(gone, g1, g2) > 0);
    assert_int_equal(later, 0);
    for (int i = 0; i < 2; i++) {                         /* cycles at 3 s, 4 s */
        publish_states();
        tb_run(&tb, 1000);
    }
    assert_int_equal(last_cycle.n_candidates, 2);
    assert_int_equal(last_cycle.n_selected, 2);
    for (int k = 0; k < 2; k++)
        assert_int_not_equal(last_cycle.selected_ids[k], gone);
    assert_true(last_cycle.selected_ids[0] == kept || last_cycle.selected_ids[1] == kept);
    assert_int_equal(last_cycle.misses, 0);
}

/* Kills (mutes) a granted helper right after the first decision, with
 * every later request lost on the air, and runs the rest of the cycle.
 * Returns the first grant after the kill naming two helpers (n_helpers 0:
 * none) and when it went out; *gone is the killed helper. */
static cp_grant_t lost_helper_run(int lost_ms, int *gone, int64_t *t_kill, int64_t *t_grant)
{
    cfg.helper_lost_ms = lost_ms;
    cfg.silent_ms = 600;   /* the default: a helper lost 400 ms ago is still in the neighbour table */
    bed_up();
    first_decision();
    *gone = last_cycle.selected_ids[0];
    *t_kill = tb.mono_ns;
    tb.muted[*gone] = 1;
    drop_requests = 1;
    cp_grant_t g;
    memset(&g, 0, sizeof g);
    *t_grant = -1;
    for (int ms = 0; ms < 750; ms += 10) {   /* up to the next cycle's decision */
        if (ms % 100 == 0)
            publish_states();
        tb_run(&tb, 10);
        int64_t t = last_grant_time(0);
        if (*t_grant < 0 && t > *t_kill && last_grant.n_helpers == 2) {
            g = last_grant;
            *t_grant = t;
        }
    }
    return g;
}

/* A granted helper that falls silent is replaced within one cycle, from
 * the other Acks of the request in force, though every later request is
 * lost: helper_lost_ms after it was last heard, the ego decides again (a
 * cycle and grant of their own under the same request) and the live
 * helpers obey. With helper_lost_ms 0 it waits for a request, and none
 * comes through within the cycle. */
static void test_lost_helper_replaced_within_the_cycle(void **state)
{
    (void)state;
    int gone;
    int64_t t_kill, t_grant;
    cp_grant_t g = lost_helper_run(400, &gone, &t_kill, &t_grant);
    int64_t first_request = last_cycle.request_id;
    printf("helper %d muted; replacement grant %.0f ms later: helpers %d, %d (request %lld)\n", gone,
           (double)(t_grant - t_kill) / 1e6, g.helper_ids[0], g.helper_ids[1], (long long)g.request_id);
    assert_true(t_grant > t_kill);
    /* lost 400 ms after its last beacon (at most one period before the kill) */
    assert_true(t_grant - t_kill >= 300 * CP_NS_PER_MS && t_grant - t_kill <= 420 * CP_NS_PER_MS);
    assert_int_equal(g.n_helpers, 2);
    for (int k = 0; k < 2; k++) {
        assert_int_not_equal(g.helper_ids[k], gone);
        assert_true(helper_by_id(g.helper_ids[k])->helper.granted);
        assert_int_equal(helper_by_id(g.helper_ids[k])->helper.grant_seq, g.seq);
    }
    assert_int_equal(g.request_id, first_request);
    assert_int_equal(g.seq, 2);                    /* a cycle of its own */
    assert_int_equal(last_cycle.seq, 2);
    assert_int_equal(ego.ego.replacements, 1);
    teardown(state);
    setup(state);
    g = lost_helper_run(0, &gone, &t_kill, &t_grant);
    assert_true(t_grant < 0);
    assert_int_equal(ego.ego.replacements, 0);
}

/* Every helper falls silent: each is given up once, the decisions end with
 * nobody granted, and none is taken back by a fall-back to the request in
 * force (a storm of re-decisions, one a tick, was a CI failure). */
static void test_all_helpers_lost_settles(void **state)
{
    (void)state;
    cfg.helper_lost_ms = 400;
    cfg.silent_ms = 600;
    bed_up();
    first_decision();
    const int before = n_cycles;
    for (int id = 1; id <= 3; id++)
        tb.muted[id] = 1;
    for (int ms = 0; ms < 700; ms += 100) {   /* to just before the next cycle */
        publish_states();
        tb_run(&tb, 100);
    }
    printf("all helpers silent: %lld replacements, %d cycle reports, last grant %d helpers\n",
           (long long)ego.ego.replacements, n_cycles - before, last_grant.n_helpers);
    assert_true(ego.ego.replacements >= 1 && ego.ego.replacements <= 3);
    assert_int_equal(n_cycles - before, ego.ego.replacements);
    assert_int_equal(last_grant.n_helpers, 0);
    assert_int_equal(ego.ego.prev_n, 0);
}

/* A request the air loses everywhere changes nothing: the cycle hears no
 * Ack and decides from the Acks of the request in force (the helpers hold
 * it for two cycles and a window), so its helpers keep streaming instead of
 * being granted nothing; the next request that gets through is decided
 * from its own Acks. With request_fallback off, nobody is granted. */
static void test_lost_request_keeps_the_decision(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    const int32_t a = last_cycle.selected_ids[0], b = last_cycle.selected_ids[1];
    const int64_t first_request = last_cycle.request_id;
    for (int cycle = 2; cycle <= 3; cycle++) {
        drop_requests = cycle == 2;
        for (int ms = 0; ms < 1000; ms += 100) {
            publish_states();
            tb_run(&tb, 100);
        }
        printf("cycle %lld: %d candidates, selected %d (request %s)\n", (long long)last_cycle.seq,
               last_cycle.n_candidates, last_cycle.n_selected,
               last_cycle.request_id == first_request ? "the first" : "another");
        assert_int_equal(last_cycle.seq, cycle);
        assert_int_equal(last_grant.seq, cycle);
        assert_true((last_grant.request_id == first_request) == (cycle == 2));
        assert_int_equal(last_grant.n_helpers, 2);
        assert_true((last_grant.helper_ids[0] == a && last_grant.helper_ids[1] == b) ||
                    (last_grant.helper_ids[0] == b && last_grant.helper_ids[1] == a));
        assert_true(helper_by_id(a)->helper.granted && helper_by_id(b)->helper.granted);
        assert_int_equal(helper_by_id(a)->helper.grant_seq, cycle);
    }
    assert_int_equal(ego.ego.decisions_on_bound, 1);
    /* request_fallback off: the cycle whose request was lost grants nobody */
    teardown(state);
    setup(state);
    cfg.request_fallback = 0;
    bed_up();
    first_decision();
    drop_requests = 1;
    tb_run(&tb, 1000);
    assert_int_equal(last_cycle.seq, 2);
    assert_int_equal(last_grant.n_helpers, 0);
    assert_int_equal(ego.ego.decisions_on_bound, 0);
}

/* While streaming, a helper's frames set its rhythm: every fragment of a
 * frame goes out in the step its camera frame arrives (a grant period
 * begins there), its beacons go with its frames (within
 * OBU_BEACON_ALIGN_NS of an arrival, after the first frame moved them
 * there), and the Ack to a request heard between frames waits for the next
 * frame, still in time for the ego's window. */
static void test_streaming_goes_in_bursts(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    obu_t *h = selected(0);
    const int id = h->ctx.id;
    int64_t cam_ns[40];
    int n_cam = 0;
    /* the camera at 10 Hz, 37 ms off the ego's request phase; past the next cycle's window */
    tb_run(&tb, 37);
    const int64_t first = tb.mono_ns;
    while (tb.mono_ns < first + 1500 * CP_NS_PER_MS && n_cam < 40) {
        if (n_cam % 5 == 0)
            publish_states();
        cam_ns[n_cam] = tb.mono_ns;
        tb_publish_camera(&tb, id, n_cam + 1, W, H, n_cam);
        n_cam++;
        tb_run(&tb, 100);
    }
    assert_true(h->helper.granted);
    int frags = 0, beacons = 0, acks = 0;
    for (int i = 0; i < n_tx; i++) {
        const tx_t *t = &txs[i];
        if (t->src != id || t->t_ns < first)
            continue;
        if (t->kind == OTA_FRAGMENT) {
            assert_true(t->frame_id >= 1 && t->frame_id <= n_cam);
            int64_t at = cam_ns[t->frame_id - 1];
            if (t->t_ns < at || t->t_ns > at + CP_NS_PER_MS)
                fail_msg("fragment of frame %lld sent %lld us after its frame arrived", (long long)t->frame_id,
                         (long long)((t->t_ns - at) / 1000));
            frags++;
            continue;
        }
        if (t->kind != OTA_BEACON || t->t_ns < cam_ns[0] + 2 * CP_NS_PER_MS ||
            t->t_ns > cam_ns[n_cam - 1] + 50 * CP_NS_PER_MS)
            continue;   /* the first beacon moves at the first frame; the camera stops at the last */
        int64_t best = INT64_MAX;
        for (int f = 0; f < n_cam; f++) {
            int64_t d = t->t_ns - cam_ns[f];
            d = d < 0 ? -d : d;
            best = d < best ? d : best;
        }
        if (best > OBU_BEACON_ALIGN_NS + CP_NS_PER_MS)
            fail_msg("%s %lld us from the nearest frame", t->request_id >= 0 ? "Ack" : "beacon",
                     (long long)(best / 1000));
        beacons++;
        acks += t->request_id >= 0;
    }
    printf("streaming: %d fragments, %d beacons (%d Acks), all with their frames\n", frags, beacons, acks);
    assert_int_equal(frags, n_cam * (int)h->helper.fr->stripes.n);
    assert_true(beacons >= n_cam - 3);
    assert_int_equal(h->helper.ack_pending, 0);
    assert_true(acks >= 1);   /* the second cycle's request, heard between two frames */
    assert_true(n_cycles >= 2);
    assert_int_equal(last_cycle.n_candidates, 3);   /* the deferred Ack made the window */
    assert_int_equal(n_frames, n_cam);
}

/* An argument runs only the tests it matches (cmocka's filter), so any one
 * test can be run alone: each builds its own bench. */
int main(int argc, char **argv)
{
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_request_ack_grant, setup, teardown),
        cmocka_unit_test_setup_teardown(test_late_decision_is_missed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frames_stream_whole, setup, teardown),
        cmocka_unit_test_setup_teardown(test_lost_fragments_leave_holes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_helper_keeps_slot_budget, setup, teardown),
        cmocka_unit_test_setup_teardown(test_helper_stops_at_valid_until, setup, teardown),
        cmocka_unit_test_setup_teardown(test_left_out_helper_stops_and_is_replaced, setup, teardown),
        cmocka_unit_test_setup_teardown(test_lost_helper_replaced_within_the_cycle, setup, teardown),
        cmocka_unit_test_setup_teardown(test_lost_request_keeps_the_decision, setup, teardown),
        cmocka_unit_test_setup_teardown(test_all_helpers_lost_settles, setup, teardown),
        cmocka_unit_test_setup_teardown(test_streaming_goes_in_bursts, setup, teardown),
    };
    return cmocka_run_group_tests_name("obu_protocol", tests, NULL, NULL);
}
