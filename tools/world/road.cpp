/* Road centreline (straight or curved roads). The curve is a
 * circular arc between two straights, so both directions (s -> x,y and
 * x,y -> s) are closed-form and cheap enough to run per pixel. */
#include "road.h"

#include <cmath>

namespace cpw {

Road::Road(const RoadSpec &spec) : spec_(spec), curved_(spec.kind == RoadKind::Curved)
{
    s0_ = curved_ ? spec.curve_start_m : 1e300;
    double ang = spec.curve_angle_deg * M_PI / 180.0;
    s1_ = curved_ ? s0_ + spec.curve_radius_m * ang : 1e300;
    const double R = spec.curve_radius_m, d = spec.curve_dir;
    cx_ = s0_;
    cy_ = d * R;           /* centre to the left (+y) for a left turn */
    h1_ = d * ang;
    x1_ = cx_ + d * R * std::sin(h1_);
    y1_ = cy_ - d * R * std::cos(h1_);
    if (!curved_) {
        cx_ = cy_ = h1_ = x1_ = y1_ = 0;
    }
}

Pose2 Road::centre(double s) const
{
    if (!curved_ || s <= s0_)
        return {s, 0.0, 0.0};
    const double R = spec_.curve_radius_m, d = spec_.curve_dir;
    if (s <= s1_) {
        double h = d * (s - s0_) / R;
        return {cx_ + d * R * std::sin(h), cy_ - d * R * std::cos(h), h};
    }
    double u = s - s1_;
    return {x1_ + u * std::cos(h1_), y1_ + u * std::sin(h1_), h1_};
}

Pose2 Road::at(double s, double offset) const
{
    Pose2 c = centre(s);
    return {c.x - offset * std::sin(c.heading), c.y + offset * std::cos(c.heading), c.heading};
}

RoadCoord Road::to_road(double x, double y) const
{
    if (!curved_)
        return {x, y};
    /* Candidates: first straight, arc, last straight; each valid only over
     * its own span. Keep the one with the smallest |offset|. */
    double best_d = 1e300;
    RoadCoord best{x, y};
    if (x <= s0_) {
        best_d = std::fabs(y);
        best = {x, y};
    }
    const double R = spec_.curve_radius_m, d = spec_.curve_dir;
    const double umax = s1_ - s0_;
    {
        double wx = x - cx_, wy = y - cy_;
        double h = std::atan2(wy, wx) + d * M_PI / 2; /* angle of (p - C) is h - d*90 deg */
        double u = d * h * R;                          /* arc length from the curve start */
        const double turn = 2 * M_PI * R;
        while (u < -0.5 * (turn - umax))
            u += turn;
        while (u > umax + 0.5 * (turn - umax))
            u -= turn;
        if (u >= 0 && u <= umax) {
            double off = d * (R - std::hypot(wx, wy));
            if (std::fabs(off) < best_d) {
                best_d = std::fabs(off);
                best = {s0_ + u, off};
            }
        }
    }
    double ux = x - x1_, uy = y - y1_;
    double along = ux * std::cos(h1_) + uy * std::sin(h1_);
    if (along >= 0) {
        double off = -ux * std::sin(h1_) + uy * std::cos(h1_);
        if (std::fabs(off) < best_d)
            best = {s1_ + along, off};
    }
    return best;
}

double Road::lane_offset(int lane) const
{
    return -half_width() + spec_.lane_width_m * (lane + 0.5);
}

} // namespace cpw
