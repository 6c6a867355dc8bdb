#include "helper.h"

#include <string.h>

#include "cp_err.h"
#include "cp_log.h"
#include "cp_time.h"
#include "helper_objects.h"
#include "obu_events.h"
#include "obu_tx.h"

/* Bytes of a fragment message besides its payload (LCM encoding of the fixed
 * fields, the fingerprint included): what a fragment costs on the air. The
 * encoding has a fixed size, so it is measured once, at init. */
static int fragment_header_bytes(helper_t *h)
{
    memset(&h->tx_frag, 0, sizeof h->tx_frag);
    return cp_frame_fragment_t_encoded_size(&h->tx_frag) - CP_FRAG_MAX_PAYLOAD;
}

static int64_t fragment_cost_bits(const helper_t *h, int air_bytes);
static void send_period(helper_t *h);
static int helper_streaming(const helper_t *h);
static int objects_mode(const helper_t *h) { return h->o->rs.share == OBU_SHARE_OBJECTS; }
static void send_ack(helper_t *h, int64_t request_id, int32_t ego_id);

/* The transmit path reserves for the stream while the grant holds. */
static void set_granted(helper_t *h, int granted)
{
    h->granted = granted;
    obu_tx_set_stream_slots(h->o, granted ? h->slots : 0);
}

void helper_init(helper_t *h, obu_ctx_t *o, helper_frames_t *frames)
{
    memset(h, 0, sizeof *h);
    h->o = o;
    h->fr = frames;
    h->ego_id = -1;
    /* An Acked request binds grants for two of the ego's cycles and its Ack
     * window; a grant may hand out at most what one helper can reserve on the
     * sidelink (lcmtypes/cp_limits.h). */
    bind_init(&h->bind, (2 * o->cfg.cycle_ms + o->cfg.ack_window_ms) * CP_NS_PER_MS,
              (int32_t)(o->cfg.sl_subchannels * (CP_SL_MAX_RESOURCES - 1)));
    h->quality = (int)o->cfg.stream_quality;
    h->frag_header_bytes = fragment_header_bytes(h);
    h->camera_hz = 0.0;
    h->last_frame_bits = 0;
    cpm_rules_init(&h->cpm);
}

int64_t helper_demand_bits(const helper_t *h)
{
    const obu_ctx_t *o = h->o;
    if (objects_mode(h))
        return helper_list_demand_bits(h);
    /* The demand is what the stream needs at its nominal quality, not at the
     * quality rate control fell back to (else a small grant would shrink the
     * next demand, and the next grant, in a spiral), and enough to put a frame
     * on the air within stream_latency_ms when that is shorter than the
     * camera period. */
    if (h->nominal_frame_bits <= 0 || h->camera_hz <= 0.0)
        return o->cfg.demand_bits;
    double frame_s = 1.0 / h->camera_hz, target_s = (double)o->cfg.stream_latency_ms / 1000.0;
    if (target_s < frame_s)
        frame_s = target_s;
    double per_period = (double)h->nominal_frame_bits * ((double)o->cfg.grant_period_ms / 1000.0) / frame_s;
    return (int64_t)per_period;
}

/* Granted and the camera (objects mode: the own perception) running:
 * frames (lists) set the transmit rhythm. */
static int helper_streaming(const helper_t *h)
{
    int64_t last = objects_mode(h) ? (h->have_percept ? h->percept_ns : 0) : h->last_camera_ns;
    return h->granted && last > 0 && h->o->now.mono_ns - last < 2 * h->period_ns;
}

static void send_ack(helper_t *h, int64_t request_id, int32_t ego_id)
{
    obu_ctx_t *o = h->o;
    h->ack_pending = 0;
    if (obu_tx_ack(o, request_id, ego_id, helper_demand_bits(h)) == CP_OK)
        h->requests_answered++;
}

/* The ego the helper serves now (-1: none). */
static int32_t serving(const helper_t *h) { return h->granted ? h->ego_id : -1; }

void helper_on_request(helper_t *h, const cp_help_request_t *req)
{
    obu_ctx_t *o = h->o;
    if (!o->cfg.volunteer || !o->have_self)
        return;
    /* Only an ego the helper has been hearing, and that is not in
     * quarantine, gets an Ack: an invented ego id solicits nothing. */
    const nbr_entry_t *n = nbr_live(&o->nb, req->ego_id, o->now.mono_ns, obu_silent_ns(o));
    if (!n || n->beacons < OBU_ESTABLISHED_BEACONS || plaus_suspect(&n->track, o->now.mono_ns)) {
        h->requests_unknown++;
        return;
    }
    /* One ego at a time; each request Acked once; Acks rate-limited per ego. */
    if (bind_on_request(&h->bind, req, serving(h), o->now.mono_ns) != BIND_ACK)
        return;
    /* While streaming, the Ack waits for the next frame (at most a period):
     * a packet between bursts would have the sidelink reselect a resource
     * there, outside the frame's burst window. */
    if (helper_streaming(h)) {
        h->ack_pending = 1;
        h->ack_request_id = req->request_id;
        h->ack_ego_id = req->ego_id;
        h->ack_due_ns = o->now.mono_ns + h->period_ns;
        return;
    }
    send_ack(h, req->request_id, req->ego_id);
}

