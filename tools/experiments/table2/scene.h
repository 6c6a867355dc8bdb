/* One episode rendered: every camera's frame (fog, blur, noise, JPEG as
 * cp-world makes it, decoded back to BGR) with its ground truth and camera
 * model at each frame tick, and every vehicle's state at each tick, from the
 * scene simulator library (tools/world) on a scenario built in memory. */
#ifndef T2_SCENE_H
#define T2_SCENE_H

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "episode.h"
#include "simulation.h"

namespace t2 {

constexpr int kFrameTicks = kCycles * kFramesPerCycle;
constexpr int kVehicles = kHelpers + 1;

struct CameraFrame {
    cv::Mat bgr;
    cpw::CameraModel cam;
    std::vector<cpw::GtPedestrian> gt;   /* every pedestrian, scenario order */
    double speed_mps = 0;
};

struct TickFrames {
    int tick = 0;
    std::array<CameraFrame, kVehicles> cam;      /* by vehicle id */
    std::vector<cpw::StateRecord> states;        /* by vehicle id */
    std::vector<std::array<double, 2>> ped_xy;   /* world foot points, scenario order */
};

struct Scene {
    cpw::Scenario sc;
    EpisodeInfo info;
    std::array<TickFrames, kFrameTicks> frames;  /* frame tick f = f * kTicksPerFrame */
};

/* Renders the episode. With a non-empty export_dir the frames go through
 * cp-world's dataset export (tools/world/dataset.h) into
 * export_dir/eNNNNN (unless that dataset is already there) and are read
 * back from it, so a rerun of the same episodes reads instead of renders.
 * Returns 0, or a negative cp_err_t when a frame did not come out (no
 * camera, bad JPEG, unreadable dataset; err says which). */
int render_scene(Scene &scene, const cpw::SpriteSet &sprites, const std::string &export_dir, std::string &err);

/* Along-road distance of a world point ahead of the ego camera at frame f
 * (the road is straight along +x) and its lateral offset from the centre. */
double ahead_of_ego(const Scene &s, int f, double x);

/* The region of interest (README): the pedestrian's foot point on the road
 * or its shoulders and 0..kRoiAheadM ahead of the ego camera at frame f,
 * whether any camera sees it or not. */
bool in_roi(const Scene &s, int f, int ped);

} // namespace t2

#endif
