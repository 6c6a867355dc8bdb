/* Reassembly on real stripe fragments: any order, duplicates, stale and
 * out-of-range fragments, corrupt stripes, a newer frame closing an older
 * one, and a full pool evicting the oldest frame. Every closed frame is
 * compared with the image rebuilt independently from the source rows
 * (tb_expected_image): received stripes exactly, missing rows exactly the
 * fill value. The three ways a frame closes on time are each pinned to the
 * nanosecond: the grace after the last index, idle time (shorter than the
 * timeout), and the timeout (shorter than the idle time). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

#include "cp_rng.h"
#include "obu_testbed.h"
#include "reassembly.h"
#include "stripes.h"

static jpeg_codec_t codec;
static reasm_t r;
static stripe_set_t stripes;
static uint8_t rgb[320 * 240 * 3];
static int closed;
static reasm_frame_t last;   /* copy of the last closed frame */
static int64_t last_closed_at;
static uint8_t want[320 * 240 * 3];

static void done(void *ctx, const reasm_frame_t *f, int64_t now)
{
    (void)ctx;
    memcpy(&last, f, sizeof last);
    last_closed_at = now;
    closed++;
}

/* The last closed frame holds exactly the received stripes, every other row
 * the fill value. */
static void expect_image(void)
{
    uint8_t missing[CP_MAX_FRAGMENTS];
    for (int k = 0; k < stripes.n; k++)
        missing[k] = (uint8_t)!last.received[k];
    assert_int_equal(last.width, 320);
    assert_int_equal(last.height, 240);
    assert_int_equal(tb_expected_image(&codec, &stripes, rgb, missing, want), 0);
    for (int y = 0; y < 240; y++)
        if (memcmp(last.rgb + (size_t)y * 320 * 3, want + (size_t)y * 320 * 3, 320 * 3) != 0)
            fail_msg("row %d differs from its %s", y, "source stripe or fill value");
}

static void make_fragment(cp_frame_fragment_t *f, int helper, int64_t frame, int k)
{
    memset(f, 0, sizeof *f);
    f->src_id = helper;
    f->dst_id = 0;
    f->frame_id = frame;
    f->frag_index = (int16_t)k;
    f->frag_count = (int16_t)stripes.n;
    f->width = 320;
    f->height = 240;
    f->stripe_y = stripes.y[k];
    f->stripe_h = stripes.h[k];
    f->jpeg_quality = stripes.quality[k];
    f->payload_len = stripes.len[k];
    memcpy(f->payload, stripes.data[k], (size_t)stripes.len[k]);
}

static int setup(void **state)
{
    (void)state;
    assert_int_equal(jpeg_codec_init(&codec), 0);
    tb_pattern(rgb, 320, 240, 3);
    assert_int_equal(stripes_build(&stripes, &codec, rgb, 320, 240, 16, 70), 0);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    jpeg_codec_fini(&codec);
    return 0;
}

static int reset(void **state)
{
    (void)state;
    reasm_init(&r, &codec, 400 * 1000000LL, 400 * 1000000LL, done, NULL);
    closed = 0;
    return 0;
}

static void test_any_order_completes(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, 11);
    int order[CP_MAX_FRAGMENTS];
    for (int k = 0; k < stripes.n; k++)
        order[k] = k;
    for (int k = stripes.n - 1; k > 0; k--) {
        int j = (int)cp_rng_range(&rng, 0, k), t = order[k];
        order[k] = order[j];
        order[j] = t;
    }
    static cp_frame_fragment_t f;
    for (int k = 0; k < stripes.n; k++) {
        make_fragment(&f, 5, 1, order[k]);
        assert_int_equal(reasm_fragment(&r, &f, 1000 + k), REASM_ACCEPTED);
    }
    assert_int_equal(closed, 1);
    assert_int_equal(last.n_received, stripes.n);
    assert_int_equal(r.closed_whole, 1);
    assert_true(reasm_missing_fraction(&last) == 0.0);
    expect_image();
}

