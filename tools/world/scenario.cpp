/* Scenario file reader. Strict: an unknown key, a wrong type
 * or a value out of range is an error that names the field by its JSON path,
 * so a typo ("speed_mph") cannot silently fall back to a default. */
#include "scenario.h"

#include <cjson/cJSON.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <set>
#include <sstream>

namespace cpw {

namespace {

using JsonPtr = std::unique_ptr<cJSON, decltype(&cJSON_Delete)>;

[[noreturn]] void fail(const std::string &path, const std::string &msg)
{
    throw ScenarioError(path + ": " + msg);
}

std::string num(double v)
{
    char b[32];
    (void)std::snprintf(b, sizeof b, "%g", v);
    return b;
}

std::string join(const std::string &path, const char *key)
{
    return path.empty() ? std::string(key) : path + "." + key;
}

/* Rejects keys that are not in the allowed list. */
void check_keys(const cJSON *obj, const std::string &path, std::initializer_list<const char *> allowed)
{
    if (!cJSON_IsObject(obj))
        fail(path.empty() ? "(top level)" : path, "must be an object");
    for (const cJSON *c = obj->child; c; c = c->next) {
        for (const cJSON *d = obj->child; d != c; d = d->next)
            if (std::string(d->string) == c->string)
                fail(join(path, c->string), "duplicate key");
        bool ok = false;
        for (const char *a : allowed)
            ok = ok || std::string(a) == c->string;
        if (!ok)
            fail(join(path, c->string), "unknown key");
    }
}

const cJSON *get(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

double get_num(const cJSON *obj, const std::string &path, const char *key, double def, double lo, double hi)
{
    const cJSON *v = get(obj, key);
    if (!v)
        return def;
    if (!cJSON_IsNumber(v))
        fail(join(path, key), "must be a number");
    double d = v->valuedouble;
    if (!std::isfinite(d))
        fail(join(path, key), "must be finite");
    if (d < lo)
        fail(join(path, key), "must be >= " + num(lo) + ", got " + num(d));
    if (d > hi)
        fail(join(path, key), "must be <= " + num(hi) + ", got " + num(d));
    return d;
}

int get_int(const cJSON *obj, const std::string &path, const char *key, int def, int lo, int hi)
{
    const cJSON *v = get(obj, key);
    if (!v)
        return def;
    if (!cJSON_IsNumber(v) || v->valuedouble != std::floor(v->valuedouble))
        fail(join(path, key), "must be an integer");
    double d = v->valuedouble;
    if (d < lo || d > hi)
        fail(join(path, key), "must be in [" + num(lo) + ", " + num(hi) + "], got " + num(d));
    return (int)d;
}

bool get_bool(const cJSON *obj, const std::string &path, const char *key, bool def)
{
    const cJSON *v = get(obj, key);
    if (!v)
        return def;
    if (!cJSON_IsBool(v))
        fail(join(path, key), "must be true or false");
    return cJSON_IsTrue(v) != 0;
}

std::string get_str(const cJSON *obj, const std::string &path, const char *key, const std::string &def)
{
    const cJSON *v = get(obj, key);
    if (!v)
        return def;
    if (!cJSON_IsString(v))
        fail(join(path, key), "must be a string");
    return v->valuestring;
}

const cJSON *require(const cJSON *obj, const std::string &path, const char *key)
{
    const cJSON *v = get(obj, key);
    if (!v)
        fail(join(path, key), "missing (required)");
    return v;
}

std::array<double, 3> get_rgb(const cJSON *obj, const std::string &path, const char *key, std::array<double, 3> def)
{
    const cJSON *v = get(obj, key);
    if (!v)
        return def;
    std::string p = join(path, key);
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 3)
        fail(p, "must be an array of 3 numbers (R, G, B in 0..255)");
    std::array<double, 3> out{};
    for (int i = 0; i < 3; ++i) {
        const cJSON *c = cJSON_GetArrayItem(v, i);
        if (!cJSON_IsNumber(c) || c->valuedouble < 0 || c->valuedouble > 255)
            fail(p + "[" + std::to_string(i) + "]", "must be a number in 0..255");
        out[(size_t)i] = c->valuedouble;
    }
    return out;
}

RoadSpec parse_road(const cJSON *o)
{
    const std::string p = "road";
    check_keys(o, p, {"type", "length_m", "lanes", "lane_width_m", "shoulder_m", "curve"});
    RoadSpec r;
    std::string type = get_str(o, p, "type", "straight");
    if (type == "straight")
        r.kind = RoadKind::Straight;
    else if (type == "curved")
        r.kind = RoadKind::Curved;
    else
        fail("road.type", "must be \"straight\" or \"curved\", got \"" + type + "\"");
    r.length_m = get_num(o, p, "length_m", r.length_m, 10, 100000);
    r.lanes = get_int(o, p, "lanes", r.lanes, 1, 8);
    r.lane_width_m = get_num(o, p, "lane_width_m", r.lane_width_m, 2, 6);
    r.shoulder_m = get_num(o, p, "shoulder_m", r.shoulder_m, 0, 10);
    const cJSON *c = get(o, "curve");
    if (r.kind == RoadKind::Curved) {
        if (!c)
            fail("road.curve", "missing (required when road.type is \"curved\")");
        const std::string cp = "road.curve";
        check_keys(c, cp, {"start_m", "radius_m", "angle_deg", "direction"});
        r.curve_start_m = get_num(c, cp, "start_m", r.curve_start_m, 0, r.length_m);
        r.curve_radius_m = get_num(c, cp, "radius_m", r.curve_radius_m, 10, 100000);
        r.curve_angle_deg = get_num(c, cp, "angle_deg", r.curve_angle_deg, 1, 180);
        std::string d = get_str(c, cp, "direction", "left");
        if (d == "left")
            r.curve_dir = 1;
        else if (d == "right")
            r.curve_dir = -1;
        else
            fail("road.curve.direction", "must be \"left\" or \"right\", got \"" + d + "\"");
        double half = r.lanes * r.lane_width_m / 2 + r.shoulder_m;
        if (r.curve_radius_m <= half)
            fail("road.curve.radius_m", "must exceed the road's half width " + num(half));
    } else if (c) {
        fail("road.curve", "only allowed when road.type is \"curved\"");
    }
    return r;
}

WeatherSpec parse_weather(const cJSON *o)
{
    const std::string p = "weather";
    check_keys(o, p, {"visibility_m", "light", "airlight_rgb", "night_ambient", "headlight_range_m",
                      "noise_sigma", "night_noise_sigma"});
    WeatherSpec w;
    w.visibility_m = get_num(o, p, "visibility_m", 0, 0, 1e6);
    if (w.visibility_m > 0 && w.visibility_m < 1)
        fail("weather.visibility_m", "must be 0 (clear) or >= 1, got " + num(w.visibility_m));
    std::string l = get_str(o, p, "light", "day");
    if (l == "day")
        w.light = Light::Day;
    else if (l == "night")
        w.light = Light::Night;
    else
        fail("weather.light", "must be \"day\" or \"night\", got \"" + l + "\"");
    w.airlight_rgb = get_rgb(o, p, "airlight_rgb", w.airlight_rgb);
    w.night_ambient = get_num(o, p, "night_ambient", w.night_ambient, 0.01, 1);
    w.headlight_range_m = get_num(o, p, "headlight_range_m", w.headlight_range_m, 0, 500);
    w.noise_sigma = get_num(o, p, "noise_sigma", w.noise_sigma, 0, 50);
    w.night_noise_sigma = get_num(o, p, "night_noise_sigma", w.night_noise_sigma, 0, 50);
    return w;
}

CameraSpec parse_camera(const cJSON *o, const std::string &p, CameraSpec c)
{
    check_keys(o, p, {"enabled", "width", "height", "hfov_deg", "mount_x_m", "mount_y_m", "mount_z_m",
                      "pitch_deg", "yaw_deg", "exposure_s", "pixel_m", "jpeg_quality"});
    c.enabled = get_bool(o, p, "enabled", c.enabled);
    c.width = get_int(o, p, "width", c.width, 16, 4096);
    c.height = get_int(o, p, "height", c.height, 16, 4096);
    c.hfov_deg = get_num(o, p, "hfov_deg", c.hfov_deg, 5, 170);
    c.mount_x_m = get_num(o, p, "mount_x_m", c.mount_x_m, -20, 20);
    c.mount_y_m = get_num(o, p, "mount_y_m", c.mount_y_m, -5, 5);
    c.mount_z_m = get_num(o, p, "mount_z_m", c.mount_z_m, 0.1, 10);
    c.pitch_deg = get_num(o, p, "pitch_deg", c.pitch_deg, -45, 45);
    c.yaw_deg = get_num(o, p, "yaw_deg", c.yaw_deg, -180, 180);
    c.exposure_s = get_num(o, p, "exposure_s", c.exposure_s, 0, 0.5);
    c.pixel_m = get_num(o, p, "pixel_m", c.pixel_m, 1e-7, 1e-4);
    c.jpeg_quality = get_int(o, p, "jpeg_quality", c.jpeg_quality, 10, 100);
    return c;
}

Role parse_role(const cJSON *o, const std::string &p)
{
    std::string r = get_str(o, p, "role", "helper");
    if (r == "ego")
        return Role::Ego;
    if (r == "helper")
        return Role::Helper;
    if (r == "background")
        return Role::Background;
    fail(join(p, "role"), "must be \"ego\", \"helper\" or \"background\", got \"" + r + "\"");
}

VehicleSpec parse_vehicle(const cJSON *o, const std::string &p, const Scenario &sc, const CameraSpec &cam_def)
{
    check_keys(o, p, {"id", "role", "lane", "s_m", "speed_mps", "length_m", "width_m", "height_m", "color_rgb",
                      "camera"});
    VehicleSpec v;
    (void)require(o, p, "id");
    v.id = get_int(o, p, "id", 0, 0, 1000000);
    v.role = parse_role(o, p);
    v.lane = get_int(o, p, "lane", 0, 0, 1000);
    if (v.lane >= sc.road.lanes)
        fail(join(p, "lane"), "must be < road.lanes (" + std::to_string(sc.road.lanes) + "), got " +
                                  std::to_string(v.lane));
    v.s_m = get_num(o, p, "s_m", 0, -1e5, 1e5);
    const cJSON *sp = get(o, "speed_mps");
    if (sp && cJSON_IsNumber(sp) && sp->valuedouble < 0)
        fail(join(p, "speed_mps"), "must be >= 0 (vehicles drive forward), got " + num(sp->valuedouble));
    v.speed_mps = get_num(o, p, "speed_mps", 0, 0, 100);
    v.length_m = get_num(o, p, "length_m", v.length_m, 1, 30);
    v.width_m = get_num(o, p, "width_m", v.width_m, 0.5, sc.road.lane_width_m);
    v.height_m = get_num(o, p, "height_m", v.height_m, 0.5, 5);
    v.color_rgb = get_rgb(o, p, "color_rgb", v.color_rgb);
    const cJSON *c = get(o, "camera");
    v.camera = cam_def;
    if (!c) {
        v.has_camera = false;
    } else if (cJSON_IsBool(c)) {
        v.has_camera = cJSON_IsTrue(c) != 0;
    } else {
        v.camera = parse_camera(c, join(p, "camera"), cam_def);
        v.has_camera = v.camera.enabled;
    }
    v.camera.enabled = v.has_camera;
    return v;
}

PedestrianSpec parse_pedestrian(const cJSON *o, const std::string &p)
{
    check_keys(o, p, {"id", "path", "speed_mps", "height_m", "sprite"});
    PedestrianSpec d;
    (void)require(o, p, "id");
    d.id = get_int(o, p, "id", 0, 0, 1000000);
    const cJSON *path = require(o, p, "path");
    std::string pp = join(p, "path");
    if (!cJSON_IsArray(path) || cJSON_GetArraySize(path) < 1)
        fail(pp, "must be an array of one or more [s_m, offset_m] points");
    int n = cJSON_GetArraySize(path);
    for (int i = 0; i < n; ++i) {
        const cJSON *pt = cJSON_GetArrayItem(path, i);
        std::string ip = pp + "[" + std::to_string(i) + "]";
        if (!cJSON_IsArray(pt) || cJSON_GetArraySize(pt) != 2 || !cJSON_IsNumber(cJSON_GetArrayItem(pt, 0)) ||
            !cJSON_IsNumber(cJSON_GetArrayItem(pt, 1)))
            fail(ip, "must be [s_m, offset_m] (two numbers)");
        const double s_m = cJSON_GetArrayItem(pt, 0)->valuedouble, off = cJSON_GetArrayItem(pt, 1)->valuedouble;
        if (!std::isfinite(s_m) || s_m < -1e5 || s_m > 1e5)
            fail(ip + "[0]", "s_m must be finite and in [-1e+05, 1e+05], got " + num(s_m));
        if (!std::isfinite(off) || off < -1e4 || off > 1e4)
            fail(ip + "[1]", "offset_m must be finite and in [-1e+04, 1e+04], got " + num(off));
        d.path.push_back({s_m, off});
    }
    const cJSON *sp = get(o, "speed_mps");
    if (sp && cJSON_IsNumber(sp) && sp->valuedouble < 0)
        fail(join(p, "speed_mps"), "must be >= 0, got " + num(sp->valuedouble));
    d.speed_mps = get_num(o, p, "speed_mps", 0, 0, 10);
    d.height_m = get_num(o, p, "height_m", d.height_m, 0.5, 2.5);
    d.sprite = get_int(o, p, "sprite", -1, -1, 1000000);
    return d;
}

ObstacleSpec parse_obstacle(const cJSON *o, const std::string &p)
{
    check_keys(o, p, {"s_m", "offset_m", "length_m", "width_m", "height_m", "color_rgb"});
    ObstacleSpec b;
    (void)require(o, p, "s_m");
    (void)require(o, p, "offset_m");
    b.s_m = get_num(o, p, "s_m", 0, -1e5, 1e5);
    b.offset_m = get_num(o, p, "offset_m", 0, -1e4, 1e4);
    b.length_m = get_num(o, p, "length_m", b.length_m, 0.1, 1000);
    b.width_m = get_num(o, p, "width_m", b.width_m, 0.1, 1000);
    b.height_m = get_num(o, p, "height_m", b.height_m, 0.1, 200);
    b.color_rgb = get_rgb(o, p, "color_rgb", b.color_rgb);
    return b;
}

/* Two vehicles in one lane whose bodies overlap at the start. */
void check_overlaps(const Scenario &sc)
{
    for (size_t i = 0; i < sc.vehicles.size(); ++i)
        for (size_t j = 0; j < i; ++j) {
            const VehicleSpec &a = sc.vehicles[i], &b = sc.vehicles[j];
            if (a.id == b.id)
                fail("vehicles[" + std::to_string(i) + "].id",
                     "duplicate id " + std::to_string(a.id) + " (also vehicles[" + std::to_string(j) + "])");
            if (a.lane == b.lane && std::fabs(a.s_m - b.s_m) < (a.length_m + b.length_m) / 2)
                fail("vehicles[" + std::to_string(i) + "].s_m",
                     "overlaps vehicles[" + std::to_string(j) + "] (id " + std::to_string(b.id) + ") in lane " +
                         std::to_string(a.lane) + ": centres " + num(std::fabs(a.s_m - b.s_m)) +
                         " m apart, bodies need " + num((a.length_m + b.length_m) / 2) + " m");
        }
}

} // namespace

Scenario parse_scenario(const std::string &text)
{
    JsonPtr root(cJSON_ParseWithLength(text.data(), text.size()), cJSON_Delete);
    if (!root) {
        const char *e = cJSON_GetErrorPtr();
        size_t off = (e && e >= text.data() && e <= text.data() + text.size()) ? (size_t)(e - text.data()) : 0;
        throw ScenarioError("(json): syntax error near byte " + std::to_string(off));
    }
    const cJSON *o = root.get();
    check_keys(o, "", {"format", "version", "name", "seed", "duration_s", "rate_hz", "camera_hz", "camera_phase", "road",
                       "weather", "camera_defaults", "vehicles", "pedestrians", "obstacles", "comment"});
    Scenario sc;
    sc.text = text;
    if (get_str(o, "", "format", "") != "cpobu-scenario")
        fail("format", "must be \"cpobu-scenario\"");
    (void)require(o, "", "version");
    sc.version = get_int(o, "", "version", 0, 0, 1000);
    if (sc.version != kScenarioVersion)
        fail("version", "unsupported version " + std::to_string(sc.version) + " (this cp-world reads " +
                            std::to_string(kScenarioVersion) + ")");
    (void)get_str(o, "", "comment", "");
    sc.name = get_str(o, "", "name", "unnamed");
    sc.seed = (unsigned long long)get_num(o, "", "seed", 1, 0, 9007199254740992.0);
    sc.duration_s = get_num(o, "", "duration_s", sc.duration_s, 0.1, 86400);
    sc.rate_hz = get_num(o, "", "rate_hz", sc.rate_hz, 1, 100);
    sc.camera_hz = get_num(o, "", "camera_hz", sc.camera_hz, 0.1, 100);
    if (sc.camera_hz > sc.rate_hz)
        fail("camera_hz", "must be <= rate_hz (" + num(sc.rate_hz) + "), got " + num(sc.camera_hz));
    std::string phase = get_str(o, "", "camera_phase", "staggered");
    if (phase != "staggered" && phase != "synchronized")
        fail("camera_phase", "must be \"staggered\" or \"synchronized\", got \"" + phase + "\"");
    sc.camera_staggered = phase == "staggered";
    if (const cJSON *r = get(o, "road"))
        sc.road = parse_road(r);
    if (const cJSON *w = get(o, "weather"))
        sc.weather = parse_weather(w);
    CameraSpec cam_def;
    if (const cJSON *c = get(o, "camera_defaults"))
        cam_def = parse_camera(c, "camera_defaults", cam_def);
    const cJSON *vs = require(o, "", "vehicles");
    if (!cJSON_IsArray(vs) || cJSON_GetArraySize(vs) < 1)
        fail("vehicles", "must be a non-empty array");
    if (cJSON_GetArraySize(vs) > kMaxWorldVehicles)
        fail("vehicles", "at most " + std::to_string(kMaxWorldVehicles) + " vehicles");
    int i = 0;
    for (const cJSON *v = vs->child; v; v = v->next, ++i)
        sc.vehicles.push_back(parse_vehicle(v, "vehicles[" + std::to_string(i) + "]", sc, cam_def));
    check_overlaps(sc);
    int egos = 0;
    for (const auto &v : sc.vehicles)
        egos += v.role == Role::Ego;
    if (egos > 1)
        fail("vehicles", "at most one vehicle has role \"ego\", found " + std::to_string(egos));
    if (const cJSON *ps = get(o, "pedestrians")) {
        if (!cJSON_IsArray(ps))
            fail("pedestrians", "must be an array");
        if (cJSON_GetArraySize(ps) > kMaxWorldPedestrians)
            fail("pedestrians", "at most " + std::to_string(kMaxWorldPedestrians) + " pedestrians");
        i = 0;
        std::set<int> ids;
        for (const cJSON *pd = ps->child; pd; pd = pd->next, ++i) {
            std::string pp = "pedestrians[" + std::to_string(i) + "]";
            sc.pedestrians.push_back(parse_pedestrian(pd, pp));
            if (!ids.insert(sc.pedestrians.back().id).second)
                fail(pp + ".id", "duplicate id " + std::to_string(sc.pedestrians.back().id));
        }
    }
    if (const cJSON *os = get(o, "obstacles")) {
        if (!cJSON_IsArray(os))
            fail("obstacles", "must be an array");
        i = 0;
        for (const cJSON *b = os->child; b; b = b->next, ++i)
            sc.obstacles.push_back(parse_obstacle(b, "obstacles[" + std::to_string(i) + "]"));
    }
    return sc;
}

Scenario load_scenario(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw ScenarioError(path + ": cannot open");
    std::stringstream ss;
    ss << f.rdbuf();
    try {
        return parse_scenario(ss.str());
    } catch (const ScenarioError &e) {
        throw ScenarioError(path + ": " + e.what());
    }
}

} // namespace cpw
