/* Deterministic test messages (probe_msgs.h). */
#include "probe_msgs.h"

#include <string.h>

#include "cp_rng.h"

static int32_t i32(cp_rng_t *r) { return (int32_t)cp_rng_range(r, -1000000, 1000000); }
static int64_t i64(cp_rng_t *r) { return (int64_t)(cp_rng_u64(r) >> 1); }
static double f64(cp_rng_t *r) { return cp_rng_normal(r) * 100.0; }
static float f32(cp_rng_t *r) { return (float)cp_rng_uniform(r); }
static int8_t b01(cp_rng_t *r) { return (int8_t)(cp_rng_u64(r) & 1); }
static int16_t cnt(cp_rng_t *r, int cap) { return (int16_t)cp_rng_range(r, 0, cap); }

static void fill_fused(cp_rng_t *r, cp_fused_objects_t *m)
{
    m->ego_id = i32(r); m->ego_frame_id = i64(r); m->oldest_capture_utime = i64(r);
    m->n_frames = (int16_t)cp_rng_range(r, 0, 8); m->n = cnt(r, CP_FUSED_OBJECTS_T_MAX_OBJECTS);
    for (int i = 0; i < CP_FUSED_OBJECTS_T_MAX_OBJECTS; i++) {
        cp_fused_object_t *o = &m->objects[i];
        o->object_id = i32(r); o->x = f64(r); o->y = f64(r); o->world_x = f64(r); o->world_y = f64(r);
        o->confidence = f32(r); o->n_sources = (int8_t)cp_rng_range(r, 0, CP_FUSED_OBJECT_T_MAX_SOURCES);
        for (int k = 0; k < CP_FUSED_OBJECT_T_MAX_SOURCES; k++)
            o->source_ids[k] = i32(r);
        o->in_ego_image = b01(r);
        for (int k = 0; k < 4; k++)
            o->box[k] = f32(r) * 640.0f;
        o->capture_utime = i64(r); o->age_ms = f32(r) * 500.0f; o->vx = f32(r); o->vy = -f32(r);
    }
    m->output_utime = i64(r); m->trigger_source_id = i32(r); m->trigger_frame_id = i64(r);
    m->n_inputs = cnt(r, CP_FUSED_OBJECTS_T_MAX_INPUTS);
    for (int k = 0; k < CP_FUSED_OBJECTS_T_MAX_INPUTS; k++) {
        m->input_ids[k] = i32(r); m->input_capture_utime[k] = i64(r); m->input_stale[k] = b01(r);
    }
}

static void fill_detections(cp_rng_t *r, cp_detections_t *m)
{
    m->ego_id = i32(r); m->source_id = i32(r); m->frame_id = i64(r); m->capture_utime = i64(r);
    m->missing_fraction = f32(r); m->pre_ms = f32(r); m->forward_ms = f32(r); m->post_ms = f32(r);
    m->n = cnt(r, CP_DETECTIONS_T_MAX_DETECTIONS);
    for (int i = 0; i < CP_DETECTIONS_T_MAX_DETECTIONS; i++) {
        cp_detection_t *d = &m->dets[i];
        d->x = f32(r); d->y = f32(r); d->w = f32(r); d->h = f32(r); d->score = f32(r);
        d->class_id = (int16_t)cp_rng_range(r, 0, 79);
    }
}

static void fill_ego_cycle(cp_rng_t *r, cp_ego_cycle_t *m)
{
    m->ego_id = i32(r); m->request_id = i64(r); m->deadline_us = i32(r); m->collect_us = i32(r);
    m->estimate_us = i32(r); m->solve_us = i32(r); m->grant_us = i32(r); m->total_us = i32(r);
    m->needed_help = b01(r);
    m->deadline_hit = b01(r); m->missed = b01(r); m->misses = i64(r); m->slips = i64(r);
    m->max_total_us = i32(r); m->evaluations = i32(r); m->F1 = f64(r); m->F2 = f64(r);
    m->n_candidates = cnt(r, CP_EGO_CYCLE_T_MAX_CANDIDATES);
    for (int i = 0; i < CP_EGO_CYCLE_T_MAX_CANDIDATES; i++) {
        m->candidate_ids[i] = i32(r);
        m->per_est[i] = f32(r);
    }
    m->n_selected = cnt(r, CP_EGO_CYCLE_T_MAX_HELPERS);
    for (int i = 0; i < CP_EGO_CYCLE_T_MAX_HELPERS; i++) {
        m->selected_ids[i] = i32(r);
        m->slots[i] = i32(r);
    }
    m->sec_on = b01(r);
    m->sec_accepted = i64(r);
    for (int i = 0; i < CP_EGO_CYCLE_T_SEC_CAUSES; i++)
        m->sec_rejected[i] = i64(r);
}

static void fill_link_stats(cp_rng_t *r, cp_link_stats_t *m)
{
    m->period_s = f64(r); m->cbr = f32(r); m->n_background = i32(r); m->rx_malformed = i64(r);
    m->rx_unknown_sender = i64(r); m->late_p50_us = f32(r); m->late_p99_us = f32(r);
    m->late_max_us = f32(r); m->n_links = cnt(r, CP_LINK_STATS_T_MAX_LINKS);
    for (int i = 0; i < CP_LINK_STATS_T_MAX_LINKS; i++) {
        cp_link_stat_t *l = &m->links[i];
        l->tx_id = i32(r); l->rx_id = i32(r); l->distance_m = f32(r); l->sent = i32(r);
        l->delivered = i32(r); l->lost_hd = i32(r); l->lost_sen = i32(r); l->lost_pro = i32(r);
        l->lost_col = i32(r);
    }
}

