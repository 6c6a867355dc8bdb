/* The object list message (lcmtypes/cp_object_list.h) and the CPM
 * generation rules (obu/core/cpm_rules.h, docs/object_lists.md), on fake
 * time: the rules on their own, the message's air size, the field checks,
 * re-referencing, and damaged encodings through the decoder and the checks.
 *
 * Expected values are worked out here from the rules' text (times in ms),
 * not read back from the code. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "cp_limits.h"
#include "cp_object_list.h"
#include "cp_rng.h"
#include "cp_sec.h"
#include "cp_time.h"
#include "cpm_rules.h"

#define MS CP_NS_PER_MS
#define WALL_US 1700000000000000LL

/* A perception list of vehicle id as its cp-detect publishes it: referenced
 * to the camera 1 m ahead of the vehicle at (x, y), heading 0; n persons
 * with ids first_id.., at (10 + 2k, 1 - k) m from the camera. */
static void fill_perception(cp_object_list_t *l, int32_t id, double x, double y, int n, int first_id)
{
    memset(l, 0, sizeof *l);
    l->utime = WALL_US;
    l->src_id = id;
    l->dst_id = -1;
    l->grant_seq = -1;
    l->frame_id = WALL_US / 100000;
    l->reference_utime = WALL_US;
    l->ref_x = x + 1.0;
    l->ref_y = y;
    l->sensor_z = 1.5f;
    l->sensor_pitch_rad = 0.05f;
    l->hfov_rad = 1.047f;
    l->range_m = 80.0f;
    l->image_w = 640;
    l->image_h = 480;
    l->n = (int16_t)n;
    for (int k = 0; k < n; k++) {
        cp_list_object_t *o = &l->objects[k];
        o->object_id = (int16_t)(first_id + k);
        o->class_id = 0;
        o->score = 0.8f;
        o->x_m = (float)(10 + 2 * k);
        o->y_m = (float)(1 - k);
        o->sigma_m = 0.5f;
        o->box[0] = (int16_t)(100 + 40 * k);
        o->box[1] = 200;
        o->box[2] = 30;
        o->box[3] = 80;
    }
}

/* ---- the generation rules ---------------------------------------------------- */

static void persons(cp_object_list_t *l, int n, const int16_t *ids)
{
    memset(l, 0, sizeof *l);
    l->n = (int16_t)n;
    for (int k = 0; k < n; k++)
        l->objects[k].object_id = ids[k];
}

static int decide_and_send(cpm_rules_t *r, const cp_object_list_t *l, int64_t t_ms, uint8_t *inc)
{
    int n = cpm_rules_decide(r, l, t_ms * MS, inc);
    if (n >= 0)
        cpm_rules_sent(r, l, inc, t_ms * MS);
    return n;
}

static void test_rules_type_a(void **state)
{
    (void)state;
    static cpm_rules_t r;
    cpm_rules_init(&r);
    cp_object_list_t l;
    uint8_t inc[CP_MAX_LIST_OBJECTS];
    const int16_t two[] = {7, 9}, three[] = {7, 9, 11};
    persons(&l, 2, two);
    /* t = 0: both new, both in */
    assert_int_equal(decide_and_send(&r, &l, 10000, inc), 2);
    assert_true(inc[0] && inc[1]);
    /* 100 ms later, the same two: none due, and a list went out < 1 s ago */
    assert_int_equal(cpm_rules_decide(&r, &l, 10100 * MS, inc), -1);
    /* a new pedestrian 50 ms after a list: the 100 ms floor holds it back */
    persons(&l, 3, three);
    assert_int_equal(cpm_rules_decide(&r, &l, 10050 * MS, inc), -1);
    /* at 200 ms it goes, and brings the other two along */
    assert_int_equal(decide_and_send(&r, &l, 10200, inc), 3);
    assert_true(inc[0] && inc[1] && inc[2]);
    /* 499 ms after their last inclusion none is due; at 500 ms all are */
    assert_int_equal(cpm_rules_decide(&r, &l, 10699 * MS, inc), -1);
    assert_int_equal(decide_and_send(&r, &l, 10700, inc), 3);
    /* nobody perceived: the sensor-only list 1 s after the last list, not before */
    assert_int_equal(cpm_rules_decide(&r, NULL, 11699 * MS, inc), -1);
    assert_int_equal(decide_and_send(&r, NULL, 11700, inc), 0);
    assert_int_equal(cpm_rules_decide(&r, NULL, 12600 * MS, inc), -1);
    /* one of the three left: ids 7 and 9 were last included 1.5 s ago */
    persons(&l, 2, two);
    assert_int_equal(cpm_rules_decide(&r, &l, 12800 * MS, inc), 2);
    /* a reset forgets everything: the same objects are new again */
    decide_and_send(&r, &l, 12800, inc);
    assert_int_equal(cpm_rules_decide(&r, &l, 12900 * MS, inc), -1);
    cpm_rules_reset(&r);
    assert_int_equal(cpm_rules_decide(&r, &l, 12900 * MS, inc), 2);
}

