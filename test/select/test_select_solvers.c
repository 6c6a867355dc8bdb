/* Every solver against exhaustive enumeration on random small instances
 * (docs/selection.md sections 3-7). The reference is computed here, from
 * sel_evaluate over every feasible subset, independently of the library's
 * own enumeration. Seed: SEL_TEST_SEED or 20261214, printed. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "sel_gen.h"
#include "select.h"

static sel_instance_t inst;
static sel_workspace_t ws;
static uint64_t seed = 20261214;

#define EPS 1e-9

typedef struct {
    double F1;          /* max F1 */
    double F;           /* max F1 + max_w F2 (joint) */
    double F_two_step;  /* F of (argmax F1) with exact allocation, the best tie */
} ref_t;

/* Feasible candidate ids of inst. */
static int feasible(int32_t *ids)
{
    int n = 0;
    for (int i = 0; i < inst.n_vehicles; i++)
        if (inst.vehicles[i].candidate && inst.vehicles[i].mean_delay_ms <= inst.max_delay_ms)
            ids[n++] = inst.vehicles[i].id;
    return n;
}

static ref_t reference(void)
{
    int32_t all[SEL_MAX_VEHICLES], ids[SEL_MAX_SELECT];
    const int n = feasible(all);
    ref_t ref = {0, 0, 0};
    for (uint32_t mask = 0; mask < (1u << n); mask++) {
        if (__builtin_popcount(mask) > inst.M)
            continue;
        int m = 0;
        for (int k = 0; k < n; k++)
            if (mask >> k & 1)
                ids[m++] = all[k];
        sel_result_t r;
        assert_int_equal(sel_evaluate(&inst, ids, m, NULL, &ws, &r), 0);
        if (r.F1 > ref.F1 + EPS || (fabs(r.F1 - ref.F1) <= EPS && r.F > ref.F_two_step))
            ref.F_two_step = r.F;
        if (r.F1 > ref.F1)
            ref.F1 = r.F1;
        if (r.F > ref.F)
            ref.F = r.F;
    }
    return ref;
}

static void random_instance(cp_rng_t *rng)
{
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = (int)cp_rng_range(rng, 1, 10);
    cfg.n_other = (int)cp_rng_range(rng, 0, 3);
    cfg.M = (int)cp_rng_range(rng, 0, 4);
    cfg.lanes = (int)cp_rng_range(rng, 1, 3);
    cfg.coverage = cp_rng_uniform(rng) < 0.3 ? SEL_COVERAGE_SUM : SEL_COVERAGE_UNION;
    cfg.channel_aware = cp_rng_uniform(rng) < 0.4;
    cfg.slots = (int)cp_rng_range(rng, 0, 300);
    sel_gen_instance(&cfg, rng, &inst);
    inst.weights.blur = cp_rng_uniform(rng);
}

/* The result is a valid selection: at most M sorted unique feasible ids,
 * slots within the budget. */
static void check_valid(const sel_result_t *r)
{
    int32_t all[SEL_MAX_VEHICLES];
    const int n = feasible(all);
    assert_true(r->n_selected <= inst.M);
    int64_t used = 0;
    for (int i = 0; i < r->n_selected; i++) {
        int found = 0;
        for (int k = 0; k < n; k++)
            found |= all[k] == r->selected[i];
        assert_true(found);
        if (i)
            assert_true(r->selected[i - 1] < r->selected[i]);
        assert_true(r->slots[i] >= 0);
        used += r->slots[i];
    }
    assert_true(used <= inst.rb.slots);
}

static sel_result_t solve(sel_algo_t algo, sel_alloc_t alloc, int joint, uint64_t s)
{
    sel_params_t p;
    sel_params_defaults(&p);
    p.algo = algo;
    p.alloc = alloc;
    p.joint = joint;
    p.seed = s;
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    check_valid(&r);
    return r;
}

static void near(double got, double want, const char *what, int trial)
{
    if (fabs(got - want) > EPS * (1 + fabs(want)))
        fail_msg("trial %d (seed %llu): %s got %.12g, want %.12g", trial, (unsigned long long)seed, what, got, want);
}

#define TRIALS 400

