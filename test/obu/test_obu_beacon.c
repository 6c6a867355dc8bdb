/* beacon_build: every field from the vehicle state or the OBU's report,
 * the link ratio only when the ego's beacons were counted. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "beacon.h"

static void test_fields(void **state)
{
    (void)state;
    cp_vehicle_state_t s;
    memset(&s, 0, sizeof s);
    s.x = 12.5;
    s.y = -3.5;
    s.heading_rad = 0.25;
    s.speed_mps = 13.0;
    s.lane = 2;
    beacon_info_t in = {.vehicle_id = 4, .utime = 77, .seq = 9, .request_id = 31, .volunteer = 1,
                        .visual_range_m = 45.0, .tx_power_dbm = 20.0, .mean_delay_ms = 3.0,
                        .demand_bits = 123456, .link_expected = 8, .link_received = 6};
    cp_beacon_t b;
    memset(&b, 0x5a, sizeof b);
    beacon_build(&b, &s, &in);
    assert_int_equal(b.vehicle_id, 4);
    assert_int_equal(b.utime, 77);
    assert_int_equal(b.seq, 9);
    assert_int_equal(b.request_id, 31);
    assert_int_equal(b.volunteer, 1);
    assert_true(b.x == 12.5 && b.y == -3.5 && b.heading_rad == 0.25 && b.speed_mps == 13.0);
    assert_int_equal(b.lane, 2);
    assert_true(b.visual_range_m == 45.0);
    assert_true(b.tx_power_dbm == 20.0);
    assert_true(b.mean_delay_ms == 3.0);
    assert_int_equal(b.demand_bits, 123456);
    assert_true(b.rx_pdr == 0.75);
    assert_true(b.cbr == -1.0);
}

static void test_unknown_link_and_periodic(void **state)
{
    (void)state;
    cp_vehicle_state_t s;
    memset(&s, 0, sizeof s);
    beacon_info_t in = {.vehicle_id = 1, .request_id = -1, .volunteer = 0};
    cp_beacon_t b;
    beacon_build(&b, &s, &in);
    assert_true(b.rx_pdr == -1.0);
    assert_int_equal(b.request_id, -1);
    assert_int_equal(b.volunteer, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fields),
        cmocka_unit_test(test_unknown_link_and_periodic),
    };
    return cmocka_run_group_tests_name("obu_beacon", tests, NULL, NULL);
}
