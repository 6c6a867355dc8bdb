/* sel_solve and sel_evaluate: validate, prepare the candidates, run the
 * chosen step-1 solver and step-2 allocator, and report (docs/selection.md). */
#include <math.h>
#include <string.h>

#include "sel_priv.h"

void sel_params_defaults(sel_params_t *p)
{
    memset(p, 0, sizeof *p);
    p->algo = SEL_ALGO_GA;
    p->alloc = SEL_ALLOC_EXACT;
    p->joint = 0;
    p->seed = 1;
    p->pop = 0;                               /* scaled with N */
    p->generations = SEL_DEFAULT_GENERATIONS;
    p->deadline_ns = 0;
    p->margin_ns = SEL_DEFAULT_MARGIN_NS;
    p->check_every = SEL_DEFAULT_CHECK_EVERY;
    p->now_ns = NULL;
    p->clock_ctx = NULL;
    p->stall_generations = -1;                /* scaled with N */
}

uint64_t sel_cycle_seed(uint64_t run_seed, uint64_t cycle)
{
    uint64_t z = run_seed + 0x9E3779B97F4A7C15ULL * (cycle + 1);   /* splitmix64 */
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

/* The GA's population and stall stop for n feasible candidates when the
 * caller left them to the library (pop 0, stall -1): small instances keep the
 * paper-sized population; larger ones get a population and a patience that
 * grow with n, so N=64/M=8 reaches the exact optimum's neighbourhood within
 * the 1 ms deadline (docs/selection.md section 7). */
static void scale_ga(sel_params_t *q, int n)
{
    if (q->pop == 0)
        q->pop = n <= 16 ? SEL_DEFAULT_POP : (n < SEL_MAX_POP / 2 ? 2 * n : SEL_MAX_POP);
    if (q->stall_generations < 0)
        q->stall_generations = n <= 16 ? SEL_DEFAULT_STALL : SEL_DEFAULT_STALL + n;
}

static int params_ok(const sel_params_t *p)
{
    return (int)p->algo >= SEL_ALGO_GA && (int)p->algo <= SEL_ALGO_ENUM && (int)p->alloc >= SEL_ALLOC_EXACT &&
           (int)p->alloc <= SEL_ALLOC_RANDOM && (p->pop == 0 || (p->pop >= 2 && p->pop <= SEL_MAX_POP)) &&
           p->generations >= 1 && p->generations <= 1000000 && p->check_every >= 1 && p->margin_ns >= 0 &&
           p->stall_generations >= -1;
}

static void init_ctx(sel_ctx_t *c, const sel_instance_t *in, const sel_params_t *p, sel_workspace_t *ws)
{
    memset(c, 0, sizeof *c);
    c->inst = in;
    c->p = p;
    c->ws = ws;
    sel_prepare(in, ws);
    cp_rng_seed(&ws->rng, p->seed);
    c->all_q_one = 1;
    for (int k = 0; k < ws->n_cand; k++)
        c->all_q_one &= ws->q[k] == 1.0;
}

/* Fills res for selection bits and slot vector w (bit order), ids sorted. */
static void report(sel_ctx_t *c, uint64_t bits, const int32_t *w, sel_result_t *res)
{
    const sel_instance_t *in = c->inst;
    const sel_workspace_t *ws = c->ws;
    const int64_t evals = ws->evals;
    memset(res, 0, sizeof *res);
    res->F1 = sel_F1(c, bits);
    res->f1 = sel_f1_metres(c, bits);
    res->F2 = sel_F2(c, bits, w);
    res->F = res->F1 + res->F2;
    int m = 0;
    for (uint64_t b = bits; b; b &= b - 1, m++) {
        const int k = __builtin_ctzll(b);
        const sel_vehicle_t *v = &in->vehicles[ws->vidx[k]];
        const double got = (double)w[m] * ws->cap_bits[k];
        res->f2 += ws->blur_px[k];
        res->goodput_bps += (got < v->demand_bits ? got : v->demand_bits) / in->rb.period_s;
        res->energy_j += (double)w[m] * ws->power_w[k] * in->rb.slot_s;
        int j = m;                            /* insert by id */
        while (j > 0 && res->selected[j - 1] > v->id) {
            res->selected[j] = res->selected[j - 1];
            res->slots[j] = res->slots[j - 1];
            j--;
        }
        res->selected[j] = v->id;
        res->slots[j] = w[m];
    }
    res->n_selected = m;
    res->objective = in->objective;
    if (in->objective == SEL_OBJECTIVE_NEED) {
        res->need_covered = sel_need_cover(c, bits);
        res->need_total = ws->g_total;
        res->grid_cells = ws->g_cells;
        res->grid_dropped = ws->g_dropped;
    }
    res->evaluations = evals;
    res->deadline_hit = c->deadline_hit;
    res->elapsed_ns = -1;
}

int sel_solve(const sel_instance_t *in, const sel_params_t *p, sel_workspace_t *ws, sel_result_t *res)
{
    if (!in || !p || !ws || !res || !params_ok(p))
        return CP_ERR_ARG;
    int rc = sel_validate(in, NULL, 0);
    if (rc != CP_OK)
        return rc;
    const int64_t t0 = p->now_ns ? p->now_ns(p->clock_ctx) : 0;
    sel_params_t q = *p;
    sel_ctx_t c;
    init_ctx(&c, in, &q, ws);
    scale_ga(&q, ws->n_cand);
    uint64_t bits = 0;
    int sel_opt = 0;
    switch (p->algo) {
    case SEL_ALGO_GA: bits = sel_ga_select(&c); break;
    case SEL_ALGO_EXACT: rc = sel_exact(&c, &bits, &sel_opt); break;
    case SEL_ALGO_ENUM: rc = sel_enumerate(&c, &bits, &sel_opt); break;
    case SEL_ALGO_GREEDY: bits = sel_greedy(&c); break;
    default: bits = sel_baseline(&c, p->algo); break;
    }
    if (rc != CP_OK)
        return rc;
    int32_t w[SEL_MAX_SELECT];
    int alloc_opt = 0;
    switch (p->alloc) {
    case SEL_ALLOC_EXACT:
        (void)sel_alloc_exact(&c, bits, w);
        alloc_opt = 1;
        break;
    case SEL_ALLOC_GA: (void)sel_ga_alloc(&c, bits, w); break;
    case SEL_ALLOC_UNIFORM: sel_alloc_uniform(&c, bits, w); break;
    default: sel_alloc_random(&c, bits, w); break;
    }
    report(&c, bits, w, res);
    res->select_optimal = sel_opt && !c.deadline_hit;
    res->alloc_optimal = alloc_opt;
    if (p->now_ns)
        res->elapsed_ns = p->now_ns(p->clock_ctx) - t0;
    return CP_OK;
}

int sel_evaluate(const sel_instance_t *in, const int32_t *ids, int n, const int32_t *slots, sel_workspace_t *ws,
                 sel_result_t *res)
{
    if (!in || !ws || !res || n < 0 || (n > 0 && !ids))
        return CP_ERR_ARG;
    int rc = sel_validate(in, NULL, 0);
    if (rc != CP_OK)
        return rc;
    if (n > in->M)
        return CP_ERR_RANGE;
    sel_params_t p;
    sel_params_defaults(&p);
    sel_ctx_t c;
    init_ctx(&c, in, &p, ws);
    uint64_t bits = 0;
    int where[SEL_MAX_SELECT];                /* ids[t] is candidate where[t] */
    for (int t = 0; t < n; t++) {
        where[t] = -1;
        for (int k = 0; k < ws->n_cand; k++)
            if (in->vehicles[ws->vidx[k]].id == ids[t])
                where[t] = k;
        if (where[t] < 0 || (bits >> where[t] & 1))
            return CP_ERR_RANGE;
        bits |= (uint64_t)1 << where[t];
    }
    int32_t w[SEL_MAX_SELECT];
    if (slots) {
        int64_t sum = 0;
        for (int t = 0; t < n; t++) {
            if (slots[t] < 0)
                return CP_ERR_RANGE;
            sum += slots[t];
            /* position of candidate where[t] in bit order */
            w[sel_popcount(bits & (((uint64_t)1 << where[t]) - 1))] = slots[t];
        }
        if (sum > in->rb.slots)
            return CP_ERR_RANGE;
    } else {
        (void)sel_alloc_exact(&c, bits, w);
    }
    report(&c, bits, w, res);
    res->evaluations = 1;
    res->alloc_optimal = slots == NULL;
    return CP_OK;
}
