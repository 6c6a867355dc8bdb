/* Mode 4 SPS: TS 36.213 14.1.1.6 candidate selection and the 36.321
 * 5.14.1.1 counter/keep logic; docs/sidelink.md sections 2.1 and 2.2. */
#include "sps.h"

#include <math.h>
#include <string.h>

#include "cp_err.h"
#include "pathloss.h"

void sl_sps_cfg_default(sl_sps_cfg_t *c, const sl_grid_t *g, double thresh_dbm)
{
    memset(c, 0, sizeof *c);
    c->n_subch = g->n_subch;
    c->t1 = 1;
    c->t2_max = SL_SPS_MAX_T2;
    for (int a = 0; a < 8; a++)
        for (int b = 0; b < 8; b++)
            c->thresh_dbm[a][b] = thresh_dbm;
    c->raise_db = 3.0;
    c->min_frac = 0.2;
    c->noise_dbm = g->noise_dbm;
    c->prob_keep = 0.0;   /* see highway_sim.c: tau = lambda */
    c->periods_ms[0] = 20;
    c->periods_ms[1] = 50;
    c->periods_ms[2] = 100;
    c->n_periods = 3;
}

double sl_sps_rsrp_index_dbm(int index)
{
    if (index <= 0)
        return -INFINITY;
    if (index >= 66)
        return INFINITY;
    return -128.0 + (index - 1) * 2.0;
}

int sl_sps_counter_draw(cp_rng_t *rng, int rri_ms)
{
    if (rri_ms >= 100)
        return (int)cp_rng_range(rng, 5, 15);
    if (rri_ms >= 50)
        return (int)cp_rng_range(rng, 10, 30);
    return (int)cp_rng_range(rng, 25, 75);
}

/* t mod m in [0, m): subframe numbers may be negative at start-up. */
static int pmod(int64_t t, int m)
{
    int64_t r = t % m;
    return (int)(r < 0 ? r + m : r);
}

/* Q of steps 5 and 6: 1/k for a period below 100 ms seen recently, else 1. */
static int q_count(int period_ms, int64_t age)
{
    if (period_ms < SL_P_STEP && age <= period_ms)
        return SL_P_STEP / period_ms;
    return 1;
}

/* Marks every candidate subframe y in [lo, hi] with y + j * p_tx == t for
 * some j in [0, c_resel - 1]; mark[] is indexed by y - lo. */
static void mark_hits(uint8_t *mark, int64_t lo, int64_t hi, int64_t t, int p_tx, int c_resel)
{
    for (int j = 0; j < c_resel; j++) {
        int64_t y = t - (int64_t)j * p_tx;
        if (y < lo)
            break;
        if (y <= hi)
            mark[y - lo] = 1;
    }
}

/* Orders candidates by (metric, random key). */
static int less(const sl_sps_work_t *w, int a, int b)
{
    if (w->metric[a] != w->metric[b])
        return w->metric[a] < w->metric[b];
    return w->key[a] < w->key[b];
}

/* Quickselect: moves the k smallest of v[0..n) to v[0..k) (any order), which
 * is all step 9 needs since the final pick is uniform over S_B. */
static void select_smallest(const sl_sps_work_t *w, int16_t *v, int n, int k)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        int16_t piv = v[lo + (hi - lo) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (less(w, v[i], piv))
                i++;
            while (less(w, piv, v[j]))
                j--;
            if (i <= j) {
                int16_t t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                j--;
            }
        }
        if (k - 1 <= j)
            hi = j;
        else if (k - 1 >= i)
            lo = i;
        else
            return;
    }
}

