/* Offline highway Monte-Carlo of Mode 4 SPS, the SPS side and the pipeline
 * to the reception side (highway_rx.c); docs/sidelink.md. */
#include "highway_sim.h"

#include <pthread.h>

#include <math.h>
#include <string.h>

#include "cp_err.h"
#include "reselect.h"

#define MOVE_PERIOD_SF 100   /* positions advance every 100 ms */

void sl_hw_cfg_default(sl_hw_cfg_t *c)
{
    memset(c, 0, sizeof *c);
    c->density = 0.1;
    c->rate_hz = 10.0;
    c->tx_power_dbm = 20.0;
    c->subchannels = 4;
    c->bandwidth_mhz = 10;
    c->packet_bytes = 190;
    c->road_m = 5000.0;
    c->lanes = 3;
    c->duration_s = 20.0;
    c->warmup_s = 5.0;
    c->seed = 1;
    c->sensing_dbm = -90.5;
    c->sigma_db = SL_SHADOW_SIGMA_DB;
    /* P_keep 0: a reservation then lasts the counter's mean, 10 packets at
     * 10 Hz and 20 at 20 Hz, i.e. tau = lambda packets, which is what the
     * model's eq. (24) assumes ([A] tau = lambda); [N]'s default too. */
    c->prob_keep = 0.0;
    c->speed_mps = 30.0;
    c->speed_sd_mps = 3.0;
    c->harq = 0;
    c->interf_cut_db = 33.0;   /* docs/sidelink.md: error bound of the cut */
    c->threads = 1;
    c->rssi_floor_dbm = (double)NAN;
}

int sl_hw_cfg_check(const sl_hw_cfg_t *c, const char **why)
{
    const char *w = NULL;
    if (!(c->density > 0.0 && c->density <= 1.0))
        w = "density must be in (0, 1] veh/m";
    else if (!(c->rate_hz == 10.0 || c->rate_hz == 20.0 || c->rate_hz == 50.0))
        w = "rate must be 10, 20 or 50 Hz (RRI 100, 50, 20 ms)";
    else if (!(c->tx_power_dbm >= -10.0 && c->tx_power_dbm <= 33.0))
        w = "tx power must be in [-10, 33] dBm";
    else if (c->subchannels != 2 && c->subchannels != 4)
        w = "subchannels must be 2 or 4";
    else if (c->bandwidth_mhz != 10 && c->bandwidth_mhz != 20)
        w = "bandwidth must be 10 or 20 MHz";
    else if (c->packet_bytes < 1 || c->packet_bytes > 1400)
        w = "packet bytes must be in [1, 1400]";
    else if (!(c->road_m >= 1200.0 && c->road_m <= SL_HW_MAX_ROAD_M))
        w = "road length must be in [1200, 100000] m";
    else if (c->lanes < 1 || c->lanes > 8)
        w = "lanes must be in [1, 8]";
    else if (!(c->duration_s > 0.0 && c->duration_s <= 3600.0))
        w = "duration must be in (0, 3600] s";
    else if (!(c->warmup_s >= 0.0 && c->warmup_s <= 600.0))
        w = "warm-up must be in [0, 600] s";
    else if (c->density * c->road_m > SL_HW_MAX_VEH)
        w = "too many vehicles (density * road > 8192)";
    else if (c->density * c->road_m < 2.0)
        w = "fewer than 2 vehicles";
    else if (!(c->prob_keep >= 0.0 && c->prob_keep <= 1.0))
        w = "keep probability must be in [0, 1]";
    else if (c->harq != 0 && c->harq != 1)
        w = "harq must be 0 or 1";
    else if (!(c->interf_cut_db >= 0.0 && c->interf_cut_db <= 100.0))
        w = "interference cut must be in [0, 100] dB";
    else if (c->threads != 1 && c->threads != 2)
        w = "threads must be 1 or 2";
    if (why)
        *why = w;
    return w ? CP_ERR_RANGE : CP_OK;
}

double sl_hw_distance_at_loss_m(double target)
{
    /* path loss grows with distance: bisection */
    double lo = 1.0, hi = 1e6;
    for (int i = 0; i < 60; i++) {
        double m = 0.5 * (lo + hi);
        if (sl_pathloss_db(m) < target)
            lo = m;
        else
            hi = m;
    }
    return hi;
}

