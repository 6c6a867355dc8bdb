/* The live sidelink emulator (see emu.h for the contract): set-up, the
 * inputs (vehicle states, OTA_TX) and the subframe tick, which runs the
 * concerns in their files: background traffic (emu_bg.c), OBU transmissions
 * (emu_tx.c), reception and delivery (emu_rx.c), statistics (emu_stats.c);
 * the settings are emu_config.c. Time is injected: subframe numbers plus the
 * monotonic time a tick started. */
#include "emu_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cp_err.h"
#include "cp_log.h"
#include "rri.h"
#include "sl_events.h"

int64_t sl_emu_subframe_ns(const sl_emu_t *e, int64_t sf)
{
    return e->t0_ns + sf * (int64_t)1000000;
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
    int rri = sl_emu_rri_of_rate(cfg->bg_rate_hz);
    if (rri != 20 && rri != 50 && rri != 100)
        return CP_ERR_RANGE;
    if (cfg->bg_density * cfg->bg_road_m > SL_EMU_MAX_BG)
        return CP_ERR_FULL;
    sl_sps_cfg_default(&e->sps, &e->grid, cfg->sensing_dbm);
    e->sps.prob_keep = cfg->prob_keep;
    e->sps_obu = e->sps;
    if (cfg->obu_pdb_ms > 0)
        e->sps_obu.t2_max = (int)cfg->obu_pdb_ms;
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
        for (int s2 = 0; s2 < SL_EMU_MAX_OBU; s2++)   /* a new receiver: nothing meant for it yet */
            for (int k = 0; k < CP_MSG_KINDS; k++)
                e->obu[s2].link_count[k][i] = (sl_emu_link_count_t){0, 0};
        e->obu[i].used = 1;
        e->obu[i].vehicle_id = s->vehicle_id;
        e->obu[i].peer_id = -1;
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
        sl_emu_place_background(e, s->x, s->y);
}

/* An OBU numbers its OTA_TX packets one by one (obu/core/obu_tx.c), so a
 * gap is what the bus lost between it and us: not the air's doing, and not
 * in the link statistics. */
static void note_tx_seq(sl_emu_t *e, sl_emu_obu_t *o, int64_t seq)
{
    int64_t restarts = o->tx_seq.restarts;
    int64_t gap = cp_seq_note(&o->tx_seq, seq);
    e->bus_restarts += o->tx_seq.restarts - restarts;
    if (gap == 0)
        return;
    e->bus_lost += gap;
    if (++e->bus_gaps <= 3 || e->bus_gaps % 100 == 0)   /* a flood of warnings is a load of its own */
        CP_WARN(EV_BUS_LOSS, "OTA_TX of OBU %d: %lld packets lost on the bus before seq %lld (%lld from it, "
                "%lld in all)", o->vehicle_id, (long long)gap, (long long)seq, (long long)o->tx_seq.lost,
                (long long)e->bus_lost);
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
        p.rsv_slots > e->grid.n_subch * SL_EMU_MAX_RES || (p.rri_ms != 0 && !sl_rri_allowed(p.rri_ms)) ||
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
    note_tx_seq(e, o, p.seq);
    if (p.dst_id >= 0 && p.dst_id != p.src_id)
        o->peer_id = p.dst_id;
    int kind = cp_msg_kind(&e->kinds, p.data, p.len);
    if (o->q_len == SL_EMU_QUEUE_CAP) {
        sl_emu_count_decided(e, i, kind, sl_emu_intended(e, i, &p), 0);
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
    q->kind = (uint8_t)kind;
    return CP_OK;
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
    sl_emu_deliver_due(e, now_ns, pub, ctx);
    obu_positions(e, sl_emu_subframe_ns(e, sf));
    sl_emu_bg_step(e, sf);
    e->ntx = 0;
    sl_emu_obu_tx(e, sf);
    sl_emu_bg_tx(e, sf);
    sl_emu_receive(e, sf);
    if (sf >= e->next_stats_sf) {
        sl_emu_publish_stats(e, sf, pub, ctx);
        e->next_stats_sf = sf + (int64_t)llround(e->cfg.stats_period_s * 1000.0);
    }
}
