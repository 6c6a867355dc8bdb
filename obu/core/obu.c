#include "obu.h"

#include <stddef.h>
#include <string.h>

#include "cp_camera_frame_t.h"
#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_detections_t.h"
#include "cp_err.h"
#include "cp_frame_fragment_t.h"
#include "cp_grant_t.h"
#include "cp_ground_truth_t.h"
#include "cp_help_request_t.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_time.h"
#include "ota.h"

static obu_neighbour_t *neighbour_slot(obu_t *o, int32_t id)
{
    obu_neighbour_t *free_e = NULL;
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++) {
        if (o->nb[i].id == id)
            return &o->nb[i];
        if (!free_e && o->nb[i].id < 0)
            free_e = &o->nb[i];
    }
    if (!free_e) {          /* reuse the one silent longest */
        for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
            if (!free_e || o->nb[i].last_rx_ns < free_e->last_rx_ns)
                free_e = &o->nb[i];
        CP_WARN(OBU_EV_TABLE_FULL, "neighbour table full: %d replaces %d", id, free_e->id);
    }
    free_e->id = id;
    return free_e;
}

const obu_neighbour_t *obu_neighbour(const obu_t *o, int32_t id)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        if (o->nb[i].id == id)
            return o->now.mono_ns - o->nb[i].last_rx_ns <= o->cfg.silent_ms * CP_NS_PER_MS ? &o->nb[i]
                                                                                          : NULL;
    return NULL;
}

double obu_visual_range(const obu_t *o)
{
    if (o->cfg.visibility_from_gt && o->gt_visibility_m > 0.0)
        return o->gt_visibility_m;
    return o->cfg.visual_range_m;
}

void obu_reservation(const obu_t *o, int *rsv_slots, int *rri_ms)
{
    int S = (int)o->cfg.sl_subchannels;
    int rsv = S;
    if (o->role == OBU_ROLE_HELPER && o->helper.granted)
        rsv += (o->helper.slots + S - 1) / S * S;
    *rsv_slots = rsv;
    *rri_ms = (int)o->cfg.beacon_period_ms;
}

int obu_send_ota(obu_t *o, int32_t dst, const void *inner, int len, int air_bytes)
{
    int rsv_slots, rri_ms;
    obu_reservation(o, &rsv_slots, &rri_ms);
    int rc = ota_wrap(&o->ota_tx, o->id, dst, o->ota_seq, inner, len, air_bytes, rsv_slots, rri_ms,
                      o->now.wall_us);
    if (rc == CP_OK)
        rc = CP_PUBLISH(o->lc, CP_CH_OTA_TX, cp_ota_packet_t, &o->ota_tx, o->tx_buf, sizeof o->tx_buf);
    if (rc != CP_OK) {
        o->cnt.tx_errors++;
        return rc;
    }
    o->ota_seq++;
    o->cnt.tx_packets++;
    o->cnt.tx_bytes += air_bytes;
    return CP_OK;
}

int obu_send_beacon(obu_t *o, int64_t request_id)
{
    cp_beacon_t b;
    memset(&b, 0, sizeof b);
    b.utime = o->now.wall_us;
    b.seq = o->beacon_seq;
    b.vehicle_id = o->id;
    b.request_id = request_id;
    b.volunteer = (int8_t)(o->role == OBU_ROLE_HELPER && o->cfg.volunteer);
    b.x = o->self.x;
    b.y = o->self.y;
    b.heading_rad = o->self.heading_rad;
    b.speed_mps = o->self.speed_mps;
    b.lane = o->self.lane;
    b.visual_range_m = obu_visual_range(o);
    b.tx_power_dbm = o->cfg.tx_power_dbm;
    b.cbr = -1.0;
    b.rx_pdr = -1.0;
    b.mean_delay_ms = o->cfg.base_delay_ms;
    b.demand_bits = (int32_t)(o->role == OBU_ROLE_HELPER ? helper_demand_bits(o) : 0);
    b.exposure_s = 0.01;
    const obu_neighbour_t *ego = request_id >= 0 ? obu_neighbour(o, o->helper.ego_id) : NULL;
    if (ego) {
        link_est_entry_t *e = link_est_find(&o->links, ego->id);
        if (e) {
            int expected, received;
            link_est_counts(e, &expected, &received);
            b.rx_pdr = expected > 0 ? (double)received / expected : -1.0;
        }
    }
    int len = cp_beacon_t_encode(o->inner_buf, 0, (int)sizeof o->inner_buf, &b);
    if (len < 0)
        return CP_ERR_FULL;
    int rc = obu_send_ota(o, CP_OTA_PACKET_T_BROADCAST, o->inner_buf, len, len);
    if (rc == CP_OK)
        o->beacon_seq++;
    return rc;
}

int obu_send_control(obu_t *o, const void *inner, int len)
{
    int rc = obu_send_ota(o, CP_OTA_PACKET_T_BROADCAST, inner, len, len);
    if (rc == CP_OK && o->skip_beacons < 2)
        o->skip_beacons++;
    return rc;
}

