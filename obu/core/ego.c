#include "ego.h"

#include <math.h>
#include <string.h>

#include "cp_channels.h"
#include "cp_err.h"
#include "cp_help_request_t.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_time.h"
#include "instance_dump.h"
#include "obu_events.h"
#include "obu_tx.h"

static int64_t solver_clock(void *ctx)
{
    const obu_ctx_t *o = ctx;
    return obu_clock_now(o);
}

/* Rows of a missing fragment are those no received stripe covers; the
 * helper cuts stripes top to bottom, so a run of missing indices owns the
 * gap between its received neighbours (split evenly within the run). */
static void fill_missing_geometry(cp_helper_frame_t *hf, const reasm_frame_t *f)
{
    int k = 0;
    while (k < f->frag_count) {
        if (f->received[k]) {
            hf->stripe_y[k] = f->stripe_y[k];
            hf->stripe_h[k] = f->stripe_h[k];
            k++;
            continue;
        }
        int run_end = k;
        while (run_end < f->frag_count && !f->received[run_end])
            run_end++;
        int top = 0;
        for (int j = k - 1; j >= 0; j--)
            if (f->received[j]) {
                top = f->stripe_y[j] + f->stripe_h[j];
                break;
            }
        int bottom = run_end < f->frag_count ? f->stripe_y[run_end] : f->height;
        int n = run_end - k, rows = bottom - top > 0 ? bottom - top : 0;
        for (int j = 0; j < n; j++) {
            int y0 = top + rows * j / n, y1 = top + rows * (j + 1) / n;
            hf->stripe_y[k + j] = (int16_t)y0;
            hf->stripe_h[k + j] = (int16_t)(y1 - y0);
        }
        k = run_end;
    }
}

static void on_frame_done(void *ctx, const reasm_frame_t *f, int64_t now_ns)
{
    ego_t *e = ctx;
    obu_ctx_t *o = e->o;
    need_inputs_frame(&e->need, f->helper_id, 1.0 - reasm_missing_fraction(f), now_ns);
    cp_helper_frame_t *hf = &e->hf;
    memset(hf, 0, offsetof(cp_helper_frame_t, jpeg));
    hf->utime = o->now.wall_us;
    hf->seq = e->hf_seq;
    hf->ego_id = o->id;
    hf->helper_id = f->helper_id;
    hf->frame_id = f->frame_id;
    hf->capture_utime = f->capture_utime;
    hf->complete_utime = o->now.wall_us;
    hf->camera = f->camera;
    hf->frag_count = (int16_t)f->frag_count;
    hf->n_missing = (int16_t)(f->frag_count - f->n_received);
    for (int k = 0; k < f->frag_count; k++)
        hf->missing[k] = (uint8_t)!f->received[k];
    fill_missing_geometry(hf, f);
    hf->missing_fraction = (float)reasm_missing_fraction(f);
    int len = jpeg_encode(&o->codec, f->rgb, f->width, f->width * 3, f->height,
                          (int)o->cfg.out_jpeg_quality, e->fr->hf_jpeg, (int)sizeof e->fr->hf_jpeg);
    if (len < 0) {
        CP_WARN(OBU_EV_ENCODE_FAIL, "re-encoding frame %lld of helper %d: %s", (long long)f->frame_id,
                f->helper_id, cp_strerror(len));
        return;
    }
    hf->jpeg_size = len;
    hf->jpeg = e->fr->hf_jpeg;
    char ch[CP_CHANNEL_MAX];
    int rc = CP_PUBLISH(o->lc, cp_channel(ch, CP_CH_HELPER_FRAME, o->id), cp_helper_frame_t, hf,
                        e->fr->hf_buf, sizeof e->fr->hf_buf);
    hf->jpeg = NULL;
    if (rc != CP_OK) {
        CP_WARN(OBU_EV_FRAME_DONE, "publishing helper frame: %s", cp_strerror(rc));
        return;
    }
    e->hf_seq++;
    e->frames_published++;
    if (hf->n_missing == 0)
        e->frames_whole++;
    else
        e->frames_partial++;
    CP_DEBUG(OBU_EV_FRAME_DONE, "helper %d frame %lld: %d/%d fragments, %.0f%% rows missing", f->helper_id,
             (long long)f->frame_id, f->n_received, f->frag_count, 100.0 * (double)hf->missing_fraction);
}

