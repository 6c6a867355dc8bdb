/* Lane following with a constant-headway gap rule (a vehicle never closes
 * below kMinGapM + kHeadwayS * v behind the one ahead, so a queue forms
 * behind a stopped obstruction) and ping-pong pedestrian walks. */
#include "kinematics.h"

#include <algorithm>
#include <cmath>

namespace cpw {

World::World(const Scenario &sc) : sc_(sc), road_(sc.road)
{
    for (const auto &v : sc.vehicles) {
        VehicleState st{&v, v.s_m, road_.lane_offset(v.lane), v.speed_mps, {}};
        st.pose = road_.at(st.s, st.offset);
        veh_.push_back(st);
    }
    for (const auto &p : sc.pedestrians) {
        PedestrianState st{&p, 0, 1, 0, 0, 0};
        for (size_t i = 1; i < p.path.size(); ++i)
            st.path_len += std::hypot(p.path[i][0] - p.path[i - 1][0], p.path[i][1] - p.path[i - 1][1]);
        place_pedestrian(st);
        ped_.push_back(st);
    }
}

void World::place_pedestrian(PedestrianState &p) const
{
    const auto &path = p.spec->path;
    double left = p.along;
    double s = path[0][0], o = path[0][1];
    for (size_t i = 1; i < path.size(); ++i) {
        double seg = std::hypot(path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1]);
        if (left <= seg || i + 1 == path.size()) {
            double f = seg > 0 ? std::min(1.0, left / seg) : 0;
            s = path[i - 1][0] + f * (path[i][0] - path[i - 1][0]);
            o = path[i - 1][1] + f * (path[i][1] - path[i - 1][1]);
            break;
        }
        left -= seg;
    }
    Pose2 w = road_.at(s, o);
    p.x = w.x;
    p.y = w.y;
}

void World::step(double dt)
{
    std::vector<double> v_new(veh_.size());
    for (size_t i = 0; i < veh_.size(); ++i) {
        const VehicleState &a = veh_[i];
        double v = a.spec->speed_mps;
        for (size_t j = 0; j < veh_.size(); ++j) {
            const VehicleState &b = veh_[j];
            if (j == i || b.spec->lane != a.spec->lane || b.s <= a.s)
                continue;
            double gap = b.s - a.s - (a.spec->length_m + b.spec->length_m) / 2;
            v = std::min(v, std::max(0.0, (gap - kMinGapM) / kHeadwayS));
        }
        v_new[i] = v;
    }
    for (size_t i = 0; i < veh_.size(); ++i) {
        veh_[i].speed = v_new[i];
        veh_[i].s += v_new[i] * dt;
        veh_[i].pose = road_.at(veh_[i].s, veh_[i].offset);
    }
    for (auto &p : ped_) {
        if (p.path_len > 0 && p.spec->speed_mps > 0) {
            p.along += p.dir * p.spec->speed_mps * dt;
            if (p.along > p.path_len) {
                p.along = 2 * p.path_len - p.along;
                p.dir = -1;
            }
            if (p.along < 0) {
                p.along = -p.along;
                p.dir = 1;
            }
            p.along = std::clamp(p.along, 0.0, p.path_len);
        }
        place_pedestrian(p);
    }
    t_ += dt;
    ++tick_;
}

} // namespace cpw