/* One due pedestrian brings every pedestrian, never an object of another
 * class that is not due itself; that one is due when new or after 1 s. */
static void test_rules_type_b_alone(void **state)
{
    (void)state;
    static cpm_rules_t r;
    cpm_rules_init(&r);
    cp_object_list_t l;
    uint8_t inc[CP_MAX_LIST_OBJECTS];
    const int16_t ids[] = {1, 2, 3};
    persons(&l, 3, ids);
    l.objects[2].class_id = 2;   /* a car */
    assert_int_equal(decide_and_send(&r, &l, 0, inc), 3);
    /* 500 ms: the persons are due, the car (500 ms < 1 s) is not */
    assert_int_equal(decide_and_send(&r, &l, 500, inc), 2);
    assert_true(inc[0] && inc[1] && !inc[2]);
    /* 1000 ms: the persons are due again, and the car (1 s) */
    assert_int_equal(decide_and_send(&r, &l, 1000, inc), 3);
    /* a new person alone in a list with the car: both persons... only the new one is a person here */
    const int16_t mix[] = {3, 4};
    persons(&l, 2, mix);
    l.objects[0].class_id = 2;
    assert_int_equal(decide_and_send(&r, &l, 1100, inc), 1);
    assert_true(!inc[0] && inc[1]);
}

/* The table of ids remembered as sent is bounded: beyond it the id
 * included longest ago is forgotten (and is new again). */
static void test_rules_memory_bounded(void **state)
{
    (void)state;
    static cpm_rules_t r;
    cpm_rules_init(&r);
    cp_object_list_t l;
    uint8_t inc[CP_MAX_LIST_OBJECTS];
    int16_t ids[CP_MAX_LIST_OBJECTS];
    for (int round = 0; round < 3; round++) {
        for (int k = 0; k < CP_MAX_LIST_OBJECTS; k++)
            ids[k] = (int16_t)(round * 100 + k);
        persons(&l, CP_MAX_LIST_OBJECTS, ids);
        assert_int_equal(decide_and_send(&r, &l, 1000 * round, inc), CP_MAX_LIST_OBJECTS);
    }
    assert_int_equal(r.n_sent, CPM_MAX_TRACKED);
    assert_int_equal(r.evicted, CP_MAX_LIST_OBJECTS);
    /* round 0's ids are forgotten: new again 100 ms later; round 2's are not */
    for (int k = 0; k < CP_MAX_LIST_OBJECTS; k++)
        ids[k] = (int16_t)(200 + k);
    persons(&l, CP_MAX_LIST_OBJECTS, ids);
    assert_int_equal(cpm_rules_decide(&r, &l, 2100 * MS, inc), -1);
    ids[0] = 0;
    persons(&l, CP_MAX_LIST_OBJECTS, ids);
    assert_int_equal(cpm_rules_decide(&r, &l, 2100 * MS, inc), CP_MAX_LIST_OBJECTS);
}

