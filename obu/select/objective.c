/* The objectives of docs/selection.md: the paper's coverage f1 (sum and
 * union, q-weighted), blur f2 and F1, the need mode's F1 (need.c computes G),
 * goodput/energy F2 with its fixed throughput reference and its exact
 * separable-concave allocation, the allocation baselines, and the evaluation
 * memo and deadline check every solver shares.
 *
 * Candidate k (feasible candidates sorted by interval start) is bit k of a
 * uint64_t set, so walking the bits in order visits intervals sorted by start. */
#include <math.h>
#include <string.h>

#include "sel_priv.h"

int sel_popcount(uint64_t x)
{
    return __builtin_popcountll(x);
}

static double blur_px(const sel_instance_t *in, double speed)
{
    const sel_camera_t *cam = &in->camera;
    return speed * cam->exposure_s * cam->focal_m / (cam->depth_m * cam->pixel_m);
}

void sel_prepare(const sel_instance_t *in, sel_workspace_t *ws)
{
    int n = 0;
    const double a = in->decay_per_m;
    const double b_ref = blur_px(in, in->blur_ref_speed_mps);
    for (int i = 0; i < in->n_vehicles; i++) {
        const sel_vehicle_t *v = &in->vehicles[i];
        if (!v->candidate || !(v->mean_delay_ms <= in->max_delay_ms))
            continue;
        double lo, hi;
        (void)sel_interval(in, i, &lo, &hi);
        /* insertion by (lo, hi, id) */
        int k = n++;
        while (k > 0) {
            const int pv = ws->vidx[k - 1];
            const double plo = ws->lo[k - 1], phi = ws->hi[k - 1];
            if (plo < lo || (plo == lo && (phi < hi || (phi == hi && in->vehicles[pv].id < v->id))))
                break;
            ws->vidx[k] = ws->vidx[k - 1];
            ws->lo[k] = plo;
            ws->hi[k] = phi;
            k--;
        }
        ws->vidx[k] = (int16_t)i;
        ws->lo[k] = lo;
        ws->hi[k] = hi;
    }
    ws->n_cand = n;
    ws->M = in->M;
    for (int k = 0; k < n; k++) {
        const sel_vehicle_t *v = &in->vehicles[ws->vidx[k]];
        ws->elo[k] = exp(-a * ws->lo[k]);
        ws->ehi[k] = exp(-a * ws->hi[k]);
        ws->q[k] = in->channel_aware ? 1.0 - v->beta : 1.0;
        ws->blur_px[k] = blur_px(in, v->speed_mps);
        ws->cost[k] = in->M > 0 ? in->weights.blur * ws->blur_px[k] / ((double)in->M * b_ref) : 0.0;
        ws->cap_bits[k] = in->rb.slot_bits * (1.0 - v->beta);
        ws->power_w[k] = pow(10.0, (v->tx_power_dbm - 30.0) / 10.0);
    }
    /* Throughput reference: what M helpers of the candidates' mean demand
     * ask for, fixed for the instance, so recruiting fewer helpers cannot
     * raise the delivered share (docs/selection.md section 5). */
    double dsum = 0;
    for (int k = 0; k < n; k++)
        dsum += in->vehicles[ws->vidx[k]].demand_bits;
    const int m_eff = in->M < n ? in->M : n;
    ws->thr_ref_bps = n > 0 ? (double)m_eff * (dsum / n) / in->rb.period_s : 0.0;
    if (in->objective == SEL_OBJECTIVE_NEED)
        sel_need_prepare(in, ws);
    ws->evals = 0;
    memset(ws->cache_stamp, 0, sizeof ws->cache_stamp);
    ws->stamp = 1;
}

/* a * f1 of the plain union (every q = 1): merge the start-sorted intervals. */
static double cover_union1(const sel_workspace_t *ws, uint64_t bits)
{
    double sum = 0, cur_hi = -1, e_lo = 0, e_hi = 0;
    while (bits) {
        const int k = __builtin_ctzll(bits);
        bits &= bits - 1;
        if (ws->lo[k] > cur_hi) {
            sum += e_lo - e_hi;
            e_lo = ws->elo[k];
            e_hi = ws->ehi[k];
            cur_hi = ws->hi[k];
        } else if (ws->hi[k] > cur_hi) {
            e_hi = ws->ehi[k];
            cur_hi = ws->hi[k];
        }
    }
    return sum + e_lo - e_hi;
}

/* a * f1 of the q-weighted union: integral of g (1 - prod (1 - q_i)) over the
 * elementary segments between the members' end points. */
