/* cp-detect's object lists (docs/object_lists.md, lcmtypes/cp_object_list.h),
 * both ways, free of the node so tests can drive them without a model:
 * a vehicle's own perception of one frame as a list referenced to its
 * camera (OBJECTS_<id>), and a received list (HELPER_OBJECTS_<ego>) as the
 * detections, world points, sigmas and velocities of a fusion input with
 * given points (fusion_ground.h). Fixed capacities, no allocation. */
#ifndef CP_DETECT_LISTS_H
#define CP_DETECT_LISTS_H

#include <cstdint>

#include <Eigen/Core>

#include "box.h"
#include "camera.h"
#include "cp_object_list_t.h"
#include "fusion_ground.h"
#include "ground_track.h"

static_assert(CP_MAX_LIST_OBJECTS <= CP_MAX_DETECTIONS, "a received list must fit a frame's detections");

namespace cpd {

/* The numbers of an own list that are not the perception's. */
struct OwnListHeader {
    std::int64_t utime = 0;           /* wall clock now (us) */
    std::int64_t seq = 0;             /* the publisher's list number */
    int src_id = 0;                   /* the vehicle */
    std::int64_t frame_id = 0;        /* the frame detected */
    std::int64_t capture_utime = 0;   /* its capture: the reference time (us) */
};

/* The own perception of one frame as a list referenced to the camera: its
 * position, the heading of its forward axis, height, pitch and opening
 * angle; range p.max_range_m; speed 0 (unknown here). Objects: the person
 * boxes (cls 0) whose foot point lands on the ground within range, highest
 * score first, at most CP_MAX_LIST_OBJECTS, with p's sigma model; trk and
 * vel (one per box, from GroundTracks::update; null: untracked) give the
 * object id (-1 when untracked), age and, once the track has min_hits, the
 * velocity. dst_id and grant_seq are -1 (the local bus). Returns out.n. */
int build_own_list(const Camera &cam, const Detections &d, const TrackOut *trk, const Eigen::Vector2d *vel,
                   const FusionParams &p, const OwnListHeader &h, cp_object_list_t &out);

/* A received list (objl_check passed) as a fusion input: dets gets its boxes
 * as sent (score, class), ground[k] and sigma[k] object k's world point and
 * sigma, vel[k] its world velocity (zero without one). With to_reference
 * each point is moved from its measurement time to the list's reference
 * time at its velocity (motion compensation; meas_delta_ms). Returns the
 * objects, dets.n. */
/* A received list's boxes as sent (the helper's image, its scores and
 * classes), the first min(n, CP_MAX_LIST_OBJECTS) objects. */
void list_boxes(const cp_object_list_t &l, Detections &dets);
int list_points(const cp_object_list_t &l, bool to_reference, Detections &dets, Eigen::Vector2d *ground,
                double *sigma, Eigen::Vector2d *vel);

} // namespace cpd

#endif