/* ---- receive path ------------------------------------------------------ */

static void on_ota(obu_t *o, const cp_ota_packet_t *p)
{
    ota_kind_t kind = ota_kind(p->data, p->len);
    switch (kind) {
    case OTA_BEACON: {
        cp_beacon_t b;
        if (cp_beacon_t_decode(p->data, 0, p->len, &b) < 0)
            break;
        if (b.vehicle_id != p->src_id) {
            o->cnt.rx_bad_sender++;
            CP_WARN(OBU_EV_BAD_SENDER, "beacon from %d claims vehicle %d", p->src_id, b.vehicle_id);
            return;
        }
        if (b.vehicle_id == o->id)
            return;
        o->cnt.beacons_rx++;
        obu_neighbour_t *n = neighbour_slot(o, b.vehicle_id);
        n->last = b;
        n->last_rx_ns = o->now.mono_ns;
        if (!link_est_observe(&o->links, b.vehicle_id, b.seq, o->now.mono_ns))
            CP_WARN(OBU_EV_TABLE_FULL, "link table full, beacon of %d not counted", b.vehicle_id);
        if (o->role == OBU_ROLE_EGO && b.request_id >= 0)
            ego_on_ack(o, &b);
        return;
    }
    case OTA_HELP_REQUEST: {
        cp_help_request_t r;
        if (cp_help_request_t_decode(p->data, 0, p->len, &r) < 0)
            break;
        if (r.ego_id != p->src_id) {
            o->cnt.rx_bad_sender++;
            return;
        }
        if (o->role == OBU_ROLE_HELPER)
            helper_on_request(o, &r);
        return;
    }
    case OTA_GRANT: {
        cp_grant_t g;
        if (cp_grant_t_decode(p->data, 0, p->len, &g) < 0)
            break;
        if (g.ego_id != p->src_id) {
            o->cnt.rx_bad_sender++;
            return;
        }
        if (o->role == OBU_ROLE_HELPER)
            helper_on_grant(o, &g);
        return;
    }
    case OTA_FRAGMENT: {
        cp_frame_fragment_t *f = &o->rx_frag;
        if (cp_frame_fragment_t_decode(p->data, 0, p->len, f) < 0)
            break;
        if (f->src_id != p->src_id) {
            o->cnt.rx_bad_sender++;
            return;
        }
        if (f->dst_id != o->id || o->role != OBU_ROLE_EGO) {
            o->cnt.rx_not_for_me++;
            return;
        }
        ego_on_fragment(o, f);
        return;
    }
    case OTA_UNKNOWN:
        o->cnt.rx_unknown_kind++;
        CP_WARN(OBU_EV_UNKNOWN_KIND, "OTA packet from %d with unknown inner type (%d bytes)", p->src_id,
                p->len);
        return;
    }
    o->cnt.rx_malformed++;
    CP_WARN(OBU_EV_MALFORMED, "malformed %s from %d (%d bytes)", ota_kind_name(kind), p->src_id, p->len);
}

static void malformed(obu_t *o, const char *what, const char *channel, unsigned size)
{
    o->cnt.rx_malformed++;
    CP_WARN(OBU_EV_MALFORMED, "malformed %s on %s (%u bytes)", what, channel, size);
}

/* One handler per subscribed channel type, so nothing dispatches on names. */
static void on_ota_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_ota_packet_t *p = &o->rx_ota;
    o->cnt.rx_total++;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, p) < 0 || p->len < 0 ||
        p->len > CP_OTA_PACKET_T_MAX_BYTES) {
        malformed(o, "OTA packet", channel, rb->data_size);
        return;
    }
    on_ota(o, p);
}

static void on_state_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_vehicle_state_t s;
    o->cnt.rx_total++;
    if (cp_vehicle_state_t_decode(rb->data, 0, (int)rb->data_size, &s) < 0 || s.vehicle_id != o->id) {
        malformed(o, "vehicle state", channel, rb->data_size);
        return;
    }
    o->self = s;
    o->have_self = 1;
}

static void on_camera_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_camera_frame_t f;
    const uint8_t *jpeg;
    o->cnt.rx_total++;
    if (cp_camera_frame_t_decode_view(rb->data, (int)rb->data_size, &f, &jpeg) < 0 ||
        f.vehicle_id != o->id) {
        malformed(o, "camera frame", channel, rb->data_size);
        return;
    }
    helper_on_camera(o, f.frame_id, f.capture_utime, &f.camera, jpeg, f.jpeg_size);
}

/* GT_<id>: the simulator's visibility serves as the vehicle's fog sensor. */
static void on_gt_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_ground_truth_t *g = &o->rx_gt;
    o->cnt.rx_total++;
    if (cp_ground_truth_t_decode(rb->data, 0, (int)rb->data_size, g) < 0) {
        malformed(o, "ground truth", channel, rb->data_size);
        return;
    }
    if (g->visibility_m > 0.0)
        o->gt_visibility_m = g->visibility_m;
}

