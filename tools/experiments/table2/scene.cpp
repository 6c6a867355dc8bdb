/* Episode rendering through cpw::Simulation (scene.h). */
#include "scene.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>

#include "c_deps.h"
#include "dataset.h"

namespace t2 {

namespace {

/* One frame tick from the simulator's (or the dataset's) records. */
int fill_tick(TickFrames &tf, long tick, const std::vector<cpw::StateRecord> &states,
              const std::vector<cpw::FrameRecord> &recs, const std::vector<std::vector<unsigned char>> &jpegs)
{
    tf.tick = static_cast<int>(tick);
    tf.states.assign(kVehicles, cpw::StateRecord());
    for (const cpw::StateRecord &st : states) {
        if (st.vehicle_id < 0 || st.vehicle_id >= kVehicles)
            return CP_ERR_STATE;
        tf.states[static_cast<std::size_t>(st.vehicle_id)] = st;
    }
    if (recs.size() != kVehicles || jpegs.size() != recs.size())
        return CP_ERR_STATE;
    for (std::size_t k = 0; k < recs.size(); ++k) {
        const cpw::FrameRecord &r = recs[k];
        if (r.vehicle_id < 0 || r.vehicle_id >= kVehicles)
            return CP_ERR_STATE;
        CameraFrame &c = tf.cam[static_cast<std::size_t>(r.vehicle_id)];
        c.bgr = cv::imdecode(jpegs[k], cv::IMREAD_COLOR);
        if (c.bgr.empty())
            return CP_ERR_DECODE;
        c.cam = r.cam;
        c.gt = r.gt;
        c.speed_mps = r.speed_mps;
    }
    /* Foot points of every pedestrian, scenario order, from the ego's truth
     * (it lists every pedestrian of the scene, in view or not). */
    const std::vector<cpw::GtPedestrian> &gt = tf.cam[kEgoId].gt;
    tf.ped_xy.assign(gt.size(), {0.0, 0.0});
    for (std::size_t i = 0; i < gt.size(); ++i)
        tf.ped_xy[i] = {gt[i].world[0], gt[i].world[1]};
    return 0;
}

int from_dataset(Scene &scene, const std::string &dir, std::string &err)
{
    try {
        const cpw::Dataset ds = cpw::load_dataset(dir);
        int f = 0;
        for (long t = 0; t < ds.ticks && f < kFrameTicks; ++t) {
            if (ds.frames[static_cast<std::size_t>(t)].empty())
                continue;
            std::vector<std::vector<unsigned char>> jpegs;
            for (const std::string &file : ds.frame_files[static_cast<std::size_t>(t)])
                jpegs.push_back(cpw::read_file_bytes(file, CP_MAX_JPEG_BYTES));
            const int rc = fill_tick(scene.frames[static_cast<std::size_t>(f++)], t, ds.states[static_cast<std::size_t>(t)],
                                     ds.frames[static_cast<std::size_t>(t)], jpegs);
            if (rc < 0) {
                err = dir + ": frame tick " + std::to_string(t) + " incomplete";
                return rc;
            }
        }
        if (f != kFrameTicks) {
            err = dir + ": " + std::to_string(f) + " frame ticks, expected " + std::to_string(kFrameTicks);
            return CP_ERR_DECODE;
        }
    } catch (const std::exception &e) {
        err = e.what();
        return CP_ERR_IO;
    }
    return 0;
}

} // namespace

int render_scene(Scene &scene, const cpw::SpriteSet &sprites, const std::string &export_dir, std::string &err)
{
    cpw::Simulation sim(scene.sc, sprites, scene.sc.seed);
    if (!export_dir.empty()) {
        char name[32];
        (void)std::snprintf(name, sizeof name, "/e%05d", scene.info.index);
        const std::string dir = export_dir + name;
        struct stat st;
        if (::stat((dir + "/dataset.json").c_str(), &st) != 0) {
            const std::string tmp = dir + ".tmp";
            try {
                std::filesystem::remove_all(tmp);
                (void)cpw::run_export(sim, scene.sc, tmp, kFrameTicks);
                std::filesystem::remove_all(dir);
                std::filesystem::rename(tmp, dir);
            } catch (const std::exception &e) {
                err = "export of " + dir + ": " + e.what();
                return CP_ERR_IO;
            }
        }
        return from_dataset(scene, dir, err);
    }
    std::vector<cpw::FrameRecord> recs;
    std::vector<cpw::StateRecord> states;
    const long ticks = static_cast<long>(kFrameTicks) * kTicksPerFrame;
    int f = 0;
    for (long t = 0; t < ticks; ++t) {
        if (t % kTicksPerFrame == 0) {
            sim.states(states);
            sim.render_cameras(recs);
            std::vector<std::vector<unsigned char>> jpegs;
            for (const cpw::FrameRecord &r : recs)
                jpegs.push_back(r.jpeg);
            const int rc = fill_tick(scene.frames[static_cast<std::size_t>(f++)], t, states, recs, jpegs);
            if (rc < 0) {
                err = "episode " + std::to_string(scene.info.index) + ": frame tick " + std::to_string(t) + " incomplete";
                return rc;
            }
        }
        sim.step();
    }
    return 0;
}

double ahead_of_ego(const Scene &s, int f, double x)
{
    return x - s.frames[static_cast<std::size_t>(f)].cam[kEgoId].cam.position.x();
}

bool in_roi(const Scene &s, int f, int ped)
{
    const auto &p = s.frames[static_cast<std::size_t>(f)].ped_xy[static_cast<std::size_t>(ped)];
    const double a = ahead_of_ego(s, f, p[0]);
    return a >= 0.0 && a <= kRoiAheadM && std::fabs(p[1]) <= kHalfCorridorM;
}

} // namespace t2