static double cover_union_q(const sel_ctx_t *c, uint64_t bits)
{
    const sel_workspace_t *ws = c->ws;
    double pts[2 * SEL_MAX_SELECT], eps[2 * SEL_MAX_SELECT];
    int mem[SEL_MAX_SELECT], m = 0, np = 0;
    for (uint64_t b = bits; b && m < SEL_MAX_SELECT; b &= b - 1) {
        const int k = __builtin_ctzll(b);
        mem[m++] = k;
        const double v[2] = {ws->lo[k], ws->hi[k]}, e[2] = {ws->elo[k], ws->ehi[k]};
        for (int t = 0; t < 2; t++) {
            int j = np++;
            while (j > 0 && pts[j - 1] > v[t]) {
                pts[j] = pts[j - 1];
                eps[j] = eps[j - 1];
                j--;
            }
            pts[j] = v[t];
            eps[j] = e[t];
        }
    }
    double sum = 0;
    for (int s = 0; s + 1 < np; s++) {
        if (!(pts[s + 1] > pts[s]))
            continue;
        double miss = 1.0;
        for (int t = 0; t < m; t++)
            if (ws->lo[mem[t]] <= pts[s] && ws->hi[mem[t]] >= pts[s + 1])
                miss *= 1.0 - ws->q[mem[t]];
        sum += (1.0 - miss) * (eps[s] - eps[s + 1]);
    }
    return sum;
}

double sel_cover(const sel_ctx_t *c, uint64_t bits)
{
    const sel_workspace_t *ws = c->ws;
    if (c->inst->coverage == SEL_COVERAGE_SUM) {
        double sum = 0;
        for (; bits; bits &= bits - 1) {
            const int k = __builtin_ctzll(bits);
            sum += ws->q[k] * (ws->elo[k] - ws->ehi[k]);
        }
        return sum;
    }
    return c->all_q_one ? cover_union1(ws, bits) : cover_union_q(c, bits);
}

double sel_F1(sel_ctx_t *c, uint64_t bits)
{
    double cost = 0;
    c->ws->evals++;
    if (c->inst->objective == SEL_OBJECTIVE_NEED)
        return c->ws->g_total > 0 ? c->inst->weights.coverage * sel_need_cover(c, bits) / c->ws->g_total : 0.0;
    for (uint64_t b = bits; b; b &= b - 1)
        cost += c->ws->cost[__builtin_ctzll(b)];
    return c->inst->weights.coverage * sel_cover(c, bits) - cost;
}

double sel_F2(const sel_ctx_t *c, uint64_t bits, const int32_t *w)
{
    const sel_instance_t *in = c->inst;
    const double D = c->ws->thr_ref_bps;
    double zeta = 0, energy = 0;
    int t = 0;
    for (; bits; bits &= bits - 1, t++) {
        const int k = __builtin_ctzll(bits);
        const double dem = in->vehicles[c->ws->vidx[k]].demand_bits;
        const double got = (double)w[t] * c->ws->cap_bits[k];
        zeta += (got < dem ? got : dem) / in->rb.period_s;
        energy += (double)w[t] * c->ws->power_w[k] * in->rb.slot_s;
    }
    double F2 = D > 0 ? in->weights.throughput * zeta / D : 0.0;
    if (in->rb.slots > 0)
        F2 -= in->weights.energy * energy / ((double)in->rb.slots * SEL_P_MAX_W * in->rb.slot_s);
    return F2;
}

/* Exact step 2. Each helper's F2 term is concave piecewise linear in w_i: a
 * constant gain per full slot up to floor(demand / cap), one partial slot,
 * then pure energy cost. Filling the positive pieces by decreasing per-slot
 * gain within the slot budget is therefore optimal. */
double sel_alloc_exact(const sel_ctx_t *c, uint64_t bits, int32_t *w)
{
    const sel_instance_t *in = c->inst;
    const double D = c->ws->thr_ref_bps;
    const double e_norm = in->rb.slots > 0 ? in->weights.energy / ((double)in->rb.slots * SEL_P_MAX_W) : 0.0;
    double gain[2 * SEL_MAX_SELECT];
    int32_t count[2 * SEL_MAX_SELECT];
    int8_t who[2 * SEL_MAX_SELECT];
    int np = 0, t = 0;
    for (uint64_t b = bits; b; b &= b - 1, t++) {
        const int k = __builtin_ctzll(b);
        w[t] = 0;
        if (D <= 0)
            continue;
        const double dem = in->vehicles[c->ws->vidx[k]].demand_bits, cap = c->ws->cap_bits[k];
        const double per_bit = in->weights.throughput / (in->rb.period_s * D);
        const double cost = e_norm * c->ws->power_w[k];
        const double full = floor(dem / cap);
        const double rest = dem - full * cap;
        const double pg[2] = {per_bit * cap - cost, per_bit * rest - cost};
        const double pc[2] = {full < (double)in->rb.slots ? full : (double)in->rb.slots, rest > 0 ? 1.0 : 0.0};
        for (int s = 0; s < 2; s++) {
            if (!(pg[s] > 0) || pc[s] < 1)
                continue;
            int j = np++;
            while (j > 0 && gain[j - 1] < pg[s]) {
                gain[j] = gain[j - 1];
                count[j] = count[j - 1];
                who[j] = who[j - 1];
                j--;
            }
            gain[j] = pg[s];
            count[j] = (int32_t)pc[s];
            who[j] = (int8_t)t;
        }
    }
    int32_t left = in->rb.slots;
    for (int j = 0; j < np && left > 0; j++) {
        const int32_t take = count[j] < left ? count[j] : left;
        w[who[j]] += take;
        left -= take;
    }
    return sel_F2(c, bits, w);
}

