/* OBU transmissions: each OBU's SPS reservation shaped by its requests
 * (the selections through reselect.c), and per reserved occurrence the next
 * slots of its queue as transport blocks on the air. Also the pieces the
 * background shares: the sensing collection, the CBR note, the log of what
 * others will sense, the subframe's transmission list. */
#include "emu_internal.h"

#include <math.h>
#include <string.h>

#include "cp_log.h"
#include "reselect.h"
#include "sl_events.h"

int sl_emu_collect(sl_emu_t *e, int ue, int64_t now)
{
    const sl_sensing_cfg_t sc = {.sensing_dbm = e->cfg.sensing_dbm,
                                 .floor_dbm = e->cfg.sensing_dbm,   /* see highway_sim.c */
                                 .sigma_db = e->cfg.sigma_db,
                                 .wrap_m = 0.0,
                                 .pl = &e->pl};
    int n_ue = SL_EMU_MAX_OBU + e->n_bg;
    return sl_sensing_collect(&sc, e->ue, n_ue, ue, now, &e->rng, e->sense, SL_EMU_SENSE_CAP);
}

void sl_emu_note_pick(sl_emu_t *e, const sl_sps_pick_t *p)
{
    if (p->m_total > 0) {
        e->cbr_sum += (double)p->n_rsrp0 / p->m_total;
        e->cbr_n++;
    }
}

/* The subframes in (sf, sf + SL_SPS_MAX_T2] that OBU i's peer (the
 * addressee of its last unicast packet) reserves, as the SCIs of its
 * transmissions of the last 100 ms announced them: what i learns by
 * decoding them. A fresh reservation is unknown until its first use, as
 * with coinciding reselections (docs/sidelink.md section 2.2). Returns the
 * count. */
static int peer_subframes(const sl_emu_t *e, int i, int64_t sf, int64_t *out)
{
    uint8_t mark[SL_SPS_MAX_T2 + 1] = {0};
    const int peer = e->obu[i].peer_id;
    for (int j = 0; j < SL_EMU_MAX_OBU; j++) {
        if (j == i || !e->obu[j].used || !e->ue[j].active || e->obu[j].vehicle_id != peer)
            continue;
        const sl_txlog_t *l = &e->log[j];
        for (int k = 0; k < l->count; k++) {
            const sl_txrec_t *r = &l->rec[(l->head - 1 - k + SL_TXLOG_CAP) % SL_TXLOG_CAP];
            if (r->subframe <= sf - SL_P_STEP)
                break;   /* newest first */
            if (r->rri_ms <= 0)
                continue;   /* released */
            int64_t t = r->subframe + r->rri_ms;
            if (t <= sf)
                t += ((sf - t) / r->rri_ms + 1) * r->rri_ms;
            for (; t <= sf + SL_SPS_MAX_T2; t += r->rri_ms)
                mark[t - sf] = 1;
        }
    }
    int n = 0;
    for (int d = 1; d <= SL_SPS_MAX_T2; d++)
        if (mark[d])
            out[n++] = sf + d;
    return n;
}

/* (Re)selects the OBU's resources that need it, all of them when the
 * requested shape (count, width, period) changed. Its other resources are
 * avoided (one transport block per subframe), and with protect_peer the
 * subframes its peer transmits in, whatever the RSRP threshold's raises: a
 * helper that transmits there hears none of its ego's packets (half
 * duplex) and, on the ego's sub-channels, drowns them at every other
 * receiver (docs/protocol.md). */
