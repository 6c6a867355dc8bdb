/* Paper-mode objectives of docs/selection.md sections 3 and 5 against hand-computed values:
 * occlusion, vehicles behind the ego, overlapping lanes, sum vs union,
 * channel-aware weights, the empty selection, demand caps and the exact and
 * uniform allocations; and sel_validate naming the bad field. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "select.h"

static sel_instance_t inst;
static sel_workspace_t ws;

#define EPS 1e-9
#define BLUR_15 10.0      /* 15 m/s * 0.01 s * 0.004 m / (20 m * 3e-6 m) px */
#define BREF 20.0         /* the same at 30 m/s */

static void near(double got, double want)
{
    if (fabs(got - want) > EPS * (1 + fabs(want)))
        fail_msg("got %.12g, want %.12g", got, want);
}

static sel_vehicle_t *add(int32_t id, double x, int32_t lane, double speed)
{
    sel_vehicle_t *v = &inst.vehicles[inst.n_vehicles++];
    sel_vehicle_defaults(v, id, x);
    v->lane = lane;
    v->speed_mps = speed;
    return v;
}

static int setup(void **state)
{
    (void)state;
    sel_instance_defaults(&inst);
    return 0;
}

static void eval(const int32_t *ids, int n, const int32_t *slots, sel_result_t *r)
{
    assert_int_equal(sel_evaluate(&inst, ids, n, slots, &ws, r), 0);
}

static void test_defaults(void **state)
{
    (void)state;
    assert_int_equal(inst.M, 3);
    near(inst.visibility_m, 60.0);
    near(inst.decay_per_m, 0.02);
    assert_int_equal(inst.coverage, SEL_COVERAGE_UNION);
    assert_int_equal(inst.rb.slots, 400);
    near(inst.weights.blur, 0.3);
    char err[128];
    assert_int_equal(sel_validate(&inst, err, sizeof err), 0);
}

static void test_single_vehicle(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0);
    double lo, hi;
    assert_int_equal(sel_interval(&inst, 0, &lo, &hi), 0);
    near(lo, 10.0);
    near(hi, 70.0);
    sel_result_t r;
    const int32_t id = 1;
    eval(&id, 1, NULL, &r);
    const double af1 = exp(-0.2) - exp(-1.4);
    near(r.f1, af1 / 0.02);
    near(r.f2, BLUR_15);
    near(r.F1, af1 - 0.3 * BLUR_15 / (3 * BREF));
}

static void test_occlusion_same_lane(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0);
    add(2, 30.0, 0, 15.0);    /* 20 m ahead of 1: cuts 1's range to 20 m */
    add(3, 200.0, 1, 15.0);   /* other lane: no effect on 1 or 2 */
    double lo, hi;
    assert_int_equal(sel_interval(&inst, 0, &lo, &hi), 0);
    near(lo, 10.0);
    near(hi, 30.0);
    assert_int_equal(sel_interval(&inst, 1, &lo, &hi), 0);
    near(hi, 90.0);
    sel_result_t r;
    const int32_t ids[] = {2, 1};
    eval(ids, 2, NULL, &r);
    near(r.f1, (exp(-0.2) - exp(-1.8)) / 0.02);   /* [10,30] + [30,90] */
    assert_int_equal(r.n_selected, 2);
    assert_int_equal(r.selected[0], 1);          /* sorted by id */
    assert_int_equal(r.selected[1], 2);
}

static void test_non_candidate_occludes(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0);
    add(2, 25.0, 0, 15.0)->candidate = 0;
    sel_result_t r;
    const int32_t one = 1, two = 2;
    eval(&one, 1, NULL, &r);
    near(r.f1, (exp(-0.2) - exp(-0.5)) / 0.02);
    assert_int_equal(sel_evaluate(&inst, &two, 1, NULL, &ws, &r), CP_ERR_RANGE);  /* not a candidate */
}

static void test_behind_ego(void **state)
{
    (void)state;
    add(1, -20.0, 0, 15.0);   /* behind the ego in its lane: sees only the ego */
    add(2, -20.0, 1, 15.0);   /* behind in another lane: sees [0, 40] */
    double lo, hi;
    assert_int_equal(sel_interval(&inst, 0, &lo, &hi), 0);
    near(lo, 0.0);
    near(hi, 0.0);
    assert_int_equal(sel_interval(&inst, 1, &lo, &hi), 0);
    near(lo, 0.0);
    near(hi, 40.0);
    sel_result_t r;
    const int32_t one = 1, two = 2;
    eval(&one, 1, NULL, &r);
    near(r.f1, 0.0);
    near(r.F1, -0.3 * BLUR_15 / (3 * BREF));
    eval(&two, 1, NULL, &r);
    near(r.f1, (1.0 - exp(-0.8)) / 0.02);
}

