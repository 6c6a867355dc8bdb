/* Error attribution HD -> SEN -> PRO -> COL, docs/sidelink.md section 3, with the
 * BLER curves of section 2.1 and summed interference. */
#include "reception.h"

#include <math.h>

#include "bler.h"

static double pl_db(const sl_rx_cfg_t *c, double d)
{
    return c->pl ? sl_pathloss_fast_db(c->pl, d) : sl_pathloss_db(d);
}

static double shadow_db(const sl_rx_cfg_t *c, cp_rng_t *rng)
{
    return c->pl ? sl_shadowing_fast_db(c->pl, rng, c->sigma_db) : sl_shadowing_db(rng, c->sigma_db);
}

sl_rx_outcome_t sl_rx_decide(const sl_rx_cfg_t *cfg, const sl_tx_t *txs, int n_tx, int k,
                             const double *dist_m, int rx_transmitting, cp_rng_t *rng,
                             sl_rx_info_t *info)
{
    sl_rx_info_t tmp;
    if (!info)
        info = &tmp;
    info->rx_dbm = NAN;
    info->sinr_db = NAN;
    info->n_interferers = 0;
    if (rx_transmitting)
        return SL_RX_HD;
    const sl_tx_t *w = &txs[k];
    double pr = w->tx_dbm - pl_db(cfg, dist_m[k]) - shadow_db(cfg, rng);
    info->rx_dbm = pr;
    if (pr < cfg->sensing_dbm)
        return SL_RX_SEN;
    const double noise_dbm = sl_grid_noise_dbm(cfg->grid, w->n_subch);
    const double u = cp_rng_uniform(rng);
    if (u < sl_bler(cfg->grid->curve, pr - noise_dbm))
        return SL_RX_PRO;
    /* Interference: each overlapping transmission, weighted by the share of
     * the wanted packet's sub-channels it covers. */
    double i_mw = 0.0;
    for (int i = 0; i < n_tx; i++) {
        if (i == k)
            continue;
        int a = w->subch > txs[i].subch ? w->subch : txs[i].subch;
        int e1 = w->subch + w->n_subch, e2 = txs[i].subch + txs[i].n_subch;
        int b = e1 < e2 ? e1 : e2;
        if (b <= a)
            continue;
        double p = txs[i].tx_dbm - pl_db(cfg, dist_m[i]) - shadow_db(cfg, rng);
        i_mw += sl_dbm_to_mw(p) * (double)(b - a) / w->n_subch;
        info->n_interferers++;
    }
    return sl_rx_decide_sinr(cfg, pr, noise_dbm, i_mw, u, info);
}

sl_rx_outcome_t sl_rx_decide_sinr(const sl_rx_cfg_t *cfg, double rx_dbm, double noise_dbm,
                                  double interf_mw, double u, sl_rx_info_t *info)
{
    sl_rx_info_t tmp;
    if (!info)
        info = &tmp;
    info->rx_dbm = rx_dbm;
    if (rx_dbm < cfg->sensing_dbm) {
        info->sinr_db = NAN;
        return SL_RX_SEN;
    }
    if (u < sl_bler(cfg->grid->curve, rx_dbm - noise_dbm)) {
        info->sinr_db = NAN;
        return SL_RX_PRO;
    }
    if (!(interf_mw > 0.0)) {
        info->sinr_db = rx_dbm - noise_dbm;
        return SL_RX_OK;
    }
    double sinr = rx_dbm - 10.0 * log10(sl_dbm_to_mw(noise_dbm) + interf_mw);
    info->sinr_db = sinr;
    return u < sl_bler(cfg->grid->curve, sinr) ? SL_RX_COL : SL_RX_OK;
}

const char *sl_rx_outcome_name(sl_rx_outcome_t o)
{
    static const char *const names[SL_RX_NOUTCOMES] = {"ok", "hd", "sen", "pro", "col"};
    return (unsigned)o < SL_RX_NOUTCOMES ? names[o] : "?";
}
