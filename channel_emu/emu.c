/* The live sidelink emulator (see emu.h for the contract). Mode 4 SPS per
 * OBU and per background vehicle (specs/sidelink.md 1.2, 1.3), reception
 * with the attribution of 1.4, path loss and BLER of 2.1. Time is injected:
 * subframe numbers plus the monotonic time a tick started. */
#include "emu.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cp_channels.h"
#include "cp_err.h"
#include "cp_log.h"
#include "reselect.h"
#include "sl_events.h"

#define F(name, type, field, lo, hi, def, help) \
    {name, type, offsetof(sl_emu_cfg_t, field), lo, hi, def, help}
const cp_cfg_entry_t sl_emu_cfg_table[] = {
    F("bandwidth_mhz", CP_CFG_INT, bandwidth_mhz, 10, 20, "10", "channel bandwidth, 10 or 20 MHz"),
    F("subchannels", CP_CFG_INT, subchannels, 2, 4, "4", "S of the model: 2 or 4 (per 10 MHz)"),
    F("tx_power_dbm", CP_CFG_DOUBLE, tx_power_dbm, -10, 33, "20", "transmit power of every UE"),
    F("sensing_dbm", CP_CFG_DOUBLE, sensing_dbm, -130, -50, "-90.5", "P_sen: decoding floor and RSRP threshold"),
    F("sigma_db", CP_CFG_DOUBLE, sigma_db, 0, 20, "3", "log-normal shadowing sigma"),
    F("prob_keep", CP_CFG_DOUBLE, prob_keep, 0, 1, "0", "probResourceKeep"),
    F("reselect_after", CP_CFG_INT, reselect_after, 1, 9, "3", "unused reserved occurrences before release"),
    F("bg_density", CP_CFG_DOUBLE, bg_density, 0, 1, "0.1", "background vehicles per metre"),
    F("bg_road_m", CP_CFG_DOUBLE, bg_road_m, 200, 20000, "3000", "background road length around the first OBU"),
    F("bg_lanes", CP_CFG_INT, bg_lanes, 1, 8, "3", "background lanes"),
    F("bg_rate_hz", CP_CFG_DOUBLE, bg_rate_hz, 10, 50, "10", "background packet rate: 10, 20 or 50 Hz"),
    F("bg_packet_bytes", CP_CFG_INT, bg_packet_bytes, 1, 1400, "190", "background packet size"),
    F("bg_speed_mps", CP_CFG_DOUBLE, bg_speed_mps, 0, 60, "30", "background mean speed"),
    F("proc_delay_ms", CP_CFG_DOUBLE, proc_delay_ms, 0, 100, "0", "added after the last subframe of a packet"),
    F("perfect", CP_CFG_BOOL, perfect, 0, 1, "false", "deliver every packet, same timing, no losses"),
    F("seed", CP_CFG_INT, seed, 0, 9.2e18, "1", "PRNG seed (logged)"),
    F("stats_period_s", CP_CFG_DOUBLE, stats_period_s, 0.1, 60, "1", "LINK_STATS period"),
    F("rt_priority", CP_CFG_INT, rt_priority, 0, 99, "0", "SCHED_FIFO priority for the subframe clock, 0 = normal scheduling"),
    F("lcm_url", CP_CFG_STRING, lcm_url, 0, 0, "", "LCM provider URL, empty = LCM default"),
    F("log_level", CP_CFG_STRING, log_level, 0, 0, "info", "error, warn, info or debug"),
};
#undef F
const size_t sl_emu_cfg_table_n = sizeof sl_emu_cfg_table / sizeof sl_emu_cfg_table[0];

void sl_emu_cfg_default(sl_emu_cfg_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    (void)cp_config_defaults(sl_emu_cfg_table, sl_emu_cfg_table_n, cfg);
}

int64_t sl_emu_subframe_ns(const sl_emu_t *e, int64_t sf)
{
    return e->t0_ns + sf * (int64_t)1000000;
}

static int rri_of_rate(double hz)
{
    return (int)lround(1000.0 / hz);
}

static int rri_allowed(int rri)
{
    return rri == 20 || rri == 50 || (rri >= 100 && rri <= 1000 && rri % 100 == 0);
}

