/* Converter tests: every bridged type survives LCM -> DDS -> LCM byte for
 * byte (full content from probe_msgs.c, all array entries filled); every
 * named field of all 8 types lands in the field of the same name in each
 * direction (probe values are distinct random numbers, so a swap of two
 * fields, which a round trip cannot see, shows); counts
 * beyond capacity, wrong types and truncated bytes are refused in both
 * directions; booleans map to 0/1; the fixed-size types convert without a
 * single malloc (malloc is wrapped in this executable). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "bridge_types.h"
#include "convert.h"
#include "cp_err.h"
#include "probe_msgs.h"

void *__real_malloc(size_t n);
void *__wrap_malloc(size_t n);
static int count_mallocs;
static long mallocs;
void *__wrap_malloc(size_t n)
{
    if (count_mallocs)
        mallocs++;
    return __real_malloc(n);
}

#define SEED 0x5eedULL
static cpb_scratch_t scratch;
static cpb_dds_any_t sample;
static cpb_lcm_any_t msg;
static uint8_t jpeg[CP_MAX_JPEG_BYTES];
static uint8_t in[CPB_LCM_BUF_MAX], out[CPB_LCM_BUF_MAX];

static void round_trip(const cpb_type_t *t, int64_t seq, int32_t jpeg_bytes)
{
    probe_fill(t, SEED, seq, &msg, jpeg, jpeg_bytes);
    int n = probe_encode(t, &msg, in, (int)sizeof in);
    assert_true(n > 0);
    memset(&sample, 0xa5, sizeof sample);
    assert_int_equal(t->lcm_to_dds(in, n, &sample, &scratch), CP_OK);
    int m = t->dds_to_lcm(&sample, out, (int)sizeof out, &scratch);
    if (t->release)
        t->release(&sample, &scratch);
    assert_int_equal(m, n);
    assert_memory_equal(in, out, (size_t)n);
}

static void test_round_trip_every_type(void **state)
{
    (void)state;
    assert_int_equal(cpb_n_types, 8);
    for (size_t i = 0; i < cpb_n_types; i++)
        for (int64_t seq = 0; seq < 20; seq++)
            round_trip(&cpb_types[i], seq, (int32_t)(seq * 977 + 1));
    round_trip(cpb_type_find("camera_frame"), 3, CP_MAX_JPEG_BYTES);
    /* (A zero-length JPEG is not round-tripped here: lcm-gen's decoder then
     * memcpy()s from a NULL buffer, which UBSan flags inside lcm_coretypes.h.
     * The DDS -> LCM direction guards against it, see below.) */
}

static void test_fixed_types_do_not_allocate(void **state)
{
    (void)state;
    for (size_t i = 0; i < cpb_n_types; i++) {
        const cpb_type_t *t = &cpb_types[i];
        if (t->release)
            continue; /* the camera frame's JPEG is variable by design */
        probe_fill(t, SEED, 1, &msg, jpeg, 0);
        int n = probe_encode(t, &msg, in, (int)sizeof in);
        mallocs = 0;
        count_mallocs = 1;
        int rc1 = t->lcm_to_dds(in, n, &sample, &scratch);
        int rc2 = t->dds_to_lcm(&sample, out, (int)sizeof out, &scratch);
        count_mallocs = 0;
        assert_int_equal(rc1, CP_OK);
        assert_int_equal(rc2, n);
        assert_int_equal(mallocs, 0);
    }
}

