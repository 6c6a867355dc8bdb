/* Ground-plane fusion on synthetic camera geometry, and the oracle max-IoU
 * rule on hand-made boxes (fusion_ground.h, fusion_oracle.h). */
#include <cmath>

#include <Eigen/Dense>

#include "cp_err.h"
#include "camera.h"
#include "fusion_eval.h"
#include "fusion_ground.h"
#include "fusion_oracle.h"
#include "band_place.h"
#include "cp_object_list.h"
#include "detect_lists.h"
#include "ground_track.h"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

#include "test_util.h"

using namespace cpd;

static const double kPi = 3.14159265358979323846;

/* The box a camera sees of a 1.7 m x 0.5 m pedestrian standing at (x, y). */
static Box seen(const Camera &c, double x, double y, float score)
{
    double uf, vf, uh, vh;
    assert_true(world_to_pixel(c, Eigen::Vector3d(x, y, 0), uf, vf));
    assert_true(world_to_pixel(c, Eigen::Vector3d(x, y, 1.7), uh, vh));
    const double h = vf - vh, w = h * 0.5 / 1.7;
    Box b;
    b.x = static_cast<float>(uf - w / 2);
    b.y = static_cast<float>(vh);
    b.w = static_cast<float>(w);
    b.h = static_cast<float>(h);
    b.score = score;
    return b;
}

static void test_camera_geometry(void **)
{
    Camera c = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    assert_true(camera_valid(c));
    assert_near(c.fx, 320 / std::tan(30 * kPi / 180), 1e-9);   /* 554.26 */
    /* A point 10 m ahead on the axis projects to the principal point row + f*1.5/10. */
    double u, v;
    assert_true(world_to_pixel(c, Eigen::Vector3d(10, 0, 0), u, v));
    assert_near(u, 320, 1e-9);
    assert_near(v, 240 + c.fy * 0.15, 1e-9);
    /* A point 2 m to the left appears left of centre. */
    assert_true(world_to_pixel(c, Eigen::Vector3d(10, 2, 0), u, v));
    assert_true(u < 320);
    Eigen::Vector3d g;
    assert_true(pixel_to_ground(c, u, v, g));
    assert_near(g.x(), 10, 1e-9);
    assert_near(g.y(), 2, 1e-9);
    /* Above the horizon the ray never meets the ground; behind is not visible. */
    assert_false(pixel_to_ground(c, 320, 200, g));
    assert_false(world_to_pixel(c, Eigen::Vector3d(-5, 0, 0), u, v));
    /* Pitch down, yaw: still a rotation, and the round trip holds. */
    Camera d = make_camera(640, 480, 1.0, 30, -3, 2.0, kPi * 0.8, 0.05);
    assert_true(camera_valid(d));
    assert_true(world_to_pixel(d, Eigen::Vector3d(20, -1, 0), u, v));
    assert_true(pixel_to_ground(d, u, v, g));
    assert_near(g.x(), 20, 1e-9);
    assert_near(g.y(), -1, 1e-9);
    Camera bad = c;
    bad.R(0, 0) = 2;
    assert_false(camera_valid(bad));
}

/* Ego at x=0 looking along +x, a helper at x=35 looking back (yaw pi), both
 * see pedestrians at (15, 1) and (22, -2): two fused objects, each from both
 * vehicles, at the right place. */
static void test_fusion_two_views(void **)
{
    const Camera ego = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 35, 0.5, 1.5, kPi, 0);
    Detections de, dh;
    de.push(seen(ego, 15, 1, 0.8f));
    de.push(seen(ego, 22, -2, 0.4f));
    dh.push(seen(hel, 22, -2, 0.9f));
    dh.push(seen(hel, 15, 1, 0.7f));
    FusionInput in[2] = {{1, &ego, &de}, {7, &hel, &dh}};
    FusionParams p;
    FusedList out;
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 2);
    const FusedObject &a = out.v[0], &b = out.v[1];
    assert_near(a.world.x(), 15, 1e-3);
    assert_near(a.world.y(), 1, 1e-3);
    assert_near(a.ego.x(), 15, 1e-3);
    assert_near(a.ego.y(), 1, 1e-3);
    assert_int_equal(a.n_sources, 2);
    assert_int_equal(a.source_ids[0], 1);
    assert_int_equal(a.source_ids[1], 7);
    assert_near(a.confidence, 1 - 0.2 * 0.3, 1e-6);   /* 0.94 */
    assert_near(b.world.x(), 22, 1e-3);
    assert_near(b.world.y(), -2, 1e-3);
    assert_int_equal(b.n_sources, 2);
    /* Re-projected into the ego image it is the ego's own box. */
    assert_true(a.in_ego_image);
    assert_true(iou(a.box, de[0]) > 0.999f);
    assert_int_equal(out.no_ground, 0);
}