int ego_init(ego_t *e, obu_ctx_t *o, ego_frames_t *frames)
{
    memset(e, 0, sizeof *e);
    e->o = o;
    e->fr = frames;
    e->phase = EGO_IDLE;
    e->cycle = 0;
    e->request_id = 0;
    e->next_cycle_ns = o->now.mono_ns + o->cfg.cycle_ms * CP_NS_PER_MS;
    e->n_acks = 0;
    e->own_persons = -1;
    need_inputs_init(&e->need);
    reasm_init(&frames->reasm, &o->codec, o->cfg.frame_timeout_ms * CP_NS_PER_MS,
               o->cfg.frame_idle_ms * CP_NS_PER_MS, on_frame_done, e);

    sl_analytical_cfg_t sl;
    sl_analytical_cfg_default(&sl);
    sl.density_veh_per_m = o->cfg.sl_density;
    sl.rate_hz = o->cfg.sl_rate_hz;
    sl.tx_power_dbm = o->cfg.tx_power_dbm;
    sl.subchannels = (int)o->cfg.sl_subchannels;
    int rc = sl_analytical_table_init(&e->prior, &sl);
    if (rc != CP_OK) {
        CP_ERROR(OBU_EV_START, "analytical sidelink prior: %s", cp_strerror(rc));
        return rc;
    }
    sel_params_defaults(&e->params);
    e->params.algo = (sel_algo_t)o->rs.algo;
    e->params.alloc = (sel_alloc_t)o->rs.alloc;
    e->params.seed = (uint64_t)o->cfg.seed;
    e->params.pop = (int)o->cfg.ga_pop;
    e->params.generations = (int)o->cfg.ga_generations;
    e->params.now_ns = solver_clock;
    e->params.clock_ctx = o;
    CP_INFO(OBU_EV_START, "ego: cycle %lld ms, window %lld ms, deadline %lld us, M %lld, objective %s, %s/%s, "
            "run seed %lld, PER prior at 100/300 m %.3f/%.3f",
            o->cfg.cycle_ms, o->cfg.ack_window_ms, o->cfg.deadline_us, o->cfg.max_helpers, o->cfg.objective,
            o->rs.auto_algo ? "auto" : sel_algo_name(e->params.algo), sel_alloc_name(e->params.alloc), o->cfg.seed,
            sl_analytical_table_per(&e->prior, 100.0), sl_analytical_table_per(&e->prior, 300.0));
    return CP_OK;
}

void ego_on_ack(ego_t *e, const cp_beacon_t *b)
{
    const obu_ctx_t *o = e->o;
    if (e->phase != EGO_COLLECT || b->request_id != e->request_id || !b->volunteer)
        return;
    if (b->ego_id != o->id) {                /* an Ack to another ego's request */
        e->acks_other_ego++;
        return;
    }
    /* An Ack counts only from a sender already established by its beacons
     * and not in quarantine: identities that appear just to answer (Sybils)
     * do not crowd out the vehicles the ego has been hearing. */
    const nbr_entry_t *n = nbr_live(&o->nb, b->vehicle_id, o->now.mono_ns, obu_silent_ns(o));
    if (!n || n->beacons <= OBU_ESTABLISHED_BEACONS || plaus_suspect(&n->track, o->now.mono_ns)) {
        e->acks_unestablished++;
        return;
    }
    for (int i = 0; i < e->n_acks; i++)
        if (e->acks[i].id == b->vehicle_id) {
            e->acks[i].ack = *b;             /* a repeated Ack refreshes */
            return;
        }
    if (e->n_acks >= CP_MAX_CANDIDATES) {
        e->acks_dropped++;
        return;
    }
    e->acks[e->n_acks].id = b->vehicle_id;
    e->acks[e->n_acks].ack = *b;
    e->acks[e->n_acks].rx_ns = o->now.mono_ns;
    e->n_acks++;
}

/* A granted helper's fragments are taken for the grant's validity and one
 * reassembly timeout after it (its last frame may still be on the air). */
static void note_grantee(ego_t *e, int32_t id)
{
    const obu_ctx_t *o = e->o;
    int64_t until = o->now.mono_ns + (o->cfg.grant_validity_ms + o->cfg.frame_timeout_ms) * CP_NS_PER_MS;
    int slot = -1;
    for (int i = 0; i < 2 * CP_MAX_HELPERS; i++) {
        if (e->grantees[i].id == id) {
            slot = i;
            break;
        }
        if (slot < 0 && e->grantees[i].until_ns <= o->now.mono_ns)
            slot = i;                          /* free or expired */
    }
    if (slot >= 0) {
        /* a grant is no sign of life: a newcomer counts from its beacons */
        if (e->grantees[slot].id != id)
            e->grantees[slot].heard_ns = 0;
        e->grantees[slot].id = id;
        e->grantees[slot].until_ns = until;
    }
}

/* The entry of a helper granted lately (NULL if none): a granted helper's
 * fragments and lists also say it is alive. */
static int granted_index(const ego_t *e, int32_t id)
{
    for (int i = 0; i < 2 * CP_MAX_HELPERS; i++)
        if (e->grantees[i].id == id && e->grantees[i].until_ns > e->o->now.mono_ns)
            return i;
    return -1;
}

static int granted(const ego_t *e, int32_t id)
{
    return granted_index(e, id) >= 0;
}

