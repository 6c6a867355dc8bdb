/* Simulated background vehicles: placed on a straight road around the
 * first OBU, moved every 100 ms, periodic packets on their own SPS. They
 * load the sensing and the interference; nobody receives them. */
#include "emu_internal.h"

#include <math.h>

#include "cp_log.h"
#include "reselect.h"
#include "sl_events.h"

/* Background vehicles on a straight road of bg_road_m centred on (x, y). */
void sl_emu_place_background(sl_emu_t *e, double x, double y)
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

void sl_emu_bg_step(sl_emu_t *e, int64_t sf)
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
            int ns = sl_emu_collect(e, ue, sf);
            const sl_reselect_req_t rq = {.now = sf, .l_subch = e->bg_l, .rri_ms = e->bg_rri,
                                          .prio = 8};
            sl_sps_pick_t pick;
            (void)sl_reselect(&rc, &e->log[ue], e->sense, ns, &rq, &e->rng, m, &pick);
            sl_emu_note_pick(e, &pick);
        }
        e->bg_pending[b] = 1;
    }
}

void sl_emu_bg_tx(sl_emu_t *e, int64_t sf)
{
    for (int b = 0; b < e->n_bg; b++) {
        sl_sps_mac_t *m = &e->bg_mac[b];
        if (!e->bg_pending[b] || !m->has_grant || m->next_tx != sf)
            continue;
        int ue = SL_EMU_MAX_OBU + b;
        int subch = m->subch;
        int announce = sl_sps_mac_on_tx(m, &e->sps, &e->rng);
        sl_emu_log_tx(e, ue, subch, m->l_subch, announce, 8, sf);
        (void)sl_emu_add_tx(e, ue, subch, m->l_subch, e->ue[ue].tx_dbm);
        e->bg_pending[b] = 0;
    }
}
