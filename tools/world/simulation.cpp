/* Scenario run loop pieces shared by live mode, export and the benchmark.
 * Camera frames fall on the ticks where floor(tick * camera_hz / rate_hz)
 * increases, so a 2 Hz camera on a 10 Hz world fires every 5th tick. */
#include "simulation.h"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

namespace cpw {

uint64_t frame_seed(uint64_t seed, int vehicle_id, int64_t frame_id)
{
    uint64_t z = seed ^ ((uint64_t)(uint32_t)vehicle_id << 40) ^ (uint64_t)frame_id;
    z += 0x9e3779b97f4a7c15ULL; /* splitmix64 finaliser */
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

Simulation::Simulation(const Scenario &sc, const SpriteSet &sprites, uint64_t seed)
    : sc_(sc), world_(sc), seed_(seed)
{
    auto tex = make_ground_textures();
    for (size_t i = 0; i < world_.vehicles().size(); ++i)
        if (world_.vehicles()[i].spec->has_camera) {
            cams_.push_back(i);
            renderers_.push_back(std::make_unique<Renderer>(sc, sprites, tex));
        }
    outs_.resize(cams_.size());
    next_frame_.assign(cams_.size(), 0);
    const double ticks_per_frame = sc_.rate_hz / sc_.camera_hz;
    for (size_t i = 0; i < cams_.size(); ++i)
        phase_.push_back(sc_.camera_staggered
                             ? (long)std::floor((double)i * ticks_per_frame / (double)cams_.size() + 1e-9)
                             : 0);
}

bool Simulation::camera_due(size_t ci) const
{
    long k = world_.tick() - phase_[ci];
    if (k < 0)
        return false;
    if (k == 0)
        return true;
    double r = sc_.camera_hz / sc_.rate_hz;
    return std::floor((double)k * r + 1e-9) > std::floor((double)(k - 1) * r + 1e-9);
}

bool Simulation::camera_due() const
{
    for (size_t i = 0; i < cams_.size(); ++i)
        if (camera_due(i))
            return true;
    return false;
}

void Simulation::states(std::vector<StateRecord> &out) const
{
    out.resize(world_.vehicles().size());
    for (size_t i = 0; i < out.size(); ++i) {
        const VehicleState &v = world_.vehicles()[i];
        StateRecord &s = out[i];
        s.tick = world_.tick();
        s.sim_time_s = world_.time();
        s.vehicle_id = v.spec->id;
        s.role = (int)v.spec->role;
        s.x = v.pose.x;
        s.y = v.pose.y;
        s.heading_rad = v.pose.heading;
        s.speed_mps = v.speed;
        s.lane = v.spec->lane;
        s.length_m = v.spec->length_m;
        s.width_m = v.spec->width_m;
    }
}

void Simulation::render_cameras(std::vector<FrameRecord> &frames)
{
    mask_.assign(cams_.size(), 0);
    for (size_t i = 0; i < cams_.size(); ++i)
        mask_[i] = camera_due(i) ? 1 : 0;
    render_cameras(frames, mask_);
}

void Simulation::render_cameras(std::vector<FrameRecord> &frames, const std::vector<char> &due)
{
    due_.clear();
    for (size_t i = 0; i < cams_.size() && i < due.size(); ++i)
        if (due[i])
            due_.push_back(i);
    frames.resize(due_.size());
    cv::parallel_for_(cv::Range(0, (int)due_.size()), [&](const cv::Range &r) {
        for (int c = r.start; c < r.end; ++c) {
            const size_t ci = due_[(size_t)c];
            const VehicleState &v = world_.vehicles()[cams_[ci]];
            FrameRecord &f = frames[(size_t)c];
            f.vehicle_id = v.spec->id;
            f.frame_id = next_frame_[ci];
            f.tick = world_.tick();
            f.sim_time_s = world_.time();
            f.speed_mps = v.speed;
            f.visibility_m = sc_.weather.visibility_m;
            renderers_[ci]->render(world_, cams_[ci], frame_seed(seed_, f.vehicle_id, f.frame_id), outs_[ci]);
            f.cam = outs_[ci].cam;
            f.gt = outs_[ci].gt;
            const std::vector<int> params{cv::IMWRITE_JPEG_QUALITY, v.spec->camera.jpeg_quality};
            cv::imencode(".jpg", outs_[ci].bgr, f.jpeg, params);
        }
    });
    for (size_t ci : due_)
        ++next_frame_[ci];
}

void Simulation::step()
{
    world_.step(dt());
}

} // namespace cpw
