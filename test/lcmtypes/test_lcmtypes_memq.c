/* memq:// publish/subscribe round trip through the project's own publish
 * path (CP_PUBLISH into a caller-owned buffer) and the generated subscribe. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "cp_channels.h"
#include "cp_grant_t.h"
#include "cp_lcm.h"
#include "cp_ota_packet_t.h"

static int got;
static cp_grant_t last;

static void on_grant(const lcm_recv_buf_t *rb, const char *ch, const cp_grant_t *m, void *u)
{
    (void)rb;
    (void)u;
    assert_string_equal(ch, CP_CH_OTA_RX "7");
    last = *m;
    got++;
}

static void test_memq_roundtrip(void **state)
{
    (void)state;
    lcm_t *lc = lcm_create("memq://");
    assert_non_null(lc);
    got = 0;
    char ch[CP_CHANNEL_MAX];
    cp_grant_t_subscription_t *sub = cp_grant_t_subscribe(lc, CP_CH_OTA_RX ".*", on_grant, NULL);
    assert_non_null(sub);
    cp_grant_t g;
    memset(&g, 0, sizeof g);
    g.seq = 41;
    g.n_helpers = 3;
    for (int i = 0; i < 3; i++) {
        g.helper_ids[i] = 10 + i;
        g.slots[i] = 100 + i;
    }
    static uint8_t buf[4096];
    for (int i = 0; i < 100; i++) {
        g.seq = 41 + i;
        assert_int_equal(CP_PUBLISH(lc, cp_channel(ch, CP_CH_OTA_RX, 7), cp_grant_t, &g, buf, sizeof buf), 0);
    }
    int handled = cp_lcm_handle_until(lc, cp_mono_now() + 500 * CP_NS_PER_MS, NULL);
    (void)handled;
    assert_int_equal(got, 100);
    assert_int_equal(last.seq, 140);
    assert_int_equal(last.n_helpers, 3);
    assert_int_equal(last.slots[2], 102);
    (void)cp_grant_t_unsubscribe(lc, sub);
    lcm_destroy(lc);
}

/* An encode into a buffer too small fails and publishes nothing. */
static void test_publish_buffer_too_small(void **state)
{
    (void)state;
    lcm_t *lc = lcm_create("memq://");
    assert_non_null(lc);
    cp_ota_packet_t p;
    memset(&p, 0, sizeof p);
    uint8_t small[64];
    assert_true(CP_PUBLISH(lc, CP_CH_OTA_TX, cp_ota_packet_t, &p, small, sizeof small) < 0);
    lcm_destroy(lc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memq_roundtrip),
        cmocka_unit_test(test_publish_buffer_too_small),
    };
    return cmocka_run_group_tests_name("lcmtypes_memq", tests, NULL, NULL);
}
