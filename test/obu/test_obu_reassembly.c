/* Reassembly on real stripe fragments: any order, duplicates, stale and
 * out-of-range fragments, corrupt stripes, timeouts, a newer frame closing
 * an older one, and a full pool evicting the oldest frame. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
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
static reasm_frame_t last;   /* copy of the last closed frame (without the image) */

static void done(void *ctx, const reasm_frame_t *f, int64_t now)
{
    (void)ctx;
    (void)now;
    memcpy(&last, f, offsetof(reasm_frame_t, rgb));
    closed++;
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
    /* time out: the frame closes with one fragment */
    reasm_poll(&r, 400 * 1000000LL + 1);
    assert_int_equal(closed, 1);
    assert_int_equal(last.n_received, 1);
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
    };
    return cmocka_run_group_tests_name("obu_reassembly", tests, setup, teardown);
}
