/* Scenario files of cp-world: format "cpobu-scenario", version 1, JSON read
 * with libcjson. The format is documented in tools/world/README.md. Every
 * error names the field ("vehicles[2].speed_mps: must be >= 0, got -3"). */
#ifndef CPW_SCENARIO_H
#define CPW_SCENARIO_H

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace cpw {

constexpr int kScenarioVersion = 1;
constexpr int kMaxWorldVehicles = 64;     /* = CP_MAX_VEHICLES */
constexpr int kMaxWorldPedestrians = 64;  /* = cp_ground_truth_t MAX_PEDESTRIANS */

struct ScenarioError : std::runtime_error {
    explicit ScenarioError(const std::string &m) : std::runtime_error(m) {}
};

enum class RoadKind { Straight, Curved };
enum class Role { Helper = 0, Ego = 1, Background = 2 }; /* = vehicle_state_t ROLE_* */
enum class Light { Day, Night };

struct RoadSpec {
    RoadKind kind = RoadKind::Straight;
    double length_m = 400;       /* road ends here (rendered as field beyond) */
    int lanes = 2;
    double lane_width_m = 3.5;
    double shoulder_m = 1.0;
    double curve_start_m = 60;   /* curved: straight until here, then the arc */
    double curve_radius_m = 80;
    double curve_angle_deg = 90; /* arc length = radius * angle */
    int curve_dir = 1;           /* +1 left, -1 right */
};

struct WeatherSpec {
    double visibility_m = 0;     /* Koschmieder visibility; 0 = clear (no fog) */
    Light light = Light::Day;
    std::array<double, 3> airlight_rgb{{205, 208, 212}}; /* fog colour, 0..255 */
    double night_ambient = 0.12;     /* scene light at night vs day */
    double headlight_range_m = 35;   /* headlights' useful reach at night */
    double noise_sigma = 1.5;        /* sensor noise by day, 0..255 units */
    double night_noise_sigma = 7.0;
};

struct CameraSpec {
    bool enabled = true;
    int width = 640, height = 480;
    double hfov_deg = 60;
    double mount_x_m = 1.2, mount_y_m = 0, mount_z_m = 1.5; /* in the vehicle frame */
    double pitch_deg = 0;        /* positive looks down */
    double yaw_deg = 0;          /* positive looks left */
    double exposure_s = 0.01;
    double pixel_m = 3.0e-6;     /* sensor pixel pitch Q */
    int jpeg_quality = 90;
};

struct VehicleSpec {
    int id = 0;
    Role role = Role::Helper;
    int lane = 0;                /* 0 = rightmost */
    double s_m = 0;              /* start position along the road */
    double speed_mps = 0;        /* desired speed */
    double length_m = 4.5, width_m = 1.8, height_m = 1.5;
    std::array<double, 3> color_rgb{{170, 30, 30}};
    bool has_camera = false;
    CameraSpec camera;
};

struct PedestrianSpec {
    int id = 0;
    std::vector<std::array<double, 2>> path; /* [s_m, offset_m] waypoints (>= 1) */
    double speed_mps = 0;        /* walking speed along the path (back and forth) */
    double height_m = 1.7;
    int sprite = -1;             /* sprite index; -1 = by id */
};

/* A static solid beside or on the road (building, hedge, wall), aligned with
 * the road at s. */
struct ObstacleSpec {
    double s_m = 0, offset_m = 0;
    double length_m = 10, width_m = 5, height_m = 5;
    std::array<double, 3> color_rgb{{150, 140, 130}};
};

struct Scenario {
    int version = kScenarioVersion;
    std::string name;
    unsigned long long seed = 1;
    double duration_s = 10;
    double rate_hz = 10;         /* kinematics (and VEH_STATE) rate */
    double camera_hz = 10;       /* camera frame rate, <= rate_hz */
    bool camera_staggered = true; /* camera_phase "staggered" | "synchronized" */
    RoadSpec road;
    WeatherSpec weather;
    std::vector<VehicleSpec> vehicles;
    std::vector<PedestrianSpec> pedestrians;
    std::vector<ObstacleSpec> obstacles;
    std::string text;            /* the file as read (the export copies it) */
};

/* Parses and validates scenario JSON; throws ScenarioError naming the field. */
Scenario parse_scenario(const std::string &json_text);
/* Reads a file and parses it; errors are prefixed with the path. */
Scenario load_scenario(const std::string &path);

} // namespace cpw

#endif