int sl_emu_cfg_check(const sl_emu_cfg_t *c, const char **why)
{
    const char *w = NULL;
    int rri = rri_of_rate(c->bg_rate_hz);
    if (c->bandwidth_mhz != 10 && c->bandwidth_mhz != 20)
        w = "bandwidth_mhz must be 10 or 20";
    else if (c->subchannels != 2 && c->subchannels != 4)
        w = "subchannels must be 2 or 4";
    else if (rri != 20 && rri != 50 && rri != 100)
        w = "bg_rate_hz must be 10, 20 or 50";
    else if (c->bg_density * c->bg_road_m > SL_EMU_MAX_BG)
        w = "bg_density * bg_road_m exceeds the background capacity (2048 vehicles)";
    if (why)
        *why = w;
    return w ? CP_ERR_RANGE : CP_OK;
}

int sl_emu_init(sl_emu_t *e, const sl_emu_cfg_t *cfg, int64_t t0_ns, int64_t t0_wall_us)
{
    int rc0 = sl_emu_cfg_check(cfg, NULL);
    if (rc0 < 0)
        return rc0;
    memset(e, 0, sizeof *e);
    e->cfg = *cfg;
    int rc = sl_grid_init(&e->grid, (int)cfg->bandwidth_mhz, (int)cfg->subchannels);
    if (rc < 0)
        return rc;
    int rri = rri_of_rate(cfg->bg_rate_hz);
    if (rri != 20 && rri != 50 && rri != 100)
        return CP_ERR_RANGE;
    if (cfg->bg_density * cfg->bg_road_m > SL_EMU_MAX_BG)
        return CP_ERR_FULL;
    sl_sps_cfg_default(&e->sps, &e->grid, cfg->sensing_dbm);
    e->sps.prob_keep = cfg->prob_keep;
    sl_pathloss_table_init(&e->pl);
    cp_rng_seed(&e->rng, (uint64_t)cfg->seed);
    e->t0_ns = t0_ns;
    e->t0_wall_us = t0_wall_us;
    e->sf = -1;
    e->bg_rri = rri;
    int l = sl_grid_slots(&e->grid, (int)cfg->bg_packet_bytes);
    e->bg_l = l > e->grid.n_subch ? e->grid.n_subch : l;
    e->n_bg = (int)lround(cfg->bg_density * cfg->bg_road_m);
    e->next_stats_sf = (int64_t)llround(cfg->stats_period_s * 1000.0);
    for (int i = 0; i < SL_EMU_MAX_UE; i++) {
        e->ue[i].log = &e->log[i];
        e->ue[i].tx_dbm = cfg->tx_power_dbm;
        e->tx_at[i] = -1;
    }
    return CP_OK;
}

/* Background vehicles on a straight road of bg_road_m centred on (x, y). */
static void place_background(sl_emu_t *e, double x, double y)
{
    const sl_emu_cfg_t *c = &e->cfg;
    e->bg_x0 = x - c->bg_road_m / 2.0;
    for (int b = 0; b < e->n_bg; b++) {
        int lane = b % (int)c->bg_lanes;
        int dir = lane < (c->bg_lanes + 1) / 2 ? 1 : -1;
        double sp = c->bg_speed_mps * (1.0 + 0.1 * cp_rng_normal(&e->rng));
        sl_ue_t *u = &e->ue[SL_EMU_MAX_OBU + b];
        u->x = e->bg_x0 + cp_rng_uniform(&e->rng) * c->bg_road_m;
        u->y = y + (lane - (double)(c->bg_lanes - 1) / 2.0) * 4.0;
        u->active = 1;
        e->bg_vx[b] = dir * sp;
        e->bg_phase[b] = (int)cp_rng_range(&e->rng, 0, e->bg_rri - 1);
    }
    e->bg_placed = 1;
    CP_INFO(EV_BG, "%d background vehicles on %.0f m around x=%.1f y=%.1f, %d ms, %d sub-channel(s)",
            e->n_bg, c->bg_road_m, x, y, e->bg_rri, e->bg_l);
}

static int obu_find(const sl_emu_t *e, int id)
{
    for (int i = 0; i < SL_EMU_MAX_OBU; i++)
        if (e->obu[i].used && e->obu[i].vehicle_id == id)
            return i;
    return -1;
}

