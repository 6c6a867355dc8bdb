/* Occlusion: a pedestrian behind a vehicle gets a visible
 * fraction < 1 or no box; one in the open is fully visible with a box of the
 * projected height; one outside the image has no box. Also kinematics:
 * followers keep their gap behind a stopped car. */
#include "kinematics.h"
#include "render.h"

#include <cmath>

#include "world_test_util.h"

static cpw::Scenario make(const std::string &peds)
{
    /* ego at s = 0 (camera 1.2 m ahead of centre, 1.5 m up), a tall van
     * 15 m ahead in the same lane */
    return cpw::parse_scenario(scenario_doc(
        "[{\"id\":0,\"role\":\"ego\",\"lane\":0,\"s_m\":0,\"speed_mps\":0,\"camera\":true},"
        "{\"id\":1,\"role\":\"background\",\"lane\":0,\"s_m\":15,\"speed_mps\":0,\"height_m\":2.6,\"width_m\":2.2}]",
        peds));
}

static const cpw::SpriteSet g_sprites = synthetic_sprites();

static std::vector<cpw::GtPedestrian> render(const cpw::Scenario &sc)
{
    const cpw::SpriteSet &spr = g_sprites;
    cpw::World w(sc);
    cpw::Renderer r(sc, spr, cpw::make_ground_textures());
    cpw::RenderOutput out;
    r.render(w, 0, 1, out);
    assert_int_equal(out.bgr.cols, 640);
    return out.gt;
}

static void test_behind_vehicle(void **state)
{
    (void)state;
    /* lane 0 centre is offset -1.75; pedestrian right behind the van */
    auto gt = render(make("[{\"id\":5,\"path\":[[30,-1.75]]}]"));
    assert_int_equal(gt.size(), 1);
    print_message("behind: in_view %d visible %.3f\n", gt[0].in_view, gt[0].visible_fraction);
    assert_true(!gt[0].in_view || gt[0].visible_fraction < 1.0f);
    assert_true(gt[0].visible_fraction < 0.5f);
    assert_int_equal(gt[0].ped_id, 5);
}

static void test_partly_behind(void **state)
{
    (void)state;
    /* beside the van's edge: partly hidden */
    auto gt = render(make("[{\"id\":1,\"path\":[[30,1.0]]}]"));
    print_message("partly: in_view %d visible %.3f\n", gt[0].in_view, gt[0].visible_fraction);
    assert_true(gt[0].in_view);
    assert_true(gt[0].visible_fraction > 0.05f && gt[0].visible_fraction < 0.95f);
}

static void test_in_the_open(void **state)
{
    (void)state;
    /* on the left verge, 20 m ahead of and 6 m left of the camera, clear of the van */
    auto gt = render(make("[{\"id\":2,\"path\":[[21.2,4.25]]}]"));
    print_message("open: visible %.3f box %.1f %.1f %.1f %.1f\n", gt[0].visible_fraction, gt[0].box[0], gt[0].box[1],
                  gt[0].box[2], gt[0].box[3]);
    assert_true(gt[0].in_view);
    assert_true(gt[0].visible_fraction > 0.98f);
    /* height f * 1.7 / 20 = 47.1 px, foot on the ground line */
    assert_true(std::fabs(gt[0].box[3] - 47.11) < 0.2);
    assert_true(std::fabs(gt[0].box[1] + gt[0].box[3] - (239.5 + 554.256 * 1.5 / 20)) < 0.2);
    assert_true(std::fabs(gt[0].distance_m - std::hypot(20.0, 6.0)) < 1e-3);
    assert_true(gt[0].world[0] == 21.2 && gt[0].world[1] == 4.25);
}

static void test_out_of_view_and_clipped(void **state)
{
    (void)state;
    auto gt = render(make("[{\"id\":3,\"path\":[[-10,0]]},{\"id\":4,\"path\":[[11.2,-7.5]]}]"));
    assert_int_equal(gt.size(), 2);
    assert_false(gt[0].in_view); /* behind the camera */
    assert_true(gt[0].box[2] == 0 && gt[0].visible_fraction == 0);
    /* at the image's right edge (u = cx + f * 5.75 / 10 = 638.2, half width
     * about 16 px): clipped box, part outside the image */
    print_message("edge: visible %.3f box x %.1f w %.1f\n", gt[1].visible_fraction, gt[1].box[0], gt[1].box[2]);
    assert_true(gt[1].in_view);
    assert_true(gt[1].box[0] + gt[1].box[2] <= 640.0f);
    assert_true(gt[1].visible_fraction > 0.2f && gt[1].visible_fraction < 0.9f);
}

static void test_following_gap(void **state)
{
    (void)state;
    cpw::Scenario sc = cpw::parse_scenario(scenario_doc(
        "[{\"id\":0,\"lane\":0,\"s_m\":0,\"speed_mps\":15},{\"id\":1,\"lane\":0,\"s_m\":40,\"speed_mps\":0}]", "[]"));
    cpw::World w(sc);
    for (int i = 0; i < 200; ++i)
        w.step(0.1);
    double gap = w.vehicles()[1].s - w.vehicles()[0].s - 4.5;
    print_message("gap after 20 s: %.3f m, speed %.3f\n", gap, w.vehicles()[0].speed);
    assert_true(gap >= cpw::kMinGapM - 1e-9 && gap < cpw::kMinGapM + 0.5);
    assert_true(w.vehicles()[0].speed < 0.5);
    assert_true(w.tick() == 200 && std::fabs(w.time() - 20) < 1e-9);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_behind_vehicle),          cmocka_unit_test(test_partly_behind),
        cmocka_unit_test(test_in_the_open),             cmocka_unit_test(test_out_of_view_and_clipped),
        cmocka_unit_test(test_following_gap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
