/* Hostile files at cp-world's readers: scenario numbers that overflow to
 * infinity, a dataset that declares 1e8 ticks (nothing may be sized by the
 * declaration), file names that lead out of the dataset folder, numbers that
 * are undefined behaviour to cast, and oversized files. Each must be refused
 * with an error naming the field, or read within bounded memory. */
#include "dataset.h"
#include "live.h"
#include "simulation.h"

extern "C" {
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_limits.h"
}

#include <cjson/cJSON.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "world_test_util.h"

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
#define CP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CP_TEST_ASAN 1
#endif
#endif

namespace {

const char *kVehicles = "[{\"id\":0,\"role\":\"ego\",\"lane\":0,\"s_m\":0,\"speed_mps\":12,"
                        "\"camera\":{\"width\":160,\"height\":120}}]";
const cpw::SpriteSet g_sprites = synthetic_sprites();

bool scenario_refused(const std::string &peds, const std::string &field)
{
    try {
        (void)cpw::parse_scenario(scenario_doc(kVehicles, peds));
    } catch (const cpw::ScenarioError &e) {
        std::printf("refused: %s\n", e.what());
        return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
}

fs::path g_clean;   /* an exported dataset, copied per test */

fs::path fresh_copy(const char *tag)
{
    fs::path d = fs::temp_directory_path() / ("cpw_hostile_" + std::to_string(::getpid()) + "_" + tag);
    fs::remove_all(d);
    fs::copy(g_clean, d, fs::copy_options::recursive);
    return d;
}

/* Rewrites a JSON file of the dataset with edit(root). */
void edit_json(const fs::path &file, const std::function<void(cJSON *)> &edit)
{
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    cJSON *root = cJSON_Parse(ss.str().c_str());
    assert_non_null(root);
    edit(root);
    char *text = cJSON_PrintUnformatted(root);
    std::ofstream(file) << text;
    std::free(text);
    cJSON_Delete(root);
}

cJSON *first_image(cJSON *coco) { return cJSON_GetArrayItem(cJSON_GetObjectItem(coco, "images"), 0); }

void set_raw(cJSON *o, const char *key, const char *raw)
{
    cJSON_DeleteItemFromObject(o, key);
    cJSON_AddItemToObject(o, key, cJSON_CreateRaw(raw));
}

void set_str(cJSON *o, const char *key, const char *v)
{
    cJSON_DeleteItemFromObject(o, key);
    cJSON_AddStringToObject(o, key, v);
}

/* load_dataset must throw, naming `field`. */
void expect_refused(const fs::path &dir, const std::string &field)
{
    bool threw = false;
    try {
        (void)cpw::load_dataset(dir.string());
    } catch (const std::runtime_error &e) {
        std::printf("refused: %s\n", e.what());
        threw = std::string(e.what()).find(field) != std::string::npos;
    }
    assert_true(threw);
    fs::remove_all(dir);
}

long max_rss_kb()
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

} // namespace

static int setup(void **state)
{
    (void)state;
    cpw::Scenario sc = cpw::parse_scenario(scenario_doc(kVehicles, "[{\"id\":0,\"path\":[[30,0]]}]", "", "5"));
    g_clean = fs::temp_directory_path() / ("cpw_hostile_" + std::to_string(::getpid()) + "_clean");
    fs::remove_all(g_clean);
    cpw::Simulation sim(sc, g_sprites, 7);
    return cpw::run_export(sim, sc, g_clean.string(), 0) == 10 ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    fs::remove_all(g_clean);
    return 0;
}

/* A pedestrian path point of 1e999 (infinity once parsed) or far off the road. */
static void test_scenario_path_numbers(void **state)
{
    (void)state;
    assert_true(scenario_refused("[{\"id\":0,\"path\":[[1e999,0]]}]", "pedestrians[0].path[0][0]"));
    assert_true(scenario_refused("[{\"id\":0,\"path\":[[10,0],[20,-1e999]]}]", "pedestrians[0].path[1][1]"));
    assert_true(scenario_refused("[{\"id\":0,\"path\":[[1e6,0]]}]", "path[0][0]"));
    assert_true(scenario_refused("[{\"id\":0,\"path\":[[0,0]],\"speed_mps\":1e999}]", "speed_mps"));
    (void)cpw::parse_scenario(scenario_doc(kVehicles, "[{\"id\":0,\"path\":[[-99999,9999]]}]"));
}

/* ticks = 1e8 in dataset.json: read within a few MB (the reader used to size
 * three per-tick tables by it, about 7 GB, before reading anything), and a
 * short replay still publishes the frames that exist. */
static void test_declared_ticks_not_allocated(void **state)
{
    (void)state;
    fs::path d = fresh_copy("ticks");
    edit_json(d / "dataset.json", [](cJSON *r) { set_raw(r, "ticks", "100000000"); });
#ifndef CP_TEST_ASAN
    /* Cap the address space so the old behaviour fails fast instead of
     * paging the machine; the sanitizer's shadow memory needs it unbounded. */
    struct rlimit old_lim, lim;
    getrlimit(RLIMIT_AS, &old_lim);
    std::ifstream vm("/proc/self/status");
    long vm_kb = 0;
    for (std::string line; std::getline(vm, line);)
        if (line.rfind("VmSize:", 0) == 0)
            vm_kb = std::atol(line.c_str() + 7);
    lim = old_lim;
    lim.rlim_cur = static_cast<rlim_t>(vm_kb + 512 * 1024) * 1024;
    setrlimit(RLIMIT_AS, &lim);
#endif
    const long rss0 = max_rss_kb();
    bool ok = true;
    cpw::Dataset ds;
    try {
        ds = cpw::load_dataset(d.string());
    } catch (const std::exception &e) {
        std::printf("load failed: %s\n", e.what());
        ok = false;
    }
#ifndef CP_TEST_ASAN
    setrlimit(RLIMIT_AS, &old_lim);
#endif
    const long grew = max_rss_kb() - rss0;
    std::printf("ticks=1e8: loaded %d, max RSS +%ld kB, index of %zu ticks\n", ok, grew, ds.frames.size());
    assert_true(ok);
    assert_int_equal(ds.ticks, 100000000);
    assert_true(ds.frames.size() <= 10);
    assert_true(grew < 32 * 1024);
    lcm_t *lc = lcm_create("memq://");
    cpw::RunOptions opt;
    opt.realtime_factor = 0;
    opt.duration_s = 2;   /* 20 ticks: 10 with records, 10 past them */
    cpw::RunStats st;
    assert_int_equal(cpw::run_replay(ds, lc, opt, nullptr, &st), 0);
    assert_int_equal(st.ticks, 20);
    assert_int_equal(st.camera_ticks, 5);
    lcm_destroy(lc);
    fs::remove_all(d);
}

/* File names that lead out of the dataset folder. */
static void test_paths_confined(void **state)
{
    (void)state;
    fs::path d = fresh_copy("dotdot");
    edit_json(d / "cam_0.json", [](cJSON *r) { set_str(first_image(r), "file_name", "../../../../etc/passwd"); });
    expect_refused(d, "images[0].file_name");
    d = fresh_copy("abs");
    edit_json(d / "cam_0.json", [](cJSON *r) { set_str(first_image(r), "file_name", "/etc/passwd"); });
    expect_refused(d, "images[0].file_name");
    d = fresh_copy("coco");
    edit_json(d / "dataset.json", [](cJSON *r) {
        set_str(cJSON_GetArrayItem(cJSON_GetObjectItem(r, "cameras"), 0), "coco", "../outside.json");
    });
    expect_refused(d, "cameras[0].coco");
    d = fresh_copy("imgdir");
    edit_json(d / "dataset.json", [](cJSON *r) {
        set_str(cJSON_GetArrayItem(cJSON_GetObjectItem(r, "cameras"), 0), "images", "/tmp");
    });
    expect_refused(d, "cameras[0].images");
    /* A symbolic link inside the folder that points out of it. */
    d = fresh_copy("link");
    fs::create_symlink("/etc/passwd", d / "cam_0" / "escape.jpg");
    edit_json(d / "cam_0.json", [](cJSON *r) { set_str(first_image(r), "file_name", "escape.jpg"); });
    expect_refused(d, "images[0].file_name");
}

/* Numbers that would be undefined behaviour to cast, or are not finite. */
static void test_numbers_checked_before_casts(void **state)
{
    (void)state;
    const struct {
        const char *key, *raw, *field;
    } image_cases[] = {
        {"width", "1e300", "images[0].width"},   {"height", "-5", "images[0].height"},
        {"tick", "1e300", "images[0].tick"},      {"tick", "2.5", "images[0].tick"},
        {"frame_id", "-1e20", "images[0].frame_id"}, {"id", "1e30", "images[0].id"},
        {"speed_mps", "1e999", "images[0].speed_mps"},
    };
    for (const auto &c : image_cases) {
        fs::path d = fresh_copy("num");
        edit_json(d / "cam_0.json", [&](cJSON *r) { set_raw(first_image(r), c.key, c.raw); });
        expect_refused(d, c.field);
    }
    fs::path d = fresh_copy("vid");
    edit_json(d / "dataset.json", [](cJSON *r) {
        set_raw(cJSON_GetArrayItem(cJSON_GetObjectItem(r, "cameras"), 0), "vehicle_id", "1e12");
    });
    expect_refused(d, "cameras[0].vehicle_id");
    d = fresh_copy("ticks_inf");
    edit_json(d / "dataset.json", [](cJSON *r) { set_raw(r, "ticks", "1e999"); });
    expect_refused(d, "ticks");
    d = fresh_copy("fx");
    edit_json(d / "cam_0.json", [](cJSON *r) {
        set_raw(cJSON_GetObjectItem(first_image(r), "camera"), "fx", "1e999");
    });
    expect_refused(d, "camera.fx");
    d = fresh_copy("pose");
    {
        std::ofstream p(d / "poses.csv", std::ios::app);
        p << "3,0.3,0,1,nan,0,0,12,0,4.5,1.8\n";
    }
    expect_refused(d, "poses.csv");
}

/* A frame file larger than any JPEG the bus carries is not published. */
static void test_oversized_frame_file(void **state)
{
    (void)state;
    fs::path d = fresh_copy("big");
    fs::resize_file(d / "cam_0" / "000000.jpg", CP_MAX_JPEG_BYTES + 1);
    cpw::Dataset ds = cpw::load_dataset(d.string());
    lcm_t *lc = lcm_create("memq://");
    cpw::RunOptions opt;
    opt.realtime_factor = 0;
    cpw::RunStats st;
    assert_int_equal(cpw::run_replay(ds, lc, opt, nullptr, &st), CP_ERR_IO);
    assert_int_equal(st.ticks, 10);
    lcm_destroy(lc);
    fs::remove_all(d);
}

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scenario_path_numbers),
        cmocka_unit_test(test_declared_ticks_not_allocated),
        cmocka_unit_test(test_paths_confined),
        cmocka_unit_test(test_numbers_checked_before_casts),
        cmocka_unit_test(test_oversized_frame_file),
    };
    return cmocka_run_group_tests_name("world_hostile", tests, setup, teardown);
}