/* The same single pedestrian with the helper's pose wrong by 4 m sideways:
 * the two ground points are 4 m apart, beyond the gate, so two objects. */
static void test_fusion_wrong_pose(void **)
{
    const Camera ego = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 35, 0.5, 1.5, kPi, 0);
    Detections de, dh;
    de.push(seen(ego, 18, 0.5, 0.8f));
    dh.push(seen(hel, 18, 0.5, 0.7f));
    FusionParams p;
    FusedList out;
    FusionInput right[2] = {{1, &ego, &de}, {7, &hel, &dh}};
    assert_int_equal(fuse_ground(right, 2, p, out), 0);
    assert_int_equal(out.n, 1);
    assert_near(out.v[0].world.x(), 18, 1e-3);

    Camera wrong = hel;
    wrong.position.y() += 4.0;
    FusionInput bad[2] = {{1, &ego, &de}, {7, &wrong, &dh}};
    assert_int_equal(fuse_ground(bad, 2, p, out), 0);
    assert_int_equal(out.n, 2);
    assert_int_equal(out.v[0].n_sources, 1);
    assert_int_equal(out.v[1].n_sources, 1);
    assert_int_equal(out.v[1].source_ids[0], 7);
    assert_near(out.v[1].world.y(), 4.5, 1e-3);
    /* An invalid camera is refused. */
    Camera broken = hel;
    broken.fx = 0;
    FusionInput inv[2] = {{1, &ego, &de}, {7, &broken, &dh}};
    assert_int_equal(fuse_ground(inv, 2, p, out), CP_ERR_ARG);
}

/* Weighted merge: noisy views 0.6 m apart within the gate average towards
 * the nearer (more certain) camera. */
static void test_fusion_weights(void **)
{
    const Camera ego = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 14, 0, 1.5, kPi, 0);
    Detections de, dh;
    de.push(seen(ego, 10.0, 0, 0.5f));   /* range 10 m: sigma 0.2+0.3 = 0.5 */
    dh.push(seen(hel, 10.6, 0, 0.5f));   /* range 3.4 m: sigma 0.302 */
    FusionParams p;
    FusedList out;
    FusionInput in[2] = {{1, &ego, &de}, {2, &hel, &dh}};
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 1);
    const double w1 = 0.5 / (0.5 * 0.5), w2 = 0.5 / (0.302 * 0.302);
    assert_near(out.v[0].world.x(), (10.0 * w1 + 10.6 * w2) / (w1 + w2), 1e-3);
}

/* Association is one to one: the helper sees two pedestrians 1 m apart,
 * both within the 1.5 m gate of the one the ego sees; the nearer joins the
 * ego's object, the other stays its own (one vehicle never sees the same
 * pedestrian twice). */
static void test_fusion_one_to_one(void **)
{
    const Camera ego = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 35, 0.5, 1.5, kPi, 0);
    Detections de, dh;
    de.push(seen(ego, 16, 0, 0.8f));
    dh.push(seen(hel, 16, 1.0, 0.7f));
    dh.push(seen(hel, 16, 0.1, 0.6f));
    FusionInput in[2] = {{1, &ego, &de}, {7, &hel, &dh}};
    FusionParams p;
    FusedList out;
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 2);
    assert_int_equal(out.v[0].n_sources, 2);
    assert_true(out.v[0].world.y() > 0 && out.v[0].world.y() < 0.1);
    assert_int_equal(out.v[1].n_sources, 1);
    assert_int_equal(out.v[1].source_ids[0], 7);
    assert_near(out.v[1].world.y(), 1.0, 1e-3);
}

