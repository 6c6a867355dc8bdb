#include "need_inputs.h"

#include <math.h>
#include <string.h>

#include "cp_log.h"
#include "obu_events.h"

void need_inputs_init(need_inputs_t *ni)
{
    memset(ni, 0, sizeof *ni);
    for (int i = 0; i < NEED_DELIVERY_HELPERS; i++)
        ni->helpers[i].helper_id = -1;
}

static int object_ok(const cp_fused_object_t *ob, double self_x, double self_y)
{
    if (!isfinite(ob->world_x) || !isfinite(ob->world_y) || !isfinite(ob->confidence))
        return 0;
    if (ob->confidence < 0.0f || ob->confidence > 1.0f)
        return 0;
    return fabs(ob->world_x - self_x) <= NEED_MAX_OFFSET_M && fabs(ob->world_y - self_y) <= NEED_MAX_OFFSET_M;
}

void need_inputs_fused(need_inputs_t *ni, const cp_fused_objects_t *m, int32_t ego_id, double self_x,
                       double self_y, int64_t now_wall_us)
{
    ni->fused_msgs++;
    if (m->ego_id != ego_id) {
        if (ni->fused_other_ego++ % 100 == 0)
            CP_WARN(OBU_EV_MALFORMED, "FUSED for ego %d on this ego's channel: ignored (%lld so far)", m->ego_id,
                    (long long)ni->fused_other_ego);
        return;
    }
    /* The capture time ages every object of the message: one from the
     * future would make a sighting look fresher than it is. */
    if (m->oldest_capture_utime > now_wall_us + NEED_FUTURE_SLACK_US) {
        if (ni->fused_future++ % 100 == 0)
            CP_WARN(OBU_EV_MALFORMED, "FUSED %lld captured %.1f s in the future: ignored (%lld so far)",
                    (long long)m->seq, (double)(m->oldest_capture_utime - now_wall_us) / 1e6,
                    (long long)ni->fused_future);
        return;
    }
    for (int k = 0; k < m->n; k++) {
        const cp_fused_object_t *ob = &m->objects[k];
        if (!object_ok(ob, self_x, self_y)) {
            if (ni->objects_bad++ % 100 == 0)
                CP_WARN(OBU_EV_MALFORMED, "FUSED %lld object %d not finite, confidence outside [0, 1] or "
                        "far off: left out (%lld so far)", (long long)m->seq, k, (long long)ni->objects_bad);
            continue;
        }
        need_sighting_t *s = &ni->sight[ni->sight_next];
        s->world_x = ob->world_x;
        s->world_y = ob->world_y;
        s->capture_utime = m->oldest_capture_utime;
        s->weight = ob->confidence;
        ni->sight_next = (ni->sight_next + 1) % NEED_SIGHTINGS;
        if (ni->n_sight < NEED_SIGHTINGS)
            ni->n_sight++;
    }
}

static need_delivery_t *delivery_entry(need_inputs_t *ni, int32_t id)
{
    need_delivery_t *oldest = &ni->helpers[0];
    for (int i = 0; i < NEED_DELIVERY_HELPERS; i++) {
        need_delivery_t *d = &ni->helpers[i];
        if (d->helper_id == id)
            return d;
        if (d->helper_id < 0 || (oldest->helper_id >= 0 && d->last_ns < oldest->last_ns))
            oldest = d;
    }
    if (oldest->helper_id >= 0)
        ni->delivery_evicted++;   /* the helper heard from longest ago makes room */
    memset(oldest, 0, sizeof *oldest);
    oldest->helper_id = id;
    return oldest;
}

void need_inputs_frame(need_inputs_t *ni, int32_t helper_id, double delivered, int64_t now_ns)
{
    if (!isfinite(delivered))
        return;
    delivered = delivered < 0.0 ? 0.0 : delivered > 1.0 ? 1.0 : delivered;
    need_delivery_t *d = delivery_entry(ni, helper_id);
    d->closed_ns[d->next] = now_ns;
    d->delivered[d->next] = delivered;
    d->next = (d->next + 1) % NEED_DELIVERY_FRAMES;
    if (d->n < NEED_DELIVERY_FRAMES)
        d->n++;
    d->last_ns = now_ns;
    ni->frames_measured++;
}

void need_inputs_delivery(const need_inputs_t *ni, int32_t helper_id, int64_t now_ns, int64_t window_ns,
                          double *mean, int32_t *count)
{
    *mean = 0.0;
    *count = 0;
    for (int i = 0; i < NEED_DELIVERY_HELPERS; i++) {
        const need_delivery_t *d = &ni->helpers[i];
        if (d->helper_id != helper_id)
            continue;
        double sum = 0.0;
        for (int k = 0; k < d->n; k++)
            if (now_ns - d->closed_ns[k] <= window_ns) {
                sum += d->delivered[k];
                (*count)++;
            }
        if (*count > 0)
            *mean = sum / *count;
        return;
    }
}

void need_inputs_sightings(const need_inputs_t *ni, sel_need_t *need, double self_x, double self_y,
                           double heading_rad, int64_t now_wall_us, int64_t max_age_us)
{
    double ch = cos(heading_rad), sh = sin(heading_rad);
    need->n_sightings = 0;
    for (int k = 1; k <= ni->n_sight && need->n_sightings < SEL_MAX_SIGHTINGS; k++) {
        const need_sighting_t *s = &ni->sight[(ni->sight_next - k + NEED_SIGHTINGS) % NEED_SIGHTINGS];
        int64_t age_us = now_wall_us - s->capture_utime;
        if (age_us > max_age_us)
            continue;
        double dx = s->world_x - self_x, dy = s->world_y - self_y;
        sel_sighting_t *o = &need->sightings[need->n_sightings++];
        o->x_m = dx * ch + dy * sh;
        o->y_m = -dx * sh + dy * ch;
        o->age_s = age_us > 0 ? (double)age_us / 1e6 : 0.0;
        o->weight = s->weight;
    }
}