static void heard_from_grantee(ego_t *e, int32_t id)
{
    int i = granted_index(e, id);
    if (i >= 0)
        e->grantees[i].heard_ns = e->o->now.mono_ns;
}

void ego_on_fragment(ego_t *e, const cp_frame_fragment_t *f)
{
    if (!granted(e, f->src_id)) {            /* only helpers this ego granted lately */
        if (e->fragments_ungranted++ % 1000 == 0)
            CP_WARN(OBU_EV_FRAGMENT_BAD, "fragment from %d, which this ego did not grant: dropped (%lld so far)",
                    f->src_id, (long long)e->fragments_ungranted);
        return;
    }
    heard_from_grantee(e, f->src_id);
    reasm_status_t st = reasm_fragment(&e->fr->reasm, f, e->o->now.mono_ns);
    if (st == REASM_INVALID || st == REASM_CORRUPT)
        CP_WARN(OBU_EV_FRAGMENT_BAD, "fragment %d/%d of frame %lld from %d rejected: %s", f->frag_index,
                f->frag_count, (long long)f->frame_id, f->src_id,
                st == REASM_INVALID ? "invalid geometry or count" : "stripe does not decode");
}

static void list_refused(ego_t *e, const cp_object_list_t *l, const char *why)
{
    int64_t n = e->lists_ungranted;
    for (int r = 0; r < OBJL_N_REASONS; r++)
        n += e->lists_refused[r];
    if (n <= 3 || n % 100 == 0)
        CP_WARN(OBU_EV_LIST_BAD, "object list %lld from %d refused: %s (%lld so far)", (long long)l->seq, l->src_id,
                why, (long long)n);
}

void ego_on_object_list(ego_t *e, const cp_object_list_t *l)
{
    obu_ctx_t *o = e->o;
    e->lists_rx++;
    if (!granted(e, l->src_id)) {
        e->lists_ungranted++;
        list_refused(e, l, "not a helper this ego granted");
        return;
    }
    heard_from_grantee(e, l->src_id);
    objl_reason_t r = objl_check(l);
    if (r != OBJL_OK) {
        e->lists_refused[r]++;
        list_refused(e, l, objl_reason_name(r));
        return;
    }
    char ch[CP_CHANNEL_MAX];
    if (CP_PUBLISH(o->lc, cp_channel(ch, CP_CH_HELPER_OBJECTS, o->id), cp_object_list_t, l, e->list_buf,
                   sizeof e->list_buf) == CP_OK)
        e->lists_published++;
}

void ego_on_own_persons(ego_t *e, int persons)
{
    e->own_persons = persons;
    e->own_det_ns = e->o->now.mono_ns;
}

void ego_on_fused(ego_t *e, const cp_fused_objects_t *m)
{
    const obu_ctx_t *o = e->o;
    need_inputs_fused(&e->need, m, o->id, o->self.x, o->self.y, o->now.wall_us);
}

static int needs_help(const ego_t *e)
{
    const obu_ctx_t *o = e->o;
    switch (o->rs.help_mode) {
    case OBU_HELP_ALWAYS:
        return 1;
    case OBU_HELP_VISIBILITY:
        return obu_visual_range(o) < o->cfg.help_visibility_m;
    case OBU_HELP_DETECTIONS:
        /* no recent own detections counts as seeing nothing */
        return e->own_persons < o->cfg.help_min_detections ||
               o->now.mono_ns - e->own_det_ns > 2 * o->cfg.cycle_ms * CP_NS_PER_MS;
    }
    return 1;
}

static int acked(const ego_t *e, int32_t id)
{
    for (int i = 0; i < e->n_acks; i++)
        if (e->acks[i].id == id)
            return 1;
    return 0;
}

/* Heading of b relative to the ego's, degrees in (-180, 180]. */
static double relative_heading_deg(double heading_rad, double self_rad)
{
    const double pi = 3.14159265358979323846;
    double d = remainder(heading_rad - self_rad, 2.0 * pi);
    return d * 180.0 / pi;
}

/* The need mode's grid and prior (docs/selection.md section 11): the road
 * ahead of the ego camera and across the configured half-width of a
 * straight road along world x (cp-world's; a map would give them in the
 * ego's frame), bands moved from world into the ego's frame, the fused
 * sightings, and the camera defaults beacons do not carry. */
