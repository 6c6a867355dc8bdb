#include "obu.h"

#include <string.h>

#include "cp_camera_frame_t.h"
#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_detections_t.h"
#include "cp_err.h"
#include "cp_frame_fragment_t.h"
#include "cp_grant_t.h"
#include "cp_ground_truth_t.h"
#include "cp_frame_manifest_t.h"
#include "cp_fused_objects_t.h"
#include "cp_help_request_t.h"
#include "cp_lcm.h"
#include "cp_object_list.h"
#include "cp_log.h"
#include "cp_time.h"
#include "obu_tx.h"
#include "ota.h"

const nbr_entry_t *obu_neighbour(const obu_t *o, int32_t id)
{
    return nbr_live(&o->ctx.nb, id, o->ctx.now.mono_ns, obu_silent_ns(&o->ctx));
}

/* ---- receive path ------------------------------------------------------ */

static void implausible(obu_ctx_t *c, const cp_beacon_t *b, plaus_reason_t r)
{
    int64_t n = c->cnt.implausible[r]++;
    if (n < 3 || n % 100 == 0)   /* a flood must not flood the log */
        CP_WARN(OBU_EV_IMPLAUSIBLE, "beacon of %d implausible (%s), %lld so far: %s", b->vehicle_id,
                plaus_reason_name(r), (long long)n + 1,
                r == PLAUS_RATE ? "dropped" : r >= PLAUS_ACCELERATION ? "in quarantine" : "excluded");
}

/* A beacon passes the field checks before anything is recorded; a sender
 * over the beacon rate is dropped unrecorded; the track checks then judge
 * it against the sender's previous claims (plausibility.h). air: cp-chemu's
 * numbers that came with it (link_est.h). */
static void on_beacon(obu_t *o, const cp_beacon_t *b, link_est_air_t air)
{
    obu_ctx_t *c = &o->ctx;
    plaus_reason_t r = plaus_beacon_fields(b);
    if (r != PLAUS_OK) {
        implausible(c, b, r);
        return;
    }
    nbr_entry_t *n = nbr_find(&c->nb, b->vehicle_id);
    if (n && !plaus_rate_ok(&n->track, c->now.mono_ns)) {
        implausible(c, b, PLAUS_RATE);
        return;
    }
    n = nbr_observe(&c->nb, b, c->now.mono_ns, air);
    if (!n)
        return;
    double self_xy[2] = {c->self.x, c->self.y};
    r = plaus_beacon_track(&n->track, b, c->now.mono_ns, c->have_self ? self_xy : NULL);
    if (r != PLAUS_OK)
        implausible(c, b, r);
    if (c->role == OBU_ROLE_EGO && b->request_id >= 0)
        ego_on_ack(&o->ego, b);
}

/* A fragment the security layer let through (at once, or from the queue
 * of fragments that waited for their manifest). */
static void deliver_fragment(void *ctx, const cp_frame_fragment_t *f)
{
    obu_t *o = ctx;
    ego_on_fragment(&o->ego, f);
}