static GtBox gb(int id, Box b, bool ignore = false)
{
    GtBox g;
    g.id = id;
    g.box = b;
    g.ignore = ignore;
    return g;
}

/* Hand-made boxes, values worked by hand:
 *  ego GT: p1 (0,0,10,10), p2 (100,0,10,20); ego dets: (1,0,10,10) IoU 90/110
 *  with p1; (200,200,10,10) a false positive.
 *  helper GT: p2 (50,50,20,20), p3 (0,100,10,10); helper dets: (50,50,20,20)
 *  IoU 1 with p2; (0,100,10,5) IoU 50/100 = 0.5 with p3.
 *  Oracle: peds {1,2,3}, IoU_s = 0.818, 1.0, 0.5; tp 3, fp 1, n_det 4. */
static void test_oracle_rule(void **)
{
    Detections de, dh;
    de.push(bx(1, 0, 10, 10));
    de.push(bx(200, 200, 10, 10));
    dh.push(bx(50, 50, 20, 20));
    dh.push(bx(0, 100, 10, 5));
    GtBox ge[2] = {gb(1, bx(0, 0, 10, 10)), gb(2, bx(100, 0, 10, 20))};
    GtBox gh[2] = {gb(2, bx(50, 50, 20, 20)), gb(3, bx(0, 100, 10, 10))};
    OracleSource src[2] = {{&de, ge, 2}, {&dh, gh, 2}};
    Counts c;
    OraclePed peds[kMaxOraclePeds];
    std::size_t np = 0;
    assert_int_equal(oracle_fuse(src, 2, 0.5f, c, peds, &np), 0);
    assert_int_equal(np, 3);
    assert_int_equal(c.n_gt, 3);
    assert_int_equal(c.tp, 3);
    assert_int_equal(c.n_det, 4);
    assert_near(peds[0].iou_s, 90.0 / 110.0, 1e-6);
    assert_int_equal(peds[0].source, 0);
    assert_near(peds[1].iou_s, 1.0, 1e-6);
    assert_int_equal(peds[1].source, 1);
    assert_near(peds[2].iou_s, 0.5, 1e-6);
    assert_near(c.precision(), 0.75, 1e-9);
    assert_near(c.recall(), 1.0, 1e-9);
    assert_near(c.mean_iou(), (90.0 / 110.0 + 1.0 + 0.5) / 3.0, 1e-6);

    /* The ego alone: p1 only (tp 1 of 2, fp 1). */
    Counts e;
    assert_int_equal(oracle_fuse(src, 1, 0.5f, e, nullptr, nullptr), 0);
    assert_int_equal(e.n_gt, 2);
    assert_int_equal(e.tp, 1);
    assert_int_equal(e.n_det, 2);

    /* Max rule: helper sees p2 at IoU 0.25 (no match), ego at 0.6 -> IoU_s
     * from the ego. Ego det (100,0,10,12): IoU 120/200 = 0.6. Helper det
     * (50,50,10,10): IoU 100/400 = 0.25. */
    Detections de2, dh2;
    de2.push(bx(100, 0, 10, 12));
    dh2.push(bx(50, 50, 10, 10));
    OracleSource s2[2] = {{&de2, ge, 2}, {&dh2, gh, 2}};
    Counts c2;
    assert_int_equal(oracle_fuse(s2, 2, 0.5f, c2, peds, &np), 0);
    assert_int_equal(c2.tp, 1);
    assert_near(peds[1].iou_s, 0.6, 1e-6);
    assert_int_equal(peds[1].source, 0);
    assert_near(peds[1].best_iou, 0.6, 1e-6);
    assert_int_equal(c2.n_det, 2);   /* tp 1 + helper's false positive */
}

/* Fused objects against world truth: hit within the gate, ignored
 * pedestrian neither hit nor miss, the rest false alarms. */