static void test_duplicates_stale_invalid(void **state)
{
    (void)state;
    static cp_frame_fragment_t f;
    make_fragment(&f, 5, 7, 0);
    assert_int_equal(reasm_fragment(&r, &f, 0), REASM_ACCEPTED);
    assert_int_equal(reasm_fragment(&r, &f, 1), REASM_DUPLICATE);
    make_fragment(&f, 5, 7, 1);
    f.frag_index = f.frag_count;                       /* index past the count */
    assert_int_equal(reasm_fragment(&r, &f, 2), REASM_INVALID);
    make_fragment(&f, 5, 7, 1);
    f.frag_count = (int16_t)(f.frag_count + 1);        /* disagrees with the frame */
    assert_int_equal(reasm_fragment(&r, &f, 3), REASM_INVALID);
    make_fragment(&f, 5, 7, 1);
    f.stripe_y = 235;                                  /* stripe beyond the image */
    assert_int_equal(reasm_fragment(&r, &f, 4), REASM_INVALID);
    make_fragment(&f, 5, 7, 1);
    f.payload_len = 2000;
    assert_int_equal(reasm_fragment(&r, &f, 5), REASM_INVALID);
    make_fragment(&f, 5, 7, 1);
    f.frag_count = 300;
    assert_int_equal(reasm_fragment(&r, &f, 6), REASM_INVALID);
    make_fragment(&f, 5, 7, 1);
    memset(f.payload + 2, 0x55, 40);                   /* corrupt JPEG */
    assert_int_equal(reasm_fragment(&r, &f, 7), REASM_CORRUPT);
    assert_int_equal(r.invalid, 5);
    assert_int_equal(r.duplicates, 1);
    /* time out: the frame closes with one fragment (the corrupt stripe's
     * rows stay the fill value) */
    reasm_poll(&r, 400 * 1000000LL + 1);
    assert_int_equal(closed, 1);
    assert_int_equal(last.n_received, 1);
    assert_true(last.received[0] && !last.received[1]);
    expect_image();
    /* a late fragment of the closed frame is stale */
    make_fragment(&f, 5, 7, 3);
    assert_int_equal(reasm_fragment(&r, &f, 500000000LL), REASM_STALE);
}

static void test_newer_frame_closes_older(void **state)
{
    (void)state;
    static cp_frame_fragment_t f;
    make_fragment(&f, 4, 10, 0);
    assert_int_equal(reasm_fragment(&r, &f, 0), REASM_ACCEPTED);
    make_fragment(&f, 4, 11, 0);
    assert_int_equal(reasm_fragment(&r, &f, 1), REASM_ACCEPTED);
    assert_int_equal(closed, 1);
    assert_int_equal(last.frame_id, 10);
    assert_int_equal(r.closed_partial, 1);
    expect_image();
}

/* Every other stripe arrives, the last index among them: the frame closes
 * REASM_LAST_GRACE_NS after that fragment, though its idle time is longer. */
static void test_grace_after_last_index(void **state)
{
    (void)state;
    const int64_t ms = 1000000LL;
    reasm_init(&r, &codec, 400 * ms, 100 * ms, done, NULL);
    static cp_frame_fragment_t f;
    int64_t t = 5 * ms;
    for (int k = 0; k < stripes.n; k++) {
        if (k % 2 && k != stripes.n - 1)
            continue;
        make_fragment(&f, 6, 3, k);
        assert_int_equal(reasm_fragment(&r, &f, t), REASM_ACCEPTED);
        t += ms;
    }
    const int64_t last_rx = t - ms;
    assert_true(REASM_LAST_GRACE_NS < 100 * ms);
    assert_true(reasm_next_deadline(&r) == last_rx + REASM_LAST_GRACE_NS);
    reasm_poll(&r, last_rx + REASM_LAST_GRACE_NS - 1);
    assert_int_equal(closed, 0);
    reasm_poll(&r, last_rx + REASM_LAST_GRACE_NS);
    assert_int_equal(closed, 1);
    assert_true(last_closed_at == last_rx + REASM_LAST_GRACE_NS);
    assert_int_equal(last.n_received, stripes.n / 2 + 1);
    assert_true(last.got_last);
    long rows = 0;
    for (int k = 0; k < stripes.n; k++)
        if (!last.received[k])
            rows += stripes.h[k];
    assert_true(fabs(reasm_missing_fraction(&last) - (double)rows / 240.0) < 1e-12);
    expect_image();
}

