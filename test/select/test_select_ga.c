/* The GA's contract (docs/selection.md section 7): reproducible with a fixed
 * seed and independent of the workspace's previous contents; anytime with
 * an injected clock (a fake clock that jumps past the deadline gives the
 * best so far and deadline_hit, the clock is read every check_every
 * evaluations, the margin is honoured); and no heap allocation in any solve
 * (malloc, calloc, realloc are wrapped at link time and counted). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sel_gen.h"
#include "select.h"

static sel_instance_t inst;
static sel_workspace_t ws, ws2;

#include "heap_count.h"                 /* heap_calls */

/* ---- fake clock ---- */
typedef struct {
    int64_t t;          /* current time */
    int64_t step;       /* added after every read */
    int calls;
    int jump_at;        /* on this read (1-based) the time jumps to jump_to */
    int64_t jump_to;
} fake_clock_t;

static int64_t fake_now(void *ctx)
{
    fake_clock_t *c = ctx;
    c->calls++;
    if (c->calls == c->jump_at)
        c->t = c->jump_to;
    const int64_t now = c->t;
    c->t += c->step;
    return now;
}

/* N = 64, M = 8 along 400 m, in the paper's objective or the need mode. */
static void big_instance_in(uint64_t seed, int need)
{
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = 64;
    cfg.M = 8;
    cfg.x_max = 400.0;
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    if (need)
        sel_gen_need_instance(&cfg, &rng, &inst);
    else
        sel_gen_instance(&cfg, &rng, &inst);
}

static void big_instance(uint64_t seed)
{
    big_instance_in(seed, 0);
}

static void params(sel_params_t *p, sel_algo_t algo, sel_alloc_t alloc, uint64_t seed)
{
    sel_params_defaults(p);
    p->algo = algo;
    p->alloc = alloc;
    p->seed = seed;
    p->pop = 64;
    p->generations = 200;
}

static void same(const sel_result_t *a, const sel_result_t *b)
{
    assert_int_equal(a->n_selected, b->n_selected);
    assert_memory_equal(a->selected, b->selected, sizeof a->selected[0] * (size_t)a->n_selected);
    assert_memory_equal(a->slots, b->slots, sizeof a->slots[0] * (size_t)a->n_selected);
    assert_true(a->F == b->F);
    assert_int_equal(a->evaluations, b->evaluations);
}

static void test_reproducible(void **state)
{
    (void)state;
    big_instance(11);
    sel_params_t p;
    params(&p, SEL_ALGO_GA, SEL_ALLOC_GA, 42);
    sel_result_t a, b, c;
    assert_int_equal(sel_solve(&inst, &p, &ws, &a), 0);
    memset(&ws2, 0xA5, sizeof ws2);                 /* a dirty workspace */
    assert_int_equal(sel_solve(&inst, &p, &ws2, &b), 0);
    same(&a, &b);
    assert_int_equal(sel_solve(&inst, &p, &ws, &c), 0);   /* a reused one */
    same(&a, &c);
    assert_true(a.n_selected > 0 && a.n_selected <= 8);
    assert_false(a.deadline_hit);
    assert_int_equal(a.elapsed_ns, -1);                /* no clock */
}

static void test_deadline_jump(void **state)
{
    (void)state;
    big_instance(12);
    sel_params_t p;
    params(&p, SEL_ALGO_GA, SEL_ALLOC_EXACT, 7);
    sel_result_t full, cut;
    assert_int_equal(sel_solve(&inst, &p, &ws, &full), 0);
    fake_clock_t clk = {.t = 0, .step = 0, .jump_at = 6, .jump_to = 5000000000LL};
    p.now_ns = fake_now;
    p.clock_ctx = &clk;
    p.deadline_ns = 1000000000LL;
    assert_int_equal(sel_solve(&inst, &p, &ws, &cut), 0);
    assert_true(cut.deadline_hit);
    assert_false(full.deadline_hit);
    /* start read, then reads before evaluations 1, 17, 33, 49: the jump on
     * read 6 stops it before evaluation 65 */
    assert_int_equal(cut.evaluations, 64);
    assert_true(cut.evaluations < full.evaluations);
    assert_true(cut.n_selected > 0);                  /* best of the first 64 */
    assert_true(cut.F1 > 0 && cut.F1 <= full.F1);
    assert_int_equal(cut.elapsed_ns, 5000000000LL);   /* by the injected clock */
    assert_int_equal(clk.calls, 7);                   /* start, 5 checks, end */
    /* The best so far is the best of what it evaluated: the same seed with
     * the population stopped there (one generation of 64) cannot beat it. */
    sel_params_t q;
    params(&q, SEL_ALGO_GA, SEL_ALLOC_EXACT, 7);
    q.generations = 1;
    q.pop = 64;
    sel_result_t one;
    assert_int_equal(sel_solve(&inst, &q, &ws, &one), 0);
    assert_true(one.F1 >= cut.F1);
}

