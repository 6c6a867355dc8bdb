/* cp-detect's object lists (detect_lists.h). */
#include "detect_lists.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "cp_object_list.h"

namespace cpd {

namespace {

std::int16_t px16(float v)
{
    const double lim = std::numeric_limits<std::int16_t>::max();
    return static_cast<std::int16_t>(std::lround(std::clamp(static_cast<double>(v), -lim, lim)));
}

} // namespace

int build_own_list(const Camera &cam, const Detections &d, const TrackOut *trk, const Eigen::Vector2d *vel,
                   const FusionParams &p, const OwnListHeader &h, cp_object_list_t &out)
{
    std::memset(&out, 0, sizeof out);
    out.utime = h.utime;
    out.seq = h.seq;
    out.src_id = h.src_id;
    out.dst_id = -1;
    out.grant_seq = -1;
    out.frame_id = h.frame_id;
    out.reference_utime = h.capture_utime;
    out.ref_x = cam.position.x();
    out.ref_y = cam.position.y();
    const Eigen::Vector3d fwd = cam.R.col(2);
    out.heading_rad = static_cast<float>(std::atan2(fwd.y(), fwd.x()));
    out.speed_mps = 0;   /* unknown here: the OBU fills it */
    out.sensor_z = static_cast<float>(cam.position.z());
    out.sensor_pitch_rad = static_cast<float>(-std::asin(std::clamp(fwd.z(), -1.0, 1.0)));
    out.hfov_rad = static_cast<float>(2.0 * std::atan(cam.width / 2.0 / cam.fx));
    out.range_m = static_cast<float>(p.max_range_m);
    out.image_w = static_cast<std::int16_t>(std::min(cam.width, 32767));
    out.image_h = static_cast<std::int16_t>(std::min(cam.height, 32767));
    /* The list frame: the heading as sent (a float), so objl_world puts
     * each object back on its ground point. */
    const double hd = static_cast<double>(out.heading_rad), c = std::cos(hd), s = std::sin(hd);
    std::array<std::size_t, kMaxDetections> order{};
    const std::size_t n = std::min(d.n, kMaxDetections);
    for (std::size_t i = 0; i < n; ++i)
        order[i] = i;
    /* Highest score first, so a cut at the capacity keeps the surest. */
    std::stable_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n),
                     [&](std::size_t a, std::size_t b) { return d[a].score > d[b].score; });
    for (std::size_t k = 0; k < n && out.n < CP_MAX_LIST_OBJECTS; ++k) {
        const std::size_t i = order[k];
        const Box &b = d[i];
        Eigen::Vector2d g;
        double range;
        if (b.cls != 0 || !foot_point(cam, b, p, g, range))
            continue;
        cp_list_object_t &o = out.objects[out.n++];
        const double dx = g.x() - out.ref_x, dy = g.y() - out.ref_y;
        o.x_m = static_cast<float>(c * dx + s * dy);
        o.y_m = static_cast<float>(-s * dx + c * dy);
        o.sigma_m = static_cast<float>(p.sigma0_m + p.sigma_per_m * range);   /* the fusion's own model */
        o.score = std::clamp(b.score, 0.0f, 1.0f);
        o.class_id = 0;
        o.meas_delta_ms = 0;   /* every object is of the reference frame */
        o.object_id = -1;
        if (trk && trk[i].id >= 0) {
            o.object_id = static_cast<std::int16_t>(std::min(trk[i].id, kMaxTrackId));
            o.age_ms = static_cast<std::int16_t>(std::clamp<std::int64_t>(trk[i].age_us / 1000, 0, 32767));
            if (trk[i].has_velocity && vel) {
                o.has_velocity = 1;
                o.vx_mps = static_cast<float>(c * vel[i].x() + s * vel[i].y());
                o.vy_mps = static_cast<float>(-s * vel[i].x() + c * vel[i].y());
            }
        }
        o.box[0] = px16(b.x);
        o.box[1] = px16(b.y);
        o.box[2] = px16(b.w);
        o.box[3] = px16(b.h);
    }
    return out.n;
}

void list_boxes(const cp_object_list_t &l, Detections &dets)
{
    dets.clear();
    const int n = std::clamp(static_cast<int>(l.n), 0, CP_MAX_LIST_OBJECTS);
    for (int k = 0; k < n; ++k) {
        const cp_list_object_t &o = l.objects[k];
        Box b;
        b.x = o.box[0];
        b.y = o.box[1];
        b.w = o.box[2];
        b.h = o.box[3];
        b.score = o.score;
        b.cls = o.class_id;
        (void)dets.push(b);
    }
}

int list_points(const cp_object_list_t &l, bool to_reference, Detections &dets, Eigen::Vector2d *ground,
                double *sigma, Eigen::Vector2d *vel)
{
    list_boxes(l, dets);
    const int n = static_cast<int>(dets.n);
    const double hd = static_cast<double>(l.heading_rad), c = std::cos(hd), s = std::sin(hd);
    for (int k = 0; k < n; ++k) {
        const cp_list_object_t &o = l.objects[k];
        const std::size_t i = static_cast<std::size_t>(k);
        double wx, wy;
        objl_world(&l, k, &wx, &wy);
        vel[i] = o.has_velocity ? Eigen::Vector2d(c * o.vx_mps - s * o.vy_mps, s * o.vx_mps + c * o.vy_mps)
                                : Eigen::Vector2d::Zero();
        ground[i] = Eigen::Vector2d(wx, wy);
        if (to_reference)   /* measured meas_delta_ms (<= 0) before the reference time */
            ground[i] -= vel[i] * (o.meas_delta_ms * 1e-3);
        sigma[i] = o.sigma_m;
    }
    return static_cast<int>(dets.n);
}

} // namespace cpd
