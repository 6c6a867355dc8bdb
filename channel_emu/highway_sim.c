/* Offline highway Monte-Carlo of Mode 4 SPS; specs/sidelink.md 1.2-1.4, the
 * scenario of 2.1 and the validation metric of eq. (35). */
#include "highway_sim.h"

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
    else if (!(c->road_m >= 1200.0 && c->road_m <= 20000.0))
        w = "road length must be in [1200, 20000] m";
    else if (c->lanes < 1 || c->lanes > 8)
        w = "lanes must be in [1, 8]";
    else if (!(c->duration_s > 0.0 && c->duration_s <= 3600.0))
        w = "duration must be in (0, 3600] s";
    else if (!(c->warmup_s >= 0.0 && c->warmup_s <= 600.0))
        w = "warm-up must be in [0, 600] s";
    else if (c->density * c->road_m > SL_HW_MAX_VEH)
        w = "too many vehicles (density * road > 4096)";
    else if (c->density * c->road_m < 2.0)
        w = "fewer than 2 vehicles";
    else if (!(c->prob_keep >= 0.0 && c->prob_keep <= 1.0))
        w = "keep probability must be in [0, 1]";
    if (why)
        *why = w;
    return w ? CP_ERR_RANGE : CP_OK;
}

static int l_subch_for(const sl_hw_state_t *st, int bytes)
{
    int l = sl_grid_slots(&st->grid, bytes);
    return l > st->grid.n_subch ? st->grid.n_subch : l;
}

static void select_resource(const sl_hw_cfg_t *c, sl_hw_state_t *st, int v, int64_t t,
                            int l_subch, int rri, sl_hw_result_t *res, int measuring,
                            double *cbr_sum, int64_t *cbr_n)
{
    const sl_sensing_cfg_t scfg = {
        .sensing_dbm = c->sensing_dbm,
        .floor_dbm = c->sensing_dbm,
        .sigma_db = c->sigma_db,
        .wrap_m = c->road_m,
        .pl = &st->pl,
    };
    int ns = sl_sensing_collect(&scfg, st->ue, res->n_vehicles, v, t, &st->rng, st->sense,
                                SL_HW_SENSE_CAP);
    if (ns == SL_HW_SENSE_CAP)
        res->sense_truncated++;
    const sl_reselect_ctx_t rc = {.sps = &st->sps, .own = st->own, .work = &st->work};
    const sl_reselect_req_t rq = {.now = t, .l_subch = l_subch, .rri_ms = rri, .prio = 4};
    sl_sps_pick_t pick;
    res->sps_failures += sl_reselect(&rc, &st->log[v], st->sense, ns, &rq, &st->rng, &st->mac[v],
                                     &pick);
    if (measuring) {
        *cbr_sum += (double)pick.n_rsrp0 / pick.m_total;
        (*cbr_n)++;
        res->selections++;
    }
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
    int fill[SL_HW_MAX_CELLS];
    memcpy(fill, cs, sizeof(int) * (size_t)st->n_cells);
    for (int v = 0; v < nv; v++) {
        int c = (int)(st->ue[v].x / SL_HW_CELL_M);
        st->cell_veh[fill[c < st->n_cells ? c : st->n_cells - 1]++] = v;
    }
}

/* Decides transmission k of this subframe at every vehicle within
 * SL_HW_MAX_BIN_M (found through the 50 m cells) and counts the outcome. */
