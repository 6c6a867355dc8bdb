/* The request / Ack / grant protocol and frame streaming, end to end over
 * memq:// with fake time: an ego and three helpers, a test "air" that can
 * mute a vehicle or drop chosen fragments. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_ego_cycle_t.h"
#include "cp_log.h"
#include "jpeg_codec.h"
#include "obu_testbed.h"
#include "ota.h"

static obu_t ego, h1, h2, h3;
static testbed_t tb;
static cp_ego_cycle_t last_cycle;
static int n_cycles;
static cp_helper_frame_t last_frame;
static uint8_t last_jpeg[512 * 1024];
static int n_frames;
static int drop_frags_of = -1;   /* helper whose fragments 2 and 5 are dropped */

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

static int drop_fn(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    (void)dst;
    if (p->src_id != drop_frags_of || ota_kind(p->data, p->len) != OTA_FRAGMENT)
        return 0;
    cp_frame_fragment_t f;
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

static int setup(void **state)
{
    (void)state;
    cp_log_init("test", CP_LOG_WARN);
    obu_config_t cfg;
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &cfg), 0);
    cfg.visibility_from_gt = 0;
    cfg.max_helpers = 2;
    cfg.cycle_ms = 1000;
    cfg.ack_window_ms = 200;
    cfg.grant_validity_ms = 1500;
    cfg.silent_ms = 400;
    tb_init(&tb);
    assert_int_equal(tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h1, 1, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h2, 2, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h3, 3, OBU_ROLE_HELPER, &cfg), 0);
    tb.drop = drop_fn;
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE "0", on_cycle, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_HELPER_FRAME "0", on_frame, NULL);
    publish_states();
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tb_fini(&tb);
    return 0;
}

static int in_grant(const obu_t *h) { return h->helper.granted; }

/* Cycle 1 at t = 1 s: request, Acks within the window, a decision within the
 * deadline naming two helpers, and the two named ones hold the grant. */
static void test_request_ack_grant(void **state)
{
    (void)state;
    tb_run(&tb, 1000 + 200 + 20);
    assert_int_equal(n_cycles, 1);
    assert_true(last_cycle.needed_help);
    assert_int_equal(last_cycle.n_candidates, 3);
    assert_int_equal(last_cycle.n_selected, 2);
    assert_false(last_cycle.missed);
    for (int k = 0; k < 2; k++)
        assert_true(last_cycle.slots[k] > 0);
    int granted = in_grant(&h1) + in_grant(&h2) + in_grant(&h3);
    assert_int_equal(granted, 2);
    for (int k = 0; k < 2; k++) {
        int id = last_cycle.selected_ids[k];
        const obu_t *h = id == 1 ? &h1 : id == 2 ? &h2 : &h3;
        assert_true(h->helper.granted);
        assert_int_equal(h->helper.slots, last_cycle.slots[k]);
    }
    /* the ego's decision is the selector's on the instance it built */
    sel_result_t r;
    static sel_workspace_t ws;
    sel_params_t p = ego.ego.params;
    p.now_ns = NULL;
    assert_int_equal(sel_solve(&ego.ego.inst, &p, &ws, &r), 0);
    assert_int_equal(r.n_selected, last_cycle.n_selected);
    for (int k = 0; k < r.n_selected; k++)
        assert_int_equal(r.selected[k], last_cycle.selected_ids[k]);
}

static obu_t *selected(int k)
{
    int id = last_cycle.selected_ids[k];
    return id == 1 ? &h1 : id == 2 ? &h2 : &h3;
}