static void fill_need(ego_t *e, sel_instance_t *in)
{
    const obu_ctx_t *o = e->o;
    sel_need_t *g = &in->need;
    in->objective = SEL_OBJECTIVE_NEED;
    g->x_min_m = g->mount_x_m;
    g->x_max_m = g->mount_x_m + o->cfg.need_ahead_m;
    g->y_min_m = -o->cfg.need_road_half_m - o->self.y;
    g->y_max_m = o->cfg.need_road_half_m - o->self.y;
    g->cell_x_m = g->cell_y_m = o->cfg.need_cell_m;
    g->ego_hfov_deg = o->cfg.need_hfov_deg;
    g->base_density_per_m2 = o->cfg.need_base_density;
    g->n_sidewalks = o->rs.n_sidewalks;
    for (int k = 0; k < g->n_sidewalks; k++) {
        g->sidewalks[k] = o->rs.sidewalks[k];
        g->sidewalks[k].lo_m -= o->self.y;
        g->sidewalks[k].hi_m -= o->self.y;
    }
    g->n_crossings = o->rs.n_crossings;
    for (int k = 0; k < g->n_crossings; k++) {
        g->crossings[k] = o->rs.crossings[k];
        g->crossings[k].lo_m -= o->self.x;
        g->crossings[k].hi_m -= o->self.x;
    }
    need_inputs_sightings(&e->need, g, o->self.x, o->self.y, o->self.heading_rad, o->now.wall_us,
                          o->cfg.need_sighting_max_age_ms * 1000);
}

/* A vehicle's need-mode inputs: its camera's heading from the beacon, the
 * field of view from the configuration, the measured frame delivery. */
static void fill_need_vehicle(const ego_t *e, sel_vehicle_t *v, const cp_beacon_t *b)
{
    const obu_ctx_t *o = e->o;
    v->heading_deg = relative_heading_deg(b->heading_rad, o->self.heading_rad);
    v->hfov_deg = o->cfg.need_hfov_deg;
    need_inputs_delivery(&e->need, v->id, o->now.mono_ns, o->cfg.need_delivery_window_ms * CP_NS_PER_MS,
                         &v->frame_delivery, &v->frame_count);
}

/* Builds the selection instance from what the ego heard: every live
 * neighbour occludes; the volunteers that answered this request are the
 * candidates. Positions are projected on the ego's heading. */
static void build_instance(ego_t *e)
{
    const obu_ctx_t *o = e->o;
    sel_instance_t *in = &e->inst;
    sel_instance_defaults(in);
    const int need = o->rs.objective == SEL_OBJECTIVE_NEED;
    if (need)
        fill_need(e, in);
    in->M = (int)o->cfg.max_helpers;
    in->visibility_m = obu_visual_range(o);
    in->decay_per_m = o->cfg.decay_per_m;
    in->coverage = (sel_coverage_t)o->rs.coverage;
    in->channel_aware = o->cfg.channel_aware;
    in->max_delay_ms = o->cfg.max_delay_ms;
    in->ego_lane = o->self.lane;
    in->ego_speed_mps = plaus_speed(o->self.speed_mps);   /* noise below 0 reads as standing */
    in->rb.slots = (int32_t)o->cfg.rb_slots;
    in->rb.slot_bits = (double)o->cfg.slot_bits;
    in->rb.slot_s = 0.001;
    in->rb.period_s = (double)o->cfg.grant_period_ms / 1000.0;
    double ch = cos(o->self.heading_rad), sh = sin(o->self.heading_rad);
    cp_ego_cycle_t *r = &e->report;
    r->n_candidates = 0;
    in->n_vehicles = 0;
    for (int i = 0; i < OBU_MAX_NEIGHBOURS && in->n_vehicles < SEL_MAX_VEHICLES; i++) {
        const nbr_entry_t *n = &o->nb.e[i];
        if (n->id < 0 || o->now.mono_ns - n->last_rx_ns > o->cfg.silent_ms * CP_NS_PER_MS)
            continue;
        /* Per vehicle, never for the whole instance: a sender in quarantine
         * or not yet established is left out, the cycle goes on. */
        if (n->beacons < OBU_ESTABLISHED_BEACONS || plaus_suspect(&n->track, o->now.mono_ns))
            continue;
        const cp_beacon_t *b = &n->last;
        double dx = b->x - o->self.x, dy = b->y - o->self.y;
        sel_vehicle_t *v = &in->vehicles[in->n_vehicles++];
        sel_vehicle_defaults(v, n->id, dx * ch + dy * sh);
        v->y = -dx * sh + dy * ch;
        v->lane = b->lane;
        v->speed_mps = plaus_speed(b->speed_mps);
        double dist = sqrt(dx * dx + dy * dy);
        v->beta = link_est_per(&o->nb.est, &n->link, sl_analytical_table_per(&e->prior, dist));
        v->mean_delay_ms = b->mean_delay_ms >= 0.0 ? b->mean_delay_ms : 0.0;
        v->tx_power_dbm = b->tx_power_dbm;
        v->demand_bits = b->demand_bits > 0 ? b->demand_bits : 0;
        v->candidate = acked(e, n->id);
        if (b->visual_range_m > 0.0) {
            v->has_visibility = 1;
            v->visibility_m = b->visual_range_m;
        }
        if (need)
            fill_need_vehicle(e, v, b);
        if (v->candidate && r->n_candidates < CP_MAX_CANDIDATES) {
            r->candidate_ids[r->n_candidates] = n->id;
            r->per_est[r->n_candidates] = (float)v->beta;
            r->n_candidates++;
        }
    }
}