void sl_emu_on_vehicle_state(sl_emu_t *e, const cp_vehicle_state_t *s, int64_t now_ns)
{
    if (s->role != CP_VEHICLE_STATE_T_ROLE_HELPER && s->role != CP_VEHICLE_STATE_T_ROLE_EGO)
        return;   /* background scene vehicles are not OBUs */
    if (!isfinite(s->x) || !isfinite(s->y) || !isfinite(s->speed_mps) || !isfinite(s->heading_rad)) {
        e->rx_malformed++;
        return;
    }
    int i = obu_find(e, s->vehicle_id);
    if (i < 0) {
        for (i = 0; i < SL_EMU_MAX_OBU && e->obu[i].used; i++)
            ;
        if (i == SL_EMU_MAX_OBU) {
            e->rx_unknown++;
            CP_WARN(EV_UNKNOWN, "vehicle %d ignored: %d OBUs already", s->vehicle_id, SL_EMU_MAX_OBU);
            return;
        }
        memset(&e->obu[i], 0, sizeof e->obu[i]);
        e->obu[i].used = 1;
        e->obu[i].vehicle_id = s->vehicle_id;
        sl_txlog_reset(&e->log[i]);
        CP_INFO(EV_OBU_NEW, "OBU %d (role %d) at x=%.1f y=%.1f", s->vehicle_id, s->role, s->x, s->y);
    }
    sl_emu_obu_t *o = &e->obu[i];
    o->role = s->role;
    o->x = s->x;
    o->y = s->y;
    o->vx = s->speed_mps * cos(s->heading_rad);
    o->vy = s->speed_mps * sin(s->heading_rad);
    o->state_ns = now_ns;
    e->ue[i].x = s->x;
    e->ue[i].y = s->y;
    e->ue[i].active = 1;
    if (!e->bg_placed)
        place_background(e, s->x, s->y);
}

int sl_emu_on_ota_tx(sl_emu_t *e, const void *buf, int len)
{
    cp_ota_packet_t *pp = &e->rx_scratch;   /* 1.4 kB: not on the stack */
    if (!buf || len <= 0 || cp_ota_packet_t_decode(buf, 0, len, pp) < 0) {
        e->rx_malformed++;
        CP_WARN(EV_MALFORMED, "undecodable OTA_TX message (%d bytes), %lld so far", len,
                (long long)e->rx_malformed);
        return CP_ERR_DECODE;
    }
    const cp_ota_packet_t p = *pp;
    if (p.len < 0 ||
        p.len > CP_OTA_PACKET_T_MAX_BYTES || p.air_bytes <= 0 || p.rsv_slots < 0 ||
        p.rsv_slots > e->grid.n_subch * SL_EMU_MAX_RES || (p.rri_ms != 0 && !rri_allowed(p.rri_ms)) ||
        p.priority < 0 || p.priority > 8) {
        e->rx_malformed++;
        CP_WARN(EV_MALFORMED, "malformed OTA_TX message (%d bytes), %lld so far", len,
                (long long)e->rx_malformed);
        return CP_ERR_DECODE;
    }
    int i = obu_find(e, p.src_id);
    if (i < 0 || !e->ue[i].active) {
        e->rx_unknown++;
        CP_WARN(EV_UNKNOWN, "packet from unknown sender %d, %lld so far", p.src_id,
                (long long)e->rx_unknown);
        return CP_ERR_UNKNOWN;
    }
    sl_emu_obu_t *o = &e->obu[i];
    if (o->q_len == SL_EMU_QUEUE_CAP) {
        o->overflow++;
        e->q_overflow++;
        CP_WARN(EV_OVERFLOW, "queue of OBU %d full (%d), %lld dropped", o->vehicle_id,
                SL_EMU_QUEUE_CAP, (long long)o->overflow);
        return CP_ERR_FULL;
    }
    sl_emu_qent_t *q = &o->q[(o->q_head + o->q_len) % SL_EMU_QUEUE_CAP];
    o->q_len++;
    q->pkt = p;
    q->arrival_sf = e->sf + 1;
    q->slots = sl_grid_slots(&e->grid, p.air_bytes);
    q->sent_slots = 0;
    q->alive = 0;
    return CP_OK;
}

/* ---- SPS of the OBUs and the background ---------------------------------- */

static int collect(sl_emu_t *e, int ue, int64_t now)
{
    const sl_sensing_cfg_t sc = {.sensing_dbm = e->cfg.sensing_dbm,
                                 .floor_dbm = e->cfg.sensing_dbm,   /* see highway_sim.c */
                                 .sigma_db = e->cfg.sigma_db,
                                 .wrap_m = 0.0,
                                 .pl = &e->pl};
    int n_ue = SL_EMU_MAX_OBU + e->n_bg;
    return sl_sensing_collect(&sc, e->ue, n_ue, ue, now, &e->rng, e->sense, SL_EMU_SENSE_CAP);
}

static void note_pick(sl_emu_t *e, const sl_sps_pick_t *p)
{
    if (p->m_total > 0) {
        e->cbr_sum += (double)p->n_rsrp0 / p->m_total;
        e->cbr_n++;
    }
}

