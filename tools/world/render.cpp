/* The renderer. Every pixel's ray is cast against the
 * ground plane z = 0 (road, lane markings, shoulder, grass, by road
 * coordinates), then against the other vehicles' boxes, then the pedestrian
 * silhouettes are composited as upright billboards standing on their foot
 * points, each with one depth. All three write the z-depth buffer, so
 * occlusion, fog and blur follow from it. Colours are BGR, radiance 0..255. */
#include "render.h"

#include "effects.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cpw {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kMarkW = 0.15;    /* lane-marking width (m) */
constexpr double kDash = 3.0, kDashPeriod = 9.0; /* dashed divider (m) */
constexpr double kFarGround = 3000; /* beyond this the ground is a flat colour */

cv::Vec3f bgr(const std::array<double, 3> &rgb)
{
    return {(float)rgb[2], (float)rgb[1], (float)rgb[0]};
}

float sample(const GroundTextures &t, double u_m, double v_m, double footprint_m)
{
    int level = 0;
    double texel = t.texel_m;
    while (texel < footprint_m && level + 1 < (int)t.mips.size()) {
        texel *= 2;
        ++level;
    }
    const cv::Mat &m = t.mips[(size_t)level];
    int n = m.rows; /* power of two */
    int i = (int)std::floor(u_m / texel) & (n - 1);
    int j = (int)std::floor(v_m / texel) & (n - 1);
    return m.at<float>(j, i);
}

/* Coverage of a stripe of width w centred at c by a pixel footprint fp at o. */
double stripe(double o, double c, double w, double fp)
{
    double d = std::fabs(o - c);
    double half = w / 2 + fp / 2;
    if (d >= half)
        return 0;
    return std::min(1.0, w / std::max(fp, 1e-6));
}

struct Box {
    double x0, x1, y0, y1, z0, z1;
    cv::Vec3f side, top;
};

} // namespace

Renderer::Renderer(const Scenario &sc, const SpriteSet &sprites, std::shared_ptr<const GroundTextures> tex)
    : sc_(sc), sprites_(sprites), tex_(std::move(tex))
{
}

void Renderer::draw_ground(const World &w, const CameraModel &cam)
{
    const Road &road = w.road();
    const RoadSpec &rs = road.spec();
    const double hw = road.half_width();
    const GroundTextures &tex = *tex_;
    const cv::Vec3f asphalt(92, 90, 88), gravel(118, 128, 136), grass(62, 112, 78), paint(222, 226, 228);
    const cv::Vec3f horizon(214, 206, 196), zenith(200, 150, 105);
    const Eigen::Vector3d c0 = cam.R.col(0), c1 = cam.R.col(1), c2 = cam.R.col(2);
    const double Cx = cam.position.x(), Cy = cam.position.y(), Cz = cam.position.z();
    for (int v = 0; v < cam.height; ++v) {
        cv::Vec3f *px = img_.ptr<cv::Vec3f>(v);
        float *zb = zbuf_.ptr<float>(v);
        const float *nrm = ray_norm_.ptr<float>(v);
        const Eigen::Vector3d base = ((v - cam.cy) / cam.fy) * c1 + c2;
        for (int u = 0; u < cam.width; ++u) {
            const double xn = (u - cam.cx) / cam.fx;
            const double dx = base.x() + xn * c0.x(), dy = base.y() + xn * c0.y(), dz = base.z() + xn * c0.z();
            const double n = nrm[u];
            if (dz >= -1e-9) {
                double el = std::min(1.0, std::max(0.0, dz / n) * 3.0);
                px[u] = horizon * (float)(1 - el) + zenith * (float)el;
                zb[u] = kInf;
                continue;
            }
            const double t = -Cz / dz; /* = z-depth, since the camera-frame ray has z = 1 */
            zb[u] = (float)t;
            if (t > kFarGround) {
                px[u] = grass * 0.9f;
                continue;
            }
            const double gx = Cx + t * dx, gy = Cy + t * dy;
            const RoadCoord rc = road.to_road(gx, gy);
            const double fp = t * n * n / (cam.fx * -dz); /* ground footprint along the view (m) */
            const double ao = std::fabs(rc.offset);
            const bool on_road_span = rc.s >= -200 && rc.s <= rs.length_m;
            cv::Vec3f col;
            if (on_road_span && ao <= hw) {
                float tx = sample(tex, rc.s, rc.offset, fp);
                col = asphalt * (0.78f + 0.44f * tx);
                double cov = stripe(ao, hw - 0.25, kMarkW, fp);
                if (std::fmod(rc.s + 1000 * kDashPeriod, kDashPeriod) < kDash)
                    for (int k = 1; k < rs.lanes; ++k)
                        cov = std::max(cov, stripe(rc.offset, -hw + k * rs.lane_width_m, kMarkW, fp));
                col = col * (float)(1 - cov) + paint * (float)cov;
            } else if (on_road_span && ao <= hw + rs.shoulder_m) {
                float tx = sample(tex, rc.s * 1.7 + 3.1, rc.offset * 1.7, fp * 1.7);
                col = gravel * (0.75f + 0.5f * tx);
            } else {
                float tx = sample(tex, rc.s * 0.6 + 71.0, rc.offset * 0.6 + 13.0, fp * 0.6);
                float tx2 = sample(tex, rc.s * 0.05, rc.offset * 0.05, fp * 0.05);
                col = grass * (0.6f + 0.55f * tx) * (0.8f + 0.4f * tx2);
            }
            px[u] = col;
        }
    }
}