static void publish_report(ego_t *e)
{
    const obu_ctx_t *o = e->o;
    char ch[CP_CHANNEL_MAX];
    e->report.utime = o->now.wall_us;
    e->report.ego_id = o->id;
    e->report.misses = e->misses;
    e->report.slips = e->slips;
    e->report.max_total_us = e->max_total_us;
    e->report.sec_on = (int8_t)o->sec.on;
    e->report.sec_accepted = o->sec.ctx.cnt.accepted;
    for (int k = 0; k < SEC_N_CAUSES; k++)     /* SEC_REJ_UNSIGNED .. SEC_REJ_REPLAYED */
        e->report.sec_rejected[k] = o->sec.ctx.cnt.rejected[SEC_REJ_UNSIGNED + k];
    (void)CP_PUBLISH(o->lc, cp_channel(ch, CP_CH_EGO_CYCLE, o->id), cp_ego_cycle_t, &e->report,
                     e->report_buf, sizeof e->report_buf);
}

/* A new cycle: its number and an empty report for it. */
static void begin_report(ego_t *e)
{
    e->cycle++;
    memset(&e->report, 0, sizeof e->report);
    e->report.seq = e->cycle;
    e->report.deadline_us = (int32_t)e->o->cfg.deadline_us;
}

static void start_cycle(ego_t *e)
{
    obu_ctx_t *o = e->o;
    int64_t period = o->cfg.cycle_ms * CP_NS_PER_MS;
    int64_t late = o->now.mono_ns - e->next_cycle_ns;
    e->cycle_start_ns = o->now.mono_ns;
    e->next_cycle_ns += period;
    if (late >= period) {                  /* woke more than a cycle late: skip ahead */
        e->slips++;
        e->next_cycle_ns += (late / period) * period;
    }
    begin_report(e);
    if (!o->have_self) {
        CP_WARN(OBU_EV_NO_STATE, "cycle %lld: no own vehicle state yet, not asking", (long long)e->cycle);
        publish_report(e);
        return;
    }
    if (!needs_help(e)) {
        e->cycles_skipped++;
        publish_report(e);
        return;
    }
    /* Request ids are random nonces (62 bits from the seeded PRNG), so no one
     * can send the next one ahead of the ego and have it taken as answered. */
    int64_t id;
    do
        id = (int64_t)(cp_rng_u64(&o->rng) >> 2);
    while (id == e->request_id);
    e->request_id = id;
    e->n_acks = 0;
    cp_help_request_t req;
    memset(&req, 0, sizeof req);
    req.utime = o->now.wall_us;
    req.request_id = e->request_id;
    req.ego_id = o->id;
    req.x = o->self.x;
    req.y = o->self.y;
    req.speed_mps = o->self.speed_mps;
    req.lane = o->self.lane;
    req.visibility_m = obu_visual_range(o);
    req.ack_window_ms = (int32_t)o->cfg.ack_window_ms;
    req.max_helpers = (int32_t)o->cfg.max_helpers;
    int len = cp_help_request_t_encode(o->tx.inner, 0, (int)sizeof o->tx.inner, &req);
    if (len < 0 || obu_tx_control(o, o->tx.inner, len) != CP_OK) {
        CP_WARN(OBU_EV_REQUEST, "cycle %lld: sending the help request failed", (long long)e->cycle);
        publish_report(e);
        return;
    }
    e->report.request_id = e->request_id;
    e->report.needed_help = 1;
    e->request_ns = o->now.mono_ns;
    e->phase = EGO_COLLECT;
    e->window_end_ns = o->now.mono_ns + o->cfg.ack_window_ms * CP_NS_PER_MS;
    CP_DEBUG(OBU_EV_REQUEST, "cycle %lld: request %lld", (long long)e->cycle, (long long)e->request_id);
}

/* Hysteresis for the optimising solvers: last cycle's helpers stay when
 * they are still feasible and the new set is not better by switch_margin
 * (relative), since every switch costs a grant round trip and a partial
 * frame. The baselines are left as they are, for honest comparisons. */
static void keep_previous_if_close(ego_t *e)
{
    const obu_ctx_t *o = e->o;
    sel_algo_t a = e->params.algo;
    if (e->prev_n == 0 || (a != SEL_ALGO_GA && a != SEL_ALGO_EXACT && a != SEL_ALGO_GREEDY))
        return;
    if (e->prev_n == e->res.n_selected &&
        memcmp(e->prev_ids, e->res.selected, sizeof(int32_t) * (size_t)e->prev_n) == 0)
        return;
    sel_result_t prev;
    if (sel_evaluate(&e->inst, e->prev_ids, e->prev_n, NULL, &e->ws, &prev) != CP_OK)
        return;                            /* a previous helper is gone or infeasible */
    if (prev.F >= e->res.F - o->cfg.switch_margin * fabs(e->res.F)) {
        prev.evaluations += e->res.evaluations;
        prev.deadline_hit = e->res.deadline_hit;
        e->res = prev;
        e->kept_previous = 1;
        e->decisions_kept++;
    }
}