/* (Re)selects the OBU's resources that need it, all of them when the
 * requested shape (count, width, period) changed. */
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
    const int l = o->l_subch;
    rri = o->rri_ms;
    int ns = -1;
    int64_t avoid[SL_EMU_MAX_RES];
    const sl_reselect_ctx_t rc = {.sps = &e->sps, .own = e->own, .work = &e->work};
    int done = 0;
    for (int r = 0; r < o->n_res && done < SL_EMU_SEL_PER_TICK; r++) {
        sl_sps_mac_t *m = &o->res[r];
        if ((m->has_grant && !m->reselect) || (!m->has_grant && !revive))
            continue;
        done++;
        int na = 0;
        for (int j = 0; j < o->n_res; j++)
            if (j != r && o->res[j].has_grant && !o->res[j].reselect)
                avoid[na++] = o->res[j].next_tx;
        if (ns < 0)
            ns = collect(e, i, sf);
        int prio = h->pkt.priority >= 1 ? h->pkt.priority : 8;
        const sl_reselect_req_t rq = {.now = sf, .l_subch = l, .rri_ms = rri, .prio = prio,
                                      .avoid = avoid, .n_avoid = na};
        sl_sps_pick_t pick;
        (void)sl_reselect(&rc, &e->log[i], e->sense, ns, &rq, &e->rng, m, &pick);
        note_pick(e, &pick);
        o->unused[r] = 0;
    }
}

static void bg_step(sl_emu_t *e, int64_t sf)
{
    if (!e->bg_placed)
        return;
    if (sf % 100 == 0) {   /* positions advance every 100 ms, wrapping on the road */
        for (int b = 0; b < e->n_bg; b++) {
            sl_ue_t *u = &e->ue[SL_EMU_MAX_OBU + b];
            double x = u->x - e->bg_x0 + e->bg_vx[b] * 0.1;
            u->x = e->bg_x0 + fmod(x + e->cfg.bg_road_m, e->cfg.bg_road_m);
        }
    }
    const sl_reselect_ctx_t rc = {.sps = &e->sps, .own = e->own, .work = &e->work};
    for (int b = 0; b < e->n_bg; b++) {
        if ((sf - e->bg_phase[b]) % e->bg_rri != 0)
            continue;
        sl_sps_mac_t *m = &e->bg_mac[b];
        if (!m->has_grant || m->reselect || m->next_tx <= sf || m->next_tx > sf + e->bg_rri) {
            int ue = SL_EMU_MAX_OBU + b;
            int ns = collect(e, ue, sf);
            const sl_reselect_req_t rq = {.now = sf, .l_subch = e->bg_l, .rri_ms = e->bg_rri,
                                          .prio = 8};
            sl_sps_pick_t pick;
            (void)sl_reselect(&rc, &e->log[ue], e->sense, ns, &rq, &e->rng, m, &pick);
            note_pick(e, &pick);
        }
        e->bg_pending[b] = 1;
    }
}

/* One transmission in the UE's log (what others will sense). */
static void log_tx(sl_emu_t *e, int ue, int subch, int n_subch, int announce, int prio, int64_t sf)
{
    sl_txrec_t r = {.subframe = sf, .rri_ms = (int16_t)announce, .subch = (int8_t)subch,
                    .n_subch = (int8_t)n_subch, .prio = (int8_t)prio};
    sl_txlog_push(&e->log[ue], &r);
    e->tx_at[ue] = sf;
}

/* One transport block on the air in this subframe; returns its index or -1. */
static int add_tx(sl_emu_t *e, int ue, int subch, int n_subch, double tx_dbm)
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
static uint64_t intended(const sl_emu_t *e, int sender, const cp_ota_packet_t *p)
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

static sl_emu_link_t *link_of(sl_emu_t *e, int tx_id, int rx_id)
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

/* OBU transmissions of this subframe. Each reserved occurrence carries the
 * next slots of the queue in order: the rest of a packet begun earlier,
 * then whole or first parts of the following ones, each part a separate
 * transport block sharing the UE's power in proportion to its sub-channels.
 * Unused occurrences count towards the release of the resource. */