/* Ranks of the members by id (0 = lowest id), in bit order. */
static int id_ranks(const sel_ctx_t *c, uint64_t bits, int *rank)
{
    int32_t ids[SEL_MAX_SELECT];
    int m = 0;
    for (; bits && m < SEL_MAX_SELECT; bits &= bits - 1)
        ids[m++] = c->inst->vehicles[c->ws->vidx[__builtin_ctzll(bits)]].id;
    for (int a = 0; a < m; a++) {
        rank[a] = 0;
        for (int b = 0; b < m; b++)
            rank[a] += ids[b] < ids[a];
    }
    return m;
}

void sel_alloc_uniform(const sel_ctx_t *c, uint64_t bits, int32_t *w)
{
    int rank[SEL_MAX_SELECT];
    const int m = id_ranks(c, bits, rank);
    if (m == 0)
        return;
    const int32_t base = c->inst->rb.slots / m, extra = c->inst->rb.slots % m;
    for (int t = 0; t < m; t++)
        w[t] = base + (rank[t] < extra ? 1 : 0);
}

void sel_alloc_random(const sel_ctx_t *c, uint64_t bits, int32_t *w)
{
    const int m = sel_popcount(bits);
    for (int t = 0; t < m; t++)
        w[t] = 0;
    if (m == 0)
        return;
    for (int32_t s = 0; s < c->inst->rb.slots; s++)
        w[cp_rng_range(&c->ws->rng, 0, m - 1)]++;
}

double sel_value(sel_ctx_t *c, uint64_t bits)
{
    double v = sel_F1(c, bits);
    if (c->p->joint)
        v += sel_alloc_exact(c, bits, c->ws->slots);
    return v;
}

double sel_f1_metres(sel_ctx_t *c, uint64_t bits)
{
    const double a = c->inst->decay_per_m;
    if (a > 0)
        return sel_cover(c, bits) / a;
    /* g = 1: with e(x) = -x in place of exp(-a x) the cover sums are lengths. */
    sel_workspace_t *ws = c->ws;
    for (int k = 0; k < ws->n_cand; k++) {
        ws->elo[k] = -ws->lo[k];
        ws->ehi[k] = -ws->hi[k];
    }
    const double len = sel_cover(c, bits);
    for (int k = 0; k < ws->n_cand; k++)
        ws->elo[k] = ws->ehi[k] = 1.0;
    return len;
}

static unsigned slot_of(uint64_t bits)    /* Fibonacci hashing into the memo */
{
    _Static_assert(SEL_CACHE_SIZE == 1 << 10, "hash width");
    return (unsigned)((bits * 0x9E3779B97F4A7C15ULL) >> (64 - 10));
}

int sel_seen(const sel_ctx_t *c, uint64_t bits)
{
    const unsigned h = slot_of(bits);
    return c->ws->cache_stamp[h] == c->ws->stamp && c->ws->cache_key[h] == bits;
}

double sel_objective(sel_ctx_t *c, uint64_t bits)
{
    sel_workspace_t *ws = c->ws;
    const unsigned h = slot_of(bits);
    if (sel_seen(c, bits))
        return ws->cache_val[h];
    const double v = sel_value(c, bits);
    ws->cache_stamp[h] = ws->stamp;
    ws->cache_key[h] = bits;
    ws->cache_val[h] = v;
    return v;
}

int sel_out_of_time(sel_ctx_t *c)
{
    if (c->deadline_hit)
        return 1;
    if (!c->p->now_ns || ++c->ticks < c->next_check)
        return 0;
    c->next_check = c->ticks + c->p->check_every;
    if (c->p->now_ns(c->p->clock_ctx) >= c->p->deadline_ns - c->p->margin_ns)
        c->deadline_hit = 1;
    return c->deadline_hit;
}