static void obu_grants(sl_emu_t *e, int i, const sl_emu_qent_t *h, int64_t sf)
{
    sl_emu_obu_t *o = &e->obu[i];
    const int S = e->grid.n_subch;
    /* rsv_slots > 0 (re)shapes the reservation; 0 rides on the current one,
     * or asks for this packet's size when there is none. */
    int rsv = h->pkt.rsv_slots;
    int rri = h->pkt.rri_ms > 0 ? h->pkt.rri_ms : (o->rri_ms > 0 ? o->rri_ms : 100);
    int ride = rsv == 0 && o->n_res > 0;
    if (rsv == 0 && !ride)
        rsv = h->slots;
    if (!ride) {
        int l = rsv < S ? rsv : S;
        int k = (rsv + S - 1) / S;
        if (k > SL_EMU_MAX_RES)
            k = SL_EMU_MAX_RES;
        if (k != o->n_res || l != o->l_subch || rri != o->rri_ms) {
            for (int r = 0; r < SL_EMU_MAX_RES; r++)
                sl_sps_mac_reset(&o->res[r]);
            o->n_res = k;
            o->l_subch = l;
            o->rri_ms = rri;
        }
    }
    /* A resource whose counter ran out (reselect) is replaced now; one
     * released for disuse is revived only by a request that shapes the
     * reservation, or when nothing else is left. */
    int granted = 0;
    for (int r = 0; r < o->n_res; r++) {
        sl_sps_mac_t *m = &o->res[r];
        while (m->has_grant && !m->reselect && m->next_tx < sf)
            m->next_tx += m->rri_ms;   /* occurrences that passed while idle */
        granted += m->has_grant && !m->reselect;
    }
    const int revive = !ride || granted == 0;
    /* With a delay budget a (re)selection is triggered by new data: the
     * newest queued packet arrived in this subframe (or nothing is granted);
     * the selections it starts go on, SL_EMU_SEL_PER_TICK per subframe. */
    if (e->cfg.obu_pdb_ms > 0 && granted > 0) {
        if (o->q[(o->q_head + o->q_len - 1) % SL_EMU_QUEUE_CAP].arrival_sf == sf)
            o->select_open = 1;
        if (!o->select_open)
            return;
    }
    const int l = o->l_subch;
    rri = o->rri_ms;
    int ns = -1;
    int64_t avoid[SL_EMU_MAX_RES + SL_SPS_MAX_T2], peer_sf[SL_SPS_MAX_T2];
    int n_peer = -1;
    const sl_reselect_ctx_t rc = {.sps = &e->sps_obu, .own = e->own, .work = &e->work};
    int done = 0;
    for (int r = 0; r < o->n_res && done < SL_EMU_SEL_PER_TICK; r++) {
        sl_sps_mac_t *m = &o->res[r];
        if ((m->has_grant && !m->reselect) || (!m->has_grant && !revive))
            continue;
        done++;
        int na = 0;
        if (n_peer < 0)
            n_peer = e->cfg.protect_peer ? peer_subframes(e, i, sf, peer_sf) : 0;
        for (int j = 0; j < o->n_res; j++)
            if (j != r && o->res[j].has_grant && !o->res[j].reselect)
                avoid[na++] = o->res[j].next_tx;
        for (int j = 0; j < n_peer; j++)
            avoid[na++] = peer_sf[j];
        if (ns < 0)
            ns = sl_emu_collect(e, i, sf);
        int prio = h->pkt.priority >= 1 ? h->pkt.priority : 8;
        const sl_reselect_req_t rq = {.now = sf, .l_subch = l, .rri_ms = rri, .prio = prio,
                                      .avoid = avoid, .n_avoid = na};
        sl_sps_pick_t pick;
        (void)sl_reselect(&rc, &e->log[i], e->sense, ns, &rq, &e->rng, m, &pick);
        sl_emu_note_pick(e, &pick);
        o->unused[r] = 0;
    }
    o->select_open = done == SL_EMU_SEL_PER_TICK;   /* more may be waiting */
}

/* One transmission in the UE's log (what others will sense). */
void sl_emu_log_tx(sl_emu_t *e, int ue, int subch, int n_subch, int announce, int prio, int64_t sf)
{
    sl_txrec_t r = {.subframe = sf, .rri_ms = (int16_t)announce, .subch = (int8_t)subch,
                    .n_subch = (int8_t)n_subch, .prio = (int8_t)prio};
    sl_txlog_push(&e->log[ue], &r);
    e->tx_at[ue] = sf;
}