/* algo "auto": the need mode's branch and bound is cheaper than its GA
 * and proves its answer at small N (obu/select/README.md: 363 k against
 * 855 k instructions at N = 10); beyond OBU_AUTO_EXACT_MAX candidates,
 * and in the paper mode, the GA. */
static sel_algo_t choose_auto_algo(const sel_instance_t *in)
{
    int n = 0;
    for (int i = 0; i < in->n_vehicles; i++)
        n += in->vehicles[i].candidate != 0;
    return in->objective == SEL_OBJECTIVE_NEED && n <= OBU_AUTO_EXACT_MAX ? SEL_ALGO_EXACT : SEL_ALGO_GA;
}

/* Solve: the instance from what the ego heard, the solver within its
 * budget, the hysteresis. Leaves the decision in e->res (empty on failure). */
static void decide_solve(ego_t *e, int64_t t0, int64_t *t_built)
{
    const obu_ctx_t *o = e->o;
    build_instance(e);
    *t_built = obu_clock_now(o);
    e->params.deadline_ns = t0 + o->cfg.solver_budget_us * CP_NS_PER_US;
    /* Every decision draws afresh (GA, random), reproducibly from the logged run seed. */
    e->params.seed = sel_cycle_seed((uint64_t)o->cfg.seed, (uint64_t)e->cycle);
    if (o->rs.auto_algo)
        e->params.algo = choose_auto_algo(&e->inst);
    int rc = sel_solve(&e->inst, &e->params, &e->ws, &e->res);
    e->solver_res = e->res;
    e->kept_previous = 0;
    if (rc == CP_OK)
        keep_previous_if_close(e);
    if (rc != CP_OK) {
        char why[160] = "";
        (void)sel_validate(&e->inst, why, sizeof why);
        CP_ERROR(OBU_EV_SELECT_FAIL, "cycle %lld: selection failed: %s %s", (long long)e->cycle,
                 cp_strerror(rc), why);
        memset(&e->res, 0, sizeof e->res);
    }
}

/* Grant: the decision as a grant_t, broadcast as a control message. */
static void send_grant(ego_t *e)
{
    obu_ctx_t *o = e->o;
    cp_grant_t *g = &e->grant;
    memset(g, 0, sizeof *g);
    g->utime = o->now.wall_us;
    g->seq = e->cycle;
    g->ego_id = o->id;
    g->request_id = e->request_id;
    g->n_helpers = (int16_t)e->res.n_selected;
    for (int k = 0; k < e->res.n_selected; k++) {
        g->helper_ids[k] = e->res.selected[k];
        g->slots[k] = e->res.slots[k];
        note_grantee(e, g->helper_ids[k]);
    }
    g->slot_bits = (int32_t)o->cfg.slot_bits;
    g->period_ms = (int32_t)o->cfg.grant_period_ms;
    g->valid_from_utime = o->now.wall_us;
    g->valid_until_utime = o->now.wall_us + o->cfg.grant_validity_ms * 1000;
    int len = cp_grant_t_encode(o->tx.inner, 0, (int)sizeof o->tx.inner, g);
    if (len < 0 || obu_tx_control(o, o->tx.inner, len) != CP_OK)
        CP_WARN(OBU_EV_DECISION, "cycle %lld: sending the grant failed", (long long)e->cycle);
}

/* Report: the phase times against the deadline, the decision, the cycle
 * report on EGO_CYCLE_<id>, and (after the deadline-bound work) the
 * instance dump. */
static void report_decision(ego_t *e, int64_t t0, int64_t t1, int64_t t2, int64_t t3)
{
    const obu_ctx_t *o = e->o;
    cp_ego_cycle_t *r = &e->report;
    r->estimate_us = (int32_t)((t1 - t0) / CP_NS_PER_US);
    r->solve_us = (int32_t)((t2 - t1) / CP_NS_PER_US);
    r->grant_us = (int32_t)((t3 - t2) / CP_NS_PER_US);
    r->total_us = (int32_t)((t3 - t0) / CP_NS_PER_US);
    r->deadline_hit = (int8_t)e->res.deadline_hit;
    r->missed = (int8_t)(r->total_us > o->cfg.deadline_us);
    if (r->missed) {
        e->misses++;
        CP_WARN(OBU_EV_MISS, "cycle %lld: decision took %d us, deadline %lld us", (long long)e->cycle,
                r->total_us, o->cfg.deadline_us);
    }
    if (r->total_us > e->max_total_us)
        e->max_total_us = r->total_us;
    r->evaluations = (int32_t)e->res.evaluations;
    r->F1 = e->res.F1;
    r->F2 = e->res.F2;
    r->n_selected = (int16_t)e->res.n_selected;
    for (int k = 0; k < e->res.n_selected; k++) {
        r->selected_ids[k] = e->res.selected[k];
        r->slots[k] = e->res.slots[k];
    }
    e->prev_n = e->res.n_selected;
    memcpy(e->prev_ids, e->res.selected, sizeof e->prev_ids);
    e->cycles_helped++;
    publish_report(e);
    CP_INFO(OBU_EV_DECISION, "cycle %lld: %d Acks of %d vehicles, selected %d (%s, F1 %.4f F2 %.4f, %d us%s%s)",
            (long long)e->cycle, e->n_acks, e->inst.n_vehicles, e->res.n_selected, sel_algo_name(e->params.algo),
            e->res.F1, e->res.F2,
            r->total_us, e->res.deadline_hit ? ", solver budget hit" : "",
            e->kept_previous ? ", kept last cycle's helpers" : "");
    if (o->cfg.instance_dir[0])
        (void)instance_dump(o->cfg.instance_dir, e->cycle, &e->inst, &e->params, &e->solver_res,
                            &e->res, e->kept_previous);
}