namespace {

/* One occluding solid for this frame: boxes in its own frame (x forward,
 * y left, z up, origin on the ground) at a ground pose. */
struct Solid {
    Pose2 pose;
    Box boxes[3];
    int n;
    bool tail_lights;
    double W, H;
};

} // namespace

namespace {

void draw_solid(const Solid &so, const CameraModel &cam, cv::Mat &img_, cv::Mat &zbuf_)
{
    const Eigen::Vector3d sun = Eigen::Vector3d(-0.35, 0.45, 0.82).normalized();
    const Box *boxes = so.boxes;
    {
        /* Camera in the solid's frame. */
        const double ch = std::cos(so.pose.heading), sh = std::sin(so.pose.heading);
        const Eigen::Vector3d rel = cam.position - Eigen::Vector3d(so.pose.x, so.pose.y, 0);
        const Eigen::Vector3d o(ch * rel.x() + sh * rel.y(), -sh * rel.x() + ch * rel.y(), rel.z());
        /* Screen rectangle of the whole solid. */
        int u0 = cam.width, u1 = -1, v0 = cam.height, v1 = -1;
        bool behind = true, straddles = false;
        for (int n = 0; n < so.n; ++n)
            for (int c = 0; c < 8; ++c) {
                const Box &b = boxes[n];
                double lx = (c & 1) ? b.x1 : b.x0, ly = (c & 2) ? b.y1 : b.y0, lz = (c & 4) ? b.z1 : b.z0;
                Eigen::Vector3d wp(so.pose.x + ch * lx - sh * ly, so.pose.y + sh * lx + ch * ly, lz);
                double u, v, z;
                bool in = project(cam, wp, &u, &v, &z);
                if (!in || z < 0.05) {
                    straddles = true;
                    continue;
                }
                behind = false;
                u0 = std::min(u0, (int)std::floor(u) - 1);
                u1 = std::max(u1, (int)std::ceil(u) + 1);
                v0 = std::min(v0, (int)std::floor(v) - 1);
                v1 = std::max(v1, (int)std::ceil(v) + 1);
            }
        if (behind)
            return;
        if (straddles) {
            u0 = 0;
            v0 = 0;
            u1 = cam.width - 1;
            v1 = cam.height - 1;
        }
        u0 = std::max(u0, 0);
        v0 = std::max(v0, 0);
        u1 = std::min(u1, cam.width - 1);
        v1 = std::min(v1, cam.height - 1);
        for (int v = v0; v <= v1; ++v) {
            cv::Vec3f *px = img_.ptr<cv::Vec3f>(v);
            float *zb = zbuf_.ptr<float>(v);
            for (int u = u0; u <= u1; ++u) {
                Eigen::Vector3d d = cam.R * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
                const Eigen::Vector3d dl(ch * d.x() + sh * d.y(), -sh * d.x() + ch * d.y(), d.z());
                double best = zb[u];
                int face = -1;
                const Box *hit = nullptr;
                for (int n = 0; n < so.n; ++n) {
                    const Box &b = boxes[n];
                    double tmin = 0, tmax = best;
                    int f = -1;
                    const double lo[3] = {b.x0, b.y0, b.z0}, hi[3] = {b.x1, b.y1, b.z1};
                    bool miss = false;
                    for (int a = 0; a < 3 && !miss; ++a) {
                        if (std::fabs(dl[a]) < 1e-12) {
                            miss = o[a] < lo[a] || o[a] > hi[a];
                            continue;
                        }
                        double t0 = (lo[a] - o[a]) / dl[a], t1 = (hi[a] - o[a]) / dl[a];
                        int fa = a * 2 + (dl[a] > 0 ? 0 : 1); /* entering face: -axis when moving +axis */
                        if (t0 > t1)
                            std::swap(t0, t1);
                        if (t0 > tmin) {
                            tmin = t0;
                            f = fa;
                        }
                        tmax = std::min(tmax, t1);
                        miss = tmin > tmax;
                    }
                    if (!miss && f >= 0 && tmin < best) {
                        best = tmin;
                        face = f;
                        hit = &b;
                    }
                }
                if (!hit)
                    continue;
                Eigen::Vector3d nl(0, 0, 0);
                nl[face / 2] = (face % 2 == 0) ? -1 : 1;
                const Eigen::Vector3d nw(ch * nl.x() - sh * nl.y(), sh * nl.x() + ch * nl.y(), nl.z());
                float shade = (float)(0.5 + 0.5 * std::max(0.0, nw.dot(sun)));
                cv::Vec3f col = (face == 5) ? hit->top : hit->side;
                /* tail lights on the rear face of a vehicle body */
                if (so.tail_lights && hit == &boxes[1] && face == 0) {
                    const Eigen::Vector3d p = o + best * dl;
                    if (std::fabs(p.y()) > 0.3 * so.W && p.z() > 0.45 * so.H)
                        col = cv::Vec3f(40, 30, 190);
                }
                px[u] = col * shade;
                zb[u] = (float)best;
            }
        }
    }
}

} // namespace