static void on_ota(obu_t *o, const cp_ota_packet_t *p, int64_t rx_wall_us)
{
    obu_ctx_t *c = &o->ctx;
    ota_kind_t kind = ota_kind(p->data, p->len);
    int len;   /* the inner message without its security trailer */
    if (!obu_sec_open(c, p, rx_wall_us, &len))
        return;
    switch (kind) {
    case OTA_BEACON: {
        cp_beacon_t b;
        if (cp_beacon_t_decode(p->data, 0, len, &b) < 0)
            break;
        if (b.vehicle_id != p->src_id) {
            c->cnt.rx_bad_sender++;
            CP_WARN(OBU_EV_BAD_SENDER, "beacon from %d claims vehicle %d", p->src_id, b.vehicle_id);
            return;
        }
        if (b.vehicle_id == c->id)
            return;
        c->cnt.beacons_rx++;
        on_beacon(o, &b, p->rx_seq > 0 ? (link_est_air_t){p->link_seq, p->link_lost} : LINK_EST_UNCOUNTED);
        return;
    }
    case OTA_HELP_REQUEST: {
        cp_help_request_t r;
        if (cp_help_request_t_decode(p->data, 0, len, &r) < 0)
            break;
        if (r.ego_id != p->src_id) {
            c->cnt.rx_bad_sender++;
            return;
        }
        if (c->role == OBU_ROLE_HELPER)
            helper_on_request(&o->helper, &r);
        return;
    }
    case OTA_GRANT: {
        cp_grant_t g;
        if (cp_grant_t_decode(p->data, 0, len, &g) < 0)
            break;
        if (g.ego_id != p->src_id) {
            c->cnt.rx_bad_sender++;
            return;
        }
        if (c->role == OBU_ROLE_HELPER)
            helper_on_grant(&o->helper, &g);
        return;
    }
    case OTA_FRAGMENT: {
        cp_frame_fragment_t *f = &o->rx_frag;
        if (cp_frame_fragment_t_decode(p->data, 0, len, f) < 0)
            break;
        if (f->src_id != p->src_id) {
            c->cnt.rx_bad_sender++;
            return;
        }
        if (f->dst_id != c->id || c->role != OBU_ROLE_EGO) {
            c->cnt.rx_not_for_me++;
            return;
        }
        if (obu_sec_fragment(c, f))
            ego_on_fragment(&o->ego, f);
        return;
    }
    case OTA_MANIFEST: {
        cp_frame_manifest_t *m = &c->sec.manifest;
        if (cp_frame_manifest_t_decode(p->data, 0, len, m) < 0)
            break;
        if (m->src_id != p->src_id) {
            c->cnt.rx_bad_sender++;
            return;
        }
        if (m->dst_id != c->id || c->role != OBU_ROLE_EGO || !c->sec.on) {
            c->cnt.rx_not_for_me++;
            return;
        }
        obu_sec_manifest(c, m, deliver_fragment, o);
        return;
    }
    case OTA_OBJECT_LIST: {
        cp_object_list_t *l = &o->rx_list;
        if (objl_decode_air(p->data, len, l) < 0)
            break;
        if (l->src_id != p->src_id) {
            c->cnt.rx_bad_sender++;
            return;
        }
        if (l->dst_id != c->id || c->role != OBU_ROLE_EGO) {
            c->cnt.rx_not_for_me++;
            return;
        }
        ego_on_object_list(&o->ego, l);
        return;
    }
    case OTA_UNKNOWN:
        c->cnt.rx_unknown_kind++;
        CP_WARN(OBU_EV_UNKNOWN_KIND, "OTA packet from %d with unknown inner type (%d bytes)", p->src_id,
                p->len);
        return;
    }
    c->cnt.rx_malformed++;
    CP_WARN(OBU_EV_MALFORMED, "malformed %s from %d (%d bytes)", ota_kind_name(kind), p->src_id, p->len);
}

static void malformed(obu_t *o, const char *what, const char *channel, unsigned size)
{
    o->ctx.cnt.rx_malformed++;
    CP_WARN(OBU_EV_MALFORMED, "malformed %s on %s (%u bytes)", what, channel, size);
}

/* Gaps in a local channel's numbering are what the bus dropped (a full
 * socket buffer while we were slow): cp-chemu numbers its deliveries to us
 * (rx_seq, 0: unnumbered), the simulator its camera frames and vehicle
 * states. On OTA_RX the link estimate would otherwise take them for the
 * air's loss. Restarts are counted by the tracker, never warned about. */
static void note_local_seq(cp_seq_track_t *t, const char *channel, int64_t seq)
{
    int64_t gap = cp_seq_note(t, seq);
    if (gap > 0 && (t->gaps <= 3 || t->gaps % 100 == 0))
        CP_WARN(OBU_EV_BUS_LOSS, "%lld messages lost on the bus before %s seq %lld (%lld in %lld gaps so far)",
                (long long)gap, channel, (long long)seq, (long long)t->lost, (long long)t->gaps);
}

