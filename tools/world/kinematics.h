/* Kinematics of cp-world: vehicles follow their lanes at
 * their desired speeds and keep a safe gap to the vehicle ahead in the lane;
 * pedestrians walk their paths back and forth. One step per tick. */
#ifndef CPW_KINEMATICS_H
#define CPW_KINEMATICS_H

#include "road.h"
#include "scenario.h"

#include <vector>

namespace cpw {

struct VehicleState {
    const VehicleSpec *spec;
    double s, offset, speed;
    Pose2 pose;
};

struct PedestrianState {
    const PedestrianSpec *spec;
    double along;      /* distance walked along the path polyline */
    int dir;           /* +1 forward, -1 back */
    double path_len;
    double x, y;       /* foot point, ground z = 0 */
};

/* Car following: the speed that keeps gap >= kMinGap + kHeadway * v. */
constexpr double kMinGapM = 2.0;
constexpr double kHeadwayS = 1.0;

class World {
public:
    explicit World(const Scenario &sc); /* sc must outlive the World */
    /* Advances the scene by dt seconds (one tick). */
    void step(double dt);
    double time() const { return t_; }
    long tick() const { return tick_; }
    const Road &road() const { return road_; }
    const Scenario &scenario() const { return sc_; }
    const std::vector<VehicleState> &vehicles() const { return veh_; }
    const std::vector<PedestrianState> &pedestrians() const { return ped_; }

private:
    void place_pedestrian(PedestrianState &p) const;
    const Scenario &sc_;
    Road road_;
    std::vector<VehicleState> veh_;
    std::vector<PedestrianState> ped_;
    double t_ = 0;
    long tick_ = 0;
};

} // namespace cpw

#endif