/* ---- the message ------------------------------------------------------------ */

/* 8 fingerprint + 8 utime + 8 seq + 4 src + 4 dst + 8 grant_seq + 8 frame
 * + 8 reference time + 2 x 8 reference + 9 x 4 floats + 3 x 2 int16 = 114;
 * an object: 2 id + 1 class + 1 bool + 4 score + 2 age + 2 delta + 5 x 4
 * floats + 4 x 2 box = 40. */
static void test_air_bytes(void **state)
{
    (void)state;
    assert_int_equal(objl_air_bytes(0), 114);
    assert_int_equal(objl_air_bytes(5), 314);
    assert_int_equal(objl_air_bytes(CP_MAX_LIST_OBJECTS), 114 + 40 * CP_MAX_LIST_OBJECTS);
    assert_int_equal(objl_air_bytes(CP_MAX_LIST_OBJECTS + 5), objl_air_bytes(CP_MAX_LIST_OBJECTS));
    /* the whole encoding of a full list with the longest trailer fits one packet */
    static cp_object_list_t l;
    memset(&l, 0, sizeof l);
    assert_int_equal(cp_object_list_t_encoded_size(&l), objl_air_bytes(CP_MAX_LIST_OBJECTS));
    assert_true(cp_object_list_t_encoded_size(&l) + sec_trailer_bytes(1) <= CP_OTA_MAX_BYTES);
}

/* The air encoding carries the n valid objects only, and refuses any
 * length that does not match the count it holds. */
static void test_air_codec(void **state)
{
    (void)state;
    static cp_object_list_t l, d;
    static uint8_t buf[CP_OTA_MAX_BYTES];
    for (int n = 0; n <= CP_MAX_LIST_OBJECTS; n += 6) {
        fill_perception(&l, 4, 30.0, 0.0, n, 1);
        const int len = objl_encode_air(&l, buf, (int)sizeof buf);
        assert_int_equal(len, 114 + 40 * n);
        memset(&d, 0x5a, sizeof d);
        assert_int_equal(objl_decode_air(buf, len, &d), len);
        assert_int_equal(d.n, n);
        assert_int_equal(d.src_id, 4);
        assert_true(d.ref_x == l.ref_x && d.reference_utime == l.reference_utime);
        for (int k = 0; k < n; k++)
            assert_memory_equal(&d.objects[k], &l.objects[k], sizeof l.objects[k]);
        for (int k = n; k < CP_MAX_LIST_OBJECTS; k++)   /* padding comes back zero */
            assert_int_equal(d.objects[k].object_id, 0);
        assert_int_equal(objl_check(&d), OBJL_OK);
        /* one byte short, one byte long */
        assert_int_equal(objl_decode_air(buf, len - 1, &d), -1);
        buf[len] = 0;
        assert_int_equal(objl_decode_air(buf, len + 1, &d), -1);
    }
    fill_perception(&l, 4, 30.0, 0.0, 3, 1);
    const int len = objl_encode_air(&l, buf, (int)sizeof buf);
    /* the count says 4 but 3 objects came: refused, not read past the end */
    const int n_off = len - 3 * 40 - 2;   /* n is the int16 just before the objects */
    assert_int_equal(buf[n_off + 1], 3);
    buf[n_off + 1] = 4;
    assert_int_equal(objl_decode_air(buf, len, &d), -1);
    buf[n_off + 1] = 3;
    assert_int_equal(objl_decode_air(buf, len, &d), len);
    buf[0] ^= 0x01;   /* the fingerprint */
    assert_int_equal(objl_decode_air(buf, len, &d), -1);
    buf[0] ^= 0x01;
    assert_int_equal(objl_decode_air(buf, 2000, &d), -1);
    assert_int_equal(objl_decode_air(buf, 0, &d), -1);
    /* encoding refuses a bad count and a short buffer */
    assert_int_equal(objl_encode_air(&l, buf, len - 1), -1);
    l.n = -1;
    assert_int_equal(objl_encode_air(&l, buf, (int)sizeof buf), -1);
    l.n = CP_MAX_LIST_OBJECTS + 1;
    assert_int_equal(objl_encode_air(&l, buf, (int)sizeof buf), -1);
}

