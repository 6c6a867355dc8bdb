/* Reception side of the offline highway (highway_sim.h): one block of
 * subframes, receiver by receiver. Per subframe and receiver every
 * transmitter's power is drawn once (path loss and a fresh shadowing draw,
 * independent per link and packet) and summed per sub-channel, so each
 * packet's interference is that sum over its sub-channels minus its own
 * power: O(transmitters) per receiver instead of O(transmitters^2).
 * Transmitters whose mean power is cut_db below the noise are skipped
 * (docs/sidelink.md, "The interference cut", bounds the error). */
#include "highway_sim.h"

#include <math.h>
#include <string.h>

static void build_cells(const sl_hw_rx_ctx_t *c, const sl_hw_block_t *b, sl_hw_rx_t *rx)
{
    int *cs = rx->cell_start;
    memset(cs, 0, sizeof(int) * (size_t)(c->n_cells + 1));
    for (int v = 0; v < c->nv; v++) {
        int k = (int)(b->x[v] / SL_HW_CELL_M);
        cs[(k < c->n_cells ? k : c->n_cells - 1) + 1]++;
    }
    for (int k = 0; k < c->n_cells; k++)
        cs[k + 1] += cs[k];
    int *fill = rx->cell_fill;
    memcpy(fill, cs, sizeof(int) * (size_t)c->n_cells);
    for (int v = 0; v < c->nv; v++) {
        int k = (int)(b->x[v] / SL_HW_CELL_M);
        rx->cell_veh[fill[k < c->n_cells ? k : c->n_cells - 1]++] = v;
    }
}

static double ring_dx(double a, double b, double road)
{
    double dx = fabs(a - b);
    return dx > road - dx ? road - dx : dx;
}