static void note_bus_seq(obu_ctx_t *c, int64_t rx_seq)
{
    if (rx_seq > 0)
        note_local_seq(&c->cnt.bus_rx, "OTA_RX", rx_seq);
}

/* One handler per subscribed channel type, so nothing dispatches on names. */
static void on_ota_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_ota_packet_t *p = &o->rx_ota;
    o->ctx.cnt.rx_total++;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, p) < 0 || p->len < 0 ||
        p->len > CP_OTA_PACKET_T_MAX_BYTES) {
        malformed(o, "OTA packet", channel, rb->data_size);
        return;
    }
    note_bus_seq(&o->ctx, p->rx_seq);
    on_ota(o, p, obu_sec_heard_at(&o->ctx, rb->recv_utime));
}

static void on_state_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_vehicle_state_t s;
    o->ctx.cnt.rx_total++;
    if (cp_vehicle_state_t_decode(rb->data, 0, (int)rb->data_size, &s) < 0 || s.vehicle_id != o->ctx.id) {
        malformed(o, "vehicle state", channel, rb->data_size);
        return;
    }
    note_local_seq(&o->ctx.cnt.state_rx, channel, s.seq);
    if (!plaus_own_state(s.x, s.y, s.heading_rad, s.speed_mps)) {
        if (o->ctx.cnt.own_state_bad++ < 3)
            CP_WARN(OBU_EV_IMPLAUSIBLE, "own vehicle state on %s not finite or out of range: kept the last one",
                    channel);
        return;
    }
    o->ctx.self = s;
    o->ctx.have_self = 1;
}

static void on_camera_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_camera_frame_t f;
    const uint8_t *jpeg;
    o->ctx.cnt.rx_total++;
    if (cp_camera_frame_t_decode_view(rb->data, (int)rb->data_size, &f, &jpeg) < 0 ||
        f.vehicle_id != o->ctx.id) {
        malformed(o, "camera frame", channel, rb->data_size);
        return;
    }
    note_local_seq(&o->ctx.cnt.cam_rx, channel, f.seq);
    helper_on_camera(&o->helper, f.frame_id, f.capture_utime, &f.camera, jpeg, f.jpeg_size);
}

/* OBJECTS_<id>: the vehicle's own perception (objects mode). */
static void on_objects_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    (void)channel;
    o->ctx.cnt.rx_total++;
    helper_on_percept(&o->helper, rb->data, (int)rb->data_size);
}

/* GT_<id>: the simulator's visibility serves as the vehicle's fog sensor. */
static void on_gt_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_ground_truth_t *g = &o->rx_gt;
    o->ctx.cnt.rx_total++;
    if (cp_ground_truth_t_decode(rb->data, 0, (int)rb->data_size, g) < 0) {
        malformed(o, "ground truth", channel, rb->data_size);
        return;
    }
    if (g->visibility_m > 0.0)
        o->ctx.gt_visibility_m = g->visibility_m;
}

/* DETECTIONS_<id>: persons the detector found in the ego's own frames. */
static void on_detections_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_detections_t *d = &o->rx_dets;
    o->ctx.cnt.rx_total++;
    if (cp_detections_t_decode(rb->data, 0, (int)rb->data_size, d) < 0 || d->n < 0 ||
        d->n > CP_MAX_DETECTIONS) {
        malformed(o, "detections", channel, rb->data_size);
        return;
    }
    if (d->source_id != o->ctx.id)
        return;
    int persons = 0;
    for (int i = 0; i < d->n; i++)
        persons += d->dets[i].class_id == 0;
    ego_on_own_persons(&o->ego, persons);
}

/* FUSED_<id>: the pedestrians the ego's fusion found, for the need objective. */
static void on_fused_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_fused_objects_t *m = &o->rx_fused;
    o->ctx.cnt.rx_total++;
    if (cp_fused_objects_t_decode(rb->data, 0, (int)rb->data_size, m) < 0 || m->n < 0 || m->n > CP_MAX_FUSED) {
        malformed(o, "fused objects", channel, rb->data_size);
        return;
    }
    ego_on_fused(&o->ego, m);
}

