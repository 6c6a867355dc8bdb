/* Exact step-1 solvers for docs/selection.md (and the joint problem by
 * enumeration):
 *  - sum coverage: F1 is modular, so the best M positive singletons;
 *  - union coverage with every q = 1: dynamic programming over the intervals
 *    sorted by end. Some optimum has no nested intervals (a nested one adds no
 *    coverage and costs blur), and along such a chain the new coverage of j
 *    after i is exactly [max(lo_j, hi_i), hi_j]; on any other chain that term
 *    under-counts, so the DP maximum is the optimum. O(M N^2);
 *  - union coverage with q < 1 (channel-aware): branch and bound, bounding
 *    with the best remaining singletons (the coverage is submodular);
 *  - need mode: branch and bound on G, bounding a node S by G(S) plus the
 *    best M - |S| marginal gains of the remaining candidates given S (G is
 *    monotone submodular, so no completion can gain more);
 *  - exhaustive enumeration (the reference, and the joint optimum). */
#include <math.h>

#include "sel_priv.h"

static uint64_t bit(int k)
{
    return (uint64_t)1 << k;
}

static double single(const sel_ctx_t *c, int k)
{
    const sel_workspace_t *ws = c->ws;
    return c->inst->weights.coverage * ws->q[k] * (ws->elo[k] - ws->ehi[k]) - ws->cost[k];
}

/* ws->order = candidates by decreasing singleton value; returns how many are positive. */
static int order_by_single(sel_ctx_t *c)
{
    sel_workspace_t *ws = c->ws;
    int npos = 0;
    for (int k = 0; k < ws->n_cand; k++) {
        const double v = single(c, k);
        ws->gain[0][k] = v;
        int j = k;
        while (j > 0 && ws->gain[0][ws->order[j - 1]] < v) {
            ws->order[j] = ws->order[j - 1];
            j--;
        }
        ws->order[j] = (int16_t)k;
        npos += v > 0;
    }
    return npos;
}

static uint64_t top_singles(sel_ctx_t *c)
{
    const int npos = order_by_single(c);
    uint64_t bits = 0;
    for (int j = 0; j < npos && j < c->inst->M; j++)
        bits |= bit(c->ws->order[j]);
    c->ws->evals += c->ws->n_cand;
    return bits;
}

static uint64_t interval_dp(sel_ctx_t *c)
{
    sel_workspace_t *ws = c->ws;
    const int n = ws->n_cand, M = c->inst->M < n ? c->inst->M : n;
    const double wc = c->inst->weights.coverage;
    for (int k = 0; k < n; k++) {            /* order by (hi, lo) */
        int j = k;
        while (j > 0 && (ws->hi[ws->order[j - 1]] > ws->hi[k] ||
                         (ws->hi[ws->order[j - 1]] == ws->hi[k] && ws->lo[ws->order[j - 1]] > ws->lo[k]))) {
            ws->order[j] = ws->order[j - 1];
            j--;
        }
        ws->order[j] = (int16_t)k;
    }
    double best = 0.0;
    int best_s = 0, best_j = -1;
    for (int j = 0; j < n && M >= 1; j++) {
        const int k = ws->order[j];
        ws->dp[1][j] = wc * (ws->elo[k] - ws->ehi[k]) - ws->cost[k];
        ws->parent[1][j] = -1;
        if (ws->dp[1][j] > best) {
            best = ws->dp[1][j];
            best_s = 1;
            best_j = j;
        }
    }
    for (int s = 2; s <= M; s++) {
        for (int j = 0; j < n; j++) {
            const int k = ws->order[j];
            double v = -INFINITY;
            int16_t par = -1;
            for (int i = s - 2; i < j; i++) {
                const int ki = ws->order[i];
                const double from = ws->lo[k] >= ws->hi[ki] ? ws->elo[k] : ws->ehi[ki];
                const double cand = ws->dp[s - 1][i] + wc * (from - ws->ehi[k]);
                if (cand > v) {
                    v = cand;
                    par = (int16_t)i;
                }
            }
            ws->dp[s][j] = v - ws->cost[k];
            ws->parent[s][j] = par;
            if (par >= 0 && ws->dp[s][j] > best) {
                best = ws->dp[s][j];
                best_s = s;
                best_j = j;
            }
        }
    }
    ws->evals += (int64_t)M * n;
    uint64_t bits = 0;
    for (int s = best_s, j = best_j; s >= 1 && j >= 0; j = ws->parent[s][j], s--)
        bits |= bit(ws->order[j]);
    return bits;
}

typedef struct {
    double best;
    uint64_t best_bits;
    double prefix[SEL_MAX_VEHICLES + 1];   /* sums of the positive singletons in order */
    int npos;
} bnb_t;

static void bnb(sel_ctx_t *c, bnb_t *b, int pos, uint64_t bits, int count, double val)
{
    const int n = c->ws->n_cand;
    if (val > b->best) {
        b->best = val;
        b->best_bits = bits;
    }
    if (count >= c->inst->M || pos >= n || pos >= b->npos)
        return;                               /* no positive singleton is left */
    const int hi = pos + c->inst->M - count < b->npos ? pos + c->inst->M - count : b->npos;
    if (val + b->prefix[hi] - b->prefix[pos] <= b->best + 1e-12 || sel_out_of_time(c))
        return;
    const uint64_t with = bits | bit(c->ws->order[pos]);
    bnb(c, b, pos + 1, with, count + 1, sel_F1(c, with));
    bnb(c, b, pos + 1, bits, count, val);
}