static int l_subch_for(const sl_hw_state_t *st, int bytes)
{
    int l = sl_grid_slots(&st->grid, bytes);
    return l > st->grid.n_subch ? st->grid.n_subch : l;
}

/* Counting sort of the vehicles into 50 m cells along the road. */
static void build_cells(sl_hw_state_t *st, int nv)
{
    int *cs = st->cell_start;
    memset(cs, 0, sizeof(int) * (size_t)(st->n_cells + 1));
    for (int v = 0; v < nv; v++) {
        int c = (int)(st->ue[v].x / SL_HW_CELL_M);
        cs[(c < st->n_cells ? c : st->n_cells - 1) + 1]++;
    }
    for (int c = 0; c < st->n_cells; c++)
        cs[c + 1] += cs[c];
    int *fill = st->cell_fill;
    memcpy(fill, cs, sizeof(int) * (size_t)st->n_cells);
    for (int v = 0; v < nv; v++) {
        int c = (int)(st->ue[v].x / SL_HW_CELL_M);
        st->cell_veh[fill[c < st->n_cells ? c : st->n_cells - 1]++] = v;
    }
}

/* The vehicles in the cells within sense_cells of v's cell. */
static int neighbourhood(sl_hw_state_t *st, int v, int sense_cells)
{
    const int c0 = (int)(st->ue[v].x / SL_HW_CELL_M);
    const int span = 2 * sense_cells + 1 < st->n_cells ? 2 * sense_cells + 1 : st->n_cells;
    int n = 0;
    for (int ci = 0; ci < span; ci++) {
        int cell = ((c0 - sense_cells + ci) % st->n_cells + st->n_cells) % st->n_cells;
        for (int q = st->cell_start[cell]; q < st->cell_start[cell + 1]; q++)
            st->near[n++] = st->cell_veh[q];
    }
    return n;
}

static void select_resource(const sl_hw_cfg_t *c, sl_hw_state_t *st, int v, int64_t t,
                            int l_subch, int rri, int sense_cells, sl_hw_result_t *res,
                            int measuring, double *cbr_sum, int64_t *cbr_n)
{
    const sl_sensing_cfg_t scfg = {
        .sensing_dbm = c->sensing_dbm,
        .floor_dbm = isnan(c->rssi_floor_dbm) ? c->sensing_dbm : c->rssi_floor_dbm,
        .sigma_db = c->sigma_db,
        .wrap_m = c->road_m,
        .pl = &st->pl,
    };
    int nn = neighbourhood(st, v, sense_cells);
    int ns = sl_sensing_collect_from(&scfg, st->ue, st->near, nn, v, t, &st->rng, st->sense,
                                     SL_HW_SENSE_CAP);
    if (ns == SL_HW_SENSE_CAP)
        res->sense_truncated++;
    const sl_reselect_ctx_t rc = {.sps = &st->sps, .own = st->own, .work = &st->work};
    const sl_reselect_req_t rq = {.now = t, .l_subch = l_subch, .rri_ms = rri, .prio = 4,
                                  .retx = c->harq};
    sl_sps_pick_t pick;
    res->sps_failures += sl_reselect(&rc, &st->log[v], st->sense, ns, &rq, &st->rng, &st->mac[v],
                                     &pick);
    if (measuring) {
        *cbr_sum += (double)pick.n_rsrp0 / pick.m_total;
        (*cbr_n)++;
        res->sa_frac += (double)pick.n_sa / pick.m_total;
        res->sb_frac += (double)pick.n_sb / pick.m_total;
        res->raises += pick.raises;
        res->selections++;
    }
}

/* ---- the pipeline: a finished block goes to the reception side ---------- */

static void *rx_worker(void *arg)
{
    sl_hw_state_t *st = arg;
    pthread_mutex_lock(&st->mu);
    for (;;) {
        while (st->job < 0 && !st->quit)
            pthread_cond_wait(&st->cv, &st->mu);
        if (st->job < 0 && st->quit)
            break;
        int j = st->job;
        st->job = -1;
        st->busy = 1;
        pthread_mutex_unlock(&st->mu);
        sl_hw_rx_block(&st->rx_ctx, &st->blk[j], &st->rx);
        pthread_mutex_lock(&st->mu);
        st->busy = 0;
        pthread_cond_broadcast(&st->cv);
    }
    pthread_mutex_unlock(&st->mu);
    return NULL;
}

