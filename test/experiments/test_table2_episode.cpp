/* The episode generator: seeded and reproducible, different seeds and
 * indices differ, and every draw stays inside the documented distributions
 * (README "Episodes"), at least half of the pedestrians placed anywhere. */
#include <cmath>
#include <cstdio>

#include "episode.h"
#include "t2_test_util.h"

using namespace t2;

static bool same(const cpw::Scenario &a, const cpw::Scenario &b)
{
    if (a.vehicles.size() != b.vehicles.size() || a.pedestrians.size() != b.pedestrians.size() ||
        a.weather.visibility_m != b.weather.visibility_m || a.seed != b.seed)
        return false;
    for (std::size_t i = 0; i < a.vehicles.size(); ++i) {
        const auto &x = a.vehicles[i], &y = b.vehicles[i];
        if (x.id != y.id || x.lane != y.lane || x.s_m != y.s_m || x.speed_mps != y.speed_mps ||
            x.color_rgb != y.color_rgb)
            return false;
    }
    for (std::size_t i = 0; i < a.pedestrians.size(); ++i) {
        const auto &x = a.pedestrians[i], &y = b.pedestrians[i];
        if (x.path != y.path || x.speed_mps != y.speed_mps || x.height_m != y.height_m || x.sprite != y.sprite)
            return false;
    }
    return true;
}

static void test_reproducible(void **)
{
    for (int i = 0; i < 20; ++i) {
        EpisodeInfo a, b;
        const cpw::Scenario s1 = make_episode(7, i, a), s2 = make_episode(7, i, b);
        assert_true(same(s1, s2));
        assert_int_equal(a.density_level, b.density_level);
        assert_true(a.ego_speed_mps == b.ego_speed_mps);
    }
    /* Generating other episodes in between changes nothing (no hidden state). */
    EpisodeInfo a, b, c;
    const cpw::Scenario s1 = make_episode(7, 3, a);
    (void)make_episode(99, 11, c);
    const cpw::Scenario s2 = make_episode(7, 3, b);
    assert_true(same(s1, s2));
}

static void test_seeds_differ(void **)
{
    EpisodeInfo a, b, c;
    const cpw::Scenario s1 = make_episode(7, 0, a), s2 = make_episode(8, 0, b), s3 = make_episode(7, 1, c);
    assert_false(same(s1, s2));
    assert_false(same(s1, s3));
    assert_true(a.seed != b.seed && a.seed != c.seed);
}

static void test_distributions(void **)
{
    int anywhere = 0, total = 0, crossing = 0, sidewalk = 0;
    double vis_min = 1e9, vis_max = 0;
    for (int i = 0; i < 200; ++i) {
        EpisodeInfo in;
        const cpw::Scenario sc = make_episode(1, i, in);
        assert_int_equal(sc.vehicles.size(), kHelpers + 1);
        assert_int_equal(sc.vehicles[0].role, cpw::Role::Ego);
        assert_true(sc.pedestrians.size() >= 6 && sc.pedestrians.size() <= 12);
        assert_true(in.visibility_m >= 20 && in.visibility_m <= 60);
        vis_min = std::fmin(vis_min, in.visibility_m);
        vis_max = std::fmax(vis_max, in.visibility_m);
        assert_true(in.ego_speed_mps >= 0 && in.ego_speed_mps <= 12);
        assert_true(in.density_level >= 0 && in.density_level < kNumDensities);
        assert_false(sc.camera_staggered);
        assert_true(std::fabs(sc.camera_hz - 2.0) < 1e-12);
        for (std::size_t v = 1; v < sc.vehicles.size(); ++v) {
            const auto &h = sc.vehicles[v];
            assert_int_equal(h.id, (int)v);
            assert_true(h.s_m - kEgoStartS >= 8 && h.s_m - kEgoStartS <= 150);
            assert_true(h.speed_mps >= 0 && h.speed_mps <= 14);
            assert_true(h.has_camera);
            for (std::size_t u = 0; u < v; ++u)
                if (sc.vehicles[u].lane == h.lane)
                    assert_true(std::fabs(sc.vehicles[u].s_m - h.s_m) >= 7.0);
        }
        int any_here = 0;
        for (std::size_t p = 0; p < sc.pedestrians.size(); ++p) {
            const auto &pd = sc.pedestrians[p];
            for (const auto &pt : pd.path)
                assert_true(std::fabs(pt[1]) <= kHalfCorridorM + 1e-9);
            assert_true(pd.path[0][0] - kEgoStartS >= 15 && pd.path[0][0] - kEgoStartS <= 160);
            const PedKind k = in.ped_kinds[p];
            any_here += k == PedKind::Anywhere;
            crossing += k == PedKind::Crossing;
            sidewalk += k == PedKind::Sidewalk;
            if (k == PedKind::Sidewalk)
                assert_true(std::fabs(pd.path[0][1]) >= 5.5);
            if (k == PedKind::Crossing)
                assert_true(pd.path.size() == 1 || pd.path[0][0] == pd.path[1][0]);
        }
        assert_true(2 * any_here >= (int)sc.pedestrians.size());
        anywhere += any_here;
        total += (int)sc.pedestrians.size();
    }
    std::printf("# anywhere %d / %d, crossing %d, sidewalk %d, visibility %.1f..%.1f\n", anywhere, total, crossing,
                sidewalk, vis_min, vis_max);
    assert_true(crossing > 0 && sidewalk > 0);
    assert_true(vis_min < 25 && vis_max > 55);   /* the whole range is drawn */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reproducible),
        cmocka_unit_test(test_seeds_differ),
        cmocka_unit_test(test_distributions),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
