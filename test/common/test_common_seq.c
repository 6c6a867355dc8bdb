/* Sequence-gap tracking: skipped numbers are loss, a number going back or
 * an implausible jump is a restart and never loss, and no int64 input
 * overflows (this test also runs under UBSan in the sanitizer leg). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "cp_seq.h"

static void test_in_order_and_gaps(void **state)
{
    (void)state;
    cp_seq_track_t t;
    cp_seq_init(&t);
    assert_int_equal(cp_seq_note(&t, 10), 0);   /* the first number: nothing known before it */
    assert_int_equal(cp_seq_note(&t, 11), 0);
    assert_int_equal(cp_seq_note(&t, 15), 3);   /* 12, 13, 14 lost */
    assert_int_equal(cp_seq_note(&t, 16), 0);
    assert_int_equal(cp_seq_note(&t, 18), 1);
    assert_int_equal(t.lost, 4);
    assert_int_equal(t.gaps, 2);                /* two places, not four numbers */
    assert_int_equal(t.seen, 5);
    assert_int_equal(t.restarts, 0);
    assert_int_equal(t.last, 18);
}

static void test_restart_is_not_loss(void **state)
{
    (void)state;
    cp_seq_track_t t;
    cp_seq_init(&t);
    for (int64_t s = 0; s < 500; s++)
        cp_seq_note(&t, s);
    assert_int_equal(cp_seq_note(&t, 0), 0);   /* the publisher restarted */
    assert_int_equal(cp_seq_note(&t, 1), 0);
    assert_int_equal(cp_seq_note(&t, 3), 1);   /* loss after the restart still counts */
    assert_int_equal(cp_seq_note(&t, 3), 0);   /* a repeat */
    assert_int_equal(t.restarts, 2);
    assert_int_equal(t.lost, 1);
}

static void test_jumps_at_the_limit(void **state)
{
    (void)state;
    cp_seq_track_t t;
    cp_seq_init(&t);
    cp_seq_note(&t, 0);
    assert_int_equal(cp_seq_note(&t, CP_SEQ_MAX_GAP + 1), CP_SEQ_MAX_GAP);   /* the largest loss */
    assert_int_equal(t.restarts, 0);
    assert_int_equal(cp_seq_note(&t, 2 * CP_SEQ_MAX_GAP + 3), 0);            /* one more: a restart */
    assert_int_equal(t.restarts, 1);
    assert_int_equal(t.lost, CP_SEQ_MAX_GAP);
}

static void test_extremes(void **state)
{
    (void)state;
    cp_seq_track_t t;
    cp_seq_init(&t);
    cp_seq_note(&t, INT64_MIN);
    assert_int_equal(cp_seq_note(&t, INT64_MAX), 0);   /* forged: no overflow, not loss */
    assert_int_equal(cp_seq_note(&t, INT64_MIN), 0);
    assert_int_equal(cp_seq_note(&t, INT64_MIN + 2), 1);
    assert_int_equal(cp_seq_note(&t, -1), 0);
    assert_int_equal(cp_seq_note(&t, 0), 0);
    assert_int_equal(t.lost, 1);
    assert_int_equal(t.restarts, 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_in_order_and_gaps),
        cmocka_unit_test(test_restart_is_not_loss),
        cmocka_unit_test(test_jumps_at_the_limit),
        cmocka_unit_test(test_extremes),
    };
    return cmocka_run_group_tests_name("common_seq", tests, NULL, NULL);
}
