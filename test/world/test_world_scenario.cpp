/* Scenario files with errors are rejected naming the field:
 * unknown keys, negative speeds, overlapping vehicles, and more; the paper
 * presets load. */
#include "scenario.h"

#include <cstdlib>
#include <string>

#include "world_test_util.h"

static const std::string kCar = "{\"id\":0,\"role\":\"ego\",\"lane\":0,\"s_m\":0,\"speed_mps\":5,\"camera\":true}";

static std::string error_of(const std::string &doc)
{
    try {
        (void)cpw::parse_scenario(doc);
    } catch (const cpw::ScenarioError &e) {
        return e.what();
    }
    return "";
}

static void expect_error(const std::string &doc, const std::string &starts)
{
    std::string e = error_of(doc);
    print_message("error: %s\n", e.c_str());
    assert_true(e.rfind(starts, 0) == 0);
}

static void test_valid(void **state)
{
    (void)state;
    cpw::Scenario sc = cpw::parse_scenario(scenario_doc("[" + kCar + "]", "[{\"id\":3,\"path\":[[20,-5]]}]"));
    assert_int_equal(sc.vehicles.size(), 1);
    assert_true(sc.vehicles[0].has_camera);
    assert_int_equal(sc.vehicles[0].camera.width, 640);
    assert_true(sc.vehicles[0].camera.hfov_deg == 60);
    assert_true(sc.pedestrians[0].height_m == 1.7);
    assert_true(sc.camera_hz == 10);
}

static void test_unknown_keys(void **state)
{
    (void)state;
    expect_error(scenario_doc("[" + kCar + "]", "[]", "\"speed\":3,"), "speed: unknown key");
    expect_error(scenario_doc("[{\"id\":0,\"speed_mph\":5}]", "[]"), "vehicles[0].speed_mph: unknown key");
    expect_error(scenario_doc("[{\"id\":0,\"camera\":{\"fov\":60}}]", "[]"), "vehicles[0].camera.fov: unknown key");
    expect_error(scenario_doc("[" + kCar + "]", "[{\"id\":1,\"path\":[[1,2]],\"colour\":1}]"),
                 "pedestrians[0].colour: unknown key");
    expect_error(scenario_doc("[" + kCar + "]", "[]", "\"weather\":{\"fog\":30},"), "weather.fog: unknown key");
}

static void test_negative_speeds(void **state)
{
    (void)state;
    expect_error(scenario_doc("[" + kCar + ",{\"id\":1,\"lane\":1,\"speed_mps\":-3}]", "[]"),
                 "vehicles[1].speed_mps: must be >= 0");
    expect_error(scenario_doc("[" + kCar + "]", "[{\"id\":1,\"path\":[[1,2]],\"speed_mps\":-1}]"),
                 "pedestrians[0].speed_mps: must be >= 0");
}

static void test_overlapping_vehicles(void **state)
{
    (void)state;
    /* two 4.5 m cars 3 m apart in one lane */
    expect_error(scenario_doc("[" + kCar + ",{\"id\":1,\"lane\":0,\"s_m\":3}]", "[]"), "vehicles[1].s_m: overlaps vehicles[0]");
    /* the same spacing in different lanes is fine */
    assert_true(error_of(scenario_doc("[" + kCar + ",{\"id\":1,\"lane\":1,\"s_m\":3}]", "[]")).empty());
    expect_error(scenario_doc("[" + kCar + ",{\"id\":0,\"lane\":1,\"s_m\":30}]", "[]"), "vehicles[1].id: duplicate id");
}

static void test_other_errors(void **state)
{
    (void)state;
    expect_error("{\"format\":\"cpobu-scenario\",\"vehicles\":[]}", "version: missing");
    expect_error(scenario_doc("[" + kCar + "]", "[]", "", "20"), "camera_hz: must be <= rate_hz");
    expect_error(scenario_doc("[" + kCar + "]", "[]", "\"seed\":3,"), "seed: duplicate key");
    expect_error(scenario_doc("[{\"id\":0,\"lane\":2}]", "[]"), "vehicles[0].lane: must be < road.lanes");
    expect_error(scenario_doc("[{\"id\":0,\"role\":\"boss\"}]", "[]"), "vehicles[0].role: must be");
    expect_error(scenario_doc("[" + kCar + "]", "[{\"id\":1}]"), "pedestrians[0].path: missing");
    expect_error(scenario_doc("[" + kCar + "]", "[{\"id\":1,\"path\":[[1]]}]"), "pedestrians[0].path[0]: must be");
    expect_error(scenario_doc("[" + kCar + "]", "[]", "\"road\":{\"type\":\"curved\"},"), "road.curve: missing");
    expect_error(scenario_doc("[" + kCar + "]", "[]", "\"weather\":{\"visibility_m\":\"thick\"},"),
                 "weather.visibility_m: must be a number");
    expect_error("{\"format\":\"cpobu-scenario\",\"version\":2,\"vehicles\":[" + kCar + "]}",
                 "version: unsupported version 2");
    expect_error("{\"format\": \"cpobu-scenario\", ", "(json): syntax error");
}

static void test_presets_load(void **state)
{
    (void)state;
    const char *src = std::getenv("CPOBU_SOURCE_DIR");
    assert_non_null(src);
    for (const char *n : {"paper_foggy", "paper_curve", "paper_n10"}) {
        cpw::Scenario sc = cpw::load_scenario(std::string(src) + "/tools/scenarios/" + n + ".json");
        assert_string_equal(sc.name.c_str(), n);
        int ego = 0, helpers = 0;
        for (const auto &v : sc.vehicles) {
            ego += v.role == cpw::Role::Ego;
            helpers += v.role == cpw::Role::Helper;
        }
        assert_int_equal(ego, 1);
        assert_true(helpers >= 1 && !sc.pedestrians.empty());
        if (std::string(n) == "paper_n10")
            assert_int_equal(helpers, 10);
    }
    /* a missing file is named */
    try {
        (void)cpw::load_scenario("/nonexistent/x.json");
        fail();
    } catch (const cpw::ScenarioError &e) {
        assert_true(std::string(e.what()).find("/nonexistent/x.json") == 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid),          cmocka_unit_test(test_unknown_keys),
        cmocka_unit_test(test_negative_speeds), cmocka_unit_test(test_overlapping_vehicles),
        cmocka_unit_test(test_other_errors),   cmocka_unit_test(test_presets_load),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