/* Waits until the worker holds no block. */
static void rx_wait_idle(sl_hw_state_t *st)
{
    pthread_mutex_lock(&st->mu);
    while (st->job >= 0 || st->busy)
        pthread_cond_wait(&st->cv, &st->mu);
    pthread_mutex_unlock(&st->mu);
}

/* Hands block j (block number no) to the reception side. */
static void rx_submit(sl_hw_state_t *st, int threads, int j, int64_t no)
{
    if (threads == 1) {
        st->rx_ctx.block_no = no;
        sl_hw_rx_block(&st->rx_ctx, &st->blk[j], &st->rx);
        return;
    }
    rx_wait_idle(st);
    pthread_mutex_lock(&st->mu);
    st->rx_ctx.block_no = no;
    st->job = j;
    pthread_cond_broadcast(&st->cv);
    pthread_mutex_unlock(&st->mu);
}

static void block_begin(sl_hw_state_t *st, sl_hw_block_t *b, int64_t t0, int nv)
{
    b->t0 = t0;
    b->n_sf = 0;
    b->n_tx = 0;
    b->sf_start[0] = 0;
    for (int v = 0; v < nv; v++) {
        b->x[v] = st->ue[v].x;
        b->y[v] = st->ue[v].y;
    }
}

static void block_add(sl_hw_block_t *b, sl_hw_result_t *res, int ue, int subch, int n_subch,
                      double tx_dbm, sl_hw_tx_kind_t kind, int counted)
{
    if (b->n_tx == SL_HW_BLOCK_TX) {
        res->tx_overflow++;
        return;
    }
    b->tx[b->n_tx++] = (sl_hw_tx_t){.ue = ue, .subch = (int8_t)subch, .n_subch = (int8_t)n_subch,
                                    .kind = (uint8_t)kind, .counted = (uint8_t)counted,
                                    .tx_dbm = (float)tx_dbm,
                                    .tx_mw = (float)sl_dbm_to_mw(tx_dbm)};
}

