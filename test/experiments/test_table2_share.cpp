/* Object lists in the Table II experiment (tools/experiments/table2/
 * object_share.h) on a hand-built scene whose truth is projected through
 * the cameras here:
 *
 * - a list carries its detections' foot points where they are on the
 *   ground, referenced to the helper's vehicle, surest first, at most
 *   CP_MAX_LIST_OBJECTS; the camera rebuilt from its sensor information
 *   projects like the helper's own;
 * - a list is lost exactly when its common random number falls under
 *   1 - (1 - PER)^n for the n slots its air bytes occupy (worked out here
 *   from the model's one-slot PER), it arrives byte-exact otherwise, and it
 *   goes on the air only when its cost fits the grant;
 * - fused at the ego, a list of the helper's true boxes finds every region
 *   pedestrian in its view under both rules; a list whose pose is off by
 *   0.1 rad lands its objects elsewhere on the ground (the fusion uses the
 *   list's pose, not the scene's camera); a lost list adds nothing. */
#include <cmath>
#include <cstdio>
#include <cstring>

#include "c_deps.h"
#define _Static_assert static_assert
extern "C" {
#include "cpm_rules.h"
}
#undef _Static_assert
#include "evaluate.h"
#include "object_share.h"
#include "vehicle_camera.h"
#include "t2_test_util.h"

using namespace t2;

