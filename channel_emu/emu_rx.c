/* Reception: every OBU part decided at its intended receivers
 * (reception.c), packets completed when their last part went out, and the
 * delivery ring published at the modelled time. */
#include "emu_internal.h"

#include <math.h>
#include <string.h>

#include "cp_channels.h"
#include "cp_log.h"
#include "sl_events.h"

void sl_emu_count_decided(sl_emu_t *e, int s, int kind, uint64_t meant, uint64_t alive)
{
    for (int r = 0; r < SL_EMU_MAX_OBU; r++)
        if (meant >> r & 1) {
            sl_emu_link_count_t *n = &e->obu[s].link_count[kind][r];
            n->decided++;
            n->lost += !(alive >> r & 1);
        }
}

/* Accounts a packet whose last part went out and queues its delivery,
 * numbered per receiver among the sender's packets of its type. */
static void complete(sl_emu_t *e, int s, sl_emu_qent_t *h, int64_t sf)
{
    sl_emu_obu_t *o = &e->obu[s];
    uint64_t meant = sl_emu_intended(e, s, &h->pkt);
    for (int r = 0; r < SL_EMU_MAX_OBU; r++) {
        if (!(meant >> r & 1))
            continue;
        sl_emu_link_t *l = sl_emu_link_of(e, o->vehicle_id, e->obu[r].vehicle_id);
        if (!l)
            continue;
        l->sent++;
        l->dist_sum += sl_distance(e->ue[s].x, e->ue[s].y, e->ue[r].x, e->ue[r].y, 0.0);
        if (h->alive >> r & 1)
            l->delivered++;
        else
            l->lost[h->cause[r] ? h->cause[r] : SL_RX_SEN]++;
    }
    e->sent_total++;
    o->tx_packets++;
    if (!(h->alive & meant)) {
        sl_emu_count_decided(e, s, h->kind, meant, 0);
        return;
    }
    if (e->d_len == SL_EMU_DELIV_CAP) {
        if (e->deliv_overflow++ == 0)
            CP_WARN(EV_DELIV_FULL, "delivery ring full (%d)", SL_EMU_DELIV_CAP);
        sl_emu_count_decided(e, s, h->kind, meant, 0);
        return;
    }
    sl_emu_deliv_t *d = &e->deliv[(e->d_head + e->d_len) % SL_EMU_DELIV_CAP];
    e->d_len++;
    d->due_ns = sl_emu_subframe_ns(e, sf + 1) + (int64_t)llround(e->cfg.proc_delay_ms * 1e6);
    d->mask = h->alive & meant;
    d->pkt = h->pkt;
    for (int r = 0; r < SL_EMU_MAX_OBU; r++)
        if (d->mask >> r & 1)
            d->count[r] = o->link_count[h->kind][r];
    sl_emu_count_decided(e, s, h->kind, meant, d->mask);
}

/* Decides every OBU part at its intended receivers, then completes the
 * packets whose last part went out (in queue order). */
void sl_emu_receive(sl_emu_t *e, int64_t sf)
{
    const int ntx = e->ntx;
    const sl_rx_cfg_t rxc = {.grid = &e->grid, .sensing_dbm = e->cfg.sensing_dbm,
                             .sigma_db = e->cfg.sigma_db, .pl = &e->pl};
    for (int k = 0; k < ntx && !e->cfg.perfect; k++) {
        int s = e->tx_ue[k];
        if (s >= SL_EMU_MAX_OBU || e->tx_q[k] < 0)
            continue;   /* background: interference only */
        sl_emu_qent_t *h = &e->obu[s].q[e->tx_q[k]];
        for (int r = 0; r < SL_EMU_MAX_OBU; r++) {
            if (!(h->alive >> r & 1))
                continue;
            for (int i = 0; i < ntx; i++) {
                const sl_ue_t *t = &e->ue[e->tx_ue[i]];
                e->dist[i] = sl_distance(t->x, t->y, e->ue[r].x, e->ue[r].y, 0.0);
            }
            sl_rx_outcome_t out = sl_rx_decide(&rxc, e->txs, ntx, k, e->dist, e->tx_at[r] == sf,
                                               &e->rng, NULL);
            if (out != SL_RX_OK) {
                h->alive &= ~((uint64_t)1 << r);
                h->cause[r] = (uint8_t)out;
            }
        }
    }
    for (int s = 0; s < SL_EMU_MAX_OBU; s++) {
        sl_emu_obu_t *o = &e->obu[s];
        while (o->q_len > 0 && o->q[o->q_head].sent_slots >= o->q[o->q_head].slots) {
            complete(e, s, &o->q[o->q_head], sf);
            o->q_head = (o->q_head + 1) % SL_EMU_QUEUE_CAP;
            o->q_len--;
        }
    }
}

void sl_emu_deliver_due(sl_emu_t *e, int64_t now_ns, sl_emu_publish_fn pub, void *ctx)
{
    while (e->d_len > 0) {
        sl_emu_deliv_t *d = &e->deliv[e->d_head];
        if (d->due_ns > now_ns)
            break;
        d->pkt.deliver_utime = e->t0_wall_us + (d->due_ns - e->t0_ns) / 1000;
        for (int r = 0; r < SL_EMU_MAX_OBU; r++) {
            if (!(d->mask >> r & 1))
                continue;
            /* numbered per receiver, so it can tell the bus's losses from the air's */
            d->pkt.rx_seq = ++e->obu[r].rx_seq;
            d->pkt.link_seq = d->count[r].decided + 1;
            d->pkt.link_lost = d->count[r].lost;
            int len = cp_ota_packet_t_encode(e->enc, 0, (int)sizeof e->enc, &d->pkt);
            if (len <= 0)
                continue;
            char ch[CP_CHANNEL_MAX];
            if (pub)
                pub(ctx, cp_channel(ch, CP_CH_OTA_RX, e->obu[r].vehicle_id), e->enc, len);
            e->delivered_total++;
        }
        int64_t late = now_ns - d->due_ns;
        int bin = (int)(late / (SL_EMU_LATE_BIN_US * 1000));
        e->late_hist[bin < SL_EMU_LATE_BINS ? bin : SL_EMU_LATE_BINS]++;
        e->late_n++;
        if (late > e->late_max_ns)
            e->late_max_ns = late;
        e->d_head = (e->d_head + 1) % SL_EMU_DELIV_CAP;
        e->d_len--;
    }
}
