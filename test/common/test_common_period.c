/* Absolute-deadline periods: no drift over many periods, and a stall longer
 * than a period is counted as a slip (and skipped, not burst). Margins are
 * wide for a loaded 2-core machine: the assertions are on accounting. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#include "cp_time.h"

static void test_no_drift(void **state)
{
    (void)state;
    cp_period_t p;
    cp_mono_ns_t start = cp_mono_now();
    cp_period_init(&p, start, 5 * CP_NS_PER_MS);
    for (int i = 0; i < 40; i++)
        (void)cp_period_wait(&p, NULL);
    cp_mono_ns_t elapsed = cp_mono_now() - start;
    printf("40 x 5 ms took %.3f ms, slips %lld, max late %.3f ms\n", (double)elapsed / 1e6,
           (long long)p.slips, (double)p.max_late_ns / 1e6);
    /* Releases are absolute: the end is start + 200 ms, never earlier. */
    assert_true(elapsed >= 200 * CP_NS_PER_MS);
    assert_true(p.next == start + 200 * CP_NS_PER_MS || p.slips > 0);
}

static void test_stall_counts_slip(void **state)
{
    (void)state;
    cp_period_t p;
    cp_mono_ns_t start = cp_mono_now();
    cp_period_init(&p, start, 5 * CP_NS_PER_MS);
    (void)cp_period_wait(&p, NULL);
    (void)cp_sleep_until(cp_mono_now() + 23 * CP_NS_PER_MS, NULL); /* a stall of > 4 periods */
    (void)cp_period_wait(&p, NULL);
    assert_true(p.slips >= 1);
    assert_true(p.max_late_ns >= 15 * CP_NS_PER_MS);
    /* the schedule skipped ahead: the next release is in the future, on the grid */
    assert_true((p.next - start) % (5 * CP_NS_PER_MS) == 0);
    assert_true(p.next + 5 * CP_NS_PER_MS > cp_mono_now());
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_drift),
        cmocka_unit_test(test_stall_counts_slip),
    };
    return cmocka_run_group_tests_name("common_period", tests, NULL, NULL);
}
