/* Fusion and evaluation with the fixed denominator on hand-built frames:
 * the oracle rule counts a region pedestrian found by any fused source,
 * pedestrians outside the region never count, only the sources passed are
 * fused, and (randomised, seed printed) the ego alone never beats the ego
 * with helpers, and the count equals the union of per-source found sets. */
#include <bitset>
#include <cstdio>

#include "c_deps.h"
#include "evaluate.h"
#include "t2_test_util.h"

using namespace t2;

static cpw::GtPedestrian gt(int id, float x, float y, float w, float h, float vis = 1.0f)
{
    cpw::GtPedestrian g;
    g.ped_id = id;
    g.in_view = true;
    g.box[0] = x;
    g.box[1] = y;
    g.box[2] = w;
    g.box[3] = h;
    g.visible_fraction = vis;
    return g;
}

static cpd::Box box(float x, float y, float w, float h, float score = 0.9f)
{
    cpd::Box b;
    b.x = x;
    b.y = y;
    b.w = w;
    b.h = h;
    b.score = score;
    return b;
}

/* Four pedestrians: 0 and 1 in the region, 2 too far ahead, 3 off the road. */
static void make_scene(Scene &s)
{
    s = Scene();
    const double px[4] = {130, 150, 250, 120}, py[4] = {0, 3, 0, 20};
    for (int i = 0; i < 4; ++i) {
        cpw::PedestrianSpec p;
        p.id = i;
        p.path.push_back({px[i], py[i]});
        s.sc.pedestrians.push_back(p);
    }
    cpw::CameraSpec spec;
    spec.hfov_deg = 45;
    for (TickFrames &tf : s.frames) {
        for (int v = 0; v < kVehicles; ++v)
            tf.cam[static_cast<std::size_t>(v)].cam = cpw::make_camera(spec, cpw::Pose2{100.0 + 10.0 * v, 0, 0});
        for (int i = 0; i < 4; ++i)
            tf.ped_xy.push_back({px[i], py[i]});
    }
}

static void test_oracle_fixed_denominator(void **)
{
    Scene s;
    make_scene(s);
    TickFrames &tf = s.frames[0];
    tf.cam[0].gt = {gt(0, 300, 200, 20, 50), gt(1, 400, 200, 10, 25)};
    tf.cam[1].gt = {gt(1, 100, 150, 60, 150), gt(0, 10, 100, 5, 10)};
    tf.cam[2].gt = {gt(2, 300, 180, 40, 100), gt(3, 500, 200, 30, 80)};
    cpd::Detections de, d1, d2;
    de.push(box(301, 201, 20, 50));                  /* ego finds ped 0 */
    d1.push(box(102, 152, 60, 148));                 /* helper 1 finds ped 1 */
    d2.push(box(300, 180, 40, 100));                 /* helper 2: ped 2 (outside the region) */
    d2.push(box(500, 200, 30, 80));                  /* and ped 3 (off the road) */
    d2.push(box(10, 10, 30, 30, 0.5f));              /* and a false positive */
    Acc a;
    Source ego[] = {{0, &de}};
    assert_int_equal(eval_tick(s, 0, ego, 1, a, nullptr), 0);
    assert_int_equal(a.n_roi, 2);
    assert_int_equal(a.tp, 1);
    assert_int_equal(a.n_det, 1);
    Acc b;
    Source two[] = {{0, &de}, {1, &d1}};
    assert_int_equal(eval_tick(s, 0, two, 2, b, nullptr), 0);
    assert_int_equal(b.n_roi, 2);
    assert_int_equal(b.tp, 2);
    Acc c;
    Source three[] = {{0, &de}, {1, &d1}, {2, &d2}};
    assert_int_equal(eval_tick(s, 0, three, 3, c, nullptr), 0);
    assert_int_equal(c.n_roi, 2);       /* the same denominator whoever is fused */
    assert_int_equal(c.tp, 2);          /* peds 2 and 3 are outside the region */
    assert_int_equal(c.tp_all, 4);      /* but real pedestrians: not false alarms */
    assert_int_equal(c.n_det, 5);
    assert_int_equal(c.hits.size(), 3); /* two region hits and one false positive */
    /* A helper that is not passed is not fused. */
    Acc d;
    Source skip[] = {{0, &de}, {2, &d2}};
    assert_int_equal(eval_tick(s, 0, skip, 2, d, nullptr), 0);
    assert_int_equal(d.tp, 1);
    /* Per-source found sets. */
    assert_true(found_mask(s, 0, ego[0]) == 1u);
    assert_true(found_mask(s, 0, two[1]) == 2u);
    assert_true(found_mask(s, 0, three[2]) == 0u);
    assert_true(roi_mask(s, 0) == 3u);
    /* A barely visible pedestrian (ignored in that view) is no hit there. */
    tf.cam[1].gt[0].visible_fraction = 0.1f;
    Acc e;
    assert_int_equal(eval_tick(s, 0, two, 2, e, nullptr), 0);
    assert_int_equal(e.tp, 1);
    assert_int_equal(e.n_roi, 2);
}

static void test_random_property(void **)
{
    const uint64_t seed = 20240601;
    std::printf("# seed %llu\n", static_cast<unsigned long long>(seed));
    cp_rng_t r;
    cp_rng_seed(&r, seed);
    Scene s;
    make_scene(s);
    TickFrames &tf = s.frames[0];
    for (int trial = 0; trial < 300; ++trial) {
        cpd::Detections dets[4];
        for (int v = 0; v < 4; ++v) {
            auto &g = tf.cam[static_cast<std::size_t>(v)].gt;
            g.clear();
            for (int p = 0; p < 4; ++p)
                if (cp_rng_uniform(&r) < 0.7) {
                    const float x = static_cast<float>(cp_rng_range(&r, 0, 600)), h = static_cast<float>(cp_rng_range(&r, 10, 200));
                    g.push_back(gt(p, x, 150, h / 2.5f, h, cp_rng_uniform(&r) < 0.1 ? 0.2f : 1.0f));
                    if (cp_rng_uniform(&r) < 0.5) {   /* detected, more or less well */
                        const float j = static_cast<float>(cp_rng_uniform(&r) * 0.4 * h);
                        dets[v].push(box(x + j, 150, h / 2.5f, h, static_cast<float>(cp_rng_uniform(&r))));
                    }
                }
            if (cp_rng_uniform(&r) < 0.3)
                dets[v].push(box(static_cast<float>(cp_rng_range(&r, 0, 600)), 20, 30, 60, 0.3f));
        }
        Source src[4] = {{0, &dets[0]}, {1, &dets[1]}, {2, &dets[2]}, {3, &dets[3]}};
        Acc alone, all;
        assert_int_equal(eval_tick(s, 0, src, 1, alone, nullptr), 0);
        assert_int_equal(eval_tick(s, 0, src, 4, all, nullptr), 0);
        assert_true(alone.tp <= all.tp);
        assert_true(alone.n_roi == all.n_roi);
        assert_true(all.tp <= all.n_roi);
        uint64_t u = 0;
        for (const Source &x : src)
            u |= found_mask(s, 0, x);
        assert_int_equal(static_cast<int64_t>(std::bitset<64>(u & roi_mask(s, 0)).count()), all.tp);
        assert_true(all.iou_sum <= static_cast<double>(all.tp) + 1e-9 && all.iou_sum >= 0.5 * static_cast<double>(all.tp));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_oracle_fixed_denominator),
        cmocka_unit_test(test_random_property),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