/* The request in force still binds the helpers: they hold a request for
 * two cycles and a window after their Ack (helper.c), which came after it. */
static int bound_live(const ego_t *e)
{
    const obu_ctx_t *o = e->o;
    return e->bound_n_acks > 0 &&
           o->now.mono_ns - e->bound_request_ns < (2 * o->cfg.cycle_ms + o->cfg.ack_window_ms) * CP_NS_PER_MS;
}

/* The request in force and its Acks become the ones to decide from. */
static void use_bound_acks(ego_t *e)
{
    e->request_id = e->bound_request_id;
    e->request_ns = e->bound_request_ns;
    e->n_acks = e->bound_n_acks;
    memcpy(e->acks, e->bound_acks, sizeof(ego_ack_t) * (size_t)e->n_acks);
}

/* No Ack came to this cycle's request: the channel lost it, or every
 * answer. That says nothing new about the helpers, so the decision is taken
 * again from the Acks of the request in force rather than granting nobody. */
static void fall_back_to_bound(ego_t *e)
{
    if (!bound_live(e))
        return;
    CP_INFO(OBU_EV_DECISION, "cycle %lld: no Ack to request %lld: deciding from request %lld's %d Acks",
            (long long)e->cycle, (long long)e->request_id, (long long)e->bound_request_id, e->bound_n_acks);
    use_bound_acks(e);
    e->report.request_id = e->request_id;
    e->decisions_on_bound++;
}

/* The decision after the Ack window: solve, grant, report, each phase
 * timed with the injected clock. */
static void decide(ego_t *e)
{
    const obu_ctx_t *o = e->o;
    e->phase = EGO_IDLE;
    e->report.collect_us = (int32_t)((o->now.mono_ns - e->cycle_start_ns) / CP_NS_PER_US);
    if (e->n_acks == 0 && o->cfg.request_fallback)
        fall_back_to_bound(e);
    int64_t t0 = obu_clock_now(o), t1;
    decide_solve(e, t0, &t1);
    int64_t t2 = obu_clock_now(o);
    send_grant(e);
    int64_t t3 = obu_clock_now(o);
    report_decision(e, t0, t1, t2, t3);
    if (e->n_acks > 0) {   /* the request in force from now on */
        e->bound_request_id = e->request_id;
        e->bound_request_ns = e->request_ns;
        e->bound_n_acks = e->n_acks;
        memcpy(e->bound_acks, e->acks, sizeof(ego_ack_t) * (size_t)e->n_acks);
    }
}

/* When a helper of the decision in force was last heard from: its
 * beacons, fragments and lists (-1: its grant has run out). */
static int64_t last_heard(const ego_t *e, int32_t id)
{
    int g = granted_index(e, id);
    if (g < 0)
        return -1;
    int64_t t = e->grantees[g].heard_ns;
    const nbr_entry_t *n = nbr_find(&e->o->nb, id);
    return n && n->last_rx_ns > t ? n->last_rx_ns : t;
}

/* A helper of the decision in force unheard for helper_lost_ms, while the
 * request in force still binds the helpers: its id, or -1. */
static int32_t lost_helper(const ego_t *e, int64_t *silent_ns)
{
    const obu_ctx_t *o = e->o;
    int64_t lost_ns = o->cfg.helper_lost_ms * CP_NS_PER_MS;
    if (lost_ns <= 0 || e->phase != EGO_IDLE || !bound_live(e))
        return -1;
    for (int k = 0; k < e->prev_n; k++) {
        int64_t t = last_heard(e, e->prev_ids[k]);
        if (t >= 0 && o->now.mono_ns - t > lost_ns) {
            *silent_ns = o->now.mono_ns - t;
            return e->prev_ids[k];
        }
    }
    return -1;
}

