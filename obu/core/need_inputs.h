/* What the ego keeps between cycles for the need objective
 * (docs/selection.md section 11): the pedestrians its fusion reported
 * (FUSED_<ego>) as sightings, and each helper's measured frame delivery
 * (reassembly's share of a frame's rows that arrived). Both are fixed
 * tables filled on arrival and read when the instance is built; nothing is
 * allocated. Input from the bus is judged here: a message for another ego,
 * an object that is not finite, a confidence outside [0, 1], a capture time
 * in the future or a position far off the road is counted and left out. */
#ifndef OBU_NEED_INPUTS_H
#define OBU_NEED_INPUTS_H

#include <stdint.h>

#include "cp_fused_objects_t.h"
#include "cp_limits.h"
#include "select.h"

#define NEED_SIGHTINGS      SEL_MAX_SIGHTINGS     /* newest fused objects kept */
#define NEED_DELIVERY_HELPERS (2 * CP_MAX_HELPERS)/* helpers with measured frames */
#define NEED_DELIVERY_FRAMES 16                   /* newest frames kept per helper */
#define NEED_MAX_OFFSET_M   10000.0               /* a fused object farther from the ego is implausible */
#define NEED_FUTURE_SLACK_US 500000               /* capture times up to this ahead of the ego's clock pass */

_Static_assert(NEED_SIGHTINGS == CP_MAX_FUSED, "one FUSED message fills the sightings table");
_Static_assert(CP_FUSED_OBJECTS_T_MAX_OBJECTS == CP_MAX_FUSED, "fused_objects_t array = CP_MAX_FUSED");

typedef struct {
    double world_x, world_y;  /* m, world frame */
    int64_t capture_utime;    /* capture time of the frames it came from (wall us) */
    double weight;            /* fused confidence */
} need_sighting_t;

typedef struct {
    int32_t helper_id;        /* -1 free */
    int64_t last_ns;          /* newest frame's close (monotonic) */
    int n;                    /* frames in the ring, <= NEED_DELIVERY_FRAMES */
    int next;                 /* ring write index */
    int64_t closed_ns[NEED_DELIVERY_FRAMES];
    double delivered[NEED_DELIVERY_FRAMES];
} need_delivery_t;

typedef struct {
    need_sighting_t sight[NEED_SIGHTINGS];   /* ring, newest at sight_next - 1 */
    int n_sight, sight_next;
    need_delivery_t helpers[NEED_DELIVERY_HELPERS];
    /* counters */
    int64_t fused_msgs, fused_other_ego, fused_future, objects_bad;
    int64_t frames_measured, delivery_evicted;
} need_inputs_t;

void need_inputs_init(need_inputs_t *ni);

/* One FUSED_<ego> message (decoded and bounded by the caller: 0 <= n <=
 * CP_MAX_FUSED). self_x, self_y: the ego's world position for the
 * plausibility of the objects; now_wall_us the ego's wall clock. */
void need_inputs_fused(need_inputs_t *ni, const cp_fused_objects_t *m, int32_t ego_id, double self_x,
                       double self_y, int64_t now_wall_us);

/* One helper frame closed by reassembly: delivered = 1 - missing fraction. */
void need_inputs_frame(need_inputs_t *ni, int32_t helper_id, double delivered, int64_t now_ns);

/* The helper's frames closed within window_ns before now: their mean
 * delivered share (0 when none) and their number. */
void need_inputs_delivery(const need_inputs_t *ni, int32_t helper_id, int64_t now_ns, int64_t window_ns,
                          double *mean, int32_t *count);

/* Fills need->sightings with the kept objects captured at most max_age_us
 * before now, newest first, in the ego's frame (position x, y, heading
 * heading_rad in the world; +x ahead, +y left), aged by their capture time. */
void need_inputs_sightings(const need_inputs_t *ni, sel_need_t *need, double self_x, double self_y,
                           double heading_rad, int64_t now_wall_us, int64_t max_age_us);

#endif
