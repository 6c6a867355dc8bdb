/* Export then replay publishes the same frames (byte-identical JPEG) and the
 * same ground truth as live mode, over memq://. Live and
 * replay runs are unpaced (realtime factor 0). */
#include "dataset.h"
#include "live.h"
#include "simulation.h"

#include "cp_decode_safe.h"
#include "cp_ground_truth_t.h"
#include "cp_vehicle_state_t.h"
#include "cp_lcm.h"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "world_test_util.h"

namespace fs = std::filesystem;

struct Capture {
    std::vector<std::string> cam_ch, gt_ch, st_ch;
    std::vector<cp_camera_frame_t> cams;
    std::vector<std::vector<uint8_t>> jpegs;
    std::vector<cp_ground_truth_t> gts;
    std::vector<cp_vehicle_state_t> states;
    int bad = 0;
};

static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    Capture &c = *static_cast<Capture *>(u);
    std::string name(ch);
    if (name.rfind("CAM_", 0) == 0) {
        cp_camera_frame_t m;
        if (cp_camera_frame_t_decode_safe(rb->data, (int)rb->data_size, &m) < 0) {
            ++c.bad;
            return;
        }
        c.jpegs.emplace_back(m.jpeg, m.jpeg + m.jpeg_size);
        cp_camera_frame_t_decode_cleanup(&m);
        m.jpeg = nullptr;
        c.cams.push_back(m);
        c.cam_ch.push_back(name);
    } else if (name.rfind("GT_", 0) == 0) {
        cp_ground_truth_t m;
        if (cp_ground_truth_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
            ++c.bad;
            return;
        }
        c.gts.push_back(m);
        c.gt_ch.push_back(name);
    } else if (name.rfind("VEH_STATE_", 0) == 0) {
        cp_vehicle_state_t m;
        if (cp_vehicle_state_t_decode(rb->data, 0, (int)rb->data_size, &m) < 0) {
            ++c.bad;
            return;
        }
        c.states.push_back(m);
        c.st_ch.push_back(name);
    }
}

static const char *kVehicles =
    "[{\"id\":0,\"role\":\"ego\",\"lane\":0,\"s_m\":0,\"speed_mps\":12,"
    "\"camera\":{\"width\":160,\"height\":120}},"
    "{\"id\":4,\"role\":\"helper\",\"lane\":1,\"s_m\":20,\"speed_mps\":8,"
    "\"camera\":{\"width\":160,\"height\":120,\"jpeg_quality\":80}},"
    "{\"id\":9,\"role\":\"background\",\"lane\":0,\"s_m\":35,\"speed_mps\":6}]";
static const char *kPeds = "[{\"id\":0,\"path\":[[40,-5],[44,-5]],\"speed_mps\":1.2},"
                           "{\"id\":1,\"path\":[[60,4]]},{\"id\":2,\"path\":[[-20,0]]}]";

static const cpw::SpriteSet g_sprites = synthetic_sprites();

static void run_live_capture(const cpw::Scenario &sc, Capture &cap)
{
    lcm_t *lc = lcm_create("memq://");
    assert_non_null(lc);
    lcm_subscription_t *sub = lcm_subscribe(lc, ".*", on_msg, &cap);
    cpw::Simulation sim(sc, g_sprites, 7);
    cpw::RunOptions opt;
    opt.realtime_factor = 0;
    cpw::RunStats st;
    assert_int_equal(cpw::run_live(sim, lc, opt, nullptr, &st), 0);
    (void)cp_lcm_handle_until(lc, cp_mono_now() + 2 * CP_NS_PER_S, nullptr);
    assert_int_equal(st.ticks, 10);
    (void)lcm_unsubscribe(lc, sub);
    lcm_destroy(lc);
}

