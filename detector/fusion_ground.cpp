/* Ground-plane late fusion (description in fusion_ground.h). */
#include "fusion_ground.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "cp_err.h"
#include "letterbox.h"

namespace cpd {

namespace {

struct Pair {
    float d;
    std::uint16_t point, cluster;
};

constexpr std::size_t kMaxPairs = kMaxDetections * CP_MAX_FUSED;

struct Point {
    Eigen::Vector2d xy;
    double w;
    float score;
    Eigen::Vector2d vel;
    std::int64_t capture_utime;
};

void add_to(FusedObject &o, const Point &pt, int source_id)
{
    const double wsum = o.weight + pt.w;
    o.world = (o.world * o.weight + pt.xy * pt.w) / wsum;
    o.vel = (o.vel * o.weight + pt.vel * pt.w) / wsum;
    o.capture_utime = std::max(o.capture_utime, pt.capture_utime);
    o.weight = wsum;
    o.confidence = 1.0f - (1.0f - o.confidence) * (1.0f - pt.score);
    if (o.n_sources < CP_MAX_SOURCES)
        o.source_ids[static_cast<std::size_t>(o.n_sources++)] = source_id;
}

bool has_source(const FusedObject &o, int source_id)
{
    for (int i = 0; i < o.n_sources; ++i)
        if (o.source_ids[static_cast<std::size_t>(i)] == source_id)
            return true;
    return false;
}

void reproject(const Camera &ego, const FusionParams &p, FusedObject &o)
{
    const Eigen::Vector3d foot(o.world.x(), o.world.y(), 0.0);
    const Eigen::Vector3d head(o.world.x(), o.world.y(), p.ped_height_m);
    double uf, vf, uh, vh;
    o.in_ego_image = false;
    o.box = Box();
    if (!world_to_pixel(ego, foot, uf, vf) || !world_to_pixel(ego, head, uh, vh))
        return;
    const double h = vf - vh;
    if (!(h > 0))
        return;
    const double w = h * p.ped_width_m / p.ped_height_m;
    Box b;
    b.x = static_cast<float>(uf - w / 2);
    b.y = static_cast<float>(vh);
    b.w = static_cast<float>(w);
    b.h = static_cast<float>(h);
    b.score = o.confidence;
    const Box c = clip_box(b, static_cast<float>(ego.width), static_cast<float>(ego.height));
    if (c.w > 0 && c.h > 0) {
        o.in_ego_image = true;
        o.box = c;
    }
}

} // namespace

bool foot_point(const Camera &cam, const Box &b, const FusionParams &p, Eigen::Vector2d &xy, double &range)
{
    Eigen::Vector3d g;
    if (!pixel_to_ground(cam, b.x + b.w / 2.0, b.y + b.h, g))
        return false;
    range = (g - cam.position).head<2>().norm();
    if (range > p.max_range_m)
        return false;
    xy = g.head<2>();
    return true;
}

int fuse_ground(const FusionInput *in, int n, const FusionParams &p, FusedList &out)
{
    out.n = 0;
    out.overflow = 0;
    out.no_ground = 0;
    if (!in || n < 1)
        return CP_ERR_ARG;
    for (int s = 0; s < n; ++s) {
        const bool cam_needed = s == 0 || !in[s].ground;
        if (!in[s].dets || (cam_needed && !in[s].camera) || (in[s].camera && !camera_valid(*in[s].camera)))
            return CP_ERR_ARG;
    }

    std::array<Point, kMaxDetections> pts;
    std::array<Pair, kMaxPairs> pairs;
    std::array<bool, kMaxDetections> used;
    std::array<bool, CP_MAX_FUSED> taken;
    for (int s = 0; s < n; ++s) {
        const Detections &d = *in[s].dets;
        std::size_t np = 0;
        for (std::size_t i = 0; i < d.n; ++i) {
            Eigen::Vector2d g;
            double sigma;
            const Box &b = d[i];
            if (in[s].ground) {
                g = in[s].ground[i];
                sigma = in[s].sigma ? in[s].sigma[i] : p.sigma0_m;
                if (!g.allFinite() || !std::isfinite(sigma) || !(sigma > 0)) {
                    ++out.no_ground;
                    continue;
                }
            } else {
                double range;
                if (!foot_point(*in[s].camera, b, p, g, range)) {
                    ++out.no_ground;
                    continue;
                }
                sigma = p.sigma0_m + p.sigma_per_m * range;
            }
            const Eigen::Vector2d v = in[s].vel ? in[s].vel[i] : Eigen::Vector2d::Zero();
            pts[np++] = Point{g + v * in[s].dt_s, std::max(1e-6, static_cast<double>(b.score)) / (sigma * sigma),
                              b.score, v, in[s].capture_utime};
        }
        /* Gated pairs between this vehicle's points and the clusters so far,
         * nearest first; a cluster that already holds this vehicle is not a
         * candidate (one pedestrian is one box per camera). */
        std::size_t npairs = 0;
        for (std::size_t i = 0; i < np; ++i)
            for (std::size_t c = 0; c < out.n; ++c) {
                if (has_source(out.v[c], in[s].source_id))
                    continue;
                const double dist = (pts[i].xy - out.v[c].world).norm();
                if (dist < p.gate_m && npairs < kMaxPairs)
                    pairs[npairs++] = Pair{static_cast<float>(dist), static_cast<std::uint16_t>(i),
                                           static_cast<std::uint16_t>(c)};
            }
        std::sort(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(npairs),
                  [](const Pair &a, const Pair &b) { return a.d < b.d; });
        std::fill(used.begin(), used.end(), false);
        std::fill(taken.begin(), taken.end(), false);
        for (std::size_t k = 0; k < npairs; ++k) {
            const Pair &pr = pairs[k];
            if (used[pr.point] || taken[pr.cluster])
                continue;
            used[pr.point] = true;
            taken[pr.cluster] = true;
            add_to(out.v[pr.cluster], pts[pr.point], in[s].source_id);
        }
        for (std::size_t i = 0; i < np; ++i) {
            if (used[i])
                continue;
            if (out.n >= out.v.size()) {
                ++out.overflow;
                continue;
            }
            FusedObject &o = out.v[out.n++];
            o = FusedObject();
            add_to(o, pts[i], in[s].source_id);
        }
    }

    /* Ego frame: origin under the ego camera, x along its heading. */
    const Camera &ego = *in[0].camera;
    Eigen::Vector3d fwd = ego.R.col(2);
    Eigen::Vector2d f(fwd.x(), fwd.y());
    if (f.norm() < 1e-9)
        f = Eigen::Vector2d(1, 0);
    f.normalize();
    const Eigen::Vector2d left(-f.y(), f.x());
    const Eigen::Vector2d origin = ego.position.head<2>();
    for (std::size_t c = 0; c < out.n; ++c) {
        FusedObject &o = out.v[c];
        const Eigen::Vector2d rel = o.world - origin;
        o.ego = Eigen::Vector2d(rel.dot(f), rel.dot(left));
        reproject(ego, p, o);
    }
    return 0;
}

} // namespace cpd