/* A granted helper was lost (killed, out of range): re-decide at once from
 * the other Acks of the request in force, as a cycle of its own (its own
 * report and grant sequence, that request), instead of waiting for the
 * next request, which the channel may lose as well. */
static void replace_lost(ego_t *e, int32_t id, int64_t silent_ns)
{
    obu_ctx_t *o = e->o;
    /* out of the request in force for good, so that no decision under it
     * (this one, or a fall-back when it leaves no Ack) takes it back */
    for (int i = 0; i < e->bound_n_acks; i++)
        if (e->bound_acks[i].id == id) {
            e->bound_acks[i] = e->bound_acks[--e->bound_n_acks];
            break;
        }
    use_bound_acks(e);
    e->replacements++;
    begin_report(e);
    CP_INFO(OBU_EV_DECISION, "cycle %lld: helper %d unheard for %lld ms: deciding again from request %lld's "
            "other %d Acks", (long long)e->cycle, id, (long long)(silent_ns / CP_NS_PER_MS),
            (long long)e->request_id, e->n_acks);
    e->report.request_id = e->request_id;
    e->report.needed_help = 1;
    e->cycle_start_ns = o->now.mono_ns;
    decide(e);
}

void ego_tick(ego_t *e)
{
    const obu_ctx_t *o = e->o;
    reasm_poll(&e->fr->reasm, o->now.mono_ns);
    if (e->phase == EGO_COLLECT && o->now.mono_ns >= e->window_end_ns)
        decide(e);
    int64_t silent_ns;
    int32_t lost = lost_helper(e, &silent_ns);
    if (lost >= 0)
        replace_lost(e, lost, silent_ns);
    if (e->phase == EGO_IDLE && o->now.mono_ns >= e->next_cycle_ns)
        start_cycle(e);
}

int64_t ego_next_wakeup(const ego_t *e)
{
    int64_t t = e->phase == EGO_COLLECT ? e->window_end_ns : e->next_cycle_ns;
    int64_t r = reasm_next_deadline(&e->fr->reasm);
    if (r < t)
        t = r;
    /* when the first helper of the decision in force would count as lost */
    int64_t lost_ns = e->o->cfg.helper_lost_ms * CP_NS_PER_MS;
    for (int k = 0; lost_ns > 0 && e->phase == EGO_IDLE && k < e->prev_n; k++) {
        int64_t h = last_heard(e, e->prev_ids[k]);
        if (h >= 0 && h + lost_ns + 1 < t)
            t = h + lost_ns + 1;
    }
    return t;
}

void ego_log_counters(const ego_t *e)
{
    const reasm_t *r = &e->fr->reasm;
    CP_INFO(OBU_EV_STOP, "ego: %lld cycles (%lld helped, %lld skipped, %lld kept last helpers, %lld after a lost helper, %lld on the last request's Acks), %lld misses, %lld slips, max decision %d us; "
            "frames %lld (%lld whole, %lld partial); fragments accepted %lld dup %lld stale %lld invalid %lld corrupt %lld",
            (long long)e->cycle, (long long)e->cycles_helped, (long long)e->cycles_skipped,
            (long long)e->decisions_kept, (long long)e->replacements, (long long)e->decisions_on_bound,
            (long long)e->misses, (long long)e->slips, e->max_total_us, (long long)e->frames_published,
            (long long)e->frames_whole, (long long)e->frames_partial, (long long)r->accepted,
            (long long)r->duplicates, (long long)r->stale, (long long)r->invalid, (long long)r->corrupt);
    CP_INFO(OBU_EV_STOP, "ego: Acks dropped %lld, unestablished %lld, for another ego %lld; fragments from "
            "ungranted senders %lld, out of the frame-id window %lld, over the new-frame rate %lld; frame-id "
            "resets %lld; helper entries evicted %lld",
            (long long)e->acks_dropped, (long long)e->acks_unestablished, (long long)e->acks_other_ego,
            (long long)e->fragments_ungranted, (long long)r->out_of_window, (long long)r->rate_limited,
            (long long)r->resets, (long long)r->helpers_evicted);
    const need_inputs_t *ni = &e->need;
    CP_INFO(OBU_EV_STOP, "ego: FUSED %lld (for another ego %lld, from the future %lld), objects left out %lld; "
            "frames measured for delivery %lld, delivery entries evicted %lld",
            (long long)ni->fused_msgs, (long long)ni->fused_other_ego, (long long)ni->fused_future,
            (long long)ni->objects_bad, (long long)ni->frames_measured, (long long)ni->delivery_evicted);
    int64_t bad = 0;
    for (int k = 0; k < OBJL_N_REASONS; k++)
        bad += e->lists_refused[k];
    CP_INFO(OBU_EV_STOP, "ego: object lists %lld (from ungranted senders %lld, refused by the checks %lld), "
            "published %lld", (long long)e->lists_rx, (long long)e->lists_ungranted, (long long)bad,
            (long long)e->lists_published);
}