static void test_small_instances(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    int ga_equal = 0, ga_joint_equal = 0;
    for (int t = 0; t < TRIALS; t++) {
        random_instance(&rng);
        const ref_t ref = reference();
        sel_result_t r = solve(SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 0, 1);
        near(r.F1, ref.F1, "exact F1", t);
        assert_true(r.select_optimal && r.alloc_optimal);
        r = solve(SEL_ALGO_ENUM, SEL_ALLOC_EXACT, 0, 1);
        near(r.F1, ref.F1, "enum F1", t);
        r = solve(SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 1, 1);
        near(r.F, ref.F, "exact joint F", t);
        assert_true(r.F >= ref.F_two_step - EPS);     /* joint never loses to two-step */
        r = solve(SEL_ALGO_ENUM, SEL_ALLOC_EXACT, 1, 1);
        near(r.F, ref.F, "enum joint F", t);
        r = solve(SEL_ALGO_GA, SEL_ALLOC_EXACT, 0, (uint64_t)t + 1);
        assert_true(r.F1 <= ref.F1 + EPS);
        ga_equal += r.F1 >= ref.F1 - EPS;
        r = solve(SEL_ALGO_GA, SEL_ALLOC_EXACT, 1, (uint64_t)t + 1);
        assert_true(r.F <= ref.F + EPS);
        ga_joint_equal += r.F >= ref.F - EPS;
        r = solve(SEL_ALGO_GREEDY, SEL_ALLOC_EXACT, 0, 1);
        assert_true(r.F1 <= ref.F1 + EPS);
        const sel_algo_t base[] = {SEL_ALGO_RANDOM, SEL_ALGO_NEAREST, SEL_ALGO_FARTHEST, SEL_ALGO_SLOWEST};
        for (int b = 0; b < 4; b++) {
            r = solve(base[b], SEL_ALLOC_UNIFORM, 0, (uint64_t)t);
            assert_true(r.F1 <= ref.F1 + EPS);
            r = solve(base[b], SEL_ALLOC_RANDOM, 0, (uint64_t)t);
            assert_true(r.F1 <= ref.F1 + EPS);
        }
    }
    printf("seed %llu: GA equals the optimum on %d/%d (two-step), %d/%d (joint)\n", (unsigned long long)seed,
           ga_equal, TRIALS, ga_joint_equal, TRIALS);
    /* The GA is a heuristic; on N <= 10 with the default population it
     * must still find the optimum almost always. */
    assert_true(ga_equal >= TRIALS * 98 / 100);
    assert_true(ga_joint_equal >= TRIALS * 98 / 100);
}

/* Exact allocation against every slot vector with sum <= slots. */
static void test_allocation_bruteforce(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, seed + 1);
    for (int t = 0; t < 200; t++) {
        random_instance(&rng);
        inst.rb.slots = (int32_t)cp_rng_range(&rng, 0, 12);
        inst.rb.slot_bits = 4000.0 + 20000.0 * cp_rng_uniform(&rng);  /* demands of a few slots */
        inst.weights.energy = 2.0 * cp_rng_uniform(&rng);
        int32_t all[SEL_MAX_VEHICLES];
        const int n = feasible(all);
        const int m = n < 3 ? n : 3;
        if (inst.M < m)
            inst.M = m;
        sel_result_t r;
        assert_int_equal(sel_evaluate(&inst, all, m, NULL, &ws, &r), 0);
        const double exact = r.F2;
        double best = -INFINITY;
        const int S = inst.rb.slots;
        int32_t w[3] = {0, 0, 0};
        for (w[0] = 0; w[0] <= (m > 0 ? S : 0); w[0]++)
            for (w[1] = 0; w[1] <= (m > 1 ? S - w[0] : 0); w[1]++)
                for (w[2] = 0; w[2] <= (m > 2 ? S - w[0] - w[1] : 0); w[2]++) {
                    assert_int_equal(sel_evaluate(&inst, all, m, w, &ws, &r), 0);
                    if (r.F2 > best)
                        best = r.F2;
                }
        near(exact, best, "exact allocation F2", t);
        /* the GA allocation never beats it, and is a valid vector */
        sel_params_t p;
        sel_params_defaults(&p);
        p.algo = SEL_ALGO_EXACT;
        p.alloc = SEL_ALLOC_GA;
        p.seed = (uint64_t)t;
        assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
        check_valid(&r);
        sel_result_t re;
        p.alloc = SEL_ALLOC_EXACT;
        assert_int_equal(sel_solve(&inst, &p, &ws, &re), 0);
        assert_true(r.F2 <= re.F2 + EPS);
        assert_false(r.alloc_optimal);
    }
}

