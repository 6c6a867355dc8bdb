/* Statistics: per directed OBU link counters, the delivery lateness
 * histogram, and the LINK_STATS message once per period. */
#include "emu_internal.h"

#include <math.h>
#include <string.h>

#include "cp_channels.h"
#include "cp_log.h"
#include "sl_events.h"

sl_emu_link_t *sl_emu_link_of(sl_emu_t *e, int tx_id, int rx_id)
{
    for (int i = 0; i < e->n_links; i++)
        if (e->links[i].tx_id == tx_id && e->links[i].rx_id == rx_id)
            return &e->links[i];
    if (e->n_links == CP_MAX_LINKS) {
        if (e->links_dropped++ == 0)
            CP_WARN(EV_LINKS_FULL, "more than %d links in one period; extra links not reported",
                    CP_MAX_LINKS);
        return NULL;
    }
    sl_emu_link_t *l = &e->links[e->n_links++];
    memset(l, 0, sizeof *l);
    l->tx_id = tx_id;
    l->rx_id = rx_id;
    return l;
}

double sl_emu_late_percentile_us(const sl_emu_t *e, double q)
{
    if (e->late_n == 0)
        return 0.0;
    int64_t want = (int64_t)ceil(q * (double)e->late_n);
    if (want < 1)
        want = 1;
    int64_t acc = 0;
    for (int b = 0; b <= SL_EMU_LATE_BINS; b++) {
        acc += e->late_hist[b];
        if (acc >= want)   /* upper edge of the bin, capped by the maximum */
            return fmin((double)(b + 1) * SL_EMU_LATE_BIN_US, (double)e->late_max_ns / 1000.0);
    }
    return (double)e->late_max_ns / 1000.0;
}

void sl_emu_publish_stats(sl_emu_t *e, int64_t sf, sl_emu_publish_fn pub, void *ctx)
{
    cp_link_stats_t *m = &e->stats_msg;
    memset(m, 0, sizeof *m);
    m->utime = e->t0_wall_us + (sl_emu_subframe_ns(e, sf) - e->t0_ns) / 1000;
    m->seq = e->stats_seq++;
    m->period_s = e->cfg.stats_period_s;
    if (e->cbr_n > 0)
        e->cbr_last = (float)(e->cbr_sum / (double)e->cbr_n);
    m->cbr = e->cbr_last;
    m->n_background = e->n_bg;
    m->rx_malformed = e->rx_malformed;
    m->rx_unknown_sender = e->rx_unknown;
    m->late_p50_us = (float)sl_emu_late_percentile_us(e, 0.50);
    m->late_p99_us = (float)sl_emu_late_percentile_us(e, 0.99);
    m->late_max_us = (float)((double)e->late_max_ns / 1000.0);
    m->n_links = (int16_t)e->n_links;
    for (int i = 0; i < e->n_links; i++) {
        const sl_emu_link_t *l = &e->links[i];
        cp_link_stat_t *o = &m->links[i];
        o->tx_id = l->tx_id;
        o->rx_id = l->rx_id;
        o->distance_m = l->sent ? (float)(l->dist_sum / l->sent) : 0.0f;
        o->sent = l->sent;
        o->delivered = l->delivered;
        o->lost_hd = l->lost[SL_RX_HD];
        o->lost_sen = l->lost[SL_RX_SEN];
        o->lost_pro = l->lost[SL_RX_PRO];
        o->lost_col = l->lost[SL_RX_COL];
    }
    int len = cp_link_stats_t_encode(e->stats_enc, 0, (int)sizeof e->stats_enc, m);
    if (len > 0 && pub)
        pub(ctx, CP_CH_LINK_STATS, e->stats_enc, len);
    /* new period */
    e->n_links = 0;
    e->links_dropped = 0;
    memset(e->late_hist, 0, sizeof e->late_hist);
    e->late_n = 0;
    e->late_max_ns = 0;
    e->cbr_sum = 0.0;
    e->cbr_n = 0;
}
