/* Abbreviated stripes (RFC 2435 style): dropping the tables and rebuilding
 * them from the quality gives back a JPEG of the same length that decodes to
 * exactly the encoder's pixels, at every quality (the tables move before the
 * frame header, which JPEG allows); a damaged or foreign JPEG is refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "cp_err.h"
#include "jpeg_abbrev.h"
#include "obu_testbed.h"

static jpeg_codec_t codec;
static jpeg_tables_t tables;
static uint8_t rgb[320 * 16 * 3], full[16384], abbrev[16384], back[16384];
static uint8_t pix_a[320 * 16 * 3], pix_b[320 * 16 * 3];

static void test_round_trip_every_quality(void **state)
{
    (void)state;
    tb_pattern(rgb, 320, 16, 2);
    long saved = 0;
    for (int q = 5; q <= 100; q += 5) {
        int n = jpeg_encode(&codec, rgb, 320, 320 * 3, 16, q, full, (int)sizeof full);
        assert_true(n > 0);
        int a = jpeg_abbreviate(full, n, abbrev, (int)sizeof abbrev);
        assert_true(a > 0 && a < n);
        int b = jpeg_restore(&tables, &codec, q, abbrev, a, back, (int)sizeof back);
        assert_int_equal(b, n);
        int w, h;
        assert_int_equal(jpeg_decode(&codec, full, n, 1, pix_a, 320, 16, &w, &h), 0);
        assert_int_equal(jpeg_decode(&codec, back, b, 1, pix_b, 320, 16, &w, &h), 0);
        assert_memory_equal(pix_a, pix_b, sizeof pix_a);
        saved += n - a;
    }
    printf("tables left out: %.0f bytes per stripe on average\n", (double)saved / 20.0);
    assert_true(saved / 20 > 400);
}

static void test_bad_input(void **state)
{
    (void)state;
    static const uint8_t junk[64] = {0xFF, 0xD8, 0xFF, 0xDB, 0x7F, 0xFF};
    assert_true(jpeg_abbreviate(junk, sizeof junk, abbrev, (int)sizeof abbrev) < 0);
    assert_true(jpeg_abbreviate(junk + 2, 10, abbrev, (int)sizeof abbrev) < 0);   /* no SOI */
    assert_true(jpeg_restore(&tables, &codec, 0, junk, sizeof junk, back, (int)sizeof back) < 0);
    assert_true(jpeg_restore(&tables, &codec, 101, junk, sizeof junk, back, (int)sizeof back) < 0);
    assert_true(jpeg_restore(&tables, &codec, 50, junk + 2, 10, back, (int)sizeof back) < 0);
    int n = jpeg_encode(&codec, rgb, 320, 320 * 3, 16, 50, full, (int)sizeof full);
    assert_int_equal(jpeg_abbreviate(full, n, abbrev, 100), CP_ERR_FULL);
    int a = jpeg_abbreviate(full, n, abbrev, (int)sizeof abbrev);
    assert_int_equal(jpeg_restore(&tables, &codec, 50, abbrev, a, back, a), CP_ERR_FULL);
}

static int setup(void **state)
{
    (void)state;
    memset(&tables, 0, sizeof tables);
    return jpeg_codec_init(&codec);
}

static int teardown(void **state)
{
    (void)state;
    jpeg_codec_fini(&codec);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_every_quality),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("obu_jpeg_abbrev", tests, setup, teardown);
}