static void test_eval_fused(void **)
{
    FusedList f;
    f.n = 3;
    f.v[0].world = Eigen::Vector2d(10, 0);
    f.v[0].confidence = 0.9f;
    f.v[1].world = Eigen::Vector2d(20.5, 1);
    f.v[1].confidence = 0.8f;
    f.v[2].world = Eigen::Vector2d(40, 0);
    f.v[2].confidence = 0.7f;
    WorldPed p[3];
    p[0].x = 10.3;   /* 0.3 m from object 0 */
    p[1].x = 20;
    p[1].y = 1;
    p[1].ignore = true;
    p[2].x = 30;     /* missed */
    Counts c;
    long long n_iou = 0;
    assert_int_equal(eval_fused(f, p, 3, 1.0, c, &n_iou), 0);
    assert_int_equal(c.n_gt, 2);
    assert_int_equal(c.tp, 1);
    assert_int_equal(c.n_det, 2);
    assert_int_equal(c.n_ignored_det, 1);
    assert_near(c.recall(), 0.5, 1e-9);
    assert_near(c.precision(), 0.5, 1e-9);
}

/* Motion compensation: a detection moved dt_s at its velocity before
 * association, so a walker seen 0.4 s ago by the helper lands where the ego
 * sees it now and the two merge; without the velocity they stay apart. The
 * fused object keeps the newest capture and the weighted velocity. */
static void test_fusion_compensated(void **)
{
    const Camera ego = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 35, 0.5, 1.5, kPi, 0);
    Detections de, dh;
    de.push(seen(ego, 15, 1.0, 0.8f));   /* now */
    dh.push(seen(hel, 15, -1.0, 0.8f));  /* 0.4 s ago, walking +y at 5 m/s (outside the 1.5 m gate) */
    const Eigen::Vector2d ve[1] = {Eigen::Vector2d(0, 5)}, vh[1] = {Eigen::Vector2d(0, 5)};
    FusionInput in[2] = {{1, &ego, &de}, {7, &hel, &dh}};
    in[0].capture_utime = 2000000;
    in[1].capture_utime = 1600000;
    FusionParams p;
    FusedList out;
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 2);   /* static: 2 m apart, beyond the gate */
    in[0].vel = ve;
    in[0].dt_s = 0.0;
    in[1].vel = vh;
    in[1].dt_s = 0.4;
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 1);
    assert_near(out.v[0].world.x(), 15, 1e-3);
    assert_near(out.v[0].world.y(), 1.0, 1e-3);
    assert_int_equal(out.v[0].n_sources, 2);
    assert_true(out.v[0].capture_utime == 2000000);
    assert_near(out.v[0].vel.y(), 5, 1e-9);
    assert_near(out.v[0].vel.x(), 0, 1e-9);
}

/* One walker at 1.2 m/s along x, frames 100 ms apart: no velocity on its
 * first frame (a new track), then the measured one; a replayed older frame
 * teaches nothing; a speed beyond a pedestrian's is clipped; a track unseen
 * beyond max_gap_s is dropped. */
static void test_ground_tracks(void **)
{
    GroundTracks t;
    TrackParams p;
    Eigen::Vector2d pt[2], vel[2];
    bool ok[2] = {true, true};
    pt[1] = Eigen::Vector2d(40, 40);   /* a second, standing person */
    for (int k = 0; k < 5; ++k) {
        pt[0] = Eigen::Vector2d(10 + 0.12 * k, 2);
        t.update(pt, ok, 2, 1000000 + 100000LL * k, p, vel);
        if (k == 0) {
            assert_near(vel[0].norm(), 0, 1e-12);
        } else if (k >= p.min_hits) {
            assert_near(vel[0].x(), 1.2, 1e-6);
            assert_near(vel[0].y(), 0, 1e-6);
            assert_near(vel[1].norm(), 0, 1e-6);
        }
    }
    assert_int_equal(t.size(), 2);
    t.update(pt, ok, 2, 1200000, p, vel);   /* older than the newest: ignored */
    assert_near(vel[0].norm(), 0, 1e-12);
    /* Jump 1 m in 0.1 s (10 m/s): clipped to max_speed_mps. */
    pt[0].x() += 1.0;
    ok[1] = false;
    t.update(pt, ok, 2, 1500000, p, vel);
    assert_near(vel[0].norm(), p.max_speed_mps, 1e-6);
    assert_near(vel[1].norm(), 0, 1e-12);   /* not valid: zero */
    /* Both unseen for 1 s: dropped, the walker starts a new track. */
    t.update(pt, ok, 1, 2500000, p, vel);
    assert_int_equal(t.size(), 1);
    assert_near(vel[0].norm(), 0, 1e-12);
}