static void unbound(const helper_t *h, const cp_grant_t *g, bind_grant_verdict_t v)
{
    int64_t n = 0;
    for (int i = 0; i < BIND_N_GRANT_VERDICTS; i++)
        n += h->bind.grants_refused[i];
    if (n <= 3 || n % 100 == 0)
        CP_WARN(OBU_EV_UNBOUND, "grant %lld from ego %d for request %lld refused: %s (%lld so far)", (long long)g->seq,
                g->ego_id, (long long)g->request_id, bind_grant_verdict_name(v), (long long)n);
}

void helper_on_grant(helper_t *h, const cp_grant_t *g)
{
    const obu_ctx_t *o = h->o;
    int k = -1;
    int n = g->n_helpers < 0 ? 0 : (g->n_helpers > CP_MAX_HELPERS ? CP_MAX_HELPERS : g->n_helpers);
    for (int i = 0; i < n; i++)
        if (g->helper_ids[i] == o->id)
            k = i;
    if (k < 0 && !(h->granted && g->ego_id == h->ego_id))
        return;                              /* neither for us nor from the ego we serve */
    /* Bound to a request we Acked, newer than the last grant obeyed for it,
     * within the pool (binding.h). */
    bind_grant_verdict_t v = bind_on_grant(&h->bind, g, k, serving(h), o->now.mono_ns);
    if (v != BIND_OBEY) {
        unbound(h, g, v);
        return;
    }
    if (k < 0) {                             /* a newer grant of our ego left us out */
        set_granted(h, 0);
        CP_INFO(OBU_EV_GRANT_END, "grant %lld from ego %d does not name us: stop streaming", (long long)g->seq,
                g->ego_id);
        return;
    }
    int was = h->granted;
    if (!was || h->ego_id != g->ego_id)
        helper_lists_reset(h);   /* a new ego, or a grant after none: every object is new */
    h->ego_id = g->ego_id;
    h->grant_seq = g->seq;
    h->slots = g->slots[k];
    set_granted(h, 1);
    h->slot_bits = g->slot_bits;
    h->period_ns = (int64_t)g->period_ms * CP_NS_PER_MS;
    /* The validity window is wall clock (shared across vehicles); convert
     * its remaining length to our monotonic clock once, here. */
    int64_t left_us = g->valid_until_utime - o->now.wall_us;
    if (left_us < 0)
        left_us = 0;
    if (left_us > o->cfg.grant_validity_ms * 1000)   /* no grant outlives what an honest one asks */
        left_us = o->cfg.grant_validity_ms * 1000;
    h->valid_until_ns = o->now.mono_ns + left_us * CP_NS_PER_US;
    if (!was)
        h->next_period_ns = o->now.mono_ns;
    h->grants++;
    CP_INFO(OBU_EV_GRANTED, "grant %lld from ego %d: %d slots of %d bits per %d ms", (long long)g->seq,
            g->ego_id, g->slots[k], g->slot_bits, g->period_ms);
}

/* A grant period begins now, with its whole budget, unless one began
 * within the beacon alignment (a capture or perception sets the rhythm). */
static void restart_period(helper_t *h)
{
    const int64_t now = h->o->now.mono_ns;
    if (h->period_ns > 0 && h->next_period_ns - now < h->period_ns - OBU_BEACON_ALIGN_NS) {
        h->budget_bits = (int64_t)h->slots * h->slot_bits;
        h->next_period_ns = now + h->period_ns;
        h->periods_at_capture++;
    }
}