/* One transport block on the air in this subframe; returns its index or -1. */
int sl_emu_add_tx(sl_emu_t *e, int ue, int subch, int n_subch, double tx_dbm)
{
    int ntx = e->ntx;
    if (ntx == SL_EMU_MAX_TX_SF) {
        if (e->tx_overflow++ == 0)
            CP_WARN(EV_TX_FULL, "more than %d transmissions in one subframe", SL_EMU_MAX_TX_SF);
        return -1;
    }
    e->txs[ntx] = (sl_tx_t){.tx_dbm = tx_dbm, .subch = subch, .n_subch = n_subch};
    e->tx_ue[ntx] = ue;
    e->tx_q[ntx] = -1;
    e->ntx = ntx + 1;
    return ntx;
}

/* Receivers a packet is meant for, as OBU index bits. */
uint64_t sl_emu_intended(const sl_emu_t *e, int sender, const cp_ota_packet_t *p)
{
    uint64_t m = 0;
    for (int r = 0; r < SL_EMU_MAX_OBU; r++) {
        if (r == sender || !e->obu[r].used || !e->ue[r].active)
            continue;
        if (p->dst_id >= 0 && e->obu[r].vehicle_id != p->dst_id)
            continue;
        m |= (uint64_t)1 << r;
    }
    return m;
}

/* OBU transmissions of this subframe. Each reserved occurrence carries the
 * next slots of the queue in order: the rest of a packet begun earlier,
 * then whole or first parts of the following ones, each part a separate
 * transport block sharing the UE's power in proportion to its sub-channels.
 * Unused occurrences count towards the release of the resource. */
void sl_emu_obu_tx(sl_emu_t *e, int64_t sf)
{
    for (int i = 0; i < SL_EMU_MAX_OBU; i++) {
        sl_emu_obu_t *o = &e->obu[i];
        if (!o->used || !e->ue[i].active)
            continue;
        sl_emu_qent_t *h = o->q_len ? &o->q[o->q_head] : NULL;
        if (h && h->arrival_sf <= sf)
            obu_grants(e, i, h, sf);
        else
            h = NULL;
        int sent = 0;
        for (int r = 0; r < o->n_res; r++) {
            sl_sps_mac_t *m = &o->res[r];
            if (!m->has_grant || m->next_tx != sf)
                continue;
            if (m->reselect) {   /* released in its last SCI: never sent on again */
                m->next_tx += m->rri_ms;
                continue;
            }
            if (!h || sent) {
                m->next_tx += m->rri_ms;
                if (++o->unused[r] >= e->cfg.reselect_after)
                    m->has_grant = 0;   /* released; a new request selects anew */
                continue;
            }
            o->unused[r] = 0;
            sent = 1;
            /* plan the parts of this occurrence */
            int qs[SL_MAX_SUBCH], ps[SL_MAX_SUBCH], np = 0, used = 0;
            for (int qi = 0; qi < o->q_len && used < m->l_subch && np < SL_MAX_SUBCH; qi++) {
                int slot = (o->q_head + qi) % SL_EMU_QUEUE_CAP;
                sl_emu_qent_t *q = &o->q[slot];
                if (q->arrival_sf > sf)
                    break;
                int part = q->slots - q->sent_slots;
                if (part <= 0)
                    continue;
                if (part > m->l_subch - used)
                    part = m->l_subch - used;
                qs[np] = slot;
                ps[np++] = part;
                used += part;
            }
            int prio = h->pkt.priority >= 1 ? h->pkt.priority : 8;
            int announce = sl_sps_mac_on_tx(m, &e->sps, &e->rng);
            sl_emu_log_tx(e, i, m->subch, used, announce, prio, sf);
            int subch = m->subch;
            for (int j = 0; j < np; j++) {
                sl_emu_qent_t *q = &o->q[qs[j]];
                double p_dbm = e->ue[i].tx_dbm + 10.0 * log10((double)ps[j] / used);
                int k = sl_emu_add_tx(e, i, subch, ps[j], p_dbm);
                subch += ps[j];
                if (q->sent_slots == 0) {
                    q->alive = sl_emu_intended(e, i, &q->pkt);
                    memset(q->cause, 0, sizeof q->cause);
                }
                q->sent_slots += ps[j];
                if (k >= 0)
                    e->tx_q[k] = qs[j];
                else
                    q->alive = 0;   /* could not be put on the air: lost everywhere */
            }
        }
    }
}
