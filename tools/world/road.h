/* Road geometry: a centreline parametrised by arc length s (straight, or a
 * straight - arc - straight curve), with signed lateral offset (left > 0).
 * World frame: x along the first straight, y left, z up, ground z = 0. */
#ifndef CPW_ROAD_H
#define CPW_ROAD_H

#include "scenario.h"

namespace cpw {

struct Pose2 {
    double x, y, heading; /* heading: 0 = +x, counter-clockwise (rad) */
};

struct RoadCoord {
    double s, offset;
};

class Road {
public:
    explicit Road(const RoadSpec &spec);
    /* Centreline pose at arc length s (extends straight past both ends). */
    Pose2 centre(double s) const;
    /* Point at (s, offset), heading of the centreline there. */
    Pose2 at(double s, double offset) const;
    /* Nearest centreline coordinate of a ground point. */
    RoadCoord to_road(double x, double y) const;
    /* Lane centre offset (lane 0 = rightmost). */
    double lane_offset(int lane) const;
    double half_width() const { return spec_.lanes * spec_.lane_width_m / 2; }
    const RoadSpec &spec() const { return spec_; }

private:
    RoadSpec spec_;
    bool curved_;
    double s0_, s1_;        /* arc from s0_ to s1_ */
    double cx_, cy_;        /* arc centre */
    double h1_, x1_, y1_;   /* heading and start of the final straight */
};

} // namespace cpw

#endif
