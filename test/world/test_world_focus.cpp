/* Live camera focus (camera_focus.h): the ego at the full rate from the
 * start, granted helpers at the full rate on distinct phases, the rest at the
 * low rate; counts over a window worked out by hand. */
#include "camera_focus.h"

#include <vector>

#include "world_test_util.h"

/* 11 cameras: the ego (id 0) and helpers 1..10; 30 Hz ticks, 10 Hz cameras
 * (P = 3), the rest at 1 Hz (every 10 periods). */
static cpw::CameraFocus make()
{
    std::vector<int> ids;
    std::vector<bool> ego;
    for (int i = 0; i <= 10; ++i) {
        ids.push_back(i);
        ego.push_back(i == 0);
    }
    cpw::CameraFocus f;
    f.init(ids, ego, 3, 10);
    return f;
}

static int count_due(const cpw::CameraFocus &f, size_t ci, long from, long to)
{
    int n = 0;
    for (long t = from; t < to; ++t)
        n += f.due(ci, t);
    return n;
}

static void test_no_focus_ego_full_rest_low(void **state)
{
    (void)state;
    cpw::CameraFocus f = make();
    assert_int_equal(count_due(f, 0, 0, 300), 100);   /* 10 s at 10 Hz */
    for (size_t ci = 1; ci <= 10; ++ci)
        assert_int_equal(count_due(f, ci, 0, 300), 10);   /* 1 Hz */
    assert_true(f.due(0, 0) && f.due(0, 3) && !f.due(0, 1));
}

static void test_granted_helpers_full_rate_on_distinct_phases(void **state)
{
    (void)state;
    cpw::CameraFocus f = make();
    const int32_t grant[] = {4, 1, 3};
    assert_true(f.set_focus(grant, 3));
    /* helpers in id order on phases 0, 1, 2 of the 3-tick period */
    assert_int_equal(f.phase(1), 0);
    assert_int_equal(f.phase(3), 1);
    assert_int_equal(f.phase(4), 2);
    for (size_t ci : {1u, 3u, 4u}) {
        assert_true(f.full_rate(ci));
        assert_int_equal(count_due(f, ci, 0, 300), 100);
    }
    assert_int_equal(count_due(f, 2, 0, 300), 10);
    /* within every period each granted helper fires once, on its own tick */
    for (long t0 = 0; t0 < 300; t0 += 3)
        for (long t = t0; t < t0 + 3; ++t)
            assert_int_equal(f.due(1, t) + f.due(3, t) + f.due(4, t), 1);
    std::vector<char> mask;
    /* tick 4: helper 3 (phase 1); not the ego (0, 3, 6, ...); the low
     * cameras sit on phase = index of 30, and index 4 is in focus */
    assert_int_equal(f.due_mask(4, mask), 1);
    assert_int_equal(mask[3], 1);
}

static void test_same_set_unchanged_unknown_ignored(void **state)
{
    (void)state;
    cpw::CameraFocus f = make();
    const int32_t a[] = {2, 7}, b[] = {7, 2, 99, 0};   /* 99: no camera; 0: the ego itself */
    assert_true(f.set_focus(a, 2));
    assert_false(f.set_focus(b, 4));
    assert_int_equal(f.phase(2), 0);
    assert_int_equal(f.phase(7), 1);   /* 1 * 3 / 2 */
    assert_true(f.set_focus(nullptr, 0));   /* no helper granted: back to the low rate */
    assert_false(f.full_rate(2));
    assert_true(f.full_rate(0));
    const std::string d = f.describe(30.0);
    assert_true(d.find("no granted helper") != std::string::npos);
    assert_true(d.find("10 others at 1 Hz") != std::string::npos);
}

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_focus_ego_full_rest_low),
        cmocka_unit_test(test_granted_helpers_full_rate_on_distinct_phases),
        cmocka_unit_test(test_same_set_unchanged_unknown_ignored),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