static uint64_t branch_and_bound(sel_ctx_t *c)
{
    bnb_t b;
    const uint64_t start = sel_greedy(c);     /* incumbent */
    b.best_bits = start;
    b.best = sel_F1(c, start);
    b.npos = order_by_single(c);
    b.prefix[0] = 0;
    for (int j = 0; j < b.npos; j++)
        b.prefix[j + 1] = b.prefix[j] + c->ws->gain[0][c->ws->order[j]];
    bnb(c, &b, 0, 0, 0, 0.0);
    return b.best_bits;
}

typedef struct {
    double best;
    uint64_t best_bits;
    int nord;                                 /* candidates with a positive singleton gain */
} need_bnb_t;

static void need_bnb(sel_ctx_t *c, need_bnb_t *b, int pos, uint64_t bits, int count, double val, double *save)
{
    sel_workspace_t *ws = c->ws;
    if (val > b->best) {
        b->best = val;
        b->best_bits = bits;
    }
    const int room = c->inst->M - count;
    if (room <= 0 || pos >= b->nord || sel_out_of_time(c))
        return;
    double top[SEL_MAX_SELECT];               /* the best `room` gains, decreasing */
    int nt = 0;
    double g_pos = 0;
    for (int j = pos; j < b->nord; j++) {
        const double g = sel_need_gain(ws, ws->order[j]);
        if (j == pos)
            g_pos = g;
        if (nt == room && !(g > top[nt - 1]))
            continue;
        int t = nt < room ? nt++ : nt - 1;
        while (t > 0 && top[t - 1] < g) {
            top[t] = top[t - 1];
            t--;
        }
        top[t] = g;
    }
    ws->evals += b->nord - pos;
    double bound = val;
    for (int t = 0; t < nt; t++)
        bound += top[t];
    if (bound <= b->best * (1 + 1e-12) + 1e-300)
        return;
    const int k = ws->order[pos];
    sel_need_add(ws, k, save);
    need_bnb(c, b, pos + 1, bits | bit(k), count + 1, val + g_pos, save + (ws->g_first[k + 1] - ws->g_first[k]));
    sel_need_undo(ws, k, save);
    need_bnb(c, b, pos + 1, bits, count, val, save);
}

static uint64_t need_branch_and_bound(sel_ctx_t *c)
{
    sel_workspace_t *ws = c->ws;
    if (!(c->inst->weights.coverage > 0) || !(ws->g_total > 0))
        return 0;
    need_bnb_t b;
    b.best_bits = sel_need_greedy(c);         /* incumbent */
    b.best = sel_need_cover(c, b.best_bits);
    b.nord = 0;
    for (int k = 0; k < ws->n_cand; k++) {    /* by decreasing singleton gain */
        const double v = sel_need_gain(ws, k);
        ws->gain[0][k] = v;
        if (!(v > 0))
            continue;
        int j = b.nord++;
        while (j > 0 && ws->gain[0][ws->order[j - 1]] < v) {
            ws->order[j] = ws->order[j - 1];
            j--;
        }
        ws->order[j] = (int16_t)k;
    }
    need_bnb(c, &b, 0, 0, 0, 0.0, ws->g_save);
    return b.best_bits;
}

int sel_enumerate(sel_ctx_t *c, uint64_t *best, int *optimal)
{
    const int n = c->ws->n_cand, M = c->inst->M < n ? c->inst->M : n;
    double total = 1, binom = 1;
    for (int s = 1; s <= M; s++) {
        binom = binom * (n - s + 1) / s;
        total += binom;
    }
    if (total > (double)SEL_ENUM_LIMIT)
        return CP_ERR_RANGE;
    double best_v = 0.0;
    *best = 0;
    *optimal = 1;
    for (int s = 1; s <= M; s++) {
        const uint64_t last = (n == 64 ? ~(uint64_t)0 : bit(n) - 1) & ~(bit(n - s) - 1);
        for (uint64_t x = bit(s) - 1;;) {
            if (sel_out_of_time(c)) {
                *optimal = 0;
                return CP_OK;
            }
            const double v = sel_value(c, x);
            if (v > best_v) {
                best_v = v;
                *best = x;
            }
            if (x == last)
                break;
            const uint64_t lowest = x & (~x + 1), r = x + lowest;   /* Gosper's hack */
            x = (((r ^ x) >> 2) / lowest) | r;
        }
    }
    return CP_OK;
}

int sel_exact(sel_ctx_t *c, uint64_t *best, int *optimal)
{
    if (c->p->joint)
        return sel_enumerate(c, best, optimal);
    *optimal = 1;
    if (c->inst->objective == SEL_OBJECTIVE_NEED) {
        *best = need_branch_and_bound(c);
        *optimal = !c->deadline_hit;
    } else if (c->inst->coverage == SEL_COVERAGE_SUM)
        *best = top_singles(c);
    else if (c->all_q_one)
        *best = interval_dp(c);
    else {
        *best = branch_and_bound(c);
        *optimal = !c->deadline_hit;
    }
    return CP_OK;
}
