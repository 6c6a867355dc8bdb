/* Object lists in the experiment (object_share.h). */
#include "object_share.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <Eigen/Core>

#include "detect_lists.h"
#include "fusion_ground.h"
#include "vehicle_camera.h"

namespace t2 {

namespace {

/* Vehicle frame of a state: x ahead along the heading, y to its left. */
void to_vehicle(const cpw::StateRecord &s, double wx, double wy, double &x, double &y)
{
    const double c = std::cos(s.heading_rad), sn = std::sin(s.heading_rad), dx = wx - s.x, dy = wy - s.y;
    x = c * dx + sn * dy;
    y = -sn * dx + c * dy;
}

} // namespace

void build_list(const Scene &sc, int f, int vehicle, const cpd::Detections &dets, cp_object_list_t &out)
{
    const TickFrames &tf = sc.frames[static_cast<std::size_t>(f)];
    const cpw::StateRecord &st = tf.states[static_cast<std::size_t>(vehicle)];
    const cpd::Camera &cam = tf.cam[static_cast<std::size_t>(vehicle)].cam;
    std::memset(&out, 0, sizeof out);
    const int64_t t_us = static_cast<int64_t>(tf.tick) * 100000;   /* 10 Hz world */
    out.utime = t_us + 1;
    out.seq = tf.tick;
    out.src_id = vehicle;
    out.dst_id = kEgoId;
    out.grant_seq = tf.tick / kTicksPerCycle;
    out.frame_id = tf.tick;
    out.reference_utime = t_us + 1;   /* positive: the check refuses 0 */
    out.ref_x = st.x;
    out.ref_y = st.y;
    out.heading_rad = static_cast<float>(st.heading_rad);
    out.speed_mps = static_cast<float>(st.speed_mps);
    double mx, my;
    to_vehicle(st, cam.position.x(), cam.position.y(), mx, my);
    out.sensor_dx = static_cast<float>(mx);
    out.sensor_dy = static_cast<float>(my);
    out.sensor_z = static_cast<float>(cam.position.z());
    const Eigen::Vector3d fwd = cam.R.col(2);
    out.sensor_yaw_rad = static_cast<float>(std::atan2(fwd.y(), fwd.x()) - st.heading_rad);
    out.sensor_pitch_rad = static_cast<float>(-std::asin(std::clamp(fwd.z(), -1.0, 1.0)));
    out.hfov_rad = static_cast<float>(2.0 * std::atan(cam.width / 2.0 / cam.fx));
    out.range_m = static_cast<float>(kListRangeM);
    out.image_w = static_cast<int16_t>(cam.width);
    out.image_h = static_cast<int16_t>(cam.height);
    /* Highest score first, so a cut at the capacity keeps the surest. */
    std::array<std::size_t, cpd::kMaxDetections> order{};
    for (std::size_t i = 0; i < dets.n; ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(dets.n),
                     [&](std::size_t a, std::size_t b) { return dets[a].score > dets[b].score; });
    const cpd::FusionParams fp;
    for (std::size_t k = 0; k < dets.n && out.n < CP_MAX_LIST_OBJECTS; ++k) {
        const cpd::Box &b = dets[order[k]];
        /* The ground point from the detector's own box; the list carries
         * the box in whole pixels (list_detections puts it back on the point). */
        const int16_t bx[4] = {static_cast<int16_t>(std::lround(b.x)), static_cast<int16_t>(std::lround(b.y)),
                               static_cast<int16_t>(std::lround(b.w)), static_cast<int16_t>(std::lround(b.h))};
        Eigen::Vector3d g;
        if (b.cls != 0 || !cpd::pixel_to_ground(cam, b.x + b.w / 2.0, b.y + b.h, g))
            continue;
        const double range = std::hypot(g.x() - cam.position.x(), g.y() - cam.position.y());
        if (range > kListRangeM)
            continue;
        cp_list_object_t &o = out.objects[out.n];
        o.object_id = out.n;
        o.class_id = 0;
        o.has_velocity = 0;   /* no tracker here */
        o.score = std::clamp(b.score, 0.0f, 1.0f);
        o.age_ms = 0;
        o.meas_delta_ms = 0;   /* every object is from the reference frame */
        double x, y;
        to_vehicle(st, g.x(), g.y(), x, y);
        o.x_m = static_cast<float>(x);
        o.y_m = static_cast<float>(y);
        o.sigma_m = static_cast<float>(fp.sigma0_m + fp.sigma_per_m * range);   /* the fusion's own model */
        std::memcpy(o.box, bx, sizeof o.box);
        ++out.n;
    }
}

cpd::Camera list_camera(const cp_object_list_t &l)
{
    cpw::CameraSpec spec;
    spec.width = l.image_w;
    spec.height = l.image_h;
    spec.hfov_deg = static_cast<double>(l.hfov_rad) * 180.0 / M_PI;
    spec.mount_x_m = l.sensor_dx;
    spec.mount_y_m = l.sensor_dy;
    spec.mount_z_m = l.sensor_z;
    spec.pitch_deg = static_cast<double>(l.sensor_pitch_rad) * 180.0 / M_PI;
    spec.yaw_deg = static_cast<double>(l.sensor_yaw_rad) * 180.0 / M_PI;
    return cpw::make_camera(spec, cpw::Pose2{l.ref_x, l.ref_y, static_cast<double>(l.heading_rad)});
}

void list_detections(const cp_object_list_t &l, const cpd::Camera &cam, cpd::Detections &out)
{
    out = cpd::Detections();
    cpd::list_boxes(l, out);
    for (std::size_t k = 0; k < out.n; ++k) {
        cpd::Box &b = out[k];
        /* Foot pixel = the object's ground point seen by the list's camera,
         * so the ground fusion's cast lands on the point the list carries
         * (whole-pixel boxes alone would move a point 60 m out by metres). */
        double wx, wy, u, v;
        objl_world(&l, static_cast<int>(k), &wx, &wy);
        if (cpd::world_to_pixel(cam, Eigen::Vector3d(wx, wy, 0), u, v)) {
            b.x = static_cast<float>(u - b.w / 2.0);
            b.y = static_cast<float>(v - b.h);
        }
    }
}

Source list_source(int vehicle, const ListDelivery &d, const cp_object_list_t &received, cpd::Detections &dets,
                   cpd::Camera &cam)
{
    Source s{vehicle, nullptr, nullptr};
    if (!d.arrived())
        return s;
    cam = list_camera(received);
    list_detections(received, cam, dets);
    s.dets = &dets;
    s.camera = &cam;
    return s;
}

double list_demand_bits(int n_objects)
{
    return static_cast<double>(fragment_cost_bits(objl_air_bytes(n_objects))) / kPeriodsPerFrame;
}

ListDelivery deliver_list(const LinkModel &link, uint64_t run_seed, const EpisodeInfo &ep, int vehicle, int tick,
                          double distance_m, int slots, const cp_object_list_t &l, cp_object_list_t &received)
{
    ListDelivery d;
    std::array<uint8_t, CP_OTA_MAX_BYTES> air{};
    d.air_bytes = objl_encode_air(&l, air.data(), static_cast<int>(air.size()));
    if (d.air_bytes < 0) {
        d.air_bytes = 0;
        return d;
    }
    d.blocks = static_cast<int>((static_cast<int64_t>(d.air_bytes) * 8 + static_cast<int64_t>(kSlotBits) - 1) /
                                static_cast<int64_t>(kSlotBits));
    const int64_t budget = static_cast<int64_t>(kPeriodsPerFrame) * slots * static_cast<int64_t>(kSlotBits);
    d.fits = fragment_cost_bits(d.air_bytes) <= budget;
    if (!d.fits)
        return d;
    d.lost = crn_uniform(run_seed, ep.index, vehicle, tick, kListDraw) <
             link.fragment_loss(ep.density_level, distance_m, d.air_bytes);
    if (!d.lost && (objl_decode_air(air.data(), d.air_bytes, &received) != d.air_bytes ||
                    objl_check(&received) != OBJL_OK))
        d.lost = true;   /* refused on receipt: as good as lost */
    return d;
}

} // namespace t2