void Renderer::draw_vehicles(const World &w, size_t vi, const CameraModel &cam)
{
    std::vector<Solid> solids;
    for (size_t k = 0; k < w.vehicles().size(); ++k) {
        if (k == vi)
            continue;
        const VehicleState &vs = w.vehicles()[k];
        const VehicleSpec &sp = *vs.spec;
        const double L = sp.length_m, W = sp.width_m, H = sp.height_m;
        const cv::Vec3f body = bgr(sp.color_rgb);
        const cv::Vec3f glass(62, 56, 50), under(28, 28, 30);
        solids.push_back({vs.pose,
                          {{-0.42 * L, 0.42 * L, -0.42 * W, 0.42 * W, 0.0, 0.32, under, under},
                           {-0.5 * L, 0.5 * L, -0.5 * W, 0.5 * W, 0.32, 0.62 * H, body, body},
                           {-0.36 * L, 0.18 * L, -0.45 * W, 0.45 * W, 0.62 * H, H, glass, body}},
                          3, true, W, H});
    }
    for (const ObstacleSpec &ob : sc_.obstacles) {
        const cv::Vec3f c = bgr(ob.color_rgb);
        Solid s{w.road().at(ob.s_m, ob.offset_m), {}, 1, false, ob.width_m, ob.height_m};
        s.boxes[0] = {-ob.length_m / 2, ob.length_m / 2, -ob.width_m / 2, ob.width_m / 2, 0, ob.height_m, c,
                      c * 0.8f};
        solids.push_back(s);
    }
    for (const Solid &so : solids)
        draw_solid(so, cam, img_, zbuf_);
}