/* First position in the sorted xs[0..n) with xs[i] >= v. */
static int lower_bound(const double *xs, int n, double v)
{
    int lo = 0, hi = n;
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (xs[mid] < v)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static void count(sl_hw_rx_t *rx, const sl_hw_tx_t *tx, int r, double d, sl_rx_outcome_t o)
{
    if (tx->kind == SL_HW_TX_INITIAL) {   /* decided with the retransmission */
        if (o == SL_RX_OK)
            rx->harq_ok[tx->ue][r >> 6] |= (uint64_t)1 << (r & 63);
        return;
    }
    if (tx->kind == SL_HW_TX_RETX && (rx->harq_ok[tx->ue][r >> 6] >> (r & 63) & 1))
        o = SL_RX_OK;   /* the first attempt got through */
    int bin = (int)(d / SL_HW_BIN_M + 0.5);
    rx->n[bin]++;
    rx->out[bin][o]++;
}

/* Every counted packet of the subframe at receiver r. */
static void receive_at(const sl_hw_rx_ctx_t *c, const sl_hw_block_t *b, sl_hw_rx_t *rx,
                       const sl_hw_tx_t *txs, int ntx, int64_t t, int r)
{
    const sl_hw_cfg_t *cfg = c->cfg;
    const double road = cfg->road_m, xr = b->x[r], yr = b->y[r];
    const int hd = rx->txing[r] == t;
    const int cut = c->cut_m > 0.0 && c->cut_m < road / 2.0;
    /* the transmitters in reach: all, or up to two runs of the x order */
    int run_lo[2] = {0, 0}, run_hi[2] = {ntx, 0};
    if (cut) {
        double a = xr - c->cut_m, e = xr + c->cut_m;
        if (a < 0.0) {
            run_lo[0] = 0, run_hi[0] = lower_bound(rx->ox, ntx, e);
            run_lo[1] = lower_bound(rx->ox, ntx, a + road), run_hi[1] = ntx;
        } else if (e >= road) {
            run_lo[0] = lower_bound(rx->ox, ntx, a), run_hi[0] = ntx;
            run_lo[1] = 0, run_hi[1] = lower_bound(rx->ox, ntx, e - road);
        } else {
            run_lo[0] = lower_bound(rx->ox, ntx, a), run_hi[0] = lower_bound(rx->ox, ntx, e);
        }
    }
    /* Pass 1: the wanted packets (counted, within the measured range) get
     * their power now; everything else only when some wanted packet needs
     * the interference on its sub-channels (below). */
    double sub[SL_MAX_SUBCH] = {0};
    int sub_done[SL_MAX_SUBCH] = {0};
    int nw = 0, nr = 0;
    for (int run = 0; run < 2; run++)
        for (int oi = run_lo[run]; oi < run_hi[run]; oi++) {
            const int j = rx->order[oi];
            const sl_hw_tx_t *tx = &txs[j];
            if (tx->ue == r)
                continue;
            double dx = ring_dx(xr, b->x[tx->ue], road), dy = yr - b->y[tx->ue];
            if (!(tx->counted && dx <= SL_HW_MAX_BIN_M)) {
                if (cut && dx > c->cut_m)
                    continue;
                rx->reach[nr] = j;   /* its distance when it is needed */
                rx->reach_d[nr++] = dx;
                rx->reach_dy[nr - 1] = dy;
                continue;
            }
            double d = sqrt(dx * dx + dy * dy);
            if (d > SL_HW_MAX_BIN_M) {
                rx->reach[nr] = j;
                rx->reach_d[nr] = dx;
                rx->reach_dy[nr++] = dy;
                continue;
            }
            if (hd) {   /* the receiver sends: nothing is decoded, no draws */
                count(rx, tx, r, d, SL_RX_HD);
                continue;
            }
            double x_db, x_lin;
            sl_shadow_draw(c->sh, &rx->rng, &x_db, &x_lin);
            double p = (double)tx->tx_dbm - sl_pathloss_fast_db(c->pl, d) - x_db;
            double mw = (double)tx->tx_mw * sl_pathloss_fast_gain(c->pl, d) * x_lin;
            for (int s = tx->subch; s < tx->subch + tx->n_subch; s++)
                sub[s] += mw;
            rx->want[nw] = j;
            rx->want_dbm[nw] = p;
            rx->want_mw[nw] = mw;
            rx->want_d[nw++] = d;
        }
    if (hd)
        return;
    for (int w = 0; w < nw; w++) {
        const sl_hw_tx_t *tx = &txs[rx->want[w]];
        const double pr = rx->want_dbm[w], noise = c->noise_dbm[tx->n_subch];
        sl_rx_outcome_t o;
        double u = 0.0;
        if (pr < cfg->sensing_dbm) {
            o = SL_RX_SEN;
        } else if ((u = cp_rng_uniform(&rx->rng)) < sl_bler(c->grid->curve, pr - noise)) {
            o = SL_RX_PRO;
        } else {
            /* the interference matters: draw the other transmitters on
             * these sub-channels, once per receiver and subframe */
            for (int s = tx->subch; s < tx->subch + tx->n_subch; s++) {
                if (sub_done[s])
                    continue;
                for (int q = 0; q < nr; q++) {
                    const sl_hw_tx_t *it = &txs[rx->reach[q]];
                    if (rx->reach_d[q] < 0.0 || s < it->subch || s >= it->subch + it->n_subch)
                        continue;
                    double x_db, x_lin;
                    sl_shadow_draw(c->sh, &rx->rng, &x_db, &x_lin);
                    const double dq = sqrt(rx->reach_d[q] * rx->reach_d[q] +
                                           rx->reach_dy[q] * rx->reach_dy[q]);
                    double mw = (double)it->tx_mw * sl_pathloss_fast_gain(c->pl, dq) * x_lin;
                    for (int s2 = it->subch; s2 < it->subch + it->n_subch; s2++)
                        sub[s2] += mw;
                    rx->reach_d[q] = -1.0;   /* drawn */
                }
                sub_done[s] = 1;
            }
            double tot = 0.0;
            for (int s = tx->subch; s < tx->subch + tx->n_subch; s++)
                tot += sub[s];
            double i_mw = tot / tx->n_subch - rx->want_mw[w];
            if (i_mw < rx->want_mw[w] * 1e-12)
                i_mw = 0.0;   /* only itself: rounding */
            if (i_mw == 0.0)
                o = SL_RX_OK;
            else   /* SINR in dB from the linear sum, without exp() */
                o = u < sl_bler(c->grid->curve, pr - 10.0 * log10(c->noise_mw[tx->n_subch] + i_mw))
                        ? SL_RX_COL
                        : SL_RX_OK;
        }
        count(rx, tx, r, rx->want_d[w], o);
    }
}

void sl_hw_rx_block(const sl_hw_rx_ctx_t *c, const sl_hw_block_t *b, sl_hw_rx_t *rx)
{
    cp_rng_seed(&rx->rng, c->cfg->seed * 0x9E3779B97F4A7C15ull + (uint64_t)c->block_no * 2 + 1);
    build_cells(c, b, rx);
    const int reach = (int)ceil(SL_HW_MAX_BIN_M / SL_HW_CELL_M) + 1;
    const int words = (c->nv + 63) / 64;
    int *cells = rx->cells;
    for (int i = 0; i < b->n_sf; i++) {
        const int64_t t = b->t0 + i;
        const sl_hw_tx_t *txs = &b->tx[b->sf_start[i]];
        const int ntx = b->sf_start[i + 1] - b->sf_start[i];
        if (ntx == 0)
            continue;
        int any = 0;
        for (int k = 0; k < ntx; k++) {
            rx->txing[txs[k].ue] = t;
            any |= txs[k].counted;
            if (txs[k].kind == SL_HW_TX_INITIAL && txs[k].counted)
                memset(rx->harq_ok[txs[k].ue], 0, sizeof(uint64_t) * (size_t)words);
        }
        if (!any)
            continue;   /* interference only matters for counted packets */
        /* the subframe's transmitters by x (insertion sort: a few dozen) */
        for (int k = 0; k < ntx; k++) {
            double x = b->x[txs[k].ue];
            int p = k;
            while (p > 0 && rx->ox[p - 1] > x) {
                rx->ox[p] = rx->ox[p - 1];
                rx->order[p] = rx->order[p - 1];
                p--;
            }
            rx->ox[p] = x;
            rx->order[p] = k;
        }
        /* receivers: the cells within reach of a counted transmission */
        int nc = 0;
        for (int k = 0; k < ntx; k++) {
            if (!txs[k].counted)
                continue;
            const int c0 = (int)(b->x[txs[k].ue] / SL_HW_CELL_M);
            const int span = 2 * reach + 1 < c->n_cells ? 2 * reach + 1 : c->n_cells;
            for (int ci = 0; ci < span; ci++) {
                int cell = ((c0 - reach + ci) % c->n_cells + c->n_cells) % c->n_cells;
                if (rx->cell_stamp[cell] == t + 1)
                    continue;
                rx->cell_stamp[cell] = t + 1;
                cells[nc++] = cell;
            }
        }
        for (int ci = 0; ci < nc; ci++)
            for (int q = rx->cell_start[cells[ci]]; q < rx->cell_start[cells[ci] + 1]; q++)
                receive_at(c, b, rx, txs, ntx, t, rx->cell_veh[q]);
    }
}