static void test_fields_land_where_named(void **state)
{
    (void)state;
    const cpb_type_t *t = cpb_type_find("fused_objects");
    probe_fill(t, SEED, 5, &msg, jpeg, 0);
    msg.fused_objects.objects[2].in_ego_image = 1;
    msg.fused_objects.objects[3].in_ego_image = 0;
    int n = probe_encode(t, &msg, in, (int)sizeof in);
    assert_int_equal(t->lcm_to_dds(in, n, &sample, &scratch), CP_OK);
    const cpobu_msgs_msg_dds__FusedObjects_ *d = &sample.fused_objects;
    assert_int_equal(d->seq, 5);
    assert_int_equal(d->ego_id, msg.fused_objects.ego_id);
    assert_true(d->objects[7].world_y == msg.fused_objects.objects[7].world_y);
    assert_int_equal(d->objects[63].source_ids[7], msg.fused_objects.objects[63].source_ids[7]);
    assert_true(d->objects[2].in_ego_image);
    assert_false(d->objects[3].in_ego_image);

    cpobu_msgs_msg_dds__VehicleState_ vs;
    memset(&vs, 0, sizeof vs);
    vs.vehicle_id = 9;
    vs.role = 1;
    vs.speed_mps = 13.9;
    cp_vehicle_state_t l;
    assert_int_equal(cpb_vehicle_state_to_lcm(&vs, &l), CP_OK);
    assert_int_equal(l.vehicle_id, 9);
    assert_int_equal(l.role, 1);
    assert_true(l.speed_mps == 13.9);
}

/* Field by field, by name. SAME compares one field of the LCM struct l with
 * the DDS sample d; the caller sets the type name for messages. */