void Renderer::draw_pedestrians(const World &w, const CameraModel &cam, std::vector<GtPedestrian> &gt)
{
    struct Item {
        size_t idx;
        double z;
    };
    std::vector<Item> order;
    gt.clear();
    for (size_t i = 0; i < w.pedestrians().size(); ++i) {
        const PedestrianState &p = w.pedestrians()[i];
        GtPedestrian g;
        g.ped_id = p.spec->id;
        g.world[0] = p.x;
        g.world[1] = p.y;
        g.world[2] = 0;
        g.distance_m = (float)std::hypot(p.x - cam.position.x(), p.y - cam.position.y());
        gt.push_back(g);
        Eigen::Vector3d pc = to_camera(cam, Eigen::Vector3d(p.x, p.y, 0));
        if (pc.z() > 1.0)
            order.push_back({i, pc.z()});
    }
    std::sort(order.begin(), order.end(), [](const Item &a, const Item &b) { return a.z > b.z; });
    for (const Item &it : order) {
        const PedestrianState &p = w.pedestrians()[it.idx];
        const int nspr = (int)sprites_.sprites.size();
        int si = p.spec->sprite >= 0 ? p.spec->sprite % nspr : p.spec->id % nspr;
        const cv::Mat &spr = sprites_.sprites[(size_t)si].rgba;
        double uf, vf, zf, uh, vh, zh;
        if (!project(cam, Eigen::Vector3d(p.x, p.y, 0), &uf, &vf, &zf) ||
            !project(cam, Eigen::Vector3d(p.x, p.y, p.spec->height_m), &uh, &vh, &zh))
            continue;
        const double hpx = vf - vh;
        if (hpx < 1.0)
            continue;
        const double scale = hpx / spr.rows; /* target px per sprite px */
        const double wpx = spr.cols * scale;
        const double x0 = uf - wpx / 2, y0 = vh; /* top-left corner of the billboard */
        const float depth = (float)it.z;
        int a0 = (int)std::floor(x0), a1 = (int)std::ceil(x0 + wpx), b0 = (int)std::floor(y0), b1 = (int)std::ceil(vf);
        double total = 0, visible = 0;
        for (int v = b0; v < b1; ++v) {
            double sy = (v + 0.5 - y0) / scale - 0.5;
            if (sy < -0.5 || sy > spr.rows - 0.5)
                continue;
            bool row_in = v >= 0 && v < cam.height;
            cv::Vec3f *px = row_in ? img_.ptr<cv::Vec3f>(v) : nullptr;
            float *zb = row_in ? zbuf_.ptr<float>(v) : nullptr;
            for (int u = a0; u < a1; ++u) {
                double sx = (u + 0.5 - x0) / scale - 0.5;
                if (sx < -0.5 || sx > spr.cols - 0.5)
                    continue;
                /* bilinear sample of the RGBA sprite */
                double fx = std::clamp(sx, 0.0, spr.cols - 1.0), fy = std::clamp(sy, 0.0, spr.rows - 1.0);
                int ix = std::min((int)fx, spr.cols - 2 < 0 ? 0 : spr.cols - 2);
                int iy = std::min((int)fy, spr.rows - 2 < 0 ? 0 : spr.rows - 2);
                int jx = std::min(ix + 1, spr.cols - 1), jy = std::min(iy + 1, spr.rows - 1);
                double ax = fx - ix, ay = fy - iy;
                const cv::Vec4b &q00 = spr.at<cv::Vec4b>(iy, ix), &q01 = spr.at<cv::Vec4b>(iy, jx);
                const cv::Vec4b &q10 = spr.at<cv::Vec4b>(jy, ix), &q11 = spr.at<cv::Vec4b>(jy, jx);
                double w00 = (1 - ax) * (1 - ay), w01 = ax * (1 - ay), w10 = (1 - ax) * ay, w11 = ax * ay;
                double a = (w00 * q00[3] + w01 * q01[3] + w10 * q10[3] + w11 * q11[3]) / 255.0;
                if (a <= 0.02)
                    continue;
                total += a;
                if (!row_in || u < 0 || u >= cam.width || depth >= zb[u])
                    continue;
                visible += a;
                cv::Vec3f c;
                for (int ch = 0; ch < 3; ++ch)
                    c[ch] = (float)((w00 * q00[ch] * q00[3] + w01 * q01[ch] * q01[3] + w10 * q10[ch] * q10[3] +
                                     w11 * q11[ch] * q11[3]) /
                                    (255.0 * a));
                px[u] = px[u] * (float)(1 - a) + c * (float)a;
                if (a >= 0.5)
                    zb[u] = depth;
            }
        }
        GtPedestrian &g = gt[it.idx];
        g.visible_fraction = total > 0 ? (float)std::min(1.0, visible / total) : 0.0f;
        bool boxed = clip_box(x0, y0, x0 + wpx, vf, cam.width, cam.height, g.box);
        g.in_view = boxed && g.visible_fraction > 0;
        if (!g.in_view) {
            g.visible_fraction = 0;
            g.box[0] = g.box[1] = g.box[2] = g.box[3] = 0;
        }
    }
}

void Renderer::render(const World &w, size_t vi, uint64_t noise_seed, RenderOutput &out)
{
    const VehicleState &me = w.vehicles()[vi];
    const CameraSpec &cs = me.spec->camera;
    const CameraModel cam = make_camera(cs, me.pose);
    out.cam = cam;
    img_.create(cam.height, cam.width, CV_32FC3);
    zbuf_.create(cam.height, cam.width, CV_32F);
    if (ray_w_ != cam.width || ray_h_ != cam.height || ray_fx_ != cam.fx) {
        ray_norm_ = ray_norm_map(cam);
        ray_w_ = cam.width;
        ray_h_ = cam.height;
        ray_fx_ = cam.fx;
    }
    draw_ground(w, cam);
    draw_vehicles(w, vi, cam);
    draw_pedestrians(w, cam, out.gt);
    const WeatherSpec &ws = sc_.weather;
    const bool night = ws.light == Light::Night;
    std::array<double, 3> air{{ws.airlight_rgb[2], ws.airlight_rgb[1], ws.airlight_rgb[0]}};
    if (night) {
        NightParams np{ws.night_ambient, ws.headlight_range_m, 2.0};
        apply_night(img_, zbuf_, ray_norm_, cam, np);
        for (double &a : air)
            a *= ws.night_ambient * np.gain;
    }
    apply_fog(img_, zbuf_, ray_norm_, ws.visibility_m, air);
    apply_motion_blur(img_, zbuf_, me.speed, cs.exposure_s, cam.fx, scratch_);
    add_sensor_noise(img_, night ? ws.night_noise_sigma : ws.noise_sigma, noise_seed, scratch2_);
    img_.convertTo(out.bgr, CV_8UC3);
}

} // namespace cpw