static void test_overlap_union_vs_sum(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0);    /* [10, 70] */
    add(2, 40.0, 1, 15.0);    /* [40, 100] */
    const int32_t ids[] = {1, 2};
    sel_result_t r;
    eval(ids, 2, NULL, &r);
    near(r.f1, (exp(-0.2) - exp(-2.0)) / 0.02);
    near(r.F1, exp(-0.2) - exp(-2.0) - 0.3 * 2 * BLUR_15 / (3 * BREF));
    inst.coverage = SEL_COVERAGE_SUM;
    eval(ids, 2, NULL, &r);
    near(r.f1, (exp(-0.2) - exp(-1.4) + exp(-0.8) - exp(-2.0)) / 0.02);
}

static void test_channel_aware(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0)->beta = 0.1;
    add(2, 40.0, 1, 15.0)->beta = 0.2;
    inst.channel_aware = 1;
    const int32_t ids[] = {1, 2};
    sel_result_t r;
    eval(ids, 2, NULL, &r);
    const double want = 0.9 * (exp(-0.2) - exp(-0.8)) + (1 - 0.1 * 0.2) * (exp(-0.8) - exp(-1.4)) +
                        0.8 * (exp(-1.4) - exp(-2.0));
    near(r.f1 * 0.02, want);
    inst.coverage = SEL_COVERAGE_SUM;
    eval(ids, 2, NULL, &r);
    near(r.f1 * 0.02, 0.9 * (exp(-0.2) - exp(-1.4)) + 0.8 * (exp(-0.8) - exp(-2.0)));
}

static void test_own_visibility(void **state)
{
    (void)state;
    sel_vehicle_t *v = add(1, 10.0, 0, 15.0);
    v->has_visibility = 1;
    v->visibility_m = 25.0;
    double lo, hi;
    assert_int_equal(sel_interval(&inst, 0, &lo, &hi), 0);
    near(hi, 35.0);
}

static void test_empty_selection(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0);
    sel_result_t r;
    eval(NULL, 0, NULL, &r);
    assert_int_equal(r.n_selected, 0);
    near(r.F1, 0);
    near(r.F2, 0);
    near(r.F, 0);
    /* An instance where every helper costs more blur than it adds coverage:
     * the exact optimum is the empty set. */
    inst.weights.blur = 1000.0;
    sel_params_t p;
    sel_params_defaults(&p);
    p.algo = SEL_ALGO_EXACT;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.n_selected, 0);
    assert_true(r.select_optimal);
}

/* One helper, beta 0.2: 1235.2 bits per slot, demand 80000 bits -> 64 full
 * slots and one partial one (947.2 bits): the exact allocation is 65. */
static void test_demand_cap_and_energy(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0)->beta = 0.2;
    const double P = pow(10.0, -0.7);               /* 23 dBm in W */
    const double e_slot = 0.2 * P * 0.001 / (400 * 0.2 * 0.001);
    const int32_t id = 1, w100 = 100, w10 = 10;
    sel_result_t r;
    eval(&id, 1, &w100, &r);                          /* capped at the demand */
    near(r.goodput_bps, 800000.0);
    near(r.energy_j, 100 * P * 0.001);
    near(r.F2, 1.0 - 100 * e_slot);
    eval(&id, 1, &w10, &r);
    near(r.goodput_bps, 10 * 1235.2 / 0.1);
    near(r.F2, 10 * 1235.2 / 80000.0 - 10 * e_slot);
    eval(&id, 1, NULL, &r);
    assert_int_equal(r.slots[0], 65);
    assert_true(r.alloc_optimal);
    near(r.F2, 1.0 - 65 * e_slot);
    near(r.F, r.F1 + r.F2);
    const int32_t too_many = 401;
    assert_int_equal(sel_evaluate(&inst, &id, 1, &too_many, &ws, &r), CP_ERR_RANGE);
}

/* The throughput term is normalised by a fixed reference, min(M, n) times
 * the feasible candidates' mean demand, not by the selected set's own demand:
 * one helper fully served out of three candidates (demands 60, 80, 100 kbit,
 * mean 80) delivers 60 / 240 of the reference, all three 240 / 240. */