/* Without the last index, a frame no fragment reached for idle_ns closes
 * then, before its timeout. */
static void test_idle_before_timeout(void **state)
{
    (void)state;
    const int64_t ms = 1000000LL;
    reasm_init(&r, &codec, 400 * ms, 50 * ms, done, NULL);
    static cp_frame_fragment_t f;
    for (int k = 0; k < 4; k++) {               /* 0..3 at 10 ms intervals */
        make_fragment(&f, 7, 9, k);
        assert_int_equal(reasm_fragment(&r, &f, (int64_t)(k + 1) * 10 * ms), REASM_ACCEPTED);
    }
    assert_true(reasm_next_deadline(&r) == 40 * ms + 50 * ms);
    reasm_poll(&r, 90 * ms - 1);
    assert_int_equal(closed, 0);
    reasm_poll(&r, 90 * ms);
    assert_int_equal(closed, 1);
    assert_true(last_closed_at == 90 * ms);
    assert_false(last.got_last);
    assert_int_equal(last.n_received, 4);
    expect_image();
}

/* Fragments that keep trickling in (closer together than idle_ns) do not
 * hold a frame open past its timeout from the first fragment. */
static void test_timeout_while_trickling(void **state)
{
    (void)state;
    const int64_t ms = 1000000LL;
    reasm_init(&r, &codec, 100 * ms, 40 * ms, done, NULL);
    static cp_frame_fragment_t f;
    int k = 0;
    for (int64_t t = 0; t < 100 * ms; t += 30 * ms, k++) {    /* 0, 30, 60, 90 ms */
        make_fragment(&f, 8, 4, k);
        assert_int_equal(reasm_fragment(&r, &f, t), REASM_ACCEPTED);
        reasm_poll(&r, t);
    }
    assert_int_equal(closed, 0);
    assert_true(reasm_next_deadline(&r) == 100 * ms);
    reasm_poll(&r, 100 * ms - 1);
    assert_int_equal(closed, 0);
    reasm_poll(&r, 100 * ms);
    assert_int_equal(closed, 1);
    assert_int_equal(last.n_received, 4);
    expect_image();
}

static void test_full_pool_evicts_oldest(void **state)
{
    (void)state;
    static cp_frame_fragment_t f;
    for (int h = 0; h < OBU_REASM_SLOTS + 1; h++) {
        make_fragment(&f, 20 + h, 1, 0);
        assert_int_equal(reasm_fragment(&r, &f, h), REASM_ACCEPTED);
    }
    assert_int_equal(r.evicted, 1);
    assert_int_equal(closed, 1);
    assert_int_equal(last.helper_id, 20);
    assert_true(reasm_next_deadline(&r) == 1 + 400 * 1000000LL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_any_order_completes, reset),
        cmocka_unit_test_setup(test_duplicates_stale_invalid, reset),
        cmocka_unit_test_setup(test_newer_frame_closes_older, reset),
        cmocka_unit_test_setup(test_full_pool_evicts_oldest, reset),
        cmocka_unit_test_setup(test_grace_after_last_index, reset),
        cmocka_unit_test_setup(test_idle_before_timeout, reset),
        cmocka_unit_test_setup(test_timeout_while_trickling, reset),
    };
    return cmocka_run_group_tests_name("obu_reassembly", tests, setup, teardown);
}
