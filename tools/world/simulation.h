/* One scenario run: the World stepped at rate_hz, and every camera-enabled
 * vehicle's frame rendered (in parallel over cameras) and JPEG-encoded at
 * camera_hz. With camera_phase "staggered" (the default) camera i of n starts
 * i * (rate_hz / camera_hz) / n ticks late, so a 2 Hz camera set on a 10 Hz
 * world renders a few cameras per tick instead of all in one burst; with
 * "synchronized" every camera fires on the same ticks. Live, export and the
 * benchmark all drive this. */
#ifndef CPW_SIMULATION_H
#define CPW_SIMULATION_H

#include "kinematics.h"
#include "render.h"
#include "sprites.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace cpw {

/* One vehicle's kinematic state at a tick (VEH_STATE_<id>, poses.csv). */
struct StateRecord {
    long tick = 0;
    double sim_time_s = 0;
    int vehicle_id = 0;
    int role = 0;              /* vehicle_state_t ROLE_* */
    double x = 0, y = 0, heading_rad = 0, speed_mps = 0;
    int lane = 0;
    double length_m = 0, width_m = 0;
};

/* One camera frame with its truth (CAM_<id> + GT_<id>, one dataset image). */
struct FrameRecord {
    int vehicle_id = 0;
    int64_t frame_id = 0;
    long tick = 0;
    double sim_time_s = 0;
    double speed_mps = 0;
    double visibility_m = 0;
    CameraModel cam;
    std::vector<GtPedestrian> gt;
    std::vector<unsigned char> jpeg;
};

class Simulation {
public:
    Simulation(const Scenario &sc, const SpriteSet &sprites, uint64_t seed);
    /* True when camera ci (index into cameras()) fires at the current tick. */
    bool camera_due(size_t ci) const;
    /* True when any camera fires at the current tick. */
    bool camera_due() const;
    /* States of every vehicle at the current tick. */
    void states(std::vector<StateRecord> &out) const;
    /* Renders every camera due at the current tick into frames (one entry
     * per due camera, reused between calls); advances those frame_ids. */
    void render_cameras(std::vector<FrameRecord> &frames);
    /* The same for the cameras whose entry in due is non-zero (one entry
     * per camera, cameras() order): a live schedule of its own. */
    void render_cameras(std::vector<FrameRecord> &frames, const std::vector<char> &due);
    /* Advances one tick (1 / rate_hz). */
    void step();
    const World &world() const { return world_; }
    const std::vector<size_t> &cameras() const { return cams_; }
    uint64_t seed() const { return seed_; }
    double dt() const { return 1.0 / sc_.rate_hz; }

private:
    const Scenario &sc_;
    World world_;
    uint64_t seed_;
    std::vector<size_t> cams_;                    /* vehicle indices with a camera */
    std::vector<std::unique_ptr<Renderer>> renderers_;
    std::vector<RenderOutput> outs_;
    std::vector<int64_t> next_frame_;
    std::vector<long> phase_;                     /* tick offset per camera */
    std::vector<size_t> due_;
    std::vector<char> mask_;                      /* the scenario schedule's due cameras */
};

/* Deterministic per-frame noise seed from the run seed, camera and frame. */
uint64_t frame_seed(uint64_t seed, int vehicle_id, int64_t frame_id);

} // namespace cpw

#endif