static void test_export_replay_identical(void **state)
{
    (void)state;
    std::string doc = scenario_doc(kVehicles, kPeds, "\"weather\":{\"visibility_m\":60},", "5");
    cpw::Scenario sc = cpw::parse_scenario(doc);

    Capture live;
    run_live_capture(sc, live);
    /* 10 ticks x 3 vehicles; camera at 5 Hz: 5 frames x 2 cameras */
    assert_int_equal(live.states.size(), 30);
    assert_int_equal(live.cams.size(), 10);
    assert_int_equal(live.gts.size(), 10);
    assert_int_equal(live.bad, 0);

    fs::path dir = fs::temp_directory_path() / ("cpw_test_replay_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    {
        cpw::Simulation sim(sc, g_sprites, 7);
        long ticks = cpw::run_export(sim, sc, dir.string(), 0);
        assert_int_equal(ticks, 10);
    }
    assert_true(fs::exists(dir / "cam_0" / "000004.jpg"));
    assert_true(fs::exists(dir / "cam_4.json") && fs::exists(dir / "poses.csv") && fs::exists(dir / "scenario.json"));

    cpw::Dataset ds = cpw::load_dataset(dir.string());
    assert_int_equal(ds.ticks, 10);
    Capture rep;
    lcm_t *lc = lcm_create("memq://");
    lcm_subscription_t *sub = lcm_subscribe(lc, ".*", on_msg, &rep);
    cpw::RunOptions opt;
    opt.realtime_factor = 0;
    cpw::RunStats st;
    assert_int_equal(cpw::run_replay(ds, lc, opt, nullptr, &st), 0);
    (void)cp_lcm_handle_until(lc, cp_mono_now() + 2 * CP_NS_PER_S, nullptr);
    (void)lcm_unsubscribe(lc, sub);
    lcm_destroy(lc);

    assert_int_equal(rep.cams.size(), live.cams.size());
    assert_int_equal(rep.gts.size(), live.gts.size());
    assert_int_equal(rep.states.size(), live.states.size());
    int in_view = 0;
    for (size_t i = 0; i < live.cams.size(); ++i) {
        assert_string_equal(rep.cam_ch[i].c_str(), live.cam_ch[i].c_str());
        assert_true(rep.jpegs[i] == live.jpegs[i]); /* byte-identical JPEG */
        const cp_camera_frame_t &a = live.cams[i], &b = rep.cams[i];
        assert_true(a.frame_id == b.frame_id && a.seq == b.seq && a.vehicle_id == b.vehicle_id);
        assert_true(a.sim_time_s == b.sim_time_s && a.speed_mps == b.speed_mps);
        assert_int_equal(std::memcmp(&a.camera, &b.camera, sizeof a.camera), 0);
        const cp_ground_truth_t &g = live.gts[i], &h = rep.gts[i];
        assert_string_equal(rep.gt_ch[i].c_str(), live.gt_ch[i].c_str());
        assert_true(g.frame_id == h.frame_id && g.seq == h.seq && g.n == h.n && g.n == 3);
        assert_true(g.sim_time_s == h.sim_time_s && g.visibility_m == h.visibility_m);
        for (int k = 0; k < g.n; ++k) {
            const cp_gt_pedestrian_t &p = g.pedestrians[k], &q = h.pedestrians[k];
            assert_true(p.ped_id == q.ped_id && p.in_view == q.in_view);
            assert_int_equal(std::memcmp(p.box, q.box, sizeof p.box), 0);
            assert_true(p.visible_fraction == q.visible_fraction && p.distance_m == q.distance_m);
            assert_int_equal(std::memcmp(p.world, q.world, sizeof p.world), 0);
            in_view += p.in_view;
        }
    }
    assert_true(in_view > 0); /* the comparison covered real boxes */
    for (size_t i = 0; i < live.states.size(); ++i) {
        const cp_vehicle_state_t &a = live.states[i], &b = rep.states[i];
        assert_string_equal(rep.st_ch[i].c_str(), live.st_ch[i].c_str());
        assert_true(a.seq == b.seq && a.vehicle_id == b.vehicle_id && a.role == b.role && a.lane == b.lane);
        assert_true(a.sim_time_s == b.sim_time_s && a.x == b.x && a.y == b.y && a.heading_rad == b.heading_rad);
        assert_true(a.speed_mps == b.speed_mps && a.length_m == b.length_m && a.width_m == b.width_m);
    }
    fs::remove_all(dir);
}

static void test_export_refuses_nonempty_dir(void **state)
{
    (void)state;
    cpw::Scenario sc = cpw::parse_scenario(scenario_doc(kVehicles, kPeds));
    fs::path dir = fs::temp_directory_path() / ("cpw_test_nonempty_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    { std::FILE *f = std::fopen((dir / "x").c_str(), "w"); assert_non_null(f); std::fclose(f); }
    cpw::Simulation sim(sc, g_sprites, 7);
    bool threw = false;
    try {
        (void)cpw::run_export(sim, sc, dir.string(), 1);
    } catch (const std::runtime_error &) {
        threw = true;
    }
    assert_true(threw);
    bool threw2 = false;
    try {
        (void)cpw::load_dataset(dir.string()); /* no dataset.json */
    } catch (const std::runtime_error &e) {
        threw2 = std::string(e.what()).find("dataset.json") != std::string::npos;
    }
    assert_true(threw2);
    fs::remove_all(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_export_replay_identical),
        cmocka_unit_test(test_export_refuses_nonempty_dir),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
