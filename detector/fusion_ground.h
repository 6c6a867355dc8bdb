/* Real late fusion, no ground truth needed: every person
 * box's foot point (bottom centre) is cast onto the ground plane with its
 * camera's intrinsics and pose (camera.h); points from different vehicles are
 * associated by gating (distance < gate_m) and a greedy nearest-pair
 * assignment (each cluster takes at most one point per vehicle), merged with
 * confidence weights (score / sigma^2, sigma growing with range since a foot
 * pixel error grows with distance), and reported in the ego frame (x ahead
 * along the ego camera's heading, y left, origin under the ego camera) with
 * their boxes re-projected into the ego image as a ped_height_m x ped_width_m
 * upright rectangle. Fixed capacities, no allocation. */
#ifndef CP_DETECT_FUSION_GROUND_H
#define CP_DETECT_FUSION_GROUND_H

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "box.h"
#include "camera.h"
#include "cp_limits.h"

namespace cpd {

struct FusionParams {
    double gate_m = 1.5;          /* association gate on the ground (m) */
    double max_range_m = 120.0;   /* foot points farther than this are dropped (m) */
    double ped_height_m = 1.7;    /* for re-projection (m) */
    double ped_width_m = 0.5;     /* for re-projection (m) */
    double sigma0_m = 0.2;        /* foot-point sigma at range 0 (m) */
    double sigma_per_m = 0.03;    /* added sigma per metre of range (m/m) */
};

/* One vehicle's detections of one frame. With vel set (one world-frame
 * velocity per detection, m/s) each foot point is moved dt_s seconds at its
 * velocity before association: motion compensation from the frame's capture
 * to the output time. With ground set the points are given (a received
 * object list, docs/object_lists.md): ground[i] is detection i's world point
 * and sigma[i] its sigma (null: sigma0_m), used instead of casting the box's
 * foot point; such an input needs no camera unless it is the ego's (in[0]). */
struct FusionInput {
    int source_id = 0;
    const Camera *camera = nullptr;
    const Detections *dets = nullptr;
    std::int64_t capture_utime = 0;            /* of the frame (us) */
    double dt_s = 0;                           /* output time - capture time (s) */
    const Eigen::Vector2d *vel = nullptr;      /* dets->n entries, or null: static */
    const Eigen::Vector2d *ground = nullptr;   /* dets->n world points (m), or null: cast from the boxes */
    const double *sigma = nullptr;             /* dets->n sigmas of the given points (m), or null */
};

struct FusedObject {
    Eigen::Vector2d world = Eigen::Vector2d::Zero();   /* ground point, world frame (m) */
    Eigen::Vector2d ego = Eigen::Vector2d::Zero();     /* x ahead, y left of the ego (m) */
    float confidence = 0;                              /* 1 - prod(1 - score) */
    int n_sources = 0;
    std::array<int, CP_MAX_SOURCES> source_ids{};
    bool in_ego_image = false;
    Box box;                                           /* ego image, clipped (px) */
    Eigen::Vector2d vel = Eigen::Vector2d::Zero();     /* weighted mean of the merged velocities (m/s) */
    std::int64_t capture_utime = 0;                    /* newest capture among the merged (us) */
    double weight = 0;                                 /* sum of weights (internal) */
};

struct FusedList {
    std::array<FusedObject, CP_MAX_FUSED> v{};
    std::size_t n = 0;
    std::size_t overflow = 0;      /* objects that did not fit */
    std::size_t no_ground = 0;     /* boxes whose foot ray misses the ground or range */
};

/* The foot point (bottom centre) of box b on the ground, world frame; false
 * when its ray misses the ground or lands beyond p.max_range_m. range gets
 * its distance from the camera. */
bool foot_point(const Camera &cam, const Box &b, const FusionParams &p, Eigen::Vector2d &xy, double &range);

/* Fuses in[0..n) (in[0] is the ego). Returns 0, or CP_ERR_ARG when the ego
 * input or its camera is missing, a camera given is invalid (camera_valid),
 * or an input k > 0 has neither a camera nor given ground points. A given
 * point that is not finite is counted in no_ground. */
int fuse_ground(const FusionInput *in, int n, const FusionParams &p, FusedList &out);

} // namespace cpd

#endif