static void receive_around(const sl_hw_cfg_t *c, sl_hw_state_t *st, const sl_rx_cfg_t *rxc,
                           int reach, int k, int ntx, int64_t t, sl_hw_result_t *res)
{
    const sl_ue_t *tx = &st->ue[st->tx_ue[k]];
    const int c0 = (int)(tx->x / SL_HW_CELL_M);
    const int span = 2 * reach + 1 < st->n_cells ? 2 * reach + 1 : st->n_cells;
    for (int ci = 0; ci < span; ci++) {
        int cell = ((c0 - reach + ci) % st->n_cells + st->n_cells) % st->n_cells;
        for (int ri = st->cell_start[cell]; ri < st->cell_start[cell + 1]; ri++) {
            int r = st->cell_veh[ri];
            if (r == st->tx_ue[k])
                continue;
            const sl_ue_t *rx = &st->ue[r];
            double d = sl_distance(tx->x, tx->y, rx->x, rx->y, c->road_m);
            if (d > SL_HW_MAX_BIN_M)
                continue;
            for (int i = 0; i < ntx; i++) {
                const sl_ue_t *u = &st->ue[st->tx_ue[i]];
                st->dist[i] = i == k ? d : sl_distance(u->x, u->y, rx->x, rx->y, c->road_m);
            }
            sl_rx_outcome_t o = sl_rx_decide(rxc, st->txs, ntx, k, st->dist, st->tx_at[r] == t,
                                             &st->rng, NULL);
            int bin = (int)lround(d / SL_HW_BIN_M);
            res->n[bin]++;
            res->out[bin][o]++;
        }
    }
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
        st->tx_at[v] = -1;
        sl_txlog_reset(&st->log[v]);
        sl_sps_mac_reset(&st->mac[v]);
    }

    st->n_cells = (int)ceil(c->road_m / SL_HW_CELL_M);
    build_cells(st, nv);
    const int reach = (int)ceil(SL_HW_MAX_BIN_M / SL_HW_CELL_M) + 1;
    const sl_rx_cfg_t rxc = {.grid = &st->grid, .sensing_dbm = c->sensing_dbm,
                             .sigma_db = c->sigma_db, .pl = &st->pl};
    const int64_t warm = (int64_t)llround(c->warmup_s * 1000.0);
    const int64_t end = warm + (int64_t)llround(c->duration_s * 1000.0);
    double cbr_sum = 0.0;
    int64_t cbr_n = 0;
    for (int64_t t = 0; t < end; t++) {
        const int measuring = t >= warm;
        if (t % MOVE_PERIOD_SF == 0 && t > 0)
            for (int v = 0; v < nv; v++) {
                double x = st->ue[v].x + st->vx[v] * (MOVE_PERIOD_SF / 1000.0);
                st->ue[v].x = fmod(x + c->road_m, c->road_m);
            }
        if (t % MOVE_PERIOD_SF == 0 && t > 0)
            build_cells(st, nv);
        /* Packet arrivals: a missing or released grant triggers selection. */
        for (int v = 0; v < nv; v++) {
            if ((t - st->phase[v]) % rri != 0)
                continue;
            sl_sps_mac_t *m = &st->mac[v];
            if (!m->has_grant || m->reselect || m->next_tx <= t || m->next_tx > t + rri)
                select_resource(c, st, v, t, l_subch, rri, res, measuring, &cbr_sum, &cbr_n);
            st->pending[v] = 1;
        }
        /* Transmissions of this subframe. */
        int ntx = 0;
        for (int v = 0; v < nv && ntx < SL_HW_MAX_TX_SF; v++) {
            sl_sps_mac_t *m = &st->mac[v];
            if (!st->pending[v] || !m->has_grant || m->next_tx != t)
                continue;
            int sub = m->subch;
            int announce = sl_sps_mac_on_tx(m, &st->sps, &st->rng);
            sl_txrec_t r = {.subframe = t, .rri_ms = (int16_t)announce, .subch = (int8_t)sub,
                            .n_subch = (int8_t)m->l_subch, .prio = 4};
            sl_txlog_push(&st->log[v], &r);
            st->pending[v] = 0;
            st->tx_at[v] = t;
            st->txs[ntx] = (sl_tx_t){.tx_dbm = c->tx_power_dbm, .subch = sub,
                                     .n_subch = m->l_subch};
            st->tx_ue[ntx++] = v;
        }
        if (!measuring || ntx == 0)
            continue;
        res->packets += ntx;
        /* Receptions at every vehicle within the measured range. */
        for (int k = 0; k < ntx; k++)
            receive_around(c, st, &rxc, reach, k, ntx, t, res);
    }
    for (int v = 0; v < nv; v++)
        res->keeps += st->mac[v].keeps;
    res->cbr = cbr_n ? cbr_sum / (double)cbr_n : (double)NAN;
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