static int subscribe(obu_t *o, const char *prefix, lcm_msg_handler_t handler)
{
    char ch[CP_CHANNEL_MAX];
    if (o->n_subs >= (int)(sizeof o->subs / sizeof o->subs[0]))
        return CP_ERR_FULL;
    lcm_subscription_t *s = lcm_subscribe(o->ctx.lc, cp_channel(ch, prefix, o->ctx.id), handler, o);
    if (!s)
        return CP_ERR_IO;
    o->subs[o->n_subs++] = s;
    return CP_OK;
}

static int64_t default_clock(void *ctx)
{
    (void)ctx;
    return cp_mono_now();
}

int obu_init(obu_t *o, int32_t id, obu_role_t role, const obu_config_t *cfg, lcm_t *lc, obu_time_t now,
             obu_frames_t *frames)
{
    char err[200];
    obu_ctx_t *c = &o->ctx;
    memset(o, 0, sizeof *o);
    c->id = id;
    c->role = role;
    c->cfg = *cfg;
    c->lc = lc;
    c->now = now;
    c->gt_visibility_m = -1.0;
    c->clock = default_clock;
    if (id < 0 || !lc || !frames)
        return CP_ERR_ARG;
    int rc = obu_config_resolve(cfg, &c->rs, err, sizeof err);
    if (rc != CP_OK) {
        CP_ERROR(OBU_EV_START, "config: %s", err);
        return rc;
    }
    ota_init();
    cp_rng_seed(&c->rng, (uint64_t)cfg->seed ^ ((uint64_t)(uint32_t)id * UINT64_C(0x9E3779B97F4A7C15)));
    nbr_init(&c->nb, cfg->prior_weight, cfg->link_memory);
    nbr_set_evict_after(&c->nb, obu_silent_ns(c));   /* live vehicles are never pushed out */
    rc = jpeg_codec_init(&c->codec);
    if (rc != CP_OK)
        return rc;
    if ((rc = obu_sec_init(c)) != CP_OK)
        return rc;
    obu_tx_init(c);
    if ((rc = subscribe(o, CP_CH_OTA_RX, on_ota_raw)) != CP_OK ||
        (rc = subscribe(o, CP_CH_VEH_STATE, on_state_raw)) != CP_OK)
        return rc;
    if (cfg->visibility_from_gt && (rc = subscribe(o, CP_CH_GT, on_gt_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_HELPER && (rc = subscribe(o, CP_CH_CAM, on_camera_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_HELPER && c->rs.share == OBU_SHARE_OBJECTS &&
        (rc = subscribe(o, CP_CH_OBJECTS, on_objects_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_EGO && c->rs.help_mode == OBU_HELP_DETECTIONS &&
        (rc = subscribe(o, CP_CH_DETECTIONS, on_detections_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_EGO && c->rs.objective == SEL_OBJECTIVE_NEED &&
        (rc = subscribe(o, CP_CH_FUSED, on_fused_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_HELPER)
        helper_init(&o->helper, c, &frames->helper);
    else if ((rc = ego_init(&o->ego, c, &frames->ego)) != CP_OK)
        return rc;
    CP_INFO(OBU_EV_START, "obu %d up as %s, seed %lld", id, role == OBU_ROLE_EGO ? "ego" : "helper",
            (long long)cfg->seed);
    return CP_OK;
}

void obu_fini(obu_t *o)
{
    for (int i = 0; i < o->n_subs; i++)
        (void)lcm_unsubscribe(o->ctx.lc, o->subs[i]);
    o->n_subs = 0;
    jpeg_codec_fini(&o->ctx.codec);
    obu_sec_fini(&o->ctx);
}

void obu_set_time(obu_t *o, obu_time_t now) { o->ctx.now = now; }

void obu_set_clock(obu_t *o, obu_clock_fn clock, void *clock_ctx)
{
    o->ctx.clock = clock;
    o->ctx.clock_ctx = clock_ctx;
}

void obu_tick(obu_t *o)
{
    obu_ctx_t *c = &o->ctx;
    if (obu_tx_beacon_due(c) && c->have_self)
        (void)obu_tx_beacon(c, c->role == OBU_ROLE_HELPER ? helper_demand_bits(&o->helper) : 0);
    if (c->role == OBU_ROLE_HELPER) {
        helper_tick(&o->helper);
    } else {
        obu_sec_poll(c);
        ego_tick(&o->ego);
    }
}

int64_t obu_next_wakeup(const obu_t *o)
{
    int64_t t = o->ctx.tx.next_beacon_ns;
    int64_t r = o->ctx.role == OBU_ROLE_HELPER ? helper_next_wakeup(&o->helper) : ego_next_wakeup(&o->ego);
    return r < t ? r : t;
}

void obu_log_counters(const obu_t *o, int signal, int64_t lcm_errors)
{
    const obu_counters_t *c = &o->ctx.cnt;
    CP_INFO(OBU_EV_STOP, "stopping on signal %d: rx %lld (malformed %lld, unknown type %lld, bad sender %lld), "
            "tx %lld packets %lld bytes (%lld errors), lcm errors %lld; lost on the bus (in gaps; numbering "
            "restarts): OTA_RX %lld (%lld; %lld), camera %lld (%lld; %lld), vehicle state %lld (%lld; %lld)",
            signal, (long long)c->rx_total, (long long)c->rx_malformed, (long long)c->rx_unknown_kind,
            (long long)c->rx_bad_sender, (long long)c->tx_packets, (long long)c->tx_bytes,
            (long long)c->tx_errors, (long long)lcm_errors, (long long)c->bus_rx.lost,
            (long long)c->bus_rx.gaps, (long long)c->bus_rx.restarts, (long long)c->cam_rx.lost,
            (long long)c->cam_rx.gaps, (long long)c->cam_rx.restarts, (long long)c->state_rx.lost,
            (long long)c->state_rx.gaps, (long long)c->state_rx.restarts);
    const nbr_table_t *nb = &o->ctx.nb;
    int64_t bus_lost = 0, unobserved = 0;
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++) {
        bus_lost += nb->e[i].link.bus_lost;
        unobserved += nb->e[i].link.unobserved;
    }
    /* evidence of entries evicted earlier is gone: a lower bound then */
    CP_INFO(OBU_EV_STOP, "OTA_RX numbers: %lld seen, last %lld; link evidence: %lld missed beacons the bus lost "
            "(counted received), %lld cp-chemu never decided for us (left out)",
            (long long)c->bus_rx.seen, (long long)c->bus_rx.last, (long long)bus_lost, (long long)unobserved);
    CP_INFO(OBU_EV_STOP, "beacons: %lld received; implausible: %lld not finite, %lld position, %lld speed, "
            "%lld lane, %lld tx power, %lld delay, %lld visual range, %lld demand, %lld ratio, %lld acceleration, "
            "%lld jump, %lld rate, %lld range; own state refused %lld; neighbours: %lld evicted, %lld refused, "
            "%lld restarts",
            (long long)c->beacons_rx, (long long)c->implausible[PLAUS_NOT_FINITE],
            (long long)c->implausible[PLAUS_POSITION], (long long)c->implausible[PLAUS_SPEED],
            (long long)c->implausible[PLAUS_LANE], (long long)c->implausible[PLAUS_TX_POWER],
            (long long)c->implausible[PLAUS_DELAY], (long long)c->implausible[PLAUS_VISUAL_RANGE],
            (long long)c->implausible[PLAUS_DEMAND], (long long)c->implausible[PLAUS_RATIO],
            (long long)c->implausible[PLAUS_ACCELERATION], (long long)c->implausible[PLAUS_JUMP],
            (long long)c->implausible[PLAUS_RATE], (long long)c->implausible[PLAUS_RANGE],
            (long long)c->own_state_bad, (long long)nb->evictions, (long long)nb->refused, (long long)nb->restarts);
    if (o->ctx.role == OBU_ROLE_EGO)
        ego_log_counters(&o->ego);
    else
        helper_log_counters(&o->helper);
}