int sl_hw_run(const sl_hw_cfg_t *c, sl_hw_state_t *st, sl_hw_result_t *res)
{
    if (!c || !st || !res)
        return CP_ERR_ARG;
    int rc = sl_hw_cfg_check(c, NULL);
    if (rc < 0)
        return rc;
    memset(res, 0, sizeof *res);
    rc = sl_grid_init(&st->grid, c->bandwidth_mhz, c->subchannels);
    if (rc < 0)
        return rc;
    sl_sps_cfg_default(&st->sps, &st->grid, c->sensing_dbm);
    st->sps.prob_keep = c->prob_keep;
    sl_pathloss_table_init(&st->pl);
    sl_shadow_table_init(&st->sh, &st->pl, c->sigma_db);
    cp_rng_seed(&st->rng, c->seed);

    const int nv = (int)lround(c->density * c->road_m);
    const int rri = (int)lround(1000.0 / c->rate_hz);
    const int l_subch = l_subch_for(st, c->packet_bytes);
    res->n_vehicles = nv;
    for (int v = 0; v < nv; v++) {
        int lane = v % c->lanes;
        int dir = lane < (c->lanes + 1) / 2 ? 1 : -1;
        double sp = c->speed_mps + c->speed_sd_mps * cp_rng_normal(&st->rng);
        if (sp < 5.0)
            sp = 5.0;
        st->ue[v] = (sl_ue_t){.x = cp_rng_uniform(&st->rng) * c->road_m,
                              .y = lane * SL_HW_LANE_W_M,
                              .tx_dbm = c->tx_power_dbm,
                              .log = &st->log[v],
                              .active = 1};
        st->vx[v] = dir * sp;
        st->phase[v] = (int)cp_rng_range(&st->rng, 0, rri - 1);
        st->pending[v] = 0;
        st->retx_at[v] = -1;
        sl_txlog_reset(&st->log[v]);
        sl_sps_mac_reset(&st->mac[v]);
    }
    /* arrivals: vehicles grouped by phase */
    memset(st->phase_start, 0, sizeof st->phase_start);
    for (int v = 0; v < nv; v++)
        st->phase_start[st->phase[v] + 1]++;
    for (int p = 0; p < rri; p++)
        st->phase_start[p + 1] += st->phase_start[p];
    {
        int fill[SL_SPS_MAX_T2];
        memcpy(fill, st->phase_start, sizeof(int) * (size_t)rri);
        for (int v = 0; v < nv; v++)
            st->by_phase[fill[st->phase[v]]++] = v;
    }
    for (int k = 0; k < SL_HW_CAL; k++)
        st->cal_head[k] = st->retx_head[k] = -1;

    st->n_cells = (int)ceil(c->road_m / SL_HW_CELL_M);
    build_cells(st, nv);
    /* sensing reach: where the mean power plus 5 sigma meets P_sen */
    const double sense_m = sl_hw_distance_at_loss_m(
        c->tx_power_dbm + 5.0 * c->sigma_db -
        (isnan(c->rssi_floor_dbm) ? c->sensing_dbm : c->rssi_floor_dbm));
    const int sense_cells = (int)ceil(sense_m / SL_HW_CELL_M) + 1;
    /* interferers: mean power cut_db below the noise */
    res->interf_cut_m = c->interf_cut_db > 0.0
                            ? sl_hw_distance_at_loss_m(c->tx_power_dbm - st->grid.noise_dbm +
                                                       c->interf_cut_db)
                            : 0.0;

    /* the reception side */
    memset(st->rx.n, 0, sizeof st->rx.n);
    memset(st->rx.out, 0, sizeof st->rx.out);
    memset(st->rx.cell_stamp, 0, sizeof st->rx.cell_stamp);
    for (int v = 0; v < nv; v++)
        st->rx.txing[v] = -1;
    st->rx_ctx = (sl_hw_rx_ctx_t){.cfg = c, .grid = &st->grid, .pl = &st->pl, .sh = &st->sh, .nv = nv,
                                  .n_cells = st->n_cells, .cut_m = res->interf_cut_m};
    for (int l = 1; l <= SL_MAX_SUBCH; l++)
    {
        st->rx_ctx.noise_dbm[l] = sl_grid_noise_dbm(&st->grid, l);
        st->rx_ctx.noise_mw[l] = sl_dbm_to_mw(st->rx_ctx.noise_dbm[l]);
    }
    st->job = -1;
    st->busy = st->quit = 0;
    if (c->threads == 2) {
        pthread_mutex_init(&st->mu, NULL);
        pthread_cond_init(&st->cv, NULL);
        if (pthread_create(&st->worker, NULL, rx_worker, st) != 0)
            return CP_ERR_STATE;
    }

    const int64_t warm = (int64_t)llround(c->warmup_s * 1000.0);
    const int64_t end = warm + (int64_t)llround(c->duration_s * 1000.0);
    /* past the end only the retransmissions of counted packets matter */
    const int64_t stop = end + (c->harq ? SL_SPS_RETX_MAX_GAP + 1 : 0);
    double cbr_sum = 0.0;
    int64_t cbr_n = 0, slots = 0;
    int fill = 0;
    sl_hw_block_t *b = &st->blk[fill];
    block_begin(st, b, 0, nv);
    for (int64_t t = 0; t < stop; t++) {
        const int measuring = t >= warm && t < end;
        if (t % SL_HW_BLOCK_SF == 0 && t > 0) {
            /* the finished block goes to the reception side */
            if (b->t0 + b->n_sf > warm)
                rx_submit(st, c->threads, fill, b->t0 / SL_HW_BLOCK_SF);
            fill ^= c->threads == 2;
            for (int v = 0; v < nv; v++) {
                double x = st->ue[v].x + st->vx[v] * (SL_HW_BLOCK_SF / 1000.0);
                st->ue[v].x = fmod(x + c->road_m, c->road_m);
            }
            build_cells(st, nv);
            b = &st->blk[fill];
            block_begin(st, b, t, nv);
        }
        /* Transmissions of this subframe: initials on the grant, then the
         * retransmissions due. */
        const int slot = (int)(t % SL_HW_CAL);
        int v = st->cal_head[slot];
        st->cal_head[slot] = -1;
        int ntx = 0;
        for (; v >= 0; v = st->cal_next[v]) {
            sl_sps_mac_t *m = &st->mac[v];
            if (!st->pending[v] || !m->has_grant || m->next_tx != t)
                continue;
            if (ntx == SL_HW_MAX_TX_SF) {
                res->tx_overflow++;
                continue;
            }
            int sub = m->subch, gap = m->retx_gap, rsub = m->retx_subch;
            int announce = sl_sps_mac_on_tx(m, &st->sps, &st->rng);
            sl_txrec_t r = {.subframe = t, .rri_ms = (int16_t)announce, .subch = (int8_t)sub,
                            .n_subch = (int8_t)m->l_subch, .prio = 4};
            sl_txlog_push(&st->log[v], &r);
            st->pending[v] = 0;
            block_add(b, res, v, sub, m->l_subch, c->tx_power_dbm,
                      gap > 0 ? SL_HW_TX_INITIAL : SL_HW_TX_SINGLE, measuring);
            ntx++;
            if (measuring) {
                res->packets++;
                slots += m->l_subch;
            }
            if (gap > 0) {
                const int rs = (int)((t + gap) % SL_HW_CAL);
                st->retx_at[v] = t + gap;
                st->retx_subch[v] = (int8_t)rsub;
                st->retx_announce[v] = (int16_t)announce;
                st->retx_counted[v] = (uint8_t)measuring;
                st->retx_next[v] = st->retx_head[rs];
                st->retx_head[rs] = v;
            }
        }
        v = st->retx_head[slot];
        st->retx_head[slot] = -1;
        for (; v >= 0; v = st->retx_next[v]) {
            if (st->retx_at[v] != t)
                continue;
            st->retx_at[v] = -1;
            sl_txrec_t r = {.subframe = t, .rri_ms = st->retx_announce[v],
                            .subch = st->retx_subch[v], .n_subch = (int8_t)l_subch, .prio = 4};
            sl_txlog_push(&st->log[v], &r);
            block_add(b, res, v, st->retx_subch[v], l_subch, c->tx_power_dbm, SL_HW_TX_RETX,
                      st->retx_counted[v]);
            if (st->retx_counted[v]) {
                res->retx++;
                slots += l_subch;
            }
        }
        b->n_sf++;
        b->sf_start[b->n_sf] = b->n_tx;
        if (t >= end)
            continue;   /* no new packets after the end */
        /* Packet arrivals: a missing, released or out-of-window grant
         * triggers a selection; the packet waits for its grant. */
        const int ph = (int)(t % rri);
        for (int q = st->phase_start[ph]; q < st->phase_start[ph + 1]; q++) {
            v = st->by_phase[q];
            sl_sps_mac_t *m = &st->mac[v];
            if (!m->has_grant || m->reselect || m->next_tx <= t || m->next_tx > t + rri)
                select_resource(c, st, v, t, l_subch, rri, sense_cells, res, measuring,
                                &cbr_sum, &cbr_n);
            st->pending[v] = 1;
            const int cs = (int)(m->next_tx % SL_HW_CAL);
            st->cal_next[v] = st->cal_head[cs];
            st->cal_head[cs] = v;
        }
    }
    if (b->n_sf > 0 && b->t0 + b->n_sf > warm)
        rx_submit(st, c->threads, fill, b->t0 / SL_HW_BLOCK_SF);
    if (c->threads == 2) {
        rx_wait_idle(st);
        pthread_mutex_lock(&st->mu);
        st->quit = 1;
        pthread_cond_broadcast(&st->cv);
        pthread_mutex_unlock(&st->mu);
        pthread_join(st->worker, NULL);
        pthread_cond_destroy(&st->cv);
        pthread_mutex_destroy(&st->mu);
    }
    memcpy(res->n, st->rx.n, sizeof res->n);
    memcpy(res->out, st->rx.out, sizeof res->out);
    for (int v = 0; v < nv; v++)
        res->keeps += st->mac[v].keeps;
    res->cbr = cbr_n ? cbr_sum / (double)cbr_n : (double)NAN;
    if (cbr_n) {
        res->sa_frac /= (double)cbr_n;
        res->sb_frac /= (double)cbr_n;
        res->raises /= (double)cbr_n;
    }
    res->occupancy = (double)slots / ((double)(end - warm) * st->grid.n_subch);
    return CP_OK;
}

void sl_hw_bin_ratios(const sl_hw_result_t *r, int bin, double *pdr, double *hd,
                      double *sen, double *pro, double *col)
{
    double n = (double)r->n[bin];
    if (n <= 0.0) {
        *pdr = *hd = *sen = *pro = *col = (double)NAN;
        return;
    }
    *pdr = (double)r->out[bin][SL_RX_OK] / n;
    *hd = (double)r->out[bin][SL_RX_HD] / n;
    *sen = (double)r->out[bin][SL_RX_SEN] / n;
    *pro = (double)r->out[bin][SL_RX_PRO] / n;
    *col = (double)r->out[bin][SL_RX_COL] / n;
}
