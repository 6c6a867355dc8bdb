/* The JSON instance reader and result writer (docs/selection.md sections 2
 * and 10): the spec's example parses to the values it shows, missing optional
 * fields take the defaults, and the writer reports a short buffer. Bad input
 * is covered end to end by cp_select_cli.sh. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "instance_json.h"

static sel_instance_t inst;

static const char example[] =
    "{\"M\": 3, \"visibility_m\": 55.0, \"decay_per_m\": 0.03, \"coverage\": \"sum\", \"channel_aware\": true,\n"
    " \"max_delay_ms\": 80.0,\n"
    " \"camera\": {\"exposure_s\": 0.02, \"focal_m\": 0.005, \"pixel_m\": 4.0e-6, \"depth_m\": 25.0},\n"
    " \"weights\": {\"coverage\": 1.5, \"blur\": 0.4, \"throughput\": 0.9, \"energy\": 0.1},\n"
    " \"blur_ref_speed_mps\": 25.0, \"ego\": {\"lane\": 1, \"speed_mps\": 12.0},\n"
    " \"vehicles\": [\n"
    "  {\"id\": 7, \"x\": 35.2, \"y\": 0.5, \"lane\": 0, \"speed_mps\": 12.3, \"beta\": 0.10, \"mean_delay_ms\": 20.0,\n"
    "   \"tx_power_dbm\": 20.0, \"demand_bits\": 70000, \"candidate\": false, \"visibility_m\": 30},\n"
    "  {\"id\": 9, \"x\": -4}\n"
    " ],\n"
    " \"rb\": {\"slots\": 300, \"slot_bits\": 1000, \"slot_s\": 0.0005, \"period_s\": 0.05}}\n";

static void test_example(void **state)
{
    (void)state;
    char err[160] = "";
    assert_int_equal(sel_instance_from_json(example, &inst, err, sizeof err), 0);
    assert_string_equal(err, "");
    assert_int_equal(inst.M, 3);
    assert_true(inst.visibility_m == 55.0 && inst.decay_per_m == 0.03);
    assert_int_equal(inst.coverage, SEL_COVERAGE_SUM);
    assert_true(inst.channel_aware);
    assert_true(inst.max_delay_ms == 80.0);
    assert_true(inst.camera.exposure_s == 0.02 && inst.camera.depth_m == 25.0);
    assert_true(inst.weights.coverage == 1.5 && inst.weights.energy == 0.1);
    assert_true(inst.blur_ref_speed_mps == 25.0);
    assert_int_equal(inst.ego_lane, 1);
    assert_true(inst.ego_speed_mps == 12.0);
    assert_int_equal(inst.n_vehicles, 2);
    const sel_vehicle_t *v = &inst.vehicles[0];
    assert_int_equal(v->id, 7);
    assert_true(v->x == 35.2 && v->y == 0.5 && v->speed_mps == 12.3 && v->beta == 0.10);
    assert_true(v->tx_power_dbm == 20.0 && v->demand_bits == 70000 && v->mean_delay_ms == 20.0);
    assert_false(v->candidate);
    assert_true(v->has_visibility && v->visibility_m == 30);
    v = &inst.vehicles[1];                        /* per-vehicle defaults */
    assert_int_equal(v->id, 9);
    assert_true(v->x == -4 && v->beta == 0 && v->tx_power_dbm == 23.0 && v->demand_bits == 80000);
    assert_true(v->candidate);
    assert_false(v->has_visibility);
    assert_int_equal(inst.rb.slots, 300);
    assert_true(inst.rb.slot_bits == 1000 && inst.rb.slot_s == 0.0005 && inst.rb.period_s == 0.05);
}

static void test_defaults(void **state)
{
    (void)state;
    char err[160];
    assert_int_equal(sel_instance_from_json("{\"M\": 2, \"vehicles\": []}", &inst, err, sizeof err), 0);
    sel_instance_t d;
    sel_instance_defaults(&d);
    d.M = 2;
    assert_memory_equal(&d, &inst, sizeof d);
}

static void test_errors(void **state)
{
    (void)state;
    char err[160];
    assert_int_equal(sel_instance_from_json("{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 2, \"lane\": 0.5}]}", &inst,
                                            err, sizeof err),
                     CP_ERR_PARSE);
    assert_string_equal(err, "vehicles[0].lane: expected an integer");
    assert_int_equal(sel_instance_from_json("{\"M\": 2, \"vehicles\": [{\"id\": 1, \"x\": 2, \"beta\": 1.5}]}", &inst,
                                            err, sizeof err),
                     CP_ERR_RANGE);
    assert_string_equal(err, "vehicles[0].beta: 1.5 outside [0, 1)");
    assert_int_equal(sel_instance_from_json("", &inst, err, sizeof err), CP_ERR_PARSE);
    assert_int_equal(sel_instance_load("/nonexistent/x.json", &inst, err, sizeof err), CP_ERR_IO);
}

