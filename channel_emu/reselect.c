/* A UE's resource (re)selection; docs/sidelink.md sections 2.1 and 2.2. */
#include "reselect.h"

int sl_reselect(const sl_reselect_ctx_t *c, const sl_txlog_t *own_log, const sl_sense_t *sense,
                int n_sense, const sl_reselect_req_t *r, cp_rng_t *rng, sl_sps_mac_t *mac,
                sl_sps_pick_t *pick)
{
    int no = sl_txlog_subframes(own_log, r->now - SL_SENSE_WINDOW, r->now, c->own, SL_TXLOG_CAP);
    int counter = sl_sps_counter_draw(rng, r->rri_ms);
    sl_sps_req_t req = {.now = r->now, .l_subch = r->l_subch, .rri_ms = r->rri_ms,
                        .prio = r->prio, .c_resel = 10 * counter,
                        .avoid = r->avoid, .n_avoid = r->n_avoid, .retx = r->retx};
    int fallback = 0;
    if (sl_sps_select(c->sps, &req, sense, n_sense, c->own, no, c->work, rng, pick) < 0) {
        int t2 = r->rri_ms < c->sps->t2_max ? r->rri_ms : c->sps->t2_max;
        pick->subframe = r->now + cp_rng_range(rng, c->sps->t1, t2);
        pick->subch = (int)cp_rng_range(rng, 0, c->sps->n_subch - r->l_subch);
        pick->m_total = 1;
        pick->n_hd = pick->n_rsrp0 = pick->n_sa = pick->n_sb = pick->raises = 0;
        pick->retx_gap = pick->retx_subch = 0;
        fallback = 1;
    }
    sl_sps_mac_grant(mac, pick, r->l_subch, r->rri_ms, counter);
    return fallback;
}
