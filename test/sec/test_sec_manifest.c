/* Fragment manifests (obu/sec/sec_manifest.h): every fragment of a frame
 * listed in a two-part manifest is accepted; one changed byte, a lying count,
 * a fragment of another frame or helper is not; the fields that change
 * between manifest and send (utime, grant_seq) do not matter; older and
 * malformed parts are refused; a full book evicts the helper silent longest. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cp_err.h"
#include "sec_manifest.h"
#include "sec_testpki.h"

#define NOW_US INT64_C(1700000000000000)

static sec_testpki_t pki;
static sec_ctx_t sec;
static manifest_scratch_t scratch;
static manifest_book_t book;
static cp_frame_fragment_t frags[70];
static cp_frame_manifest_t parts[2];

static int setup(void **state)
{
    (void)state;
    int32_t ids[] = {0};
    char err[256];
    if (sec_testpki_make(&pki, ids, 1, (uint32_t)(NOW_US / 1000000) - 10, (uint32_t)(NOW_US / 1000000) + 1000) != 0)
        return -1;
    sec_config_t c = {.dir = pki.dir, .freshness_us = 200000, .cert_period_us = 1000000};
    return sec_init(&sec, &c, 0, NOW_US, err, sizeof err) == 0 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    sec_fini(&sec);
    sec_testpki_remove(&pki);
    return 0;
}

/* A 70-fragment frame of helper src, and its manifest. */
static void make_frame(int32_t src, int64_t frame, int n)
{
    for (int k = 0; k < n; k++) {
        cp_frame_fragment_t *f = &frags[k];
        memset(f, 0, sizeof *f);
        f->utime = NOW_US + k;
        f->src_id = src;
        f->dst_id = 0;
        f->grant_seq = 4;
        f->frame_id = frame;
        f->frag_index = (int16_t)k;
        f->frag_count = (int16_t)n;
        f->width = 640;
        f->height = 560;
        f->stripe_y = (int16_t)(8 * k);
        f->stripe_h = 8;
        f->jpeg_quality = 60;
        f->payload_len = 100;
        for (int i = 0; i < 100; i++)
            f->payload[i] = (uint8_t)(k * 7 + i);
    }
    assert_int_equal(manifest_parts(n), n > 64 ? 2 : 1);
    for (int p = 0; p < manifest_parts(n); p++)
        manifest_start(&parts[p], &frags[0], p, NOW_US);
    for (int k = 0; k < n; k++) {
        uint8_t d[SEC_MANIFEST_DIGEST];
        assert_int_equal(manifest_digest(&sec, &scratch, &frags[k], d), CP_OK);
        assert_int_equal(manifest_put(&parts[k / 64], k, d), CP_OK);
        assert_int_equal(manifest_put(&parts[1 - k / 64], k, d), CP_ERR_RANGE);
    }
}

static void test_whole_frame(void **state)
{
    (void)state;
    manifest_book_init(&book);
    make_frame(3, 10, 70);
    assert_int_equal(parts[0].n_hashes, 64);
    assert_int_equal(parts[1].n_hashes, 6);
    assert_int_equal(parts[1].first_index, 64);
    assert_int_equal(manifest_book_add(&book, &parts[0], 1), CP_OK);
    for (int k = 0; k < 70; k++)
        assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[k]), k < 64 ? SEC_OK : SEC_REJ_UNSIGNED);
    assert_int_equal(manifest_book_add(&book, &parts[1], 2), CP_OK);
    for (int k = 0; k < 70; k++) {
        frags[k].utime += 12345;          /* stamped at send time */
        frags[k].grant_seq = 5;           /* sent under a later grant */
        assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[k]), SEC_OK);
    }
}

static void test_tampered_and_foreign(void **state)
{
    (void)state;
    manifest_book_init(&book);
    make_frame(3, 10, 70);
    assert_int_equal(manifest_book_add(&book, &parts[0], 1), CP_OK);
    cp_frame_fragment_t f = frags[5];
    f.payload[99] ^= 1;
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_BAD_SIGNATURE);
    f = frags[5];
    f.stripe_y = 0;                       /* moved to another place in the image */
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_BAD_SIGNATURE);
    f = frags[5];
    f.camera.fx = 1.0;                    /* another camera pose */
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_BAD_SIGNATURE);
    f = frags[5];
    f.frag_count = 71;
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_BAD_SIGNATURE);
    f = frags[5];
    f.frame_id = 11;                      /* a frame no manifest covers */
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_UNSIGNED);
    f = frags[5];
    f.src_id = 4;                         /* another helper's name */
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_UNSIGNED);
    f = frags[5];
    f.frag_index = -1;
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &f), SEC_REJ_UNSIGNED);
}

static void test_parts_refused(void **state)
{
    (void)state;
    manifest_book_init(&book);
    make_frame(3, 10, 70);
    assert_int_equal(manifest_book_add(&book, &parts[0], 1), CP_OK);
    cp_frame_manifest_t m = parts[0];
    m.frame_id = 9;                       /* older than the one kept */
    assert_int_equal(manifest_book_add(&book, &m, 2), CP_ERR_DECODE);
    int16_t bad[][3] = {{0, 0, 1}, {300, 0, 1}, {70, -1, 1}, {70, 0, 0}, {70, 0, 65}, {70, 64, 7}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        m = parts[0];
        m.frag_count = bad[i][0];
        m.first_index = bad[i][1];
        m.n_hashes = bad[i][2];
        assert_int_equal(manifest_book_add(&book, &m, 3), CP_ERR_DECODE);
    }
    assert_int_equal(book.parts_invalid, 7);
    /* A newer frame replaces the old one's digests. */
    make_frame(3, 12, 10);
    assert_int_equal(manifest_book_add(&book, &parts[0], 4), CP_OK);
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[3]), SEC_OK);
    make_frame(3, 10, 70);
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[3]), SEC_REJ_UNSIGNED);
}

static void test_book_eviction(void **state)
{
    (void)state;
    manifest_book_init(&book);
    for (int h = 0; h <= SEC_MANIFEST_HELPERS; h++) {   /* one more helper than the book holds */
        make_frame(100 + h, 1, 4);
        assert_int_equal(manifest_book_add(&book, &parts[0], 10 + h), CP_OK);
    }
    make_frame(100, 1, 4);    /* the first helper, silent longest, went */
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[0]), SEC_REJ_UNSIGNED);
    make_frame(101, 1, 4);
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[0]), SEC_OK);
    make_frame(100 + SEC_MANIFEST_HELPERS, 1, 4);
    assert_int_equal(manifest_book_check(&book, &sec, &scratch, &frags[0]), SEC_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whole_frame),
        cmocka_unit_test(test_tampered_and_foreign),
        cmocka_unit_test(test_parts_refused),
        cmocka_unit_test(test_book_eviction),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
