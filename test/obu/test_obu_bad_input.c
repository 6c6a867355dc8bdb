/* Bad input on every channel an OBU listens to: random bytes, truncations,
 * the wrong type, lying lengths and sender ids, fragments past their count,
 * an oversized camera frame. Everything is counted, nothing crashes (this
 * test also runs in the address,undefined sanitizer leg). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cp_beacon_t.h"
#include "cp_camera_frame_t.h"
#include "cp_channels.h"
#include "cp_grant_t.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_rng.h"
#include "obu_testbed.h"
#include "ota.h"

static obu_t ego, helper;
static testbed_t tb;
static cp_rng_t rng;
static uint8_t buf[8192];

static void raw(const char *ch, const void *data, size_t len)
{
    (void)lcm_publish(tb.lc, ch, data, (unsigned)len);
    tb_run(&tb, 1);
}

static int setup(void **state)
{
    (void)state;
    cp_log_init("test", CP_LOG_ERROR);
    cp_rng_seed(&rng, 5);
    obu_config_t cfg;
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &cfg), 0);
    cfg.help_mode[0] = '\0';
    strcpy(cfg.help_mode, "detections");
    tb_init(&tb);
    assert_int_equal(tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg), 0);
    assert_int_equal(tb_start(&tb, &helper, 1, OBU_ROLE_HELPER, &cfg), 0);
    tb_publish_state(&tb, 0, 0, 0, 10, 1);
    tb_publish_state(&tb, 1, 40, 0, 10, 0);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    tb_fini(&tb);
    return 0;
}

static void test_garbage_everywhere(void **state)
{
    (void)state;
    const char *chans[] = {"OTA_RX_0", "OTA_RX_1", "VEH_STATE_0", "VEH_STATE_1", "CAM_1", "GT_0", "GT_1",
                           "DETECTIONS_0"};
    int64_t before = ego.ctx.cnt.rx_malformed + helper.ctx.cnt.rx_malformed;
    int sent = 0;
    for (int trial = 0; trial < 400; trial++) {
        size_t len = (size_t)cp_rng_range(&rng, 0, (int64_t)sizeof buf);
        for (size_t i = 0; i < len; i++)
            buf[i] = (uint8_t)cp_rng_u64(&rng);
        raw(chans[trial % 8], buf, len);
        sent++;
    }
    int64_t after = ego.ctx.cnt.rx_malformed + helper.ctx.cnt.rx_malformed;
    printf("%d garbage messages -> %lld counted malformed\n", sent, (long long)(after - before));
    assert_int_equal(after - before, sent);
}

static void test_wrong_type_and_truncation(void **state)
{
    (void)state;
    cp_grant_t g;
    memset(&g, 0, sizeof g);
    int len = cp_grant_t_encode(buf, 0, (int)sizeof buf, &g);
    int64_t before = helper.ctx.cnt.rx_malformed;
    raw("VEH_STATE_1", buf, (size_t)len);             /* a grant where a state belongs */
    raw("CAM_1", buf, (size_t)len);
    cp_vehicle_state_t s;
    memset(&s, 0, sizeof s);
    s.vehicle_id = 1;
    len = cp_vehicle_state_t_encode(buf, 0, (int)sizeof buf, &s);
    raw("VEH_STATE_1", buf, (size_t)len - 3);          /* truncated */
    s.vehicle_id = 77;                                 /* someone else's state on our channel */
    len = cp_vehicle_state_t_encode(buf, 0, (int)sizeof buf, &s);
    raw("VEH_STATE_1", buf, (size_t)len);
    assert_int_equal(helper.ctx.cnt.rx_malformed - before, 4);
}

static void send_ota(const char *ch, int32_t src, const void *inner, int len, int16_t claim_len)
{
    static cp_ota_packet_t p;
    memset(&p, 0, sizeof p);
    p.src_id = src;
    p.dst_id = -1;
    p.len = (int16_t)len;
    memcpy(p.data, inner, (size_t)len);
    int n = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    if (claim_len != 0) {            /* overwrite the encoded len field: a lying length */
        cp_ota_packet_t q = p;
        q.len = claim_len;
        n = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &q);
    }
    raw(ch, buf, (size_t)n);
}

