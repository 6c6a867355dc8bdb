/* The paper's genetic algorithm ("We have used Genetic Algorithm to solve
 * optimization problems (falpha) and (fw)", section "Optimization Problem"),
 * for both steps of docs/selection.md.
 *
 * Step 1: a chromosome is a bitset over the feasible candidates (one
 * uint64_t fits SEL_MAX_VEHICLES); binary tournaments, uniform crossover,
 * flip/swap mutation, repair to |S| <= M by clearing random members, two
 * elites; a child already evaluated (the memo) is mutated again, up to
 * twice, to keep the search moving; optionally stops after a stall. Above
 * SEL_GA_SEED_ABOVE candidates the first individual is the greedy set (the
 * rest are random), so the search starts from a good set on large instances.
 * Step 2: a chromosome is the slot vector w of the selected helpers,
 * repaired to 0 <= w_i <= slots needed to carry the demand and sum w <= slots.
 * Both are anytime: every evaluation attempt passes sel_out_of_time, and the
 * best individual so far (at first the empty set / no slots, F = 0) is kept. */
#include <math.h>
#include <string.h>

#include "sel_priv.h"

/* Probabilities as thresholds on a raw 64-bit draw. */
#define P_CROSS (UINT64_C(15) << 60)      /* 15/16 */
#define P_MUT   (UINT64_C(7) << 60)       /* 7/16  */
#define N_ELITE 2
#define DUP_RETRIES 2                     /* re-mutate a child already evaluated */

/* Uniform in [0, n) by multiply-shift on 32 random bits (Lemire): one draw,
 * no division; the bias, below n / 2^32, is immaterial for n <= 2^16. */
static int rnd(sel_ctx_t *c, int n)
{
    return (int)(((cp_rng_u64(&c->ws->rng) >> 32) * (uint64_t)n) >> 32);
}

static int chance(sel_ctx_t *c, uint64_t threshold)
{
    return cp_rng_u64(&c->ws->rng) < threshold;
}

static int nth_bit(uint64_t x, int nth)
{
    for (; nth > 0; nth--)
        x &= x - 1;
    return __builtin_ctzll(x);
}

static uint64_t bit(int k)
{
    return (uint64_t)1 << k;
}

static uint64_t repair(sel_ctx_t *c, uint64_t x, int M)
{
    int pc = sel_popcount(x);
    for (; pc > M; pc--)
        x &= ~bit(nth_bit(x, rnd(c, pc)));
    return x;
}

/* Swap one member for a non-member (keeps |S|), or flip one bit. */
static uint64_t mutate(sel_ctx_t *c, uint64_t x, int n, int M, uint64_t all)
{
    const int pc = sel_popcount(x);
    if (pc > 0 && pc < n && (pc >= M || (cp_rng_u64(&c->ws->rng) >> 63))) {
        const int out = nth_bit(x, rnd(c, pc));
        const int in = nth_bit(all & ~x, rnd(c, n - pc));
        return (x & ~bit(out)) | bit(in);
    }
    return x ^ bit(rnd(c, n));
}

/* Binary tournament; both contestants from one 64-bit draw. */
static int tournament(sel_ctx_t *c, const double *fit, int n)
{
    const uint64_t r = cp_rng_u64(&c->ws->rng);
    const int a = (int)(((r >> 32) * (uint64_t)n) >> 32);
    const int b = (int)(((r & 0xffffffffu) * (uint64_t)n) >> 32);
    return fit[a] >= fit[b] ? a : b;
}

/* Indices of the best two of fit[0..n). */
static void top2(const double *fit, int n, int *i0, int *i1)
{
    *i0 = 0;
    *i1 = n > 1 ? 1 : 0;
    if (n > 1 && fit[1] > fit[0]) {
        *i0 = 1;
        *i1 = 0;
    }
    for (int i = 2; i < n; i++) {
        if (fit[i] > fit[*i0]) {
            *i1 = *i0;
            *i0 = i;
        } else if (fit[i] > fit[*i1]) {
            *i1 = i;
        }
    }
}

uint64_t sel_ga_select(sel_ctx_t *c)
{
    sel_workspace_t *ws = c->ws;
    const int n = ws->n_cand, P = c->p->pop;
    const int M = c->inst->M < n ? c->inst->M : n;
    if (n == 0 || M == 0)
        return 0;
    const uint64_t all = n == 64 ? ~(uint64_t)0 : bit(n) - 1;
    uint64_t best = 0;
    double best_f = 0.0;
    for (int i = 0; i < P; i++) {
        uint64_t x = 0;
        if (i == 0 && n > SEL_GA_SEED_ABOVE) {
            x = sel_greedy(c);                /* checks the deadline itself */
            if (c->deadline_hit && x == 0)
                return best;
        } else {
            if (sel_out_of_time(c))
                return best;
            for (int want = 1 + rnd(c, M); sel_popcount(x) < want;)
                x |= bit(rnd(c, n));
        }
        ws->pop[0][i] = x;
        ws->fit[0][i] = sel_objective(c, x);
        if (ws->fit[0][i] > best_f) {
            best_f = ws->fit[0][i];
            best = x;
        }
    }
    int cur = 0, stall = 0;
    for (int g = 0; g < c->p->generations; g++) {
        const int nx = 1 - cur;
        const double before = best_f;
        int e0, e1;
        top2(ws->fit[cur], P, &e0, &e1);
        ws->pop[nx][0] = ws->pop[cur][e0];
        ws->fit[nx][0] = ws->fit[cur][e0];
        ws->pop[nx][1] = ws->pop[cur][e1];
        ws->fit[nx][1] = ws->fit[cur][e1];
        for (int i = N_ELITE; i < P; i++) {
            if (sel_out_of_time(c))
                return best;
            const uint64_t a = ws->pop[cur][tournament(c, ws->fit[cur], P)];
            const uint64_t b = ws->pop[cur][tournament(c, ws->fit[cur], P)];
            /* one draw decides crossover (top 4 bits) and mutation (next 4) */
            const uint64_t dice = cp_rng_u64(&ws->rng);
            uint64_t x = a;
            if (dice < P_CROSS)
                x = (a & b) | (cp_rng_u64(&ws->rng) & (a ^ b));   /* uniform crossover */
            if (dice << 4 < P_MUT)
                x = mutate(c, x, n, M, all);
            x = repair(c, x & all, M);
            for (int r = 0; r < DUP_RETRIES && sel_seen(c, x); r++)
                x = repair(c, mutate(c, x, n, M, all), M);
            ws->pop[nx][i] = x;
            ws->fit[nx][i] = sel_objective(c, x);
            if (ws->fit[nx][i] > best_f) {
                best_f = ws->fit[nx][i];
                best = x;
            }
        }
        cur = nx;
        stall = best_f > before ? 0 : stall + 1;
        if (c->p->stall_generations > 0 && stall >= c->p->stall_generations)
            break;
    }
    return best;
}