static void test_deadline_already_past(void **state)
{
    (void)state;
    big_instance(13);
    sel_params_t p;
    params(&p, SEL_ALGO_GA, SEL_ALLOC_GA, 3);
    fake_clock_t clk = {.t = 2000, .step = 0};
    p.now_ns = fake_now;
    p.clock_ctx = &clk;
    p.deadline_ns = 1000;
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_true(r.deadline_hit);
    assert_int_equal(r.n_selected, 0);               /* the empty set: F = 0 */
    assert_true(r.F == 0.0);
    assert_int_equal(r.evaluations, 0);
}

static void test_margin_and_check_every(void **state)
{
    (void)state;
    big_instance(14);
    sel_params_t p;
    params(&p, SEL_ALGO_GA, SEL_ALLOC_EXACT, 5);
    p.generations = 100000;                           /* only the deadline stops it */
    p.stall_generations = 0;
    p.check_every = 8;
    p.margin_ns = 300;
    p.deadline_ns = 1000;
    fake_clock_t clk = {.t = 0, .step = 10};          /* 10 ns per read */
    p.now_ns = fake_now;
    p.clock_ctx = &clk;
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_true(r.deadline_hit);
    /* stops on the first check at or after 1000 - 300: the 71st read (t = 700) */
    assert_int_equal(clk.calls, 72);
    assert_true(r.evaluations <= 70 * 8);
}

static void test_exact_and_alloc_deadline(void **state)
{
    (void)state;
    big_instance(15);
    inst.channel_aware = 1;                           /* branch and bound */
    sel_params_t p;
    params(&p, SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 1);
    fake_clock_t clk = {.t = 0, .step = 0, .jump_at = 3, .jump_to = 1LL << 40};
    p.now_ns = fake_now;
    p.clock_ctx = &clk;
    p.deadline_ns = 1000000;
    sel_result_t r;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_true(r.deadline_hit);
    assert_false(r.select_optimal);
    assert_true(r.n_selected > 0);                    /* the greedy incumbent at least */
    /* allocation GA alone hits the deadline: best so far is a valid vector */
    params(&p, SEL_ALGO_NEAREST, SEL_ALLOC_GA, 1);
    clk = (fake_clock_t){.t = 0, .step = 0, .jump_at = 4, .jump_to = 1LL << 40};
    p.now_ns = fake_now;
    p.clock_ctx = &clk;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_true(r.deadline_hit);
    int64_t used = 0;
    for (int i = 0; i < r.n_selected; i++)
        used += r.slots[i];
    assert_true(used <= inst.rb.slots);
}

static void test_stall_stop(void **state)
{
    (void)state;
    big_instance(18);
    sel_params_t p;
    params(&p, SEL_ALGO_GA, SEL_ALLOC_EXACT, 9);
    p.stall_generations = 0;
    sel_result_t all, early;
    assert_int_equal(sel_solve(&inst, &p, &ws, &all), 0);
    p.stall_generations = 3;
    assert_int_equal(sel_solve(&inst, &p, &ws, &early), 0);
    assert_true(early.evaluations < all.evaluations);
    assert_true(early.F1 <= all.F1);                 /* the same run, stopped sooner */
    assert_false(early.deadline_hit);
    p.stall_generations = -2;                       /* -1 is "scaled with N" */
    assert_int_equal(sel_solve(&inst, &p, &ws, &early), CP_ERR_ARG);
    p.stall_generations = 0;
    p.pop = 1;
    assert_int_equal(sel_solve(&inst, &p, &ws, &early), CP_ERR_ARG);
}

/* The defaults scale with the n feasible candidates: above 16 they are
 * population min(2n, 128) and stall 8 + n (the same run, evaluation for
 * evaluation); at N = 10 the paper-sized 32 and 8. */