static void test_ota_lies(void **state)
{
    (void)state;
    static uint8_t inner[CP_OTA_MAX_BYTES];
    cp_beacon_t b;
    memset(&b, 0, sizeof b);
    b.vehicle_id = 9;
    int len = cp_beacon_t_encode(inner, 0, (int)sizeof inner, &b);
    int64_t bad_sender = ego.ctx.cnt.rx_bad_sender, malformed = ego.ctx.cnt.rx_malformed,
            unknown = ego.ctx.cnt.rx_unknown_kind;
    send_ota("OTA_RX_0", 4, inner, len, 0);            /* envelope says 4, beacon says 9 */
    assert_int_equal(ego.ctx.cnt.rx_bad_sender - bad_sender, 1);
    send_ota("OTA_RX_0", 9, inner, len - 10, 0);       /* truncated inner beacon */
    assert_int_equal(ego.ctx.cnt.rx_malformed - malformed, 1);
    send_ota("OTA_RX_0", 9, inner, len, -5);           /* negative length */
    send_ota("OTA_RX_0", 9, inner, len, 30000);        /* length past the array */
    assert_int_equal(ego.ctx.cnt.rx_malformed - malformed, 3);
    memset(inner, 0xab, 64);                           /* unknown inner type */
    send_ota("OTA_RX_0", 9, inner, 64, 0);
    assert_int_equal(ego.ctx.cnt.rx_unknown_kind - unknown, 1);
    /* an unknown sender with a well-formed beacon is simply a new neighbour */
    memset(&b, 0, sizeof b);
    b.vehicle_id = 12345;
    len = cp_beacon_t_encode(inner, 0, (int)sizeof inner, &b);
    send_ota("OTA_RX_0", 12345, inner, len, 0);
    assert_non_null(obu_neighbour(&ego, 12345));
}

static void test_bad_fragments(void **state)
{
    (void)state;
    static uint8_t inner[CP_OTA_MAX_BYTES];
    static cp_frame_fragment_t f;
    /* The ego reassembles only what helpers it granted send: let a cycle
     * grant helper 1 first. */
    for (int t = 0; t < 1300; t += 100) {
        tb_publish_state(&tb, 0, 0, 0, 10, 1);
        tb_publish_state(&tb, 1, 40, 0, 10, 0);
        tb_run(&tb, 100);
    }
    assert_true(helper.helper.granted);
    memset(&f, 0, sizeof f);
    f.src_id = 1;
    f.dst_id = 0;
    f.frag_index = 9;
    f.frag_count = 4;                                  /* index past the count */
    f.width = 320;
    f.height = 240;
    f.stripe_h = 16;
    f.payload_len = 100;
    int len = cp_frame_fragment_t_encode(inner, 0, (int)sizeof inner, &f);
    int64_t invalid = ego.ego.fr->reasm.invalid;
    send_ota("OTA_RX_0", 1, inner, len, 0);
    f.frag_index = 0;
    f.payload_len = -7;
    len = cp_frame_fragment_t_encode(inner, 0, (int)sizeof inner, &f);
    send_ota("OTA_RX_0", 1, inner, len, 0);
    f.payload_len = 100;
    f.width = 30000;
    len = cp_frame_fragment_t_encode(inner, 0, (int)sizeof inner, &f);
    send_ota("OTA_RX_0", 1, inner, len, 0);
    assert_int_equal(ego.ego.fr->reasm.invalid - invalid, 3);
    f.width = 320;                                     /* well formed, garbage JPEG */
    f.jpeg_quality = 50;
    len = cp_frame_fragment_t_encode(inner, 0, (int)sizeof inner, &f);
    int64_t corrupt = ego.ego.fr->reasm.corrupt;
    send_ota("OTA_RX_0", 1, inner, len, 0);
    assert_int_equal(ego.ego.fr->reasm.corrupt - corrupt, 1);
}

static void test_oversized_camera_frame(void **state)
{
    (void)state;
    /* a camera frame header that claims a 100 MB JPEG */
    cp_camera_frame_t c;
    memset(&c, 0, sizeof c);
    c.vehicle_id = 1;
    c.jpeg_size = 0;
    int len = cp_camera_frame_t_encode(buf, 0, (int)sizeof buf, &c);
    buf[len - 4] = 0x06;
    int64_t before = helper.ctx.cnt.rx_malformed;
    raw("CAM_1", buf, (size_t)len);
    assert_int_equal(helper.ctx.cnt.rx_malformed - before, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_garbage_everywhere),
        cmocka_unit_test(test_wrong_type_and_truncation),
        cmocka_unit_test(test_ota_lies),
        cmocka_unit_test(test_bad_fragments),
        cmocka_unit_test(test_oversized_camera_frame),
    };
    return cmocka_run_group_tests_name("obu_bad_input", tests, setup, teardown);
}
