/* Greedy selection and the paper's selection baselines (docs/selection.md section 8):
 * random (seeded), nearest (close-car), farthest (far-car),
 * slowest (slow-car), each over the feasible candidates. */
#include "sel_priv.h"

static uint64_t bit(int k)
{
    return (uint64_t)1 << k;
}

/* Adds the candidate with the best objective while it improves, up to M.
 * At the deadline it keeps the best addition seen in the current round. */
uint64_t sel_greedy(sel_ctx_t *c)
{
    if (c->inst->objective == SEL_OBJECTIVE_NEED && !c->p->joint)
        return sel_need_greedy(c);            /* the same rule, on incremental gains */
    const int n = c->ws->n_cand;
    uint64_t bits = 0;
    double val = 0.0;
    for (int s = 0; s < c->inst->M && !c->deadline_hit; s++) {
        int best_k = -1;
        double best_v = val;
        for (int k = 0; k < n; k++) {
            if (bits & bit(k))
                continue;
            if (sel_out_of_time(c))           /* one tick per evaluation attempt */
                break;
            const double v = sel_objective(c, bits | bit(k));
            if (v > best_v) {
                best_v = v;
                best_k = k;
            }
        }
        if (best_k < 0)
            break;
        bits |= bit(best_k);
        val = best_v;
    }
    return bits;
}

/* Does candidate a come before b under the baseline's order? */
static int before(const sel_ctx_t *c, sel_algo_t algo, int a, int b)
{
    const sel_vehicle_t *va = &c->inst->vehicles[c->ws->vidx[a]];
    const sel_vehicle_t *vb = &c->inst->vehicles[c->ws->vidx[b]];
    double ka = 0, kb = 0;
    switch (algo) {
    case SEL_ALGO_NEAREST: ka = va->x; kb = vb->x; break;
    case SEL_ALGO_FARTHEST: ka = -va->x; kb = -vb->x; break;
    default: ka = va->speed_mps; kb = vb->speed_mps; break;
    }
    return ka < kb || (ka == kb && va->id < vb->id);
}

/* Random: a partial Fisher-Yates shuffle of the feasible candidates drawn
 * from ws->rng, which sel_solve seeds with p->seed at the start of every
 * solve: the same seed gives the same set, so a caller that wants a fresh
 * draw per decision passes a fresh seed (sel_cycle_seed). */
uint64_t sel_baseline(sel_ctx_t *c, sel_algo_t algo)
{
    const int n = c->ws->n_cand, M = c->inst->M;
    uint64_t bits = 0;
    if (algo == SEL_ALGO_RANDOM) {
        int16_t *pool = c->ws->order;          /* partial Fisher-Yates */
        for (int k = 0; k < n; k++)
            pool[k] = (int16_t)k;
        for (int s = 0; s < M && s < n; s++) {
            const int j = (int)cp_rng_range(&c->ws->rng, s, n - 1);
            const int16_t t = pool[s];
            pool[s] = pool[j];
            pool[j] = t;
            bits |= bit(pool[s]);
        }
        return bits;
    }
    for (int s = 0; s < M; s++) {
        int pick = -1;
        for (int k = 0; k < n; k++) {
            if ((bits & bit(k)) || (algo == SEL_ALGO_NEAREST && c->inst->vehicles[c->ws->vidx[k]].x < 0))
                continue;
            if (pick < 0 || before(c, algo, k, pick))
                pick = k;
        }
        if (pick < 0)
            break;
        bits |= bit(pick);
    }
    return bits;
}