void helper_on_camera(helper_t *h, int64_t frame_id, int64_t capture_utime,
                      const cp_camera_model_t *camera, const uint8_t *jpeg, int len)
{
    obu_ctx_t *o = h->o;
    stripe_set_t *st = &h->fr->stripes;
    if (h->last_camera_ns > 0) {
        double dt = (double)(o->now.mono_ns - h->last_camera_ns) / 1e9;
        if (dt > 0.0) {
            double hz = 1.0 / dt;
            h->camera_hz = h->camera_hz > 0.0 ? 0.8 * h->camera_hz + 0.2 * hz : hz;
        }
    }
    h->last_camera_ns = o->now.mono_ns;
    if (!h->granted || objects_mode(h))
        return;
    /* The frame rhythm drives the transmissions: a deferred Ack and the
     * beacon go with the frame, so everything this OBU sends falls in the
     * burst after its capture. */
    if (h->ack_pending)
        send_ack(h, h->ack_request_id, h->ack_ego_id);
    obu_tx_align_beacon(o, OBU_BEACON_ALIGN_NS);
    /* A frame in flight is finished first: a whole older frame is worth more
     * than two halves. Only when it has been in flight too long does the new
     * one replace it. */
    if (h->have_frame) {
        if (o->now.mono_ns - h->frame_start_ns < o->cfg.max_frame_age_ms * CP_NS_PER_MS) {
            h->frames_skipped++;
            return;
        }
        h->frames_dropped++;
        CP_DEBUG(OBU_EV_FRAME_DROP, "frame %lld dropped with %d of %d fragments unsent",
                 (long long)h->frame_id, st->n - h->next_stripe, st->n);
    }
    int w = 0, hh = 0;
    int rc = jpeg_decode(&o->codec, jpeg, len, (int)o->cfg.stream_scale, h->fr->rgb, OBU_MAX_FRAME_W,
                         OBU_MAX_FRAME_H, &w, &hh);
    if (rc == CP_OK)
        rc = stripes_build(st, &o->codec, h->fr->rgb, w, hh, (int)o->cfg.stripe_rows, h->quality);
    if (rc != CP_OK) {
        h->encode_failures++;
        h->have_frame = 0;
        CP_WARN(OBU_EV_ENCODE_FAIL, "camera frame %lld: %s", (long long)frame_id, cp_strerror(rc));
        return;
    }
    h->have_frame = 1;
    h->manifest_due = 1;
    h->frame_start_ns = o->now.mono_ns;
    h->next_stripe = 0;
    h->frame_id = frame_id;
    h->capture_utime = capture_utime;
    h->camera = *camera;                 /* intrinsics follow the streamed scale */
    double s = (double)w / (camera->width > 0 ? camera->width : w);
    h->camera.width = w;
    h->camera.height = hh;
    h->camera.fx *= s;
    h->camera.fy *= s;
    h->camera.cx *= s;
    h->camera.cy *= s;
    h->camera.pixel_m /= s;
    int64_t bits = (int64_t)(st->total_bytes + st->n * h->frag_header_bytes) * 8;
    h->last_frame_bits = bits;
    /* The grant period starts at the capture (when no frame is left over),
     * so the whole frame goes out in one burst on reservations the sidelink
     * placed right after the captures. */
    restart_period(h);
    send_period(h);   /* what this period's budget carries goes now */
    /* Rate control: a frame should fit the budget of the periods until the
     * next frame; step the quality toward that. */
    if (h->camera_hz > 0.0 && h->period_ns > 0) {
        double periods = 1e9 / h->camera_hz / (double)h->period_ns;
        double budget = (double)h->slots * h->slot_bits * periods;
        double cost = 0.0;
        for (int k = 0; k < st->n; k++)
            cost += (double)fragment_cost_bits(h, h->frag_header_bytes + st->len[k]);
        if (h->quality == (int)o->cfg.stream_quality)
            h->nominal_frame_bits = (int64_t)cost;
        if (cost > budget && h->quality > 15)
            h->quality -= cost > 1.5 * budget ? 15 : 5;
        else if (cost < 0.6 * budget && h->quality < (int)o->cfg.stream_quality)
            h->quality += 5;
        if (h->quality < 15)
            h->quality = 15;
    }
}

/* What a fragment takes from the budget (helper_slot_cost_bits). */
static int64_t fragment_cost_bits(const helper_t *h, int air_bytes)
{
    return helper_slot_cost_bits(h->slot_bits, air_bytes);
}

/* Fragment k of the frame in flight, as it goes on the air (ctx: the helper;
 * also what the frame's manifest digests, obu_sec.h). */
static void fill_fragment(void *ctx, int k, cp_frame_fragment_t *f)
{
    helper_t *h = ctx;
    const obu_ctx_t *o = h->o;
    const stripe_set_t *st = &h->fr->stripes;
    memset(f, 0, offsetof(cp_frame_fragment_t, payload));
    f->utime = o->now.wall_us;
    f->src_id = o->id;
    f->dst_id = h->ego_id;
    f->grant_seq = h->grant_seq;
    f->frame_id = h->frame_id;
    f->capture_utime = h->capture_utime;
    f->camera = h->camera;
    f->frag_index = (int16_t)k;
    f->frag_count = (int16_t)st->n;
    f->width = (int16_t)st->width;
    f->height = (int16_t)st->height;
    f->stripe_y = st->y[k];
    f->stripe_h = st->h[k];
    f->jpeg_quality = st->quality[k];
    f->payload_len = st->len[k];
    memcpy(f->payload, st->data[k], (size_t)st->len[k]);
    /* The fixed array goes on the air whole: no bytes of an earlier stripe
     * behind this one (and a digest the manifest can predict). */
    memset(f->payload + st->len[k], 0, sizeof f->payload - (size_t)st->len[k]);
}