/* ---- step 2 ------------------------------------------------------------- */

static void arepair(sel_ctx_t *c, int32_t *w, const int32_t *need, int m)
{
    int64_t sum = 0;
    for (int t = 0; t < m; t++) {
        if (w[t] < 0)
            w[t] = 0;
        if (w[t] > need[t])
            w[t] = need[t];
        sum += w[t];
    }
    for (int64_t excess = sum - c->inst->rb.slots; excess > 0;) {
        const int t = rnd(c, m);
        if (w[t] == 0)
            continue;
        const int32_t d = (int32_t)cp_rng_range(&c->ws->rng, 1, w[t] < excess ? w[t] : excess);
        w[t] -= d;
        excess -= d;
    }
}

static double aeval(sel_ctx_t *c, uint64_t bits, const int32_t *w)
{
    c->ws->evals++;
    return sel_F2(c, bits, w);
}

double sel_ga_alloc(sel_ctx_t *c, uint64_t bits, int32_t *w)
{
    sel_workspace_t *ws = c->ws;
    const int m = sel_popcount(bits), P = c->p->pop;
    const int32_t S = c->inst->rb.slots;
    int32_t need[SEL_MAX_SELECT];
    int t = 0;
    for (uint64_t b = bits; b; b &= b - 1, t++) {
        const int k = __builtin_ctzll(b);
        const double nd = ceil(c->inst->vehicles[ws->vidx[k]].demand_bits / ws->cap_bits[k]);
        need[t] = nd < (double)S ? (int32_t)nd : S;
    }
    for (t = 0; t < m; t++)
        w[t] = 0;
    double best_f = sel_F2(c, bits, w);
    if (m == 0 || S == 0)
        return best_f;
    int filled = 0;
    for (; filled < P; filled++) {
        if (sel_out_of_time(c))
            return best_f;
        int32_t *x = ws->apop[0][filled];
        for (t = 0; t < m; t++)
            x[t] = (int32_t)cp_rng_range(&ws->rng, 0, need[t]);
        arepair(c, x, need, m);
        ws->afit[0][filled] = aeval(c, bits, x);
        if (ws->afit[0][filled] > best_f) {
            best_f = ws->afit[0][filled];
            memcpy(w, x, (size_t)m * sizeof *w);
        }
    }
    int cur = 0;
    for (int g = 0; g < c->p->generations; g++) {
        const int nx = 1 - cur;
        int e0, e1;
        top2(ws->afit[cur], P, &e0, &e1);
        memcpy(ws->apop[nx][0], ws->apop[cur][e0], sizeof ws->apop[0][0]);
        memcpy(ws->apop[nx][1], ws->apop[cur][e1], sizeof ws->apop[0][0]);
        ws->afit[nx][0] = ws->afit[cur][e0];
        ws->afit[nx][1] = ws->afit[cur][e1];
        for (int i = N_ELITE; i < P; i++) {
            if (sel_out_of_time(c))
                return best_f;
            const int32_t *a = ws->apop[cur][tournament(c, ws->afit[cur], P)];
            const int32_t *b = ws->apop[cur][tournament(c, ws->afit[cur], P)];
            int32_t *x = ws->apop[nx][i];
            const int cross = chance(c, P_CROSS);
            for (t = 0; t < m; t++)
                x[t] = cross && (cp_rng_u64(&ws->rng) & 1) ? b[t] : a[t];
            if (chance(c, P_MUT)) {
                t = rnd(c, m);
                const double r = cp_rng_uniform(&ws->rng);
                if (r < 1.0 / 3)
                    x[t] = (int32_t)cp_rng_range(&ws->rng, 0, need[t]);        /* reset */
                else if (r < 2.0 / 3)
                    x[t] = (cp_rng_u64(&ws->rng) & 1) ? need[t] : 0;          /* to a bound */
                else {                                                         /* small step */
                    const int32_t step = need[t] / 8 > 1 ? need[t] / 8 : 1;
                    x[t] += (int32_t)cp_rng_range(&ws->rng, -step, step);
                }
            }
            arepair(c, x, need, m);
            ws->afit[nx][i] = aeval(c, bits, x);
            if (ws->afit[nx][i] > best_f) {
                best_f = ws->afit[nx][i];
                memcpy(w, x, (size_t)m * sizeof *w);
            }
        }
        cur = nx;
    }
    return best_f;
}