static void fill_grant(cp_rng_t *r, cp_grant_t *m)
{
    m->ego_id = i32(r); m->request_id = i64(r); m->n_helpers = cnt(r, CP_GRANT_T_MAX_HELPERS);
    for (int i = 0; i < CP_GRANT_T_MAX_HELPERS; i++) {
        m->helper_ids[i] = i32(r);
        m->slots[i] = i32(r);
    }
    m->slot_bits = i32(r); m->period_ms = i32(r); m->valid_from_utime = i64(r);
    m->valid_until_utime = i64(r);
}

static void fill_vehicle_state(cp_rng_t *r, cp_vehicle_state_t *m)
{
    m->vehicle_id = i32(r); m->role = (int8_t)cp_rng_range(r, 0, 2); m->sim_time_s = f64(r);
    m->x = f64(r); m->y = f64(r); m->heading_rad = f64(r); m->speed_mps = f64(r); m->lane = i32(r);
    m->length_m = f64(r); m->width_m = f64(r);
}

static void fill_camera_frame(cp_rng_t *r, cp_camera_frame_t *m, uint8_t *jpeg, int32_t n)
{
    m->vehicle_id = i32(r); m->frame_id = i64(r); m->capture_utime = i64(r);
    m->sim_time_s = f64(r); m->speed_mps = f64(r);
    cp_camera_model_t *c = &m->camera;
    c->width = i32(r); c->height = i32(r); c->fx = f64(r); c->fy = f64(r); c->cx = f64(r);
    c->cy = f64(r);
    for (int k = 0; k < 3; k++)
        c->position[k] = f64(r);
    for (int k = 0; k < 9; k++)
        c->rotation[k] = f64(r);
    c->exposure_s = f64(r); c->pixel_m = f64(r);
    m->jpeg_size = n;
    m->jpeg = jpeg;
    for (int32_t i = 0; i < n; i += 8) {
        uint64_t v = cp_rng_u64(r);
        int32_t k = n - i < 8 ? n - i : 8;
        memcpy(jpeg + i, &v, (size_t)k);
    }
}

static void fill_bridge_status(cp_rng_t *r, cp_bridge_status_t *m)
{
    m->n_routes = i32(r); m->lcm_to_dds = i64(r); m->dds_to_lcm = i64(r); m->dropped = i64(r);
    m->conversion_errors = i64(r); m->deadline_missed = i64(r); m->loops_suppressed = i64(r);
}

void probe_fill(const cpb_type_t *t, uint64_t seed, int64_t seq, cpb_lcm_any_t *m, uint8_t *jpeg,
                int32_t jpeg_bytes)
{
    cp_rng_t r;
    cp_rng_seed(&r, seed ^ ((uint64_t)seq * 0x9e3779b97f4a7c15ULL));
    memset(m, 0, sizeof *m);
    int64_t utime = i64(&r);
    const char *n = t->name;
#define FILL(NAME, FN, ...)                                  \
    if (!strcmp(n, #NAME)) {                                 \
        FN(&r, &m->NAME, ##__VA_ARGS__);                     \
        m->NAME.utime = utime;                               \
        m->NAME.seq = seq;                                   \
        return;                                              \
    }
    FILL(fused_objects, fill_fused)
    FILL(detections, fill_detections)
    FILL(ego_cycle, fill_ego_cycle)
    FILL(link_stats, fill_link_stats)
    FILL(grant, fill_grant)
    FILL(vehicle_state, fill_vehicle_state)
    FILL(camera_frame, fill_camera_frame, jpeg, jpeg_bytes)
    FILL(bridge_status, fill_bridge_status)
#undef FILL
}

int probe_encode(const cpb_type_t *t, const cpb_lcm_any_t *m, uint8_t *buf, int cap)
{
    const char *n = t->name;
    if (!strcmp(n, "fused_objects"))
        return cp_fused_objects_t_encode(buf, 0, cap, &m->fused_objects);
    if (!strcmp(n, "detections"))
        return cp_detections_t_encode(buf, 0, cap, &m->detections);
    if (!strcmp(n, "ego_cycle"))
        return cp_ego_cycle_t_encode(buf, 0, cap, &m->ego_cycle);
    if (!strcmp(n, "link_stats"))
        return cp_link_stats_t_encode(buf, 0, cap, &m->link_stats);
    if (!strcmp(n, "grant"))
        return cp_grant_t_encode(buf, 0, cap, &m->grant);
    if (!strcmp(n, "vehicle_state"))
        return cp_vehicle_state_t_encode(buf, 0, cap, &m->vehicle_state);
    if (!strcmp(n, "camera_frame"))
        return cp_camera_frame_t_encode(buf, 0, cap, &m->camera_frame);
    if (!strcmp(n, "bridge_status"))
        return cp_bridge_status_t_encode(buf, 0, cap, &m->bridge_status);
    return -1;
}