/* Given ground points (a received object list): a helper input with no
 * camera whose point is where the ego sees a pedestrian fuses with the
 * ego's box into one object of both sources; a point 5 m away stays its
 * own object, at its point moved dt_s at its velocity. An input with
 * neither camera nor points, and an ego input without its camera, are
 * refused. */
static void test_fusion_given_points(void **)
{
    const Camera ego = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0);
    Detections de, dl;
    de.push(seen(ego, 18, 1.0, 0.8f));
    Box b;   /* a list's boxes are in the helper's image: never cast here */
    b.x = 5;
    b.y = 400;
    b.w = 10;
    b.h = 30;
    b.score = 0.6f;
    dl.push(b);
    dl.push(b);
    const Eigen::Vector2d ground[2] = {Eigen::Vector2d(18.2, 1.1), Eigen::Vector2d(18, 6.0)};
    const Eigen::Vector2d vel[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0)};
    const double sigma[2] = {0.5, 0.5};
    FusionInput in[2] = {{1, &ego, &de}, {7, nullptr, &dl}};
    in[1].ground = ground;
    in[1].sigma = sigma;
    in[1].vel = vel;
    in[1].dt_s = 0.5;
    FusionParams p;
    FusedList out;
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 2);
    assert_int_equal(out.no_ground, 0);
    const FusedObject &a = out.v[0], &c = out.v[1];
    assert_int_equal(a.n_sources, 2);
    assert_int_equal(a.source_ids[0], 1);
    assert_int_equal(a.source_ids[1], 7);
    /* ego range 18.03 m: sigma 0.2 + 0.03 * 18.03; weights score / sigma^2 */
    const double se = 0.2 + 0.03 * std::hypot(18.0, 1.0), we = 0.8 / (se * se), wl = 0.6 / (0.5 * 0.5);
    assert_near(a.world.x(), (18.0 * we + 18.2 * wl) / (we + wl), 1e-3);
    assert_near(a.world.y(), (1.0 * we + 1.1 * wl) / (we + wl), 1e-3);
    assert_int_equal(c.n_sources, 1);
    assert_int_equal(c.source_ids[0], 7);
    assert_near(c.world.x(), 18.5, 1e-9);   /* moved 0.5 s at 1 m/s */
    assert_near(c.world.y(), 6.0, 1e-9);
    assert_near(c.ego.y(), 6.0, 1e-9);
    /* A point that is not finite is not fused (counted). */
    const Eigen::Vector2d bad[2] = {Eigen::Vector2d(std::nan(""), 1), Eigen::Vector2d(18, 6)};
    in[1].ground = bad;
    assert_int_equal(fuse_ground(in, 2, p, out), 0);
    assert_int_equal(out.n, 2);
    assert_int_equal(out.no_ground, 1);
    assert_int_equal(out.v[0].n_sources, 1);
    /* No camera and no points; the ego without its camera even with points. */
    in[1].ground = nullptr;
    assert_int_equal(fuse_ground(in, 2, p, out), CP_ERR_ARG);
    in[1].ground = ground;
    FusionInput no_ego[2] = {{1, nullptr, &de}, in[1]};
    no_ego[0].ground = ground;
    assert_int_equal(fuse_ground(no_ego, 2, p, out), CP_ERR_ARG);
    no_ego[0].ground = nullptr;
    assert_int_equal(fuse_ground(no_ego, 2, p, out), CP_ERR_ARG);
}