namespace {

constexpr int kHelper = 1;
const double kPed[][2] = {{160, 0}, {165, 3}, {175, -2}, {185, 5}, {200, 1}};
constexpr int kNPed = 5;

cpw::CameraSpec spec()
{
    cpw::CameraSpec s;
    s.hfov_deg = 45;
    s.pitch_deg = 2;
    return s;
}

/* The truth box of a 1.7 m pedestrian at (x, y) in cam; false when not in view. */
bool project(const cpd::Camera &cam, double x, double y, float box[4])
{
    double uf, vf, uh, vh;
    if (!cpd::world_to_pixel(cam, Eigen::Vector3d(x, y, 0), uf, vf) ||
        !cpd::world_to_pixel(cam, Eigen::Vector3d(x, y, 1.7), uh, vh))
        return false;
    const double h = vf - vh, w = 0.3 * h;
    if (uf - w / 2 < 0 || uf + w / 2 > cam.width || vh < 0 || vf > cam.height)
        return false;
    box[0] = static_cast<float>(uf - w / 2);
    box[1] = static_cast<float>(vh);
    box[2] = static_cast<float>(w);
    box[3] = static_cast<float>(h);
    return true;
}

/* Ego at (100, 0) heading 0; helper 1 at (140, -3.5) heading 0.05 rad; the
 * pedestrians of kPed, all in the region of interest. */
void make_scene(Scene &s)
{
    s = Scene();
    for (int i = 0; i < kNPed; ++i) {
        cpw::PedestrianSpec p;
        p.id = i;
        p.path.push_back({kPed[i][0], kPed[i][1]});
        s.sc.pedestrians.push_back(p);
    }
    s.info.index = 7;
    s.info.density_level = kNumDensities - 1;
    for (std::size_t f = 0; f < s.frames.size(); ++f) {
        TickFrames &tf = s.frames[f];
        tf.tick = static_cast<int>(f) * kTicksPerFrame;
        tf.states.resize(kVehicles);
        for (int v = 0; v < kVehicles; ++v) {
            cpw::StateRecord &st = tf.states[static_cast<std::size_t>(v)];
            st.vehicle_id = v;
            st.x = v == kHelper ? 140 : 100 + 3.0 * v;
            st.y = v == kHelper ? -3.5 : 0;
            st.heading_rad = v == kHelper ? 0.05 : 0;
            tf.cam[static_cast<std::size_t>(v)].cam = cpw::make_camera(spec(), cpw::Pose2{st.x, st.y, st.heading_rad});
        }
        for (int i = 0; i < kNPed; ++i) {
            tf.ped_xy.push_back({kPed[i][0], kPed[i][1]});
            cpw::GtPedestrian g;
            g.ped_id = i;
            g.visible_fraction = 1;
            g.in_view = project(tf.cam[kHelper].cam, kPed[i][0], kPed[i][1], g.box);
            if (g.in_view)
                tf.cam[kHelper].gt.push_back(g);
        }
    }
}

/* The helper's true boxes as detections (scores falling with the index,
 * reversed so the list must sort), plus one box in the sky. */
cpd::Detections truth_dets(const Scene &s)
{
    cpd::Detections d;
    const auto &gt = s.frames[0].cam[kHelper].gt;
    for (std::size_t j = 0; j < gt.size(); ++j) {
        cpd::Box b;
        b.x = gt[j].box[0];
        b.y = gt[j].box[1];
        b.w = gt[j].box[2];
        b.h = gt[j].box[3];
        b.score = 0.5f + 0.08f * static_cast<float>(j);
        (void)d.push(b);
    }
    cpd::Box sky;
    sky.x = 300;
    sky.y = 10;
    sky.w = 10;
    sky.h = 20;
    sky.score = 0.99f;
    (void)d.push(sky);
    return d;
}

void test_list_geometry(void **)
{
    Scene s;
    make_scene(s);
    const auto &gt = s.frames[0].cam[kHelper].gt;
    assert_int_equal(gt.size(), kNPed);   /* the scene is what the test means */
    const cpd::Detections d = truth_dets(s);
    cp_object_list_t l;
    build_list(s, 0, kHelper, d, l);
    assert_int_equal(objl_check(&l), OBJL_OK);
    assert_int_equal(l.n, kNPed);   /* the sky box is left out */
    assert_int_equal(l.src_id, kHelper);
    assert_true(std::fabs(l.ref_x - 140) < 1e-9 && std::fabs(l.ref_y + 3.5) < 1e-9);
    const cpd::Camera &cam = s.frames[0].cam[kHelper].cam;
    for (int k = 0; k < l.n; ++k) {
        if (k > 0)
            assert_true(l.objects[k].score <= l.objects[k - 1].score);
        /* the surest first: object k is truth box kNPed - 1 - k */
        const int j = kNPed - 1 - k;
        const int i = gt[static_cast<std::size_t>(j)].ped_id;
        double wx, wy;
        objl_world(&l, k, &wx, &wy);
        assert_true(std::hypot(wx - kPed[i][0], wy - kPed[i][1]) < 0.05);
        const cp_list_object_t &o = l.objects[k];
        assert_true(o.sigma_m > 0 && o.meas_delta_ms == 0 && !o.has_velocity);
        const auto &tb = gt[static_cast<std::size_t>(j)].box;
        assert_true(std::fabs(o.box[2] - tb[2]) <= 0.5f && std::fabs(o.box[3] - tb[3]) <= 0.5f);
    }
    /* The camera of the sensor information projects like the helper's. */
    const cpd::Camera lc = list_camera(l);
    /* The ego's boxes of the list: their foot points cast (as the ground
     * fusion does) onto the list's points, within a pixel of the truth. */
    cpd::Detections ld;
    list_detections(l, lc, ld);
    assert_int_equal(ld.n, l.n);
    for (int k = 0; k < l.n; ++k) {
        double wx, wy;
        objl_world(&l, k, &wx, &wy);
        Eigen::Vector3d g;
        const cpd::Box &b = ld[static_cast<std::size_t>(k)];
        assert_true(cpd::pixel_to_ground(cam, b.x + b.w / 2.0, b.y + b.h, g));
        assert_true(std::hypot(wx - g.x(), wy - g.y()) < 1e-3);
        const auto &tb = gt[static_cast<std::size_t>(kNPed - 1 - k)].box;
        assert_true(std::fabs(b.x - tb[0]) < 1.0f && std::fabs(b.y - tb[1]) < 1.0f);
    }
    for (const double *p : kPed) {
        for (double z : {0.0, 1.0}) {
            double u0, v0, u1, v1;
            assert_true(cpd::world_to_pixel(cam, Eigen::Vector3d(p[0], p[1], z), u0, v0));
            assert_true(cpd::world_to_pixel(lc, Eigen::Vector3d(p[0], p[1], z), u1, v1));
            assert_true(std::fabs(u0 - u1) < 1e-3 && std::fabs(v0 - v1) < 1e-3);
        }
    }
    /* At most CP_MAX_LIST_OBJECTS, the surest kept. */
    cpd::Detections many;
    for (int k = 0; k < 30; ++k) {
        cpd::Box b = d[static_cast<std::size_t>(k % kNPed)];
        b.score = 0.3f + 0.02f * static_cast<float>(k);
        (void)many.push(b);
    }
    build_list(s, 0, kHelper, many, l);
    assert_int_equal(l.n, CP_MAX_LIST_OBJECTS);
    assert_true(std::fabs(l.objects[CP_MAX_LIST_OBJECTS - 1].score - (0.3f + 0.02f * 6)) < 1e-6);
}

void test_list_loss(void **)
{
    LinkModel link;
    std::string err;
    assert_int_equal(link.init(err), 0);
    Scene s;
    make_scene(s);
    cp_object_list_t l, got;
    build_list(s, 0, kHelper, truth_dets(s), l);
    assert_int_equal(l.n, kNPed);
    const int lvl = kNumDensities - 1;
    /* A distance where one slot is lost often, but not always. */
    double dist = 10, per = 0;
    while (dist < 1000 && (per = link.slot_per(lvl, dist)) < 0.15)
        dist += 5;
    assert_true(per >= 0.15 && per < 0.9);
    const int air = 114 + 40 * kNPed;         /* docs/object_lists.md */
    const int blocks = (air * 8 + 1543) / 1544;   /* 2 slots of 1544 bits */
    assert_int_equal(blocks, 2);
    const double p_loss = 1 - std::pow(1 - per, blocks);
    const uint64_t seed = 99;
    int lost = 0, differs_from_fragment0 = 0;
    const int N = 4000;
    for (int tick = 0; tick < N; ++tick) {
        std::memset(&got, 0, sizeof got);
        const ListDelivery d = deliver_list(link, seed, s.info, 3, tick, dist, 1, l, got);
        assert_true(d.fits);
        assert_int_equal(d.air_bytes, air);
        assert_int_equal(d.blocks, blocks);
        const double u = crn_uniform(seed, s.info.index, 3, tick, CP_MAX_FRAGMENTS);
        assert_int_equal(d.lost, u < p_loss);
        lost += d.lost;
        differs_from_fragment0 += d.lost != (crn_uniform(seed, s.info.index, 3, tick, 0) < p_loss);
        cpd::Detections dets;
        cpd::Camera cam;
        const Source src = list_source(3, d, got, dets, cam);
        if (d.lost) {
            assert_null(src.dets);
        } else {
            assert_int_equal(got.n, l.n);
            assert_memory_equal(got.objects, l.objects, sizeof l.objects[0] * static_cast<std::size_t>(l.n));
            assert_non_null(src.dets);
            assert_ptr_equal(src.camera, &cam);
            assert_int_equal(dets.n, l.n);
        }
    }
    const double sd = std::sqrt(p_loss * (1 - p_loss) / N);
    std::printf("list loss %.4f at %.0f m (one slot %.4f, two %.4f)\n", static_cast<double>(lost) / N, dist, per, p_loss);
    assert_true(std::fabs(static_cast<double>(lost) / N - p_loss) < 5 * sd);
    assert_true(differs_from_fragment0 > 0);   /* its own draw, not fragment 0's */
    /* The grant: a list goes on the air only when its cost fits 5 periods. */
    cpd::Detections many;
    for (int k = 0; k < CP_MAX_LIST_OBJECTS; ++k)
        (void)many.push(truth_dets(s)[static_cast<std::size_t>(k % kNPed)]);
    build_list(s, 0, kHelper, many, l);
    assert_int_equal(l.n, CP_MAX_LIST_OBJECTS);   /* 1074 bytes: 6 slots, 8 in whole resources */
    ListDelivery d = deliver_list(link, seed, s.info, 3, 0, 10, 1, l, got);
    assert_false(d.fits);
    assert_false(d.arrived());
    d = deliver_list(link, seed, s.info, 3, 0, 10, 2, l, got);
    assert_true(d.fits);
    assert_int_equal(d.blocks, 6);
    d = deliver_list(link, seed, s.info, 3, 0, 10, 0, l, got);
    assert_false(d.fits);
}

/* The experiment sends every list in full, one per frame: what the
 * generation rules decide for lists of per-list ids 500 ms apart. */
void test_lists_follow_the_rules(void **)
{
    Scene s;
    make_scene(s);
    cpm_rules_t r;
    cpm_rules_init(&r);
    cp_object_list_t l;
    uint8_t inc[CP_MAX_LIST_OBJECTS];
    const cpd::Detections d = truth_dets(s);
    for (int f = 0; f < kFrameTicks; ++f) {
        cpd::Detections df;   /* a changing count: the first 1 + f % 5 boxes */
        for (int k = 0; k <= f % kNPed; ++k)
            (void)df.push(d[static_cast<std::size_t>(k)]);
        build_list(s, f, kHelper, df, l);
        const int64_t now = static_cast<int64_t>(s.frames[static_cast<std::size_t>(f)].tick) * 100 * 1000000LL;
        assert_int_equal(cpm_rules_decide(&r, &l, now, inc), l.n);
        cpm_rules_sent(&r, &l, inc, now);
    }
}

void test_list_fusion(void **)
{
    Scene s;
    make_scene(s);
    cp_object_list_t l;
    build_list(s, 0, kHelper, truth_dets(s), l);
    cpd::Detections none, dets;
    cpd::Camera cam;
    ListDelivery ok;
    ok.fits = true;
    Source src[2] = {{kEgoId, &none, nullptr}, list_source(kHelper, ok, l, dets, cam)};
    Acc a;
    assert_int_equal(eval_tick(s, 0, src, 2, a, nullptr), 0);
    assert_int_equal(a.n_roi, kNPed);
    assert_int_equal(a.tp, kNPed);     /* oracle: the boxes against the helper's truth */
    assert_int_equal(a.g_tp, kNPed);   /* ground: every object at its pedestrian */
    assert_int_equal(a.g_det, kNPed);
    /* The list's pose is what the ego fuses with: off by 0.1 rad, the
     * objects 20-60 m out land 2-6 m away and match nobody. */
    cp_object_list_t off = l;
    off.heading_rad += 0.1f;
    Source src_off[2] = {{kEgoId, &none, nullptr}, list_source(kHelper, ok, off, dets, cam)};
    Acc b;
    assert_int_equal(eval_tick(s, 0, src_off, 2, b, nullptr), 0);
    assert_int_equal(b.tp, kNPed);     /* the oracle scores boxes, pose or not */
    assert_int_equal(b.g_tp, 0);
    /* A lost list: nothing of the helper. */
    ListDelivery lost;
    lost.fits = true;
    lost.lost = true;
    Source src_lost[2] = {{kEgoId, &none, nullptr}, list_source(kHelper, lost, l, dets, cam)};
    Acc c;
    assert_int_equal(eval_tick(s, 0, src_lost, 2, c, nullptr), 0);
    assert_int_equal(c.tp, 0);
    assert_int_equal(c.g_tp, 0);
}

} // namespace

int main()
{
    const CMUnitTest tests[] = {
        cmocka_unit_test(test_list_geometry),
        cmocka_unit_test(test_list_loss),
        cmocka_unit_test(test_lists_follow_the_rules),
        cmocka_unit_test(test_list_fusion),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