static void test_result_json(void **state)
{
    (void)state;
    sel_result_t r;
    memset(&r, 0, sizeof r);
    r.n_selected = 2;
    r.selected[0] = 3;
    r.selected[1] = 7;
    r.slots[0] = 52;
    r.slots[1] = 60;
    r.F1 = 0.5;
    r.F = 1.25;
    r.elapsed_ns = 83000;
    sel_params_t p;
    sel_params_defaults(&p);
    char buf[1024];
    const int n = sel_result_to_json(&r, &p, 2000, buf, sizeof buf);
    assert_true(n > 0 && (size_t)n == strlen(buf));
    assert_non_null(strstr(buf, "\"algo\": \"ga\""));
    assert_non_null(strstr(buf, "\"selected\": [3, 7]"));
    assert_non_null(strstr(buf, "\"grants\": [{\"id\": 3, \"slots\": 52}, {\"id\": 7, \"slots\": 60}]"));
    assert_non_null(strstr(buf, "\"F\": 1.25"));
    assert_non_null(strstr(buf, "\"elapsed_us\": 83.000"));
    assert_non_null(strstr(buf, "\"deadline_us\": 2000, \"deadline_hit\": false"));
    assert_non_null(strstr(buf, "\"seed\": 1}"));
    assert_int_equal(sel_result_to_json(&r, &p, -1, buf, 40), CP_ERR_FULL);
}

/* The need mode's keys land in their fields; arrays fill their counts. */
static void test_need_keys(void **state)
{
    (void)state;
    static const char need[] =
        "{\"M\": 2, \"objective\": \"need\", \"visibility_m\": 30,\n"
        " \"need\": {\"x_min_m\": -5, \"x_max_m\": 95, \"y_min_m\": -3, \"y_max_m\": 9, \"cell_x_m\": 2.5,\n"
        "  \"cell_y_m\": 1.5, \"urgency\": \"distance\", \"horizon_s\": 3, \"ego_hfov_deg\": 70, \"ego_length_m\": 5,\n"
        "  \"ego_width_m\": 2, \"mount_x_m\": 1.0, \"ped_height_m\": 1.6, \"scene_speed_mps\": 0.5,\n"
        "  \"base_density_per_m2\": 0.004, \"sidewalks\": [{\"lo_m\": -3, \"hi_m\": -1.5, \"density_per_m2\": 0.03}],\n"
        "  \"crossings\": [{\"lo_m\": 40, \"hi_m\": 44, \"density_per_m2\": 0.05},\n"
        "                {\"lo_m\": 70, \"hi_m\": 73, \"density_per_m2\": 0.01}],\n"
        "  \"sightings\": [{\"x\": 50, \"y\": 2, \"age_s\": 1.5, \"weight\": 0.7}, {\"x\": 20, \"y\": -1}],\n"
        "  \"sighting_sigma_m\": 0.8, \"walk_speed_mps\": 1.2, \"sighting_memory_s\": 6, \"delivery_prior_frames\": 4},\n"
        " \"vehicles\": [{\"id\": 1, \"x\": 30, \"heading_deg\": -3, \"hfov_deg\": 90, \"length_m\": 12,\n"
        "   \"width_m\": 2.5, \"frame_delivery\": 0.7, \"frame_count\": 9}]}";
    char err[160] = "";
    assert_int_equal(sel_instance_from_json(need, &inst, err, sizeof err), 0);
    assert_int_equal(inst.objective, SEL_OBJECTIVE_NEED);
    const sel_need_t *n = &inst.need;
    assert_true(n->x_min_m == -5 && n->x_max_m == 95 && n->y_min_m == -3 && n->y_max_m == 9);
    assert_true(n->cell_x_m == 2.5 && n->cell_y_m == 1.5);
    assert_int_equal(n->urgency, SEL_URGENCY_DISTANCE);
    assert_true(n->horizon_s == 3 && n->ego_hfov_deg == 70 && n->ego_length_m == 5 && n->ego_width_m == 2);
    assert_true(n->mount_x_m == 1.0 && n->ped_height_m == 1.6 && n->scene_speed_mps == 0.5);
    assert_true(n->base_density_per_m2 == 0.004);
    assert_int_equal(n->n_sidewalks, 1);
    assert_true(n->sidewalks[0].lo_m == -3 && n->sidewalks[0].hi_m == -1.5 && n->sidewalks[0].density_per_m2 == 0.03);
    assert_int_equal(n->n_crossings, 2);
    assert_true(n->crossings[1].lo_m == 70 && n->crossings[1].hi_m == 73 && n->crossings[1].density_per_m2 == 0.01);
    assert_int_equal(n->n_sightings, 2);
    assert_true(n->sightings[0].x_m == 50 && n->sightings[0].y_m == 2 && n->sightings[0].age_s == 1.5);
    assert_true(n->sightings[0].weight == 0.7);
    assert_true(n->sightings[1].age_s == 0 && n->sightings[1].weight == 1.0);   /* a fresh, whole sighting */
    assert_true(n->sighting_sigma_m == 0.8 && n->walk_speed_mps == 1.2 && n->sighting_memory_s == 6);
    assert_true(n->delivery_prior_frames == 4);
    const sel_vehicle_t *v = &inst.vehicles[0];
    assert_true(v->heading_deg == -3 && v->hfov_deg == 90 && v->length_m == 12 && v->width_m == 2.5);
    assert_true(v->frame_delivery == 0.7);
    assert_int_equal(v->frame_count, 9);
    /* defaults of the need mode when the object is absent */
    assert_int_equal(sel_instance_from_json("{\"M\": 1, \"vehicles\": []}", &inst, err, sizeof err), 0);
    assert_int_equal(inst.objective, SEL_OBJECTIVE_PAPER);
    assert_true(inst.need.cell_x_m == 2.0 && inst.need.x_max_m == 150.0 && inst.need.n_sightings == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_example),
        cmocka_unit_test(test_need_keys),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_result_json),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