static void test_throughput_reference(void **state)
{
    (void)state;
    add(1, 10.0, 0, 0.0)->demand_bits = 60000;
    add(2, 40.0, 1, 0.0)->demand_bits = 80000;
    add(3, 70.0, 2, 0.0)->demand_bits = 100000;
    add(4, 90.0, 2, 0.0)->candidate = 0;              /* not a candidate: not in the mean */
    inst.vehicles[3].demand_bits = 1e6;
    const double P = pow(10.0, -0.7), e_slot = 0.2 * P * 0.001 / (400 * 0.2 * 0.001);
    const int32_t one = 1, w100 = 100;
    sel_result_t r;
    eval(&one, 1, &w100, &r);
    near(r.goodput_bps, 600000.0);
    near(r.F2, 60000.0 / 240000.0 - 100 * e_slot);
    const int32_t all[] = {1, 2, 3}, w[] = {39, 52, 65};   /* ceil(demand / 1544) each */
    eval(all, 3, w, &r);
    near(r.F2, 1.0 - (39 + 52 + 65) * e_slot);
    inst.M = 5;                                       /* only 3 can be chosen: the same reference */
    eval(&one, 1, &w100, &r);
    near(r.F2, 60000.0 / 240000.0 - 100 * e_slot);
    inst.M = 2;                                       /* 2 x 80 kbit */
    eval(&one, 1, &w100, &r);
    near(r.F2, 60000.0 / 160000.0 - 100 * e_slot);
}

/* Scarce slots go to the better channel first: 30 slots for two helpers of
 * equal demand, the one with beta 0 gets all of them. */
static void test_scarce_slots(void **state)
{
    (void)state;
    inst.rb.slots = 30;
    add(1, 10.0, 0, 15.0)->beta = 0.5;
    add(2, 40.0, 1, 15.0)->beta = 0.0;
    const int32_t ids[] = {1, 2};
    sel_result_t r;
    eval(ids, 2, NULL, &r);
    assert_int_equal(r.slots[0], 0);
    assert_int_equal(r.slots[1], 30);
    near(r.goodput_bps, 30 * 1544.0 / 0.1);
    near(r.F2, 30 * 1544.0 / 160000.0 - 0.2 * 30 * pow(10.0, -0.7) / (30 * 0.2));
}

static void test_uniform_and_baselines(void **state)
{
    (void)state;
    add(9, 50.0, 0, 20.0);
    add(4, 5.0, 1, 10.0);
    add(6, 90.0, 2, 5.0);
    add(2, -10.0, 1, 25.0);
    sel_params_t p;
    sel_params_defaults(&p);
    p.alloc = SEL_ALLOC_UNIFORM;
    sel_result_t r;
    p.algo = SEL_ALGO_NEAREST;                       /* x >= 0: 4, 9, 6 */
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.n_selected, 3);
    assert_int_equal(r.selected[0], 4);
    assert_int_equal(r.selected[1], 6);
    assert_int_equal(r.selected[2], 9);
    assert_int_equal(r.slots[0], 134);               /* 400 = 134 + 133 + 133, lowest id first */
    assert_int_equal(r.slots[1], 133);
    assert_int_equal(r.slots[2], 133);
    p.algo = SEL_ALGO_FARTHEST;                      /* 6, 9, 4 */
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.selected[0], 4);
    assert_int_equal(r.selected[2], 9);
    p.algo = SEL_ALGO_SLOWEST;                       /* 6 (5), 4 (10), 9 (20) */
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.selected[0], 4);
    assert_int_equal(r.selected[1], 6);
    assert_int_equal(r.selected[2], 9);
    inst.vehicles[2].mean_delay_ms = 150.0;          /* 6 is now infeasible */
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.selected[0], 2);
    assert_int_equal(r.selected[1], 4);
    assert_int_equal(r.selected[2], 9);
    p.alloc = SEL_ALLOC_RANDOM;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.slots[0] + r.slots[1] + r.slots[2], 400);
}

/* Each baseline takes the first M in its own order, not just any M: with
 * M = 2 of four candidates (x 50, 5, 90, -10; speed 20, 10, 5, 25) nearest
 * takes the two smallest x >= 0 (4, 9), farthest the two largest (6, 9),
 * slowest the two slowest (6, 4), and each order's reverse would not. */
