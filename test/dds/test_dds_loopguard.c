/* Loop guard: a noted injection is recognised once (then consumed), only
 * within its time to live, only with the same length and bytes; a full
 * ring overwrites the oldest note and counts it. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "loopguard.h"

static cpb_loopguard_t g;

static void test_echo_once(void **state)
{
    (void)state;
    cpb_loop_init(&g);
    const char a[] = "message-a", b[] = "message-b";
    cpb_loop_note(&g, a, (int)sizeof a, 1000);
    assert_false(cpb_loop_is_echo(&g, b, (int)sizeof b, 1001));   /* other bytes, same length */
    assert_false(cpb_loop_is_echo(&g, a, (int)sizeof a - 1, 1001)); /* prefix */
    assert_true(cpb_loop_is_echo(&g, a, (int)sizeof a, 1002));
    assert_false(cpb_loop_is_echo(&g, a, (int)sizeof a, 1003));   /* consumed */
}

static void test_two_identical_injections_two_echoes(void **state)
{
    (void)state;
    cpb_loop_init(&g);
    const char a[] = "same";
    cpb_loop_note(&g, a, 4, 0);
    cpb_loop_note(&g, a, 4, 1);
    assert_true(cpb_loop_is_echo(&g, a, 4, 2));
    assert_true(cpb_loop_is_echo(&g, a, 4, 3));
    assert_false(cpb_loop_is_echo(&g, a, 4, 4));
}

static void test_ttl(void **state)
{
    (void)state;
    cpb_loop_init(&g);
    const char a[] = "late";
    cpb_loop_note(&g, a, 4, 0);
    /* A genuine copy from another publisher long after: not suppressed. */
    assert_false(cpb_loop_is_echo(&g, a, 4, CPB_LOOP_TTL_NS));
    cpb_loop_note(&g, a, 4, CPB_LOOP_TTL_NS);
    assert_true(cpb_loop_is_echo(&g, a, 4, 2 * CPB_LOOP_TTL_NS - 1));
}

static void test_ring_overflow(void **state)
{
    (void)state;
    cpb_loop_init(&g);
    int32_t v;
    for (v = 0; v < CPB_LOOP_SLOTS + 3; v++)
        cpb_loop_note(&g, &v, (int)sizeof v, 10);
    assert_int_equal(g.overflows, 3);
    v = 0; /* overwritten */
    assert_false(cpb_loop_is_echo(&g, &v, (int)sizeof v, 11));
    v = 3; /* still held */
    assert_true(cpb_loop_is_echo(&g, &v, (int)sizeof v, 11));
    v = CPB_LOOP_SLOTS + 2;
    assert_true(cpb_loop_is_echo(&g, &v, (int)sizeof v, 11));
    /* Expired notes are overwritten without counting. */
    cpb_loop_init(&g);
    for (v = 0; v < CPB_LOOP_SLOTS + 3; v++)
        cpb_loop_note(&g, &v, (int)sizeof v, (cp_mono_ns_t)v * CPB_LOOP_TTL_NS);
    assert_int_equal(g.overflows, 0);
}

static void test_hash_is_fnv1a(void **state)
{
    (void)state;
    /* Published FNV-1a 64 test vectors. */
    assert_true(cpb_loop_hash("", 0) == 0xcbf29ce484222325ULL);
    assert_true(cpb_loop_hash("a", 1) == 0xaf63dc4c8601ec8cULL);
    assert_true(cpb_loop_hash("foobar", 6) == 0x85944171f73967e8ULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_echo_once),
        cmocka_unit_test(test_two_identical_injections_two_echoes),
        cmocka_unit_test(test_ttl),
        cmocka_unit_test(test_ring_overflow),
        cmocka_unit_test(test_hash_is_fnv1a),
    };
    return cmocka_run_group_tests_name("dds_loopguard", tests, NULL, NULL);
}