/* Larger N: the interval DP and the branch and bound against enumeration. */
static void test_exact_larger(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, seed + 2);
    for (int t = 0; t < 60; t++) {
        sel_gen_cfg_t cfg;
        sel_gen_defaults(&cfg);
        cfg.n = 24;
        cfg.n_other = 8;
        cfg.M = (int)cp_rng_range(&rng, 1, 4);
        cfg.lanes = (int)cp_rng_range(&rng, 1, 4);
        cfg.channel_aware = t % 2;
        cfg.coverage = t % 5 == 4 ? SEL_COVERAGE_SUM : SEL_COVERAGE_UNION;
        cfg.x_max = 300.0;
        sel_gen_instance(&cfg, &rng, &inst);
        const sel_result_t e = solve(SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 0, 1);
        const sel_result_t n = solve(SEL_ALGO_ENUM, SEL_ALLOC_EXACT, 0, 1);
        near(e.F1, n.F1, "exact vs enum F1 (N = 24)", t);
        assert_true(e.select_optimal);
    }
    /* N = 64, M = 8 (too many subsets to enumerate): the exact optimum is at
     * least what greedy and the GA find. */
    for (int t = 0; t < 20; t++) {
        sel_gen_cfg_t cfg;
        sel_gen_defaults(&cfg);
        cfg.n = 64;
        cfg.M = 8;
        cfg.x_max = 400.0;
        cfg.channel_aware = t % 2;
        sel_gen_instance(&cfg, &rng, &inst);
        const sel_result_t e = solve(SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 0, 1);
        assert_true(e.select_optimal);
        assert_true(solve(SEL_ALGO_GREEDY, SEL_ALLOC_EXACT, 0, 1).F1 <= e.F1 + EPS);
        assert_true(solve(SEL_ALGO_GA, SEL_ALLOC_EXACT, 0, 1).F1 <= e.F1 + EPS);
        sel_params_t p;
        sel_params_defaults(&p);
        p.algo = SEL_ALGO_ENUM;
        sel_result_t r;
        assert_int_equal(sel_solve(&inst, &p, &ws, &r), CP_ERR_RANGE);
    }
}

/* GA quality where its budget does not cover the subsets: N = 64, M = 8,
 * pop 32, stall 100 (the tuned settings of obu/select/README.md, measured
 * there at a mean F1 ratio of 0.9986 on 1000 instances), on 200 instances
 * from a fixed seed, each GA run with its own fixed seed, against the exact
 * optimum. Bounds: mean ratio >= 0.995, worst >= 0.95, equal on >= 60 %. */
#define GA_BIG_INSTANCES 200
#define GA_BIG_SEED 640801u

static void test_ga_quality_n64(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, GA_BIG_SEED);
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = 64;
    cfg.M = 8;
    cfg.x_max = 400.0;
    double ratio_sum = 0.0, worst = 1.0;
    int equal = 0;
    for (int t = 0; t < GA_BIG_INSTANCES; t++) {
        sel_gen_instance(&cfg, &rng, &inst);
        const sel_result_t e = solve(SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 0, 1);
        assert_true(e.select_optimal);
        sel_params_t p;
        sel_params_defaults(&p);
        p.algo = SEL_ALGO_GA;
        p.alloc = SEL_ALLOC_EXACT;
        p.pop = 32;
        p.stall_generations = 100;
        p.generations = 1000000;
        p.seed = 1000u + (uint64_t)t;
        sel_result_t g;
        assert_int_equal(sel_solve(&inst, &p, &ws, &g), 0);
        check_valid(&g);
        assert_true(g.F1 <= e.F1 + EPS);
        const double ratio = e.F1 > 0 ? g.F1 / e.F1 : 1.0;
        ratio_sum += ratio;
        worst = ratio < worst ? ratio : worst;
        equal += g.F1 >= e.F1 - EPS;
    }
    const double mean = ratio_sum / GA_BIG_INSTANCES;
    printf("N=64 M=8 GA (pop 32, stall 100), seed %u: mean F1 ratio %.6f, worst %.6f, equal %d/%d\n",
           GA_BIG_SEED, mean, worst, equal, GA_BIG_INSTANCES);
    assert_true(mean >= 0.995);
    assert_true(worst >= 0.95);
    assert_true(equal >= GA_BIG_INSTANCES * 60 / 100);
}

int main(void)
{
    const char *s = getenv("SEL_TEST_SEED");
    if (s)
        seed = strtoull(s, NULL, 10);
    printf("test_select_solvers: seed %llu (set SEL_TEST_SEED to change)\n", (unsigned long long)seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_instances),
        cmocka_unit_test(test_allocation_bruteforce),
        cmocka_unit_test(test_exact_larger),
        cmocka_unit_test(test_ga_quality_n64),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