/* The own list of a turned camera: 26 pedestrians, a box of another class
 * (the surest) and one above the horizon; 24 go out, the surest persons
 * first, each on its box's foot point with the fusion's sigma, tracked ids
 * and ages, velocities turned into the list frame where the track has one.
 * Read back (list_points), the points, boxes and world velocities return. */
static void test_own_list(void **)
{
    const double yaw = 0.7;
    const Camera cam = make_camera(640, 480, 60 * kPi / 180, 3, -2, 1.5, yaw, 0.02);
    const Eigen::Vector2d fwd(std::cos(yaw), std::sin(yaw)), left(-std::sin(yaw), std::cos(yaw));
    Detections d;
    std::array<Eigen::Vector2d, kMaxDetections> at{}, vel{};
    std::array<TrackOut, kMaxDetections> trk{};
    for (int k = 0; k < 26; ++k) {
        at[d.n] = Eigen::Vector2d(3, -2) + fwd * (10.0 + k) + left * (((k % 5) - 2) * 0.8);
        vel[d.n] = Eigen::Vector2d(1.0, 0.5);
        trk[d.n] = TrackOut{100 + k, 1000LL * k, k % 2 == 0};
        d.push(seen(cam, at[d.n].x(), at[d.n].y(), 0.3f + 0.02f * static_cast<float>(k)));
    }
    Box other = d[0];
    other.cls = 2;
    other.score = 0.99f;
    d.push(other);
    Box sky = d[1];
    sky.y = 10;
    sky.h = 20;   /* foot above the horizon */
    sky.score = 0.98f;
    d.push(sky);
    FusionParams p;
    cp_object_list_t l;
    const OwnListHeader h{5000, 3, 4, 77, 4000};
    assert_int_equal(build_own_list(cam, d, trk.data(), vel.data(), p, h, l), CP_MAX_LIST_OBJECTS);
    assert_int_equal(objl_check(&l), OBJL_OK);
    assert_true(l.utime == 5000 && l.seq == 3 && l.src_id == 4 && l.frame_id == 77 && l.reference_utime == 4000);
    assert_near(l.heading_rad, yaw, 1e-6);
    for (int o = 0; o < l.n; ++o) {
        const int k = 25 - o;   /* the surest person first: k = 25, 24, ... 2 */
        const cp_list_object_t &ob = l.objects[o];
        assert_int_equal(ob.object_id, 100 + k);
        assert_int_equal(ob.age_ms, k);
        assert_near(ob.score, 0.3 + 0.02 * k, 1e-6);
        double wx, wy;
        objl_world(&l, o, &wx, &wy);
        assert_near(wx, at[static_cast<std::size_t>(k)].x(), 1e-3);
        assert_near(wy, at[static_cast<std::size_t>(k)].y(), 1e-3);
        const double range = (at[static_cast<std::size_t>(k)] - Eigen::Vector2d(3, -2)).norm();
        assert_near(ob.sigma_m, 0.2 + 0.03 * range, 1e-4);
        assert_int_equal(ob.has_velocity, k % 2 == 0);
        if (k % 2 == 0) {   /* (1, 0.5) in the frame turned by yaw */
            assert_near(ob.vx_mps, 1.0 * std::cos(yaw) + 0.5 * std::sin(yaw), 1e-6);
            assert_near(ob.vy_mps, -1.0 * std::sin(yaw) + 0.5 * std::cos(yaw), 1e-6);
        }
        assert_int_equal(ob.box[2], std::lround(d[static_cast<std::size_t>(k)].w));
    }
    Detections back;
    std::array<Eigen::Vector2d, kMaxDetections> g{}, v{};
    std::array<double, kMaxDetections> sg{};
    l.objects[1].meas_delta_ms = -500;
    assert_int_equal(list_points(l, true, back, g.data(), sg.data(), v.data()), CP_MAX_LIST_OBJECTS);
    assert_near(g[0].x(), at[25].x(), 1e-3);
    assert_near(g[0].y(), at[25].y(), 1e-3);
    assert_near(v[0].norm(), 0, 1e-12);   /* k = 25: no velocity */
    assert_near(v[1].x(), 1.0, 1e-6);
    assert_near(v[1].y(), 0.5, 1e-6);
    assert_near(g[1].x(), at[24].x() + 0.5, 1e-3);   /* measured 0.5 s before the reference */
    assert_near(g[1].y(), at[24].y() + 0.25, 1e-3);
    assert_near(sg[0], l.objects[0].sigma_m, 1e-9);
    assert_near(back[0].w, l.objects[0].box[2], 1e-9);
    assert_near(back[0].score, l.objects[0].score, 1e-9);
    assert_int_equal(back[0].cls, 0);
}