/* Granted helpers stream frames; they arrive whole and match the image. */
static void test_frames_stream_whole(void **state)
{
    (void)state;
    obu_t *h = selected(0);
    int before = n_frames;
    tb_publish_camera(&tb, h->ctx.id, 1, 320, 240, 0);
    tb_run(&tb, 300);
    assert_int_equal(n_frames, before + 1);
    assert_int_equal(last_frame.helper_id, h->ctx.id);
    assert_int_equal(last_frame.frame_id, 1);
    assert_int_equal(last_frame.n_missing, 0);
    assert_true(last_frame.frag_count >= 15);            /* 240 rows in <= 16-row stripes */
    assert_true(last_frame.missing_fraction < 1e-6f);
    assert_int_equal(last_frame.camera.width, 320);
    static jpeg_codec_t c;
    static uint8_t rgb[320 * 240 * 3], want[320 * 240 * 3];
    assert_int_equal(jpeg_codec_init(&c), 0);
    int w, hh;
    assert_int_equal(jpeg_decode(&c, last_frame.jpeg, last_frame.jpeg_size, 1, rgb, 320, 240, &w, &hh), 0);
    tb_pattern(want, 320, 240, 0);
    long err = 0;
    for (size_t i = 0; i < sizeof rgb; i++)
        err += labs((long)rgb[i] - (long)want[i]);
    double mae = (double)err / (double)sizeof rgb;
    printf("whole frame: %d fragments, mean abs error %.2f\n", last_frame.frag_count, mae);
    assert_true(mae < 12.0);
    jpeg_codec_fini(&c);
}

/* Lost fragments leave holes exactly where their stripes were. */
static void test_lost_fragments_leave_holes(void **state)
{
    (void)state;
    obu_t *h = selected(1);
    drop_frags_of = h->ctx.id;
    int before = n_frames;
    tb_publish_camera(&tb, h->ctx.id, 2, 320, 240, 1);
    tb_run(&tb, 1500);                                    /* past the reassembly timeout */
    drop_frags_of = -1;
    assert_int_equal(n_frames, before + 1);
    assert_int_equal(last_frame.helper_id, h->ctx.id);
    assert_int_equal(last_frame.n_missing, 2);
    for (int k = 0; k < last_frame.frag_count; k++)
        assert_int_equal(last_frame.missing[k], (k == 2 || k == 5) ? 1 : 0);
    /* the inferred rows of the holes are grey in the image */
    static jpeg_codec_t c;
    static uint8_t rgb[320 * 240 * 3];
    assert_int_equal(jpeg_codec_init(&c), 0);
    int w, hh;
    assert_int_equal(jpeg_decode(&c, last_frame.jpeg, last_frame.jpeg_size, 1, rgb, 320, 240, &w, &hh), 0);
    int y = last_frame.stripe_y[2] + last_frame.stripe_h[2] / 2;
    assert_true(last_frame.stripe_h[2] > 0);
    const uint8_t *px = rgb + ((size_t)y * 320 + 100) * 3;
    assert_true(abs(px[0] - 128) < 6 && abs(px[1] - 128) < 6 && abs(px[2] - 128) < 6);
    float want = (float)(last_frame.stripe_h[2] + last_frame.stripe_h[5]) / 240.0f;
    assert_true(last_frame.missing_fraction > want - 0.01f && last_frame.missing_fraction < want + 0.01f);
    jpeg_codec_fini(&c);
}

/* A selected helper that falls silent is replaced at a following cycle. */
static void test_silent_helper_replaced(void **state)
{
    (void)state;
    int gone = last_cycle.selected_ids[0];
    int kept = last_cycle.selected_ids[1];
    int idx = gone == 1 ? 1 : gone == 2 ? 2 : 3;          /* tb.obus[idx] */
    tb.muted[idx] = 1;
    for (int i = 0; i < 3; i++) {                         /* cycles at 2 s, 3 s, 4 s */
        publish_states();
        tb_run(&tb, 1000);
    }
    tb.muted[idx] = 0;
    assert_int_equal(last_cycle.n_candidates, 2);
    assert_int_equal(last_cycle.n_selected, 2);
    for (int k = 0; k < 2; k++)
        assert_int_not_equal(last_cycle.selected_ids[k], gone);
    assert_true(last_cycle.selected_ids[0] == kept || last_cycle.selected_ids[1] == kept);
    assert_int_equal(last_cycle.misses, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_request_ack_grant),
        cmocka_unit_test(test_frames_stream_whole),
        cmocka_unit_test(test_lost_fragments_leave_holes),
        cmocka_unit_test(test_silent_helper_replaced),
    };
    return cmocka_run_group_tests_name("obu_protocol", tests, setup, teardown);
}