static void valid_list(cp_object_list_t *l)
{
    fill_perception(l, 1, 30.0, 0.0, 3, 1);
    l->speed_mps = 14.0f;
}

static void test_check_fields(void **state)
{
    (void)state;
    cp_object_list_t l;
    valid_list(&l);
    assert_int_equal(objl_check(&l), OBJL_OK);
#define EXPECT(mut, reason)                                                                                           \
    do {                                                                                                              \
        valid_list(&l);                                                                                               \
        mut;                                                                                                          \
        assert_int_equal(objl_check(&l), reason);                                                                     \
    } while (0)
    EXPECT(l.n = -1, OBJL_COUNT);
    EXPECT(l.n = CP_MAX_LIST_OBJECTS + 1, OBJL_COUNT);
    EXPECT(l.ref_x = NAN, OBJL_NOT_FINITE);
    EXPECT(l.range_m = INFINITY, OBJL_NOT_FINITE);
    EXPECT(l.objects[2].y_m = NAN, OBJL_NOT_FINITE);
    EXPECT(l.ref_y = 2e6, OBJL_REFERENCE);
    EXPECT(l.speed_mps = 71.0f, OBJL_REFERENCE);
    EXPECT(l.reference_utime = 0, OBJL_REFERENCE);
    EXPECT(l.sensor_z = -0.5f, OBJL_SENSOR);
    EXPECT(l.sensor_dx = 11.0f, OBJL_SENSOR);
    EXPECT(l.hfov_rad = 0.0f, OBJL_SENSOR);
    EXPECT(l.range_m = 501.0f, OBJL_SENSOR);
    EXPECT(l.objects[1].x_m = 90.5f, OBJL_OBJECT);   /* beyond 80 m + 10 m of sensor offset */
    EXPECT(l.objects[1].sigma_m = 0.0f, OBJL_OBJECT);
    EXPECT(l.objects[1].score = 1.01f, OBJL_OBJECT);
    EXPECT((l.objects[0].vx_mps = 12.0f, l.objects[0].vy_mps = 9.1f), OBJL_OBJECT);   /* 15.06 m/s */
    EXPECT(l.objects[0].meas_delta_ms = 1, OBJL_OBJECT);
    EXPECT(l.objects[0].age_ms = -1, OBJL_OBJECT);
    EXPECT(l.objects[2].box[3] = -4, OBJL_OBJECT);
    /* at the edges: accepted */
    EXPECT((l.objects[1].x_m = 89.9f, l.objects[0].vx_mps = 12.0f, l.objects[0].vy_mps = 8.9f), OBJL_OK);
    /* an object beyond n is padding, never judged */
    EXPECT((l.n = 2, l.objects[2].x_m = NAN), OBJL_OK);
#undef EXPECT
}

/* Re-referencing moves the reference, never the objects: world positions
 * stay, and the offsets are the world offsets turned into the new heading. */