/* Track ids and ages: a walker keeps its id over three frames 100 ms apart
 * and its age grows with the capture time; it has a velocity from its
 * min_hits-th match; a pedestrian appearing at the second frame gets the
 * next id; an invalid point has none; ids go on after reset. */
static void test_ground_track_ids(void **)
{
    GroundTracks t;
    TrackParams p;
    Eigen::Vector2d pt[2], vel[2];
    bool ok[2] = {true, false};
    TrackOut out[2];
    pt[1] = Eigen::Vector2d(30, -5);
    for (int k = 0; k < 3; ++k) {
        pt[0] = Eigen::Vector2d(10 + 0.12 * k, 2);
        t.update(pt, ok, 2, 1000000 + 100000LL * k, p, vel, out);
        assert_int_equal(out[0].id, 0);
        assert_true(out[0].age_us == 100000LL * k);
        assert_int_equal(out[0].has_velocity, k >= p.min_hits);
        if (k == 0) {
            assert_int_equal(out[1].id, -1);   /* not valid: no track */
        } else {
            assert_int_equal(out[1].id, 1);
            assert_true(out[1].age_us == 100000LL * (k - 1));
        }
        ok[1] = true;
    }
    assert_int_equal(t.size(), 2);
    /* An ignored (older) frame: no track for anyone. */
    t.update(pt, ok, 2, 1100000, p, vel, out);
    assert_int_equal(out[0].id, -1);
    assert_int_equal(out[1].id, -1);
    t.reset();
    t.update(pt, ok, 2, 1300000, p, vel, out);
    assert_int_equal(out[0].id, 2);
    assert_int_equal(out[1].id, 3);
    assert_true(out[0].age_us == 0);
    assert_false(out[0].has_velocity);
}

/* The band follows the camera's horizon: level camera, horizon at cy, band
 * top (1.7 - 1.5) / 1.7 + 0.03 of the band above it; a camera pitched down
 * sees the horizon higher and gets a higher band; one looking straight down
 * gets the band centred; the band stays inside the frame. */
static void test_band_place(void **)
{
    const Camera level = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0.3, 0);
    double row = 0;
    assert_true(horizon_row(level, row));
    assert_near(row, 240, 1e-6);
    const int top = band_top_row(level, 480, 240, 1.7);
    assert_int_equal(top, static_cast<int>(std::lround(240 - ((0.2 / 1.7) + 0.03) * 240)));   /* 204 */
    const Camera down = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0.1);
    assert_true(horizon_row(down, row));
    assert_true(row < 240 - 50);
    assert_true(band_top_row(down, 480, 240, 1.7) < top - 50);
    const Camera nadir = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, kPi / 2);
    assert_false(horizon_row(nadir, row));
    assert_int_equal(band_top_row(nadir, 480, 240, 1.7), 120);
    const Camera up = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, -0.6);
    assert_int_equal(band_top_row(up, 480, 240, 1.7), 240);   /* horizon below the frame: clamped */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_camera_geometry),  cmocka_unit_test(test_fusion_two_views),
        cmocka_unit_test(test_fusion_one_to_one),
        cmocka_unit_test(test_fusion_wrong_pose), cmocka_unit_test(test_fusion_weights),
        cmocka_unit_test(test_oracle_rule),      cmocka_unit_test(test_eval_fused),
        cmocka_unit_test(test_fusion_compensated), cmocka_unit_test(test_ground_tracks),
        cmocka_unit_test(test_ground_track_ids), cmocka_unit_test(test_fusion_given_points),
        cmocka_unit_test(test_own_list),
        cmocka_unit_test(test_band_place),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
