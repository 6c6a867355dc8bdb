/* Episode generator (distributions in episode.h and the README). Every draw
 * comes from one cp_rng_t seeded with the episode seed, in a fixed order,
 * so an episode depends only on (run seed, index). */
#include "episode.h"

#include <algorithm>
#include <cmath>

#include "c_deps.h"

namespace t2 {

namespace {

struct Rng {
    cp_rng_t r;
    explicit Rng(uint64_t seed) { cp_rng_seed(&r, seed); }
    double uniform(double lo, double hi) { return lo + (hi - lo) * cp_rng_uniform(&r); }
    int range(int lo, int hi) { return static_cast<int>(cp_rng_range(&r, lo, hi)); }
    bool coin(double p) { return cp_rng_uniform(&r) < p; }
};

double lane_offset(int lane)
{
    return (lane + 0.5) * kLaneWidthM - kLanes * kLaneWidthM / 2;
}

/* A pedestrian standing inside a vehicle body at the start would be drawn
 * inside the car: such a placement is redrawn. */
bool inside_vehicle(const cpw::Scenario &sc, double s, double off)
{
    for (const cpw::VehicleSpec &v : sc.vehicles)
        if (std::fabs(s - v.s_m) < v.length_m / 2 + 0.5 && std::fabs(off - lane_offset(v.lane)) < v.width_m / 2 + 0.5)
            return true;
    return false;
}

double clamp_corridor(double off)
{
    return std::clamp(off, -kHalfCorridorM, kHalfCorridorM);
}

cpw::PedestrianSpec draw_pedestrian(Rng &g, const cpw::Scenario &sc, int id, PedKind kind)
{
    cpw::PedestrianSpec p;
    p.id = id;
    p.height_m = g.uniform(1.5, 1.9);
    p.sprite = g.range(0, 1023);
    for (int attempt = 0;; ++attempt) {
        const double s = kEgoStartS + g.uniform(15.0, 160.0);
        double off = 0;
        p.path.clear();
        switch (kind) {
        case PedKind::Anywhere: {
            off = g.uniform(-kHalfCorridorM, kHalfCorridorM);
            const bool stands = g.coin(0.3);
            const double th = g.uniform(0.0, 2.0 * M_PI);
            const double v = g.uniform(0.5, 1.5);
            p.path.push_back({s, off});
            if (!stands) {
                p.path.push_back({s + 8.0 * std::cos(th), clamp_corridor(off + 8.0 * std::sin(th))});
                p.speed_mps = v;
            }
            break;
        }
        case PedKind::Crossing: {
            off = g.uniform(-kHalfCorridorM, kHalfCorridorM);
            const double end = g.coin(0.5) ? kHalfCorridorM : -kHalfCorridorM;
            p.speed_mps = g.uniform(0.8, 1.6);
            p.path.push_back({s, off});
            p.path.push_back({s, end});
            break;
        }
        case PedKind::Sidewalk: {
            const double side = g.coin(0.5) ? 1.0 : -1.0;
            off = side * g.uniform(5.5, 7.0);
            const double len = (g.coin(0.5) ? 1.0 : -1.0) * g.uniform(10.0, 20.0);
            p.speed_mps = g.uniform(0.5, 1.5);
            p.path.push_back({s, off});
            p.path.push_back({s + len, off});
            break;
        }
        }
        /* A degenerate two-point path (zero length) stands still. */
        if (p.path.size() == 2 && std::hypot(p.path[1][0] - p.path[0][0], p.path[1][1] - p.path[0][1]) < 0.1) {
            p.path.pop_back();
            p.speed_mps = 0;
        }
        if (!inside_vehicle(sc, s, off) || attempt >= 50)
            return p;
    }
}

std::array<double, 3> draw_colour(Rng &g)
{
    return {g.uniform(20, 235), g.uniform(20, 235), g.uniform(20, 235)};
}

} // namespace

uint64_t episode_seed(uint64_t run_seed, int index)
{
    uint64_t z = run_seed * 0x9e3779b97f4a7c15ULL + static_cast<uint64_t>(index) + 0x7f4a7c159e3779b9ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

cpw::Scenario make_episode(uint64_t run_seed, int index, EpisodeInfo &info)
{
    info = EpisodeInfo();
    info.index = index;
    info.seed = episode_seed(run_seed, index);
    Rng g(info.seed);
    cpw::Scenario sc;
    sc.name = "table2_episode_" + std::to_string(index);
    sc.seed = info.seed;
    sc.rate_hz = 10;
    sc.camera_hz = 10.0 / kTicksPerFrame;
    sc.camera_staggered = false;
    sc.duration_s = kCycles * kTicksPerCycle / sc.rate_hz;
    sc.road.kind = cpw::RoadKind::Straight;
    sc.road.length_m = 1000;
    sc.road.lanes = kLanes;
    sc.road.lane_width_m = kLaneWidthM;
    sc.road.shoulder_m = kShoulderM;
    info.visibility_m = g.uniform(20.0, 60.0);
    sc.weather.visibility_m = info.visibility_m;
    info.density_level = g.range(0, kNumDensities - 1);

    cpw::CameraSpec cam;
    cam.hfov_deg = 45;
    cpw::VehicleSpec ego;
    ego.id = kEgoId;
    ego.role = cpw::Role::Ego;
    ego.lane = g.range(0, kLanes - 1);
    ego.s_m = kEgoStartS;
    info.ego_speed_mps = g.uniform(0.0, 12.0);
    ego.speed_mps = info.ego_speed_mps;
    ego.color_rgb = {200, 25, 25};
    ego.has_camera = true;
    ego.camera = cam;
    sc.vehicles.push_back(ego);
    for (int h = 1; h <= kHelpers; ++h) {
        cpw::VehicleSpec v;
        v.id = h;
        v.role = cpw::Role::Helper;
        v.has_camera = true;
        v.camera = cam;
        v.color_rgb = draw_colour(g);
        for (int attempt = 0;; ++attempt) {
            v.lane = g.range(0, kLanes - 1);
            v.s_m = kEgoStartS + g.uniform(8.0, 150.0);
            bool clash = false;
            for (const cpw::VehicleSpec &o : sc.vehicles)
                clash = clash || (o.lane == v.lane && std::fabs(o.s_m - v.s_m) < 7.0);
            if (!clash || attempt >= 200)
                break;
        }
        v.speed_mps = g.uniform(0.0, 14.0);
        sc.vehicles.push_back(v);
    }
    const int n_ped = g.range(6, 12);
    const int n_anywhere = (n_ped + 1) / 2;
    for (int i = 0; i < n_ped; ++i) {
        const PedKind kind = i < n_anywhere ? PedKind::Anywhere : (g.coin(0.5) ? PedKind::Crossing : PedKind::Sidewalk);
        sc.pedestrians.push_back(draw_pedestrian(g, sc, i, kind));
        info.ped_kinds.push_back(kind);
    }
    return sc;
}

} // namespace t2