/* DETECTIONS_<id>: persons the detector found in the ego's own frames. */
static void on_detections_raw(const lcm_recv_buf_t *rb, const char *channel, void *user)
{
    obu_t *o = user;
    cp_detections_t *d = &o->rx_dets;
    o->cnt.rx_total++;
    if (cp_detections_t_decode(rb->data, 0, (int)rb->data_size, d) < 0 || d->n < 0 ||
        d->n > CP_MAX_DETECTIONS) {
        malformed(o, "detections", channel, rb->data_size);
        return;
    }
    if (d->source_id != o->id)
        return;
    int persons = 0;
    for (int i = 0; i < d->n; i++)
        persons += d->dets[i].class_id == 0;
    ego_on_own_persons(o, persons);
}

static int subscribe(obu_t *o, const char *prefix, lcm_msg_handler_t handler)
{
    char ch[CP_CHANNEL_MAX];
    if (o->n_subs >= (int)(sizeof o->subs / sizeof o->subs[0]))
        return CP_ERR_FULL;
    lcm_subscription_t *s = lcm_subscribe(o->lc, cp_channel(ch, prefix, o->id), handler, o);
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

int obu_init(obu_t *o, int32_t id, obu_role_t role, const obu_config_t *cfg, lcm_t *lc, obu_time_t now)
{
    char err[200];
    memset(o, 0, offsetof(obu_t, helper));   /* the roles zero their own state */
    o->id = id;
    o->role = role;
    o->cfg = *cfg;
    o->lc = lc;
    o->now = now;
    o->gt_visibility_m = -1.0;
    o->clock = default_clock;
    if (id < 0 || !lc)
        return CP_ERR_ARG;
    int rc = obu_config_resolve(cfg, &o->rs, err, sizeof err);
    if (rc != CP_OK) {
        CP_ERROR(OBU_EV_START, "config: %s", err);
        return rc;
    }
    ota_init();
    cp_rng_seed(&o->rng, (uint64_t)cfg->seed ^ ((uint64_t)(uint32_t)id * UINT64_C(0x9E3779B97F4A7C15)));
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        o->nb[i].id = -1;
    link_est_init(&o->links, cfg->prior_weight, cfg->link_memory);
    rc = jpeg_codec_init(&o->codec);
    if (rc != CP_OK)
        return rc;
    /* Beacons start at a random phase so OBUs started together do not
     * transmit in lockstep. */
    o->next_beacon_ns = now.mono_ns + cp_rng_range(&o->rng, 0, cfg->beacon_period_ms * CP_NS_PER_MS);
    if ((rc = subscribe(o, CP_CH_OTA_RX, on_ota_raw)) != CP_OK ||
        (rc = subscribe(o, CP_CH_VEH_STATE, on_state_raw)) != CP_OK)
        return rc;
    if (cfg->visibility_from_gt && (rc = subscribe(o, CP_CH_GT, on_gt_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_HELPER && (rc = subscribe(o, CP_CH_CAM, on_camera_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_EGO && o->rs.help_mode == OBU_HELP_DETECTIONS &&
        (rc = subscribe(o, CP_CH_DETECTIONS, on_detections_raw)) != CP_OK)
        return rc;
    if (role == OBU_ROLE_HELPER)
        helper_init(o);
    else if ((rc = ego_init(o)) != CP_OK)
        return rc;
    CP_INFO(OBU_EV_START, "obu %d up as %s, seed %lld", id, role == OBU_ROLE_EGO ? "ego" : "helper",
            (long long)cfg->seed);
    return CP_OK;
}

void obu_fini(obu_t *o)
{
    for (int i = 0; i < o->n_subs; i++)
        (void)lcm_unsubscribe(o->lc, o->subs[i]);
    o->n_subs = 0;
    jpeg_codec_fini(&o->codec);
}

void obu_set_time(obu_t *o, obu_time_t now) { o->now = now; }

void obu_tick(obu_t *o)
{
    if (o->now.mono_ns >= o->next_beacon_ns) {
        if (o->skip_beacons > 0)
            o->skip_beacons--;
        else if (o->have_self)
            (void)obu_send_beacon(o, -1);
        int64_t period = o->cfg.beacon_period_ms * CP_NS_PER_MS;
        o->next_beacon_ns += period;
        if (o->next_beacon_ns <= o->now.mono_ns)   /* stalled: skip, do not burst */
            o->next_beacon_ns = o->now.mono_ns + period;
    }
    if (o->role == OBU_ROLE_HELPER)
        helper_tick(o);
    else
        ego_tick(o);
}

int64_t obu_next_wakeup(const obu_t *o)
{
    int64_t t = o->next_beacon_ns;
    int64_t r = o->role == OBU_ROLE_HELPER ? helper_next_wakeup(o) : ego_next_wakeup(o);
    return r < t ? r : t;
}