static const char *type_name;
static cpb_lcm_any_t back;
static long n_compared;
#define SAME(f)                                                                          \
    do {                                                                                 \
        n_compared++;                                                                    \
        if (!(l->f == d->f))                                                             \
            fail_msg("%s: field %s differs (%s)", type_name, #f, dir);                   \
    } while (0)
#define SAME_BOOL(f)                                                                     \
    do {                                                                                 \
        n_compared++;                                                                    \
        if ((l->f != 0) != (d->f != 0))                                                  \
            fail_msg("%s: field %s differs (%s)", type_name, #f, dir);                   \
    } while (0)
#define SAME_ARRAY(f)                                                                    \
    for (size_t i_ = 0; i_ < sizeof l->f / sizeof l->f[0]; i_++)                         \
        SAME(f[i_])

static void same_fused_objects(const cp_fused_objects_t *l, const cpobu_msgs_msg_dds__FusedObjects_ *d, const char *dir)
{
    SAME(utime); SAME(seq); SAME(ego_id); SAME(ego_frame_id); SAME(oldest_capture_utime);
    SAME(n_frames); SAME(n); SAME(output_utime); SAME(trigger_source_id); SAME(trigger_frame_id);
    SAME(n_inputs); SAME_ARRAY(input_ids); SAME_ARRAY(input_capture_utime);
    for (int i = 0; i < CP_FUSED_OBJECTS_T_MAX_INPUTS; i++)
        SAME_BOOL(input_stale[i]);
    for (int i = 0; i < CP_FUSED_OBJECTS_T_MAX_OBJECTS; i++) {
        SAME(objects[i].object_id); SAME(objects[i].x); SAME(objects[i].y);
        SAME(objects[i].world_x); SAME(objects[i].world_y); SAME(objects[i].confidence);
        SAME(objects[i].n_sources); SAME_ARRAY(objects[i].source_ids);
        SAME_BOOL(objects[i].in_ego_image); SAME_ARRAY(objects[i].box);
        SAME(objects[i].capture_utime); SAME(objects[i].age_ms); SAME(objects[i].vx); SAME(objects[i].vy);
    }
}

static void same_detections(const cp_detections_t *l, const cpobu_msgs_msg_dds__Detections_ *d, const char *dir)
{
    SAME(utime); SAME(seq); SAME(ego_id); SAME(source_id); SAME(frame_id); SAME(capture_utime);
    SAME(missing_fraction); SAME(pre_ms); SAME(forward_ms); SAME(post_ms); SAME(n);
    for (int i = 0; i < CP_DETECTIONS_T_MAX_DETECTIONS; i++) {
        SAME(dets[i].x); SAME(dets[i].y); SAME(dets[i].w); SAME(dets[i].h);
        SAME(dets[i].score); SAME(dets[i].class_id);
    }
}

static void same_ego_cycle(const cp_ego_cycle_t *l, const cpobu_msgs_msg_dds__EgoCycle_ *d, const char *dir)
{
    SAME(utime); SAME(seq); SAME(ego_id); SAME(request_id); SAME(deadline_us); SAME(collect_us);
    SAME(estimate_us); SAME(solve_us); SAME(grant_us); SAME(total_us); SAME_BOOL(needed_help);
    SAME_BOOL(deadline_hit); SAME_BOOL(missed); SAME(misses); SAME(slips); SAME(max_total_us);
    SAME(evaluations); SAME(F1); SAME(F2); SAME(n_candidates); SAME_ARRAY(candidate_ids);
    SAME_ARRAY(per_est); SAME(n_selected); SAME_ARRAY(selected_ids); SAME_ARRAY(slots);
}

static void same_link_stats(const cp_link_stats_t *l, const cpobu_msgs_msg_dds__LinkStats_ *d, const char *dir)
{
    SAME(utime); SAME(seq); SAME(period_s); SAME(cbr); SAME(n_background); SAME(rx_malformed);
    SAME(rx_unknown_sender); SAME(late_p50_us); SAME(late_p99_us); SAME(late_max_us); SAME(n_links);
    for (int i = 0; i < CP_LINK_STATS_T_MAX_LINKS; i++) {
        SAME(links[i].tx_id); SAME(links[i].rx_id); SAME(links[i].distance_m); SAME(links[i].sent);
        SAME(links[i].delivered); SAME(links[i].lost_hd); SAME(links[i].lost_sen);
        SAME(links[i].lost_pro); SAME(links[i].lost_col);
    }
}

static void same_grant(const cp_grant_t *l, const cpobu_msgs_msg_dds__Grant_ *d, const char *dir)
{
    SAME(utime); SAME(seq); SAME(ego_id); SAME(request_id); SAME(n_helpers); SAME_ARRAY(helper_ids);
    SAME_ARRAY(slots); SAME(slot_bits); SAME(period_ms); SAME(valid_from_utime); SAME(valid_until_utime);
}

static void same_vehicle_state(const cp_vehicle_state_t *l, const cpobu_msgs_msg_dds__VehicleState_ *d,
                               const char *dir)
{
    SAME(utime); SAME(seq); SAME(vehicle_id); SAME(role); SAME(sim_time_s); SAME(x); SAME(y);
    SAME(heading_rad); SAME(speed_mps); SAME(lane); SAME(length_m); SAME(width_m);
}

static void same_camera_frame(const cp_camera_frame_t *l, const cpobu_msgs_msg_dds__CameraFrame_ *d,
                              const char *dir)
{
    SAME(utime); SAME(seq); SAME(vehicle_id); SAME(frame_id); SAME(capture_utime); SAME(sim_time_s);
    SAME(speed_mps); SAME(camera.width); SAME(camera.height); SAME(camera.fx); SAME(camera.fy);
    SAME(camera.cx); SAME(camera.cy); SAME_ARRAY(camera.position); SAME_ARRAY(camera.rotation);
    SAME(camera.exposure_s); SAME(camera.pixel_m); SAME(jpeg_size);
    n_compared++;
    if (d->jpeg._length != (uint32_t)l->jpeg_size || memcmp(d->jpeg._buffer, l->jpeg, (size_t)l->jpeg_size) != 0)
        fail_msg("camera_frame: jpeg bytes differ (%s)", dir);
}

static void same_bridge_status(const cp_bridge_status_t *l, const cpobu_msgs_msg_dds__BridgeStatus_ *d,
                               const char *dir)
{
    SAME(utime); SAME(seq); SAME(n_routes); SAME(lcm_to_dds); SAME(dds_to_lcm); SAME(dropped);
    SAME(conversion_errors); SAME(deadline_missed); SAME(loops_suppressed);
}

/* One type both ways: LCM (probe content) -> DDS, named fields equal; then
 * that DDS sample -> a fresh LCM struct, named fields equal again. */
#define BOTH_WAYS(NAME)                                                                  \
    do {                                                                                 \
        type_name = #NAME;                                                               \
        probe_fill(cpb_type_find(#NAME), SEED, 9, &msg, jpeg, 333);                      \
        memset(&sample, 0xa5, sizeof sample);                                            \
        assert_int_equal(cpb_##NAME##_to_dds(&msg.NAME, &sample.NAME), CP_OK);           \
        same_##NAME(&msg.NAME, &sample.NAME, "to DDS");                                  \
        memset(&back, 0x5a, sizeof back);                                                \
        assert_int_equal(cpb_##NAME##_to_lcm(&sample.NAME, &back.NAME), CP_OK);          \
        same_##NAME(&back.NAME, &sample.NAME, "to LCM");                                 \
    } while (0)

static void test_named_fields_every_type(void **state)
{
    (void)state;
    n_compared = 0;
    BOTH_WAYS(fused_objects);
    BOTH_WAYS(detections);
    BOTH_WAYS(ego_cycle);
    BOTH_WAYS(link_stats);
    BOTH_WAYS(grant);
    BOTH_WAYS(vehicle_state);
    BOTH_WAYS(camera_frame);
    BOTH_WAYS(bridge_status);
    /* the probe content has distinct values where a swap could hide */
    const cp_detections_t *dl = &msg.detections;
    probe_fill(cpb_type_find("detections"), SEED, 9, &msg, jpeg, 0);
    assert_true(dl->dets[0].x != dl->dets[0].y && dl->dets[0].w != dl->dets[0].h);
    printf("%ld named fields compared over 8 types, both directions\n", n_compared);
}

static void test_counts_beyond_capacity_refused(void **state)
{
    (void)state;
    cp_fused_objects_t f;
    memset(&f, 0, sizeof f);
    cpobu_msgs_msg_dds__FusedObjects_ df;
    memset(&df, 0, sizeof df);
    f.n = 65;
    assert_int_equal(cpb_fused_objects_to_dds(&f, &df), CP_ERR_RANGE);
    f.n = -1;
    assert_int_equal(cpb_fused_objects_to_dds(&f, &df), CP_ERR_RANGE);
    f.n = 1;
    f.objects[0].n_sources = 9;
    assert_int_equal(cpb_fused_objects_to_dds(&f, &df), CP_ERR_RANGE);
    f.objects[0].n_sources = 8;
    assert_int_equal(cpb_fused_objects_to_dds(&f, &df), CP_OK);
    f.n_inputs = 18;
    assert_int_equal(cpb_fused_objects_to_dds(&f, &df), CP_ERR_RANGE);
    f.n_inputs = 17;
    assert_int_equal(cpb_fused_objects_to_dds(&f, &df), CP_OK);
    df.n = 64;
    df.objects[10].n_sources = -2;
    assert_int_equal(cpb_fused_objects_to_lcm(&df, &f), CP_ERR_RANGE);
    df.objects[10].n_sources = 0;
    df.n_inputs = -1;
    assert_int_equal(cpb_fused_objects_to_lcm(&df, &f), CP_ERR_RANGE);

    cp_detections_t d;
    memset(&d, 0, sizeof d);
    cpobu_msgs_msg_dds__Detections_ dd;
    d.n = 64;
    assert_int_equal(cpb_detections_to_dds(&d, &dd), CP_OK);
    dd.n = 65;
    assert_int_equal(cpb_detections_to_lcm(&dd, &d), CP_ERR_RANGE);

    cp_ego_cycle_t e;
    memset(&e, 0, sizeof e);
    cpobu_msgs_msg_dds__EgoCycle_ de;
    e.n_selected = 17;
    assert_int_equal(cpb_ego_cycle_to_dds(&e, &de), CP_ERR_RANGE);
    e.n_selected = 16;
    e.n_candidates = 65;
    assert_int_equal(cpb_ego_cycle_to_dds(&e, &de), CP_ERR_RANGE);

    cp_link_stats_t ls;
    memset(&ls, 0, sizeof ls);
    cpobu_msgs_msg_dds__LinkStats_ dls;
    ls.n_links = 129;
    assert_int_equal(cpb_link_stats_to_dds(&ls, &dls), CP_ERR_RANGE);

    cp_grant_t g;
    memset(&g, 0, sizeof g);
    cpobu_msgs_msg_dds__Grant_ dg;
    memset(&dg, 0, sizeof dg);
    dg.n_helpers = 17;
    assert_int_equal(cpb_grant_to_lcm(&dg, &g), CP_ERR_RANGE);

    /* A camera frame whose size field disagrees with its sequence. */
    cpobu_msgs_msg_dds__CameraFrame_ dc;
    memset(&dc, 0, sizeof dc);
    cp_camera_frame_t c;
    dc.jpeg_size = 10;
    dc.jpeg._length = 9;
    dc.jpeg._buffer = jpeg;
    assert_int_equal(cpb_camera_frame_to_lcm(&dc, &c), CP_ERR_RANGE);
    dc.jpeg._length = 10;
    assert_int_equal(cpb_camera_frame_to_lcm(&dc, &c), CP_OK);
    assert_ptr_equal(c.jpeg, jpeg);
    /* An empty sequence (NULL buffer) still encodes: no memcpy from NULL. */
    dc.jpeg_size = 0;
    dc.jpeg._length = 0;
    dc.jpeg._buffer = NULL;
    assert_int_equal(cpb_camera_frame_to_lcm(&dc, &c), CP_OK);
    assert_non_null(c.jpeg);
    assert_true(cp_camera_frame_t_encode(out, 0, (int)sizeof out, &c) > 0);
    dc.jpeg_size = CP_MAX_JPEG_BYTES + 1;
    dc.jpeg._length = CP_MAX_JPEG_BYTES + 1;
    assert_int_equal(cpb_camera_frame_to_lcm(&dc, &c), CP_ERR_RANGE);
}

static void test_wrong_or_truncated_bytes_refused(void **state)
{
    (void)state;
    const cpb_type_t *fused = cpb_type_find("fused_objects");
    const cpb_type_t *dets = cpb_type_find("detections");
    const cpb_type_t *cam = cpb_type_find("camera_frame");
    probe_fill(fused, SEED, 1, &msg, jpeg, 0);
    int n = probe_encode(fused, &msg, in, (int)sizeof in);
    assert_int_equal(dets->lcm_to_dds(in, n, &sample, &scratch), CP_ERR_DECODE);
    assert_int_equal(fused->lcm_to_dds(in, n - 1, &sample, &scratch), CP_ERR_DECODE);
    assert_int_equal(fused->lcm_to_dds(in, 3, &sample, &scratch), CP_ERR_DECODE);
    /* Count field corrupted on the wire: decodes, then the range check refuses. */
    probe_fill(dets, SEED, 2, &msg, jpeg, 0);
    msg.detections.n = 300;
    n = probe_encode(dets, &msg, in, (int)sizeof in);
    assert_int_equal(dets->lcm_to_dds(in, n, &sample, &scratch), CP_ERR_RANGE);
    /* A camera frame with a lying length field must not crash or allocate garbage. */
    probe_fill(cam, SEED, 3, &msg, jpeg, 100);
    n = probe_encode(cam, &msg, in, (int)sizeof in);
    int len_off = n - 100 - 4;
    in[len_off] = 0x7f;
    assert_int_equal(cam->lcm_to_dds(in, n, &sample, &scratch), CP_ERR_DECODE);
    in[len_off] = 0x80; /* negative */
    assert_int_equal(cam->lcm_to_dds(in, n, &sample, &scratch), CP_ERR_DECODE);
    /* Too small an output buffer. */
    probe_fill(fused, SEED, 4, &msg, jpeg, 0);
    n = probe_encode(fused, &msg, in, (int)sizeof in);
    assert_int_equal(fused->lcm_to_dds(in, n, &sample, &scratch), CP_OK);
    assert_int_equal(fused->dds_to_lcm(&sample, out, n - 1, &scratch), CP_ERR_FULL);
}

static void test_type_table(void **state)
{
    (void)state;
    assert_null(cpb_type_find("nope"));
    for (size_t i = 0; i < cpb_n_types; i++) {
        assert_ptr_equal(cpb_type_find(cpb_types[i].name), &cpb_types[i]);
        assert_non_null(cpb_types[i].desc);
        assert_true(strncmp(cpb_types[i].desc->m_typename, "cpobu_msgs::msg::dds_::", 23) == 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_every_type),
        cmocka_unit_test(test_fixed_types_do_not_allocate),
        cmocka_unit_test(test_fields_land_where_named),
        cmocka_unit_test(test_named_fields_every_type),
        cmocka_unit_test(test_counts_beyond_capacity_refused),
        cmocka_unit_test(test_wrong_or_truncated_bytes_refused),
        cmocka_unit_test(test_type_table),
    };
    return cmocka_run_group_tests_name("dds_convert", tests, NULL, NULL);
}
