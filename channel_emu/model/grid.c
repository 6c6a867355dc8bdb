/* Resource grid presets; docs/sidelink.md section 1. */
#include "grid.h"

#include <math.h>

#include "cp_err.h"
#include "tbs.h"

int sl_grid_init(sl_grid_t *g, int bandwidth_mhz, int model_s)
{
    if ((bandwidth_mhz != 10 && bandwidth_mhz != 20) || (model_s != 2 && model_s != 4))
        return CP_ERR_RANGE;
    g->bandwidth_mhz = bandwidth_mhz;
    g->n_rb = bandwidth_mhz * 5;
    g->model_s = model_s;
    g->n_subch = model_s * (bandwidth_mhz / 10);
    if (model_s == 4) {
        g->subch_rb = 12;
        g->data_rb = 10;
        g->mcs = 9;
        g->curve = SL_BLER_R07;
    } else {
        g->subch_rb = 14;
        g->data_rb = 12;
        g->mcs = 8;
        g->curve = SL_BLER_R05;
    }
    g->slot_bits = sl_tbs_bits(g->mcs, g->data_rb);
    g->noise_dbm = -95.0 - 10.0 * log10(50.0 / g->data_rb);
    return CP_OK;
}

int sl_grid_slots(const sl_grid_t *g, int bytes)
{
    if (bytes <= 0)
        return 1;
    return (bytes * 8 + g->slot_bits - 1) / g->slot_bits;
}

double sl_grid_noise_dbm(const sl_grid_t *g, int l_subch)
{
    if (l_subch <= 1)
        return g->noise_dbm;
    int rb = sl_pssch_prb(l_subch, g->subch_rb, 1);
    if (rb <= 0)
        rb = g->data_rb * l_subch;
    return g->noise_dbm + 10.0 * log10((double)rb / g->data_rb);
}