static void test_scaled_defaults(void **state)
{
    (void)state;
    for (int need = 0; need < 2; need++) {
        big_instance_in(21, need);
        int nf = 0;
        for (int i = 0; i < inst.n_vehicles; i++)
            nf += inst.vehicles[i].candidate && inst.vehicles[i].mean_delay_ms <= inst.max_delay_ms;
        assert_true(nf > 16 && nf < 64);
        sel_params_t d, e;
        sel_params_defaults(&d);
        sel_params_defaults(&e);
        e.pop = 2 * nf < 128 ? 2 * nf : 128;
        e.stall_generations = 8 + nf;
        sel_result_t a, b;
        assert_int_equal(sel_solve(&inst, &d, &ws, &a), 0);
        assert_int_equal(sel_solve(&inst, &e, &ws, &b), 0);
        same(&a, &b);
        e.stall_generations = 8;
        assert_int_equal(sel_solve(&inst, &e, &ws, &b), 0);
        assert_true(b.evaluations != a.evaluations);
    }
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cp_rng_t rng;
    cp_rng_seed(&rng, 22);
    sel_gen_instance(&cfg, &rng, &inst);
    sel_params_t d, e;
    sel_params_defaults(&d);
    sel_params_defaults(&e);
    e.pop = 32;
    e.stall_generations = 8;
    sel_result_t a, b;
    assert_int_equal(sel_solve(&inst, &d, &ws, &a), 0);
    assert_int_equal(sel_solve(&inst, &e, &ws, &b), 0);
    same(&a, &b);
}

/* Above 16 candidates the GA starts from the greedy set: stopped by the
 * deadline soon after (the clock jumps on its 40th read, about 620
 * evaluation attempts in), it is already at least as good as greedy, in both
 * objective modes. */
static void test_greedy_seed(void **state)
{
    (void)state;
    for (int need = 0; need < 2; need++)
        for (uint64_t sd = 30; sd < 36; sd++) {
            big_instance_in(sd, need);
            sel_params_t p;
            sel_params_defaults(&p);
            p.algo = SEL_ALGO_GREEDY;
            sel_result_t g, r;
            assert_int_equal(sel_solve(&inst, &p, &ws, &g), 0);
            p.algo = SEL_ALGO_GA;
            fake_clock_t clk = {.t = 0, .step = 0, .jump_at = 40, .jump_to = 5000000000LL};
            p.now_ns = fake_now;
            p.clock_ctx = &clk;
            p.deadline_ns = 1000000000LL;
            assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
            assert_true(r.deadline_hit);
            assert_true(r.F1 >= g.F1 - 1e-12);
        }
}

static void test_no_heap(void **state)
{
    (void)state;
    const sel_algo_t algos[] = {SEL_ALGO_GA, SEL_ALGO_EXACT, SEL_ALGO_GREEDY, SEL_ALGO_RANDOM, SEL_ALGO_NEAREST,
                                SEL_ALGO_FARTHEST, SEL_ALGO_SLOWEST};
    const sel_alloc_t allocs[] = {SEL_ALLOC_EXACT, SEL_ALLOC_GA, SEL_ALLOC_UNIFORM, SEL_ALLOC_RANDOM};
    for (int ca = 0; ca < 2; ca++) {
        big_instance(16);
        inst.channel_aware = ca;
        for (int a = 0; a < 7; a++)
            for (int b = 0; b < 4; b++) {
                sel_params_t p;
                params(&p, algos[a], allocs[b], 1);
                p.generations = 20;
                sel_result_t r;
                heap_calls = 0;
                assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
                assert_int_equal(heap_calls, 0);
            }
    }
    /* the joint enumeration on a small instance, and the heap hook works */
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cp_rng_t rng;
    cp_rng_seed(&rng, 17);
    sel_gen_instance(&cfg, &rng, &inst);
    sel_params_t p;
    params(&p, SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 1);
    p.joint = 1;
    sel_result_t r;
    heap_calls = 0;
    assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
    assert_int_equal(heap_calls, 0);
    void *volatile x = malloc(16);   /* volatile: keep the call */
    assert_int_equal(heap_calls, 1);
    free(x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reproducible),
        cmocka_unit_test(test_deadline_jump),
        cmocka_unit_test(test_deadline_already_past),
        cmocka_unit_test(test_margin_and_check_every),
        cmocka_unit_test(test_exact_and_alloc_deadline),
        cmocka_unit_test(test_stall_stop),
        cmocka_unit_test(test_scaled_defaults),
        cmocka_unit_test(test_greedy_seed),
        cmocka_unit_test(test_no_heap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
