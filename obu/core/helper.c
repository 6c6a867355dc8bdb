#include "helper.h"

#include <string.h>

#include "cp_err.h"
#include "cp_log.h"
#include "cp_time.h"
#include "obu.h"

/* Bytes of a fragment message besides its payload (LCM encoding of the fixed
 * fields, the fingerprint included): what a fragment costs on the air. The
 * encoding has a fixed size, so it is measured once, at init. */
static int fragment_header_bytes(obu_t *o)
{
    memset(&o->tx_frag, 0, sizeof o->tx_frag);
    return cp_frame_fragment_t_encoded_size(&o->tx_frag) - CP_FRAG_MAX_PAYLOAD;
}

static int64_t fragment_cost_bits(const obu_t *o, int air_bytes);
static void send_period(obu_t *o);

void helper_init(obu_t *o)
{
    helper_t *h = &o->helper;
    memset(h, 0, offsetof(helper_t, stripes));
    h->ego_id = -1;
    h->last_request_id = -1;
    h->quality = (int)o->cfg.stream_quality;
    h->frag_header_bytes = fragment_header_bytes(o);
    h->camera_hz = 0.0;
    h->last_frame_bits = 0;
}

int64_t helper_demand_bits(const obu_t *o)
{
    const helper_t *h = &o->helper;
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

void helper_on_request(obu_t *o, const cp_help_request_t *req)
{
    helper_t *h = &o->helper;
    if (!o->cfg.volunteer || !o->have_self || req->request_id == h->last_request_id)
        return;
    h->last_request_id = req->request_id;
    h->ego_id = req->ego_id;
    if (obu_send_beacon(o, req->request_id) == CP_OK) {
        h->requests_answered++;
        if (o->skip_beacons < 2)      /* the Ack takes the next beacon's place */
            o->skip_beacons++;
    }
}

void helper_on_grant(obu_t *o, const cp_grant_t *g)
{
    helper_t *h = &o->helper;
    int k = -1;
    int n = g->n_helpers < 0 ? 0 : (g->n_helpers > CP_MAX_HELPERS ? CP_MAX_HELPERS : g->n_helpers);
    for (int i = 0; i < n; i++)
        if (g->helper_ids[i] == o->id)
            k = i;
    if (k < 0) {
        if (h->granted && g->ego_id == h->ego_id) {   /* a newer grant left us out */
            h->granted = 0;
            CP_INFO(OBU_EV_GRANT_END, "grant %lld from ego %d does not name us: stop streaming",
                    (long long)g->seq, g->ego_id);
        }
        return;
    }
    if (g->slots[k] <= 0 || g->slot_bits <= 0 || g->period_ms <= 0 || g->period_ms > 10000)
        return;
    int was = h->granted;
    h->granted = 1;
    h->ego_id = g->ego_id;
    h->grant_seq = g->seq;
    h->slots = g->slots[k];
    h->slot_bits = g->slot_bits;
    h->period_ns = (int64_t)g->period_ms * CP_NS_PER_MS;
    /* The validity window is wall clock (shared across vehicles); convert
     * its remaining length to our monotonic clock once, here. */
    int64_t left_us = g->valid_until_utime - o->now.wall_us;
    if (left_us < 0)
        left_us = 0;
    if (left_us > 60LL * 1000000)
        left_us = 60LL * 1000000;
    h->valid_until_ns = o->now.mono_ns + left_us * CP_NS_PER_US;
    if (!was)
        h->next_period_ns = o->now.mono_ns;
    h->grants++;
    CP_INFO(OBU_EV_GRANTED, "grant %lld from ego %d: %d slots of %d bits per %d ms", (long long)g->seq,
            g->ego_id, g->slots[k], g->slot_bits, g->period_ms);
}

void helper_on_camera(obu_t *o, int64_t frame_id, int64_t capture_utime,
                      const cp_camera_model_t *camera, const uint8_t *jpeg, int len)
{
    helper_t *h = &o->helper;
    if (h->last_camera_ns > 0) {
        double dt = (double)(o->now.mono_ns - h->last_camera_ns) / 1e9;
        if (dt > 0.0) {
            double hz = 1.0 / dt;
            h->camera_hz = h->camera_hz > 0.0 ? 0.8 * h->camera_hz + 0.2 * hz : hz;
        }
    }
    h->last_camera_ns = o->now.mono_ns;
    if (!h->granted)
        return;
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
                 (long long)h->frame_id, h->stripes.n - h->next_stripe, h->stripes.n);
    }
    int w = 0, hh = 0;
    int rc = jpeg_decode(&o->codec, jpeg, len, (int)o->cfg.stream_scale, h->rgb, OBU_MAX_FRAME_W,
                         OBU_MAX_FRAME_H, &w, &hh);
    if (rc == CP_OK)
        rc = stripes_build(&h->stripes, &o->codec, h->rgb, w, hh, (int)o->cfg.stripe_rows, h->quality);
    if (rc != CP_OK) {
        h->encode_failures++;
        h->have_frame = 0;
        CP_WARN(OBU_EV_ENCODE_FAIL, "camera frame %lld: %s", (long long)frame_id, cp_strerror(rc));
        return;
    }
    h->have_frame = 1;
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
    int64_t bits = (int64_t)(h->stripes.total_bytes + h->stripes.n * h->frag_header_bytes) * 8;
    h->last_frame_bits = bits;
    send_period(o);   /* what this period's budget still carries goes now */
    /* Rate control: a frame should fit the budget of the periods until the
     * next frame; step the quality toward that. */
    if (h->camera_hz > 0.0 && h->period_ns > 0) {
        double periods = 1e9 / h->camera_hz / (double)h->period_ns;
        double budget = (double)h->slots * h->slot_bits * periods;
        double cost = 0.0;
        for (int k = 0; k < h->stripes.n; k++)
            cost += (double)fragment_cost_bits(o, h->frag_header_bytes + h->stripes.len[k]);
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

/* What a fragment takes from the budget: the sidelink carries a packet on
 * whole resources of S sub-channel slots, so its slots round up to those. */
static int64_t fragment_cost_bits(const obu_t *o, int air_bytes)
{
    const helper_t *h = &o->helper;
    int64_t S = o->cfg.sl_subchannels, bits = (int64_t)air_bytes * 8;
    int64_t slots = (bits + h->slot_bits - 1) / h->slot_bits;
    return (slots + S - 1) / S * S * h->slot_bits;
}

/* Sends the fragments that fit this period's budget. */
static void send_period(obu_t *o)
{
    helper_t *h = &o->helper;
    int64_t budget_bits = h->budget_bits;
    int hdr = h->frag_header_bytes;
    cp_frame_fragment_t *f = &o->tx_frag;
    while (h->have_frame && h->next_stripe < h->stripes.n) {
        int k = h->next_stripe;
        int air = hdr + h->stripes.len[k];
        if (fragment_cost_bits(o, air) > budget_bits)
            break;
        memset(f, 0, offsetof(cp_frame_fragment_t, payload));
        f->utime = o->now.wall_us;
        f->src_id = o->id;
        f->dst_id = h->ego_id;
        f->grant_seq = h->grant_seq;
        f->frame_id = h->frame_id;
        f->capture_utime = h->capture_utime;
        f->camera = h->camera;
        f->frag_index = (int16_t)k;
        f->frag_count = (int16_t)h->stripes.n;
        f->width = (int16_t)h->stripes.width;
        f->height = (int16_t)h->stripes.height;
        f->stripe_y = h->stripes.y[k];
        f->stripe_h = h->stripes.h[k];
        f->jpeg_quality = h->stripes.quality[k];
        f->payload_len = h->stripes.len[k];
        memcpy(f->payload, h->stripes.data[k], (size_t)h->stripes.len[k]);
        int len = cp_frame_fragment_t_encode(o->inner_buf, 0, (int)sizeof o->inner_buf, f);
        if (len < 0 || obu_send_ota(o, h->ego_id, o->inner_buf, len, air) != CP_OK)
            break;
        budget_bits -= fragment_cost_bits(o, air);
        h->fragments_sent++;
        h->next_stripe++;
    }
    h->budget_bits = budget_bits;
    if (h->have_frame && h->next_stripe >= h->stripes.n) {
        h->have_frame = 0;
        h->frames_sent++;
    } else if (h->have_frame) {
        h->budget_exhausted++;
    }
}

void helper_tick(obu_t *o)
{
    helper_t *h = &o->helper;
    if (!h->granted)
        return;
    if (o->now.mono_ns >= h->valid_until_ns) {
        h->granted = 0;
        h->have_frame = 0;
        CP_INFO(OBU_EV_GRANT_END, "grant %lld expired", (long long)h->grant_seq);
        return;
    }
    if (o->now.mono_ns >= h->next_period_ns) {
        h->budget_bits = (int64_t)h->slots * h->slot_bits;
        send_period(o);
        h->next_period_ns += h->period_ns;
        if (h->next_period_ns <= o->now.mono_ns)
            h->next_period_ns = o->now.mono_ns + h->period_ns;
    }
}

int64_t helper_next_wakeup(const obu_t *o)
{
    const helper_t *h = &o->helper;
    if (!h->granted)
        return INT64_MAX;
    return h->next_period_ns < h->valid_until_ns ? h->next_period_ns : h->valid_until_ns;
}