/* Sends the fragments that fit this period's budget; with security on, the
 * frame's signed manifest first, once per frame and again each period the
 * frame is still in flight (it costs budget like a fragment). */
static void send_period(helper_t *h)
{
    obu_ctx_t *o = h->o;
    const stripe_set_t *st = &h->fr->stripes;
    int64_t budget_bits = h->budget_bits;
    int hdr = h->frag_header_bytes;
    cp_frame_fragment_t *f = &h->tx_frag;
    if (h->have_frame && h->manifest_due && o->sec.on && budget_bits > 0) {
        int air = obu_sec_send_manifest(o, st->n, fill_fragment, h, f);
        if (air > 0)
            budget_bits -= fragment_cost_bits(h, air);
        h->manifest_due = 0;
    }
    while (h->have_frame && h->next_stripe < st->n) {
        int k = h->next_stripe;
        int air = hdr + st->len[k];
        if (fragment_cost_bits(h, air) > budget_bits)
            break;
        fill_fragment(h, k, f);
        int len = cp_frame_fragment_t_encode(o->tx.inner, 0, (int)sizeof o->tx.inner, f);
        if (len < 0 || obu_tx_send(o, h->ego_id, o->tx.inner, len, air) != CP_OK)
            break;
        budget_bits -= fragment_cost_bits(h, air);
        h->fragments_sent++;
        h->next_stripe++;
    }
    h->budget_bits = budget_bits;
    if (h->have_frame && h->next_stripe >= st->n) {
        h->have_frame = 0;
        h->frames_sent++;
    } else if (h->have_frame) {
        h->budget_exhausted++;
    }
}

/* A list goes with each new perception: the grant period restarts there
 * (unless it began just now), as it does at a frame's capture, so the
 * list, a deferred Ack and the beacon fall in one burst. */
void helper_on_percept(helper_t *h, const void *buf, int len)
{
    obu_ctx_t *o = h->o;
    if (!objects_mode(h) || !helper_take_percept(h, buf, len) || !h->granted)
        return;
    if (h->ack_pending)
        send_ack(h, h->ack_request_id, h->ack_ego_id);
    obu_tx_align_beacon(o, OBU_BEACON_ALIGN_NS);
    restart_period(h);
    helper_send_list(h, 1);
}

void helper_tick(helper_t *h)
{
    const obu_ctx_t *o = h->o;
    if (h->ack_pending && (o->now.mono_ns >= h->ack_due_ns || !h->granted))
        send_ack(h, h->ack_request_id, h->ack_ego_id);   /* no frame came within a period */
    if (!h->granted)
        return;
    if (o->now.mono_ns >= h->valid_until_ns) {
        set_granted(h, 0);
        h->have_frame = 0;
        CP_INFO(OBU_EV_GRANT_END, "grant %lld expired", (long long)h->grant_seq);
        return;
    }
    if (o->now.mono_ns >= h->next_period_ns) {
        h->budget_bits = (int64_t)h->slots * h->slot_bits;
        h->manifest_due = h->have_frame;
        if (objects_mode(h))
            helper_send_list(h, 0);   /* a list without objects, when due */
        else
            send_period(h);
        h->next_period_ns += h->period_ns;
        if (h->next_period_ns <= o->now.mono_ns)
            h->next_period_ns = o->now.mono_ns + h->period_ns;
    }
}

int64_t helper_next_wakeup(const helper_t *h)
{
    int64_t t = h->ack_pending ? h->ack_due_ns : INT64_MAX;
    if (!h->granted)
        return t;
    int64_t g = h->next_period_ns < h->valid_until_ns ? h->next_period_ns : h->valid_until_ns;
    return g < t ? g : t;
}

void helper_log_counters(const helper_t *h)
{
    CP_INFO(OBU_EV_STOP, "helper: %lld requests answered, %lld grants, %lld frames sent, %lld dropped, "
            "%lld skipped while sending, %lld fragments, %lld encode failures, quality %d, "
            "%lld periods begun at a capture, %lld ended with fragments left",
            (long long)h->requests_answered, (long long)h->grants, (long long)h->frames_sent,
            (long long)h->frames_dropped, (long long)h->frames_skipped, (long long)h->fragments_sent,
            (long long)h->encode_failures, h->quality, (long long)h->periods_at_capture,
            (long long)h->budget_exhausted);
    if (objects_mode(h))
        helper_lists_log(h);
}