static void obu_tx(sl_emu_t *e, int64_t sf)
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
            log_tx(e, i, m->subch, used, announce, prio, sf);
            int subch = m->subch;
            for (int j = 0; j < np; j++) {
                sl_emu_qent_t *q = &o->q[qs[j]];
                double p_dbm = e->ue[i].tx_dbm + 10.0 * log10((double)ps[j] / used);
                int k = add_tx(e, i, subch, ps[j], p_dbm);
                subch += ps[j];
                if (q->sent_slots == 0) {
                    q->alive = intended(e, i, &q->pkt);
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

static void bg_tx(sl_emu_t *e, int64_t sf)
{
    for (int b = 0; b < e->n_bg; b++) {
        sl_sps_mac_t *m = &e->bg_mac[b];
        if (!e->bg_pending[b] || !m->has_grant || m->next_tx != sf)
            continue;
        int ue = SL_EMU_MAX_OBU + b;
        int subch = m->subch;
        int announce = sl_sps_mac_on_tx(m, &e->sps, &e->rng);
        log_tx(e, ue, subch, m->l_subch, announce, 8, sf);
        (void)add_tx(e, ue, subch, m->l_subch, e->ue[ue].tx_dbm);
        e->bg_pending[b] = 0;
    }
}

/* Accounts a packet whose last part went out and queues its delivery. */
static void complete(sl_emu_t *e, int s, sl_emu_qent_t *h, int64_t sf)
{
    sl_emu_obu_t *o = &e->obu[s];
    uint64_t meant = intended(e, s, &h->pkt);
    for (int r = 0; r < SL_EMU_MAX_OBU; r++) {
        if (!(meant >> r & 1))
            continue;
        sl_emu_link_t *l = link_of(e, o->vehicle_id, e->obu[r].vehicle_id);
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
    if (!(h->alive & meant))
        return;
    if (e->d_len == SL_EMU_DELIV_CAP) {
        if (e->deliv_overflow++ == 0)
            CP_WARN(EV_DELIV_FULL, "delivery ring full (%d)", SL_EMU_DELIV_CAP);
        return;
    }
    sl_emu_deliv_t *d = &e->deliv[(e->d_head + e->d_len) % SL_EMU_DELIV_CAP];
    e->d_len++;
    d->due_ns = sl_emu_subframe_ns(e, sf + 1) + (int64_t)llround(e->cfg.proc_delay_ms * 1e6);
    d->mask = h->alive & meant;
    d->pkt = h->pkt;
}

/* Decides every OBU part at its intended receivers, then completes the
 * packets whose last part went out (in queue order). */
static void receive(sl_emu_t *e, int64_t sf)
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

static void deliver_due(sl_emu_t *e, int64_t now_ns, sl_emu_publish_fn pub, void *ctx)
{
    while (e->d_len > 0) {
        sl_emu_deliv_t *d = &e->deliv[e->d_head];
        if (d->due_ns > now_ns)
            break;
        d->pkt.deliver_utime = e->t0_wall_us + (d->due_ns - e->t0_ns) / 1000;
        int len = cp_ota_packet_t_encode(e->enc, 0, (int)sizeof e->enc, &d->pkt);
        for (int r = 0; r < SL_EMU_MAX_OBU && len > 0; r++) {
            if (!(d->mask >> r & 1))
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

static void publish_stats(sl_emu_t *e, int64_t sf, sl_emu_publish_fn pub, void *ctx)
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

static void obu_positions(sl_emu_t *e, int64_t now_ns)
{
    for (int i = 0; i < SL_EMU_MAX_OBU; i++) {
        sl_emu_obu_t *o = &e->obu[i];
        if (!o->used || !e->ue[i].active)
            continue;
        double age = (double)(now_ns - o->state_ns) * 1e-9;
        if (age > SL_EMU_STATE_TIMEOUT_S) {
            e->ue[i].active = 0;
            CP_INFO(EV_OBU_GONE, "OBU %d silent for %.1f s: removed", o->vehicle_id, age);
            o->used = 0;
            continue;
        }
        if (age < 0.0)
            age = 0.0;
        e->ue[i].x = o->x + o->vx * age;   /* extrapolate between 10 Hz states */
        e->ue[i].y = o->y + o->vy * age;
    }
}

void sl_emu_tick(sl_emu_t *e, int64_t sf, int64_t now_ns, sl_emu_publish_fn pub, void *ctx)
{
    e->sf = sf;
    deliver_due(e, now_ns, pub, ctx);
    obu_positions(e, sl_emu_subframe_ns(e, sf));
    bg_step(e, sf);
    e->ntx = 0;
    obu_tx(e, sf);
    bg_tx(e, sf);
    receive(e, sf);
    if (sf >= e->next_stats_sf) {
        publish_stats(e, sf, pub, ctx);
        e->next_stats_sf = sf + (int64_t)llround(e->cfg.stats_period_s * 1000.0);
    }
}
