/* Episode rendering through cpw::Simulation (scene.h). */
#include "scene.h"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "c_deps.h"

namespace t2 {

int render_scene(Scene &scene, const cpw::SpriteSet &sprites)
{
    cpw::Simulation sim(scene.sc, sprites, scene.sc.seed);
    std::vector<cpw::FrameRecord> recs;
    const long ticks = static_cast<long>(kFrameTicks) * kTicksPerFrame;
    int f = 0;
    for (long t = 0; t < ticks; ++t) {
        if (t % kTicksPerFrame == 0) {
            TickFrames &tf = scene.frames[static_cast<std::size_t>(f)];
            tf.tick = static_cast<int>(t);
            sim.states(tf.states);
            tf.ped_xy.clear();
            for (const cpw::PedestrianState &p : sim.world().pedestrians())
                tf.ped_xy.push_back({p.x, p.y});
            sim.render_cameras(recs);
            if (recs.size() != kVehicles)
                return CP_ERR_STATE;
            for (const cpw::FrameRecord &r : recs) {
                if (r.vehicle_id < 0 || r.vehicle_id >= kVehicles)
                    return CP_ERR_STATE;
                CameraFrame &c = tf.cam[static_cast<std::size_t>(r.vehicle_id)];
                c.bgr = cv::imdecode(r.jpeg, cv::IMREAD_COLOR);
                if (c.bgr.empty())
                    return CP_ERR_DECODE;
                c.cam = r.cam;
                c.gt = r.gt;
                c.speed_mps = r.speed_mps;
            }
            ++f;
        }
        sim.step();
    }
    return 0;
}

double ahead_of_ego(const Scene &s, int f, double x)
{
    return x - s.frames[static_cast<std::size_t>(f)].cam[kEgoId].cam.centre.x();
}

bool in_roi(const Scene &s, int f, int ped)
{
    const auto &p = s.frames[static_cast<std::size_t>(f)].ped_xy[static_cast<std::size_t>(ped)];
    const double a = ahead_of_ego(s, f, p[0]);
    return a >= 0.0 && a <= kRoiAheadM && std::fabs(p[1]) <= kHalfCorridorM;
}

} // namespace t2
