/* Sensing history rebuilt from transmission logs; docs/sidelink.md section 2.1. */
#include "sensing.h"

#include <math.h>
#include <string.h>

void sl_txlog_reset(sl_txlog_t *l)
{
    memset(l, 0, sizeof *l);
}

void sl_txlog_push(sl_txlog_t *l, const sl_txrec_t *r)
{
    l->rec[l->head] = *r;
    l->head = (l->head + 1) % SL_TXLOG_CAP;
    if (l->count < SL_TXLOG_CAP)
        l->count++;
}

int sl_txlog_subframes(const sl_txlog_t *l, int64_t from, int64_t to, int64_t *out, int cap)
{
    int n = 0;
    for (int i = 0; i < l->count && n < cap; i++) {
        const sl_txrec_t *r = &l->rec[(l->head - 1 - i + SL_TXLOG_CAP) % SL_TXLOG_CAP];
        if (r->subframe < from)
            break;   /* newest first: the rest is older */
        if (r->subframe < to)
            out[n++] = r->subframe;
    }
    return n;
}

double sl_distance(double x1, double y1, double x2, double y2, double wrap_m)
{
    double dx = fabs(x1 - x2);
    if (wrap_m > 0.0) {
        if (dx >= wrap_m)
            dx = fmod(dx, wrap_m);
        if (dx > wrap_m - dx)
            dx = wrap_m - dx;
    }
    double dy = y1 - y2;
    return sqrt(dx * dx + dy * dy);
}

/* Appends what self sensed of UE j; returns the new count. */
static int sense_one(const sl_sensing_cfg_t *cfg, const sl_ue_t *me, const sl_ue_t *u, int64_t now,
                     cp_rng_t *rng, sl_sense_t *out, int n, int cap)
{
    if (!u->active || !u->log || u->log->count == 0)
        return n;
    const int64_t from = now - SL_SENSE_WINDOW;
    double d = sl_distance(me->x, me->y, u->x, u->y, cfg->wrap_m);
    double mean = u->tx_dbm - (cfg->pl ? sl_pathloss_fast_db(cfg->pl, d) : sl_pathloss_db(d));
    if (mean + 5.0 * cfg->sigma_db < cfg->floor_dbm)
        return n;   /* never above the floor */
    const sl_txlog_t *l = u->log;
    for (int i = 0; i < l->count && n < cap; i++) {
        const sl_txrec_t *r = &l->rec[(l->head - 1 - i + SL_TXLOG_CAP) % SL_TXLOG_CAP];
        if (r->subframe < from)
            break;
        if (r->subframe >= now)
            continue;
        double p = mean - (cfg->pl ? sl_shadowing_fast_db(cfg->pl, rng, cfg->sigma_db)
                                   : sl_shadowing_db(rng, cfg->sigma_db));
        if (p < cfg->floor_dbm)
            continue;
        sl_sense_t *e = &out[n++];
        e->subframe = r->subframe;
        e->rx_dbm = (float)p;
        e->rri_ms = r->rri_ms;
        e->subch = r->subch;
        e->n_subch = r->n_subch;
        e->prio = r->prio;
        e->decoded = p >= cfg->sensing_dbm;
    }
    return n;
}

int sl_sensing_collect(const sl_sensing_cfg_t *cfg, const sl_ue_t *ues, int n_ues, int self,
                       int64_t now, cp_rng_t *rng, sl_sense_t *out, int cap)
{
    int n = 0;
    for (int j = 0; j < n_ues && n < cap; j++)
        if (j != self)
            n = sense_one(cfg, &ues[self], &ues[j], now, rng, out, n, cap);
    return n;
}

int sl_sensing_collect_from(const sl_sensing_cfg_t *cfg, const sl_ue_t *ues, const int *cand,
                            int n_cand, int self, int64_t now, cp_rng_t *rng, sl_sense_t *out,
                            int cap)
{
    int n = 0;
    for (int i = 0; i < n_cand && n < cap; i++)
        if (cand[i] != self)
            n = sense_one(cfg, &ues[self], &ues[cand[i]], now, rng, out, n, cap);
    return n;
}