int sl_sps_select(const sl_sps_cfg_t *cfg, const sl_sps_req_t *req,
                  const sl_sense_t *sense, int n_sense,
                  const int64_t *own_tx, int n_own,
                  sl_sps_work_t *w, cp_rng_t *rng, sl_sps_pick_t *out)
{
    if (!cfg || !req || !w || !rng || !out || (n_sense > 0 && !sense) || (n_own > 0 && !own_tx))
        return CP_ERR_ARG;
    const int S = cfg->n_subch, L = req->l_subch;
    if (S < 1 || S > SL_MAX_SUBCH || L < 1 || L > S || req->rri_ms < 20 ||
        req->rri_ms > 1000 || req->prio < 1 || req->prio > 8 || req->c_resel < 1 ||
        cfg->t1 < 1 || cfg->t1 > 4 || cfg->t2_max < 20 || cfg->t2_max > SL_SPS_MAX_T2)
        return CP_ERR_RANGE;
    const int64_t n = req->now;
    int t2 = req->rri_ms < cfg->t2_max ? req->rri_ms : cfg->t2_max;
    if (t2 < 20)
        t2 = 20;
    const int64_t lo = n + cfg->t1, hi = n + t2;
    const int nsf = (int)(hi - lo + 1), nx = S - L + 1;
    const int m_total = nsf * nx;
    const int64_t w0 = n - SL_SENSE_WINDOW;   /* window [w0, n-1] */

    /* Step 2: sensing window, own subframes not monitored. */
    memset(w->unmonitored, 0, sizeof w->unmonitored);
    for (int i = 0; i < n_own; i++)
        if (own_tx[i] >= w0 && own_tx[i] < n)
            w->unmonitored[own_tx[i] - w0] = 1;
    /* Step 8 needs, per candidate, the linear average S-RSSI over the
     * monitored window subframes t = y - step * j; those are exactly the
     * window's subframes with t = y (mod step), so sums per phase suffice. */
    const int step = req->rri_ms >= SL_P_STEP ? SL_P_STEP : req->rri_ms;
    memset(w->phase_mw, 0, sizeof w->phase_mw);
    memset(w->phase_cnt, 0, sizeof w->phase_cnt);
    /* window offsets (t - w0) are the index of unmonitored[] and phase_of[];
     * one modulo per selection instead of one per sensed transmission */
    for (int o = 0, ph = pmod(w0, step); o < SL_SENSE_WINDOW; o++) {
        w->phase_of[o] = (uint8_t)ph;
        if (!w->unmonitored[o])
            w->phase_cnt[ph]++;
        if (++ph == step)
            ph = 0;
    }
    for (int i = 0; i < n_sense; i++) {
        const sl_sense_t *e = &sense[i];
        if (e->subframe < w0 || e->subframe >= n || w->unmonitored[e->subframe - w0])
            continue;
        if (e->subch < 0 || e->n_subch < 1 || e->subch + e->n_subch > S)
            continue;
        double p = sl_dbm_to_mw((double)e->rx_dbm);
        if (e->n_subch > 1)
            p /= e->n_subch;
        for (int k = e->subch; k < e->subch + e->n_subch; k++)
            w->phase_mw[w->phase_of[e->subframe - w0]][k] += p;
    }

    /* Step 5: half-duplex exclusion, per candidate subframe. */
    memset(w->hd, 0, sizeof w->hd);
    for (int i = 0; i < n_own; i++) {
        int64_t z = own_tx[i];
        if (z < w0 || z >= n)
            continue;
        for (int k = 0; k < cfg->n_periods; k++) {
            int per = cfg->periods_ms[k];
            int qn = q_count(per, n - z);
            for (int q = 1; q <= qn; q++)
                mark_hits(w->hd, lo, hi, z + (int64_t)per * q, req->rri_ms, req->c_resel);
        }
    }
    for (int i = 0; i < req->n_avoid; i++)
        if (req->avoid && req->avoid[i] >= lo && req->avoid[i] <= hi)
            w->hd[req->avoid[i] - lo] = 1;
    int n_hd = 0;
    for (int y = 0; y < nsf; y++)
        n_hd += w->hd[y] ? nx : 0;

    /* Step 6: each candidate's strongest reserving SCI, as the margin of
     * its PSSCH-RSRP over Th(prio_TX, prio_RX); a candidate is excluded at
     * a raise r while its margin exceeds r * 3 dB, so the loop of steps
     * 4-7 re-counts instead of re-scanning the history. */
    for (int c = 0; c < m_total; c++)
        w->marg[c] = -INFINITY;
    for (int i = 0; i < n_sense; i++) {
        const sl_sense_t *e = &sense[i];
        if (!e->decoded || e->rri_ms <= 0 || e->subframe < w0 || e->subframe >= n ||
            w->unmonitored[e->subframe - w0])
            continue;
        int prx = e->prio >= 1 && e->prio <= 8 ? e->prio : 8;
        float margin = (float)((double)e->rx_dbm - cfg->thresh_dbm[req->prio - 1][prx - 1]);
        if (!(margin > 0.0f))
            continue;   /* not above the unraised threshold: never excludes */
        int qn = q_count(e->rri_ms, n - e->subframe);
        int x0 = e->subch - L + 1, x1 = e->subch + e->n_subch - 1;   /* overlapping x */
        if (x0 < 0)
            x0 = 0;
        if (x1 > nx - 1)
            x1 = nx - 1;
        for (int q = 1; q <= qn; q++) {
            int64_t t = e->subframe + (int64_t)e->rri_ms * q;
            for (int j = 0; j < req->c_resel; j++) {
                int64_t y = t - (int64_t)j * req->rri_ms;
                if (y < lo)
                    break;
                if (y > hi)
                    continue;
                for (int x = x0; x <= x1; x++) {
                    float *mg = &w->marg[(y - lo) * nx + x];
                    if (margin > *mg)
                        *mg = margin;
                }
            }
        }
    }
    /* Steps 4 and 7: S_A, raised by 3 dB until 20 % of M_total remain. */
    int n_sa = 0, raises = 0, n_rsrp0 = 0;
    for (raises = 0; raises <= SL_SPS_MAX_RAISES; raises++) {
        const float raise = (float)(raises * cfg->raise_db);
        n_sa = 0;
        for (int c = 0; c < m_total; c++) {
            w->excl[c] = (uint8_t)(w->hd[c / nx] || w->marg[c] > raise);
            n_sa += !w->excl[c];
        }
        if (raises == 0)
            n_rsrp0 = m_total - n_hd - n_sa;
        if ((double)n_sa >= cfg->min_frac * m_total)
            break;
    }
    if (raises > SL_SPS_MAX_RAISES)
        raises = SL_SPS_MAX_RAISES;   /* only half duplex is left excluding */
    if (n_sa == 0)
        return CP_ERR_FULL;

    /* Step 8: RSSI metric of each remaining candidate. */
    const double noise_mw = sl_dbm_to_mw(cfg->noise_dbm);
    const int ph_lo = pmod(lo, step);
    int ns = 0;
    for (int c = 0; c < m_total; c++) {
        if (w->excl[c])
            continue;
        const int y = c / nx, x = c - y * nx;
        int ph = ph_lo + y;   /* the candidate's phase */
        while (ph >= step)
            ph -= step;
        double sum = 0.0;
        for (int k = x; k < x + L; k++)
            sum += w->phase_mw[ph][k];
        int cnt = w->phase_cnt[ph];
        w->metric[c] = (float)(cnt ? sum / (cnt * L) + noise_mw : noise_mw);
        w->key[c] = (uint32_t)cp_rng_u64(rng);   /* random tie-break */
        w->idx[ns++] = (int16_t)c;
    }

    /* Step 9: S_B = the lowest-RSSI ceil(20 %) of M_total; uniform pick. */
    int n_sb = (int)ceil(cfg->min_frac * m_total - 1e-9);
    if (n_sb < 1)
        n_sb = 1;
    if (n_sb > ns)
        n_sb = ns;
    select_smallest(w, w->idx, ns, n_sb);
    int c = w->idx[cp_rng_range(rng, 0, n_sb - 1)];
    out->subframe = lo + c / nx;
    out->subch = c % nx;
    out->retx_gap = 0;
    out->retx_subch = 0;
    if (req->retx) {
        /* 36.321: the second opportunity among the same reported resources,
         * within 15 subframes of the first; S_B first, then the rest of S_A. */
        int pass_lo[2] = {0, n_sb}, pass_hi[2] = {n_sb, ns};
        for (int pass = 0; pass < 2 && out->retx_gap == 0; pass++) {
            int cnt = 0;
            for (int i = pass_lo[pass]; i < pass_hi[pass]; i++) {
                int g = w->idx[i] / nx - c / nx;
                cnt += g >= 1 && g <= SL_SPS_RETX_MAX_GAP;
            }
            if (cnt == 0)
                continue;
            int want = (int)cp_rng_range(rng, 0, cnt - 1);
            for (int i = pass_lo[pass]; i < pass_hi[pass]; i++) {
                int g = w->idx[i] / nx - c / nx;
                if (g >= 1 && g <= SL_SPS_RETX_MAX_GAP && want-- == 0) {
                    out->retx_gap = g;
                    out->retx_subch = w->idx[i] % nx;
                    break;
                }
            }
        }
    }
    out->m_total = m_total;
    out->n_hd = n_hd;
    out->n_rsrp0 = n_rsrp0;
    out->n_sa = n_sa;
    out->n_sb = n_sb;
    out->raises = raises;
    return CP_OK;
}

void sl_sps_mac_reset(sl_sps_mac_t *m)
{
    memset(m, 0, sizeof *m);
}

void sl_sps_mac_grant(sl_sps_mac_t *m, const sl_sps_pick_t *pick, int l_subch,
                      int rri_ms, int counter)
{
    m->has_grant = 1;
    m->reselect = 0;
    m->next_tx = pick->subframe;
    m->subch = pick->subch;
    m->retx_gap = pick->retx_gap;
    m->retx_subch = pick->retx_subch;
    m->l_subch = l_subch;
    m->rri_ms = rri_ms;
    m->counter = counter;
    m->selections++;
}

int sl_sps_mac_on_tx(sl_sps_mac_t *m, const sl_sps_cfg_t *cfg, cp_rng_t *rng)
{
    int announce = m->rri_ms;
    if (m->counter <= 1) {
        if (cp_rng_uniform(rng) < cfg->prob_keep) {
            m->counter = sl_sps_counter_draw(rng, m->rri_ms) + 1;
            m->keeps++;
        } else {
            m->reselect = 1;   /* [W]: the last SCI announces no reservation */
            announce = 0;
        }
    }
    m->counter--;
    m->next_tx += m->rri_ms;
    return announce;
}