static void test_baselines_take_their_order(void **state)
{
    (void)state;
    add(9, 50.0, 0, 20.0);
    add(4, 5.0, 1, 10.0);
    add(6, 90.0, 2, 5.0);
    add(2, -10.0, 1, 25.0);
    inst.M = 2;
    sel_params_t p;
    sel_params_defaults(&p);
    p.alloc = SEL_ALLOC_UNIFORM;
    const struct {
        sel_algo_t algo;
        int32_t a, b;           /* the selection, ids ascending */
    } want[] = {{SEL_ALGO_NEAREST, 4, 9}, {SEL_ALGO_FARTHEST, 6, 9}, {SEL_ALGO_SLOWEST, 4, 6}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        p.algo = want[i].algo;
        sel_result_t r;
        assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
        assert_int_equal(r.n_selected, 2);
        if (r.selected[0] != want[i].a || r.selected[1] != want[i].b)
            fail_msg("%s selected %d, %d; want %d, %d", sel_algo_name(want[i].algo), r.selected[0],
                     r.selected[1], want[i].a, want[i].b);
    }
    /* M = 1: the single first of each order; ties go to the lower id */
    inst.M = 1;
    inst.vehicles[0].x = 5.0;                        /* 9 and 4 now both at 5 m */
    p.algo = SEL_ALGO_NEAREST;
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.n_selected, 1);
    assert_int_equal(r.selected[0], 4);
    p.algo = SEL_ALGO_FARTHEST;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(r.selected[0], 6);
}

static void expect_invalid(const char *field)
{
    char err[160];
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    if (!strstr(err, field))
        fail_msg("error '%s' does not name '%s'", err, field);
    sel_params_t p;
    sel_params_defaults(&p);
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), CP_ERR_RANGE);
}

static void test_validate(void **state)
{
    (void)state;
    add(1, 10.0, 0, 15.0);
    add(2, 20.0, 0, 15.0);
    inst.M = -1;
    expect_invalid("M");
    inst.M = SEL_MAX_SELECT + 1;
    expect_invalid("M");
    inst.M = 3;
    inst.vehicles[1].beta = 1.0;
    expect_invalid("vehicles[1].beta");
    inst.vehicles[1].beta = -0.1;
    expect_invalid("vehicles[1].beta");
    inst.vehicles[1].beta = 0;
    inst.vehicles[0].speed_mps = -1;
    expect_invalid("vehicles[0].speed_mps");
    inst.vehicles[0].speed_mps = 1;
    inst.vehicles[0].mean_delay_ms = -1;
    expect_invalid("vehicles[0].mean_delay_ms");
    inst.vehicles[0].mean_delay_ms = 0;
    inst.vehicles[0].demand_bits = -1;
    expect_invalid("vehicles[0].demand_bits");
    inst.vehicles[0].demand_bits = 1;
    inst.vehicles[1].id = 1;
    expect_invalid("vehicles[1].id");
    inst.vehicles[1].id = 2;
    inst.rb.slots = -1;
    expect_invalid("rb.slots");
    inst.rb.slots = 10;
    inst.vehicles[0].x = NAN;
    expect_invalid("vehicles[0].x");
    inst.vehicles[0].x = 1;
    inst.n_vehicles = SEL_MAX_VEHICLES + 1;
    expect_invalid("vehicles");
    inst.n_vehicles = 2;
    assert_int_equal(sel_validate(&inst, NULL, 0), 0);
    sel_params_t p;
    sel_params_defaults(&p);
    p.pop = SEL_MAX_POP + 1;
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), CP_ERR_ARG);
    assert_int_equal(sel_solve(NULL, &p, &ws, &r), CP_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_defaults, setup),
        cmocka_unit_test_setup(test_single_vehicle, setup),
        cmocka_unit_test_setup(test_occlusion_same_lane, setup),
        cmocka_unit_test_setup(test_non_candidate_occludes, setup),
        cmocka_unit_test_setup(test_behind_ego, setup),
        cmocka_unit_test_setup(test_overlap_union_vs_sum, setup),
        cmocka_unit_test_setup(test_channel_aware, setup),
        cmocka_unit_test_setup(test_own_visibility, setup),
        cmocka_unit_test_setup(test_empty_selection, setup),
        cmocka_unit_test_setup(test_demand_cap_and_energy, setup),
        cmocka_unit_test_setup(test_scarce_slots, setup),
        cmocka_unit_test_setup(test_throughput_reference, setup),
        cmocka_unit_test_setup(test_uniform_and_baselines, setup),
        cmocka_unit_test_setup(test_baselines_take_their_order, setup),
        cmocka_unit_test_setup(test_validate, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