static void test_rereference(void **state)
{
    (void)state;
    cp_object_list_t l;
    valid_list(&l);
    l.heading_rad = 0.3f;
    l.objects[0].vx_mps = 1.0f;
    l.objects[0].has_velocity = 1;
    double wx[3], wy[3];
    for (int k = 0; k < 3; k++)
        objl_world(&l, k, &wx[k], &wy[k]);
    /* by hand: object 0 at (10, 1) from (31, 0) turned by 0.3 rad */
    assert_true(fabs(wx[0] - (31.0 + 10 * cos(0.3) - sin(0.3))) < 1e-5);
    assert_true(fabs(wy[0] - (10 * sin(0.3) + cos(0.3))) < 1e-5);
    objl_rereference(&l, 29.0, -1.0, -0.2);
    for (int k = 0; k < 3; k++) {
        double x, y;
        objl_world(&l, k, &x, &y);
        assert_true(fabs(x - wx[k]) < 1e-4 && fabs(y - wy[k]) < 1e-4);
    }
    /* the sensor moved with the reference: 31 - 29 = 2 m ahead, 1 m left in the world */
    assert_true(fabs((double)l.sensor_dx - (2 * cos(-0.2) + 1 * sin(-0.2))) < 1e-5);
    assert_true(fabs((double)l.sensor_dy - (-2 * sin(-0.2) + 1 * cos(-0.2))) < 1e-5);
    assert_true(fabs((double)l.sensor_yaw_rad - 0.5) < 1e-6);
    /* a velocity of 1 m/s along heading 0.3 is 1 m/s along 0.5 in the new frame */
    assert_true(fabs((double)l.objects[0].vx_mps - cos(0.5)) < 1e-6);
    assert_true(fabs((double)l.objects[0].vy_mps - sin(0.5)) < 1e-6);
}

static void test_fuzz_decode_check(void **state)
{
    (void)state;
    static cp_rng_t rng;
    cp_rng_seed(&rng, 1616);
    static uint8_t buf[CP_OTA_MAX_BYTES];
    static cp_object_list_t l, d;
    int64_t refused_decode = 0, refused_check = 0, ok = 0;
    const int N = 200000;
    for (int i = 0; i < N; i++) {
        valid_list(&l);
        const int air = i % 2;   /* half through the air codec, half the generated one */
        /* the generated encoder also sends a count one too high (refused by the checks) */
        l.n = (int16_t)cp_rng_range(&rng, 0, air ? CP_MAX_LIST_OBJECTS : CP_MAX_LIST_OBJECTS + 1);
        int len = air ? objl_encode_air(&l, buf, (int)sizeof buf) : cp_object_list_t_encode(buf, 0, (int)sizeof buf, &l);
        assert_true(len > 0);
        int flips = (int)cp_rng_range(&rng, 0, 6);
        for (int f = 0; f < flips; f++)
            buf[cp_rng_range(&rng, i % 10 == 0 ? 0 : 8, len)] = (uint8_t)cp_rng_u64(&rng);
        int cut = i % 4 == 0 ? (int)cp_rng_range(&rng, 0, len) : len;
        int rc = air ? objl_decode_air(buf, cut, &d) : cp_object_list_t_decode(buf, 0, cut, &d);
        if (rc < 0) {
            refused_decode++;
            continue;
        }
        assert_int_equal(rc, cut);
        if (objl_check(&d) != OBJL_OK) {
            refused_check++;
            continue;
        }
        ok++;
        assert_true(d.n >= 0 && d.n <= CP_MAX_LIST_OBJECTS);
        for (int k = 0; k < d.n; k++)
            assert_true(isfinite(d.objects[k].x_m) && isfinite(d.objects[k].y_m) && d.objects[k].sigma_m > 0.0f);
    }
    assert_int_equal(refused_decode + refused_check + ok, N);
    assert_true(refused_decode >= N / 4 && refused_check > N / 20 && ok > N / 20);
    printf("fuzz: %d damaged lists: %lld refused by the decoder, %lld by the checks, %lld passed\n", N,
           (long long)refused_decode, (long long)refused_check, (long long)ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rules_type_a),
        cmocka_unit_test(test_rules_type_b_alone),
        cmocka_unit_test(test_rules_memory_bounded),
        cmocka_unit_test(test_air_bytes),
        cmocka_unit_test(test_air_codec),
        cmocka_unit_test(test_check_fields),
        cmocka_unit_test(test_rereference),
        cmocka_unit_test(test_fuzz_decode_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
