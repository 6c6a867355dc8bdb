/* Export mode: frames per camera as JPEG files (the same
 * bytes live mode publishes), COCO ground truth per camera that cp-eval reads
 * as it is (category "person", bbox [x, y, w, h], iscrowd 0, plus `ignore: 1`
 * for people less than a quarter visible), camera models and poses so fusion
 * and replay have the geometry, and the scenario itself. */
#include "dataset.h"

#include "vehicle_camera.h"

#include <cjson/cJSON.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace cpw {

namespace fs = std::filesystem;

std::string camera_name(int vehicle_id)
{
    return "cam_" + std::to_string(vehicle_id);
}

struct DatasetWriter::Camera {
    cJSON *coco = nullptr;
    cJSON *images = nullptr, *annotations = nullptr;
    long next_ann = 1;
    long frames = 0;
    std::string role;
};

static void write_text(const std::string &path, const std::string &text)
{
    std::FILE *f = std::fopen(path.c_str(), "wb");
    if (!f)
        throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
    size_t n = std::fwrite(text.data(), 1, text.size(), f);
    int rc = std::fclose(f);
    if (n != text.size() || rc != 0)
        throw std::runtime_error("cannot write " + path);
}

static void write_json(const std::string &path, cJSON *j)
{
    char *s = cJSON_PrintUnformatted(j);
    if (!s)
        throw std::runtime_error("cannot serialise " + path);
    std::string text(s);
    cJSON_free(s);
    write_text(path, text + "\n");
}

/* cJSON's own number printer accepts a 15-digit form that is 1 ulp off
 * (its round-trip check has an epsilon), so numbers go out as raw %.17g:
 * replay must read back the very doubles live mode published. */
static cJSON *exact(double v)
{
    char b[40];
    (void)std::snprintf(b, sizeof b, "%.17g", std::isfinite(v) ? v : 0.0);
    return cJSON_CreateRaw(b);
}

static void add_num(cJSON *o, const char *key, double v)
{
    cJSON_AddItemToObject(o, key, exact(v));
}

static cJSON *num_array(const double *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; i < n; ++i)
        cJSON_AddItemToArray(a, exact(v[i]));
    return a;
}

static const char *role_name(int r)
{
    return r == (int)Role::Ego ? "ego" : r == (int)Role::Helper ? "helper" : "background";
}

DatasetWriter::DatasetWriter(const std::string &dir, const Scenario &sc, uint64_t seed)
    : dir_(dir), sc_(sc), seed_(seed)
{
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
        throw std::runtime_error("export directory " + dir + " exists and is not empty");
    fs::create_directories(dir, ec);
    if (ec)
        throw std::runtime_error("cannot create " + dir + ": " + ec.message());
    write_text((fs::path(dir) / "scenario.json").string(), sc.text);
    std::string pp = (fs::path(dir) / "poses.csv").string();
    poses_ = std::fopen(pp.c_str(), "wb");
    if (!poses_)
        throw std::runtime_error("cannot create " + pp);
    std::fprintf(poses_, "tick,sim_time_s,vehicle_id,role,x,y,heading_rad,speed_mps,lane,length_m,width_m\n");
    for (const auto &v : sc.vehicles)
        if (v.has_camera) {
            auto c = std::make_unique<Camera>();
            c->coco = cJSON_CreateObject();
            cJSON *info = cJSON_AddObjectToObject(c->coco, "info");
            cJSON_AddStringToObject(info, "description", ("cp-world " + sc.name + " " + camera_name(v.id)).c_str());
            add_num(info, "vehicle_id", v.id);
            c->images = cJSON_AddArrayToObject(c->coco, "images");
            c->annotations = cJSON_AddArrayToObject(c->coco, "annotations");
            cJSON *cats = cJSON_AddArrayToObject(c->coco, "categories");
            cJSON *person = cJSON_CreateObject();
            add_num(person, "id", 1);
            cJSON_AddStringToObject(person, "name", "person");
            cJSON_AddItemToArray(cats, person);
            c->role = role_name((int)v.role);
            fs::create_directories(fs::path(dir) / camera_name(v.id), ec);
            if (ec)
                throw std::runtime_error("cannot create " + (fs::path(dir) / camera_name(v.id)).string());
            cams_[v.id] = std::move(c);
        }
}

DatasetWriter::~DatasetWriter()
{
    if (poses_)
        std::fclose(poses_);
    for (auto &kv : cams_)
        cJSON_Delete(kv.second->coco);
}

void DatasetWriter::add_states(const std::vector<StateRecord> &st)
{
    for (const auto &s : st)
        std::fprintf(poses_, "%ld,%.17g,%d,%d,%.17g,%.17g,%.17g,%.17g,%d,%.17g,%.17g\n", s.tick, s.sim_time_s,
                     s.vehicle_id, s.role, s.x, s.y, s.heading_rad, s.speed_mps, s.lane, s.length_m, s.width_m);
}

void DatasetWriter::add_frame(const FrameRecord &f)
{
    auto it = cams_.find(f.vehicle_id);
    if (it == cams_.end())
        throw std::runtime_error("frame of vehicle " + std::to_string(f.vehicle_id) + " without a camera");
    Camera &c = *it->second;
    char name[32];
    (void)std::snprintf(name, sizeof name, "%06lld.jpg", (long long)f.frame_id);
    fs::path file = fs::path(dir_) / camera_name(f.vehicle_id) / name;
    write_text(file.string(), std::string(f.jpeg.begin(), f.jpeg.end()));
    const long image_id = (long)f.frame_id + 1;
    cJSON *img = cJSON_CreateObject();
    add_num(img, "id", (double)image_id);
    cJSON_AddStringToObject(img, "file_name", name);
    add_num(img, "width", f.cam.width);
    add_num(img, "height", f.cam.height);
    add_num(img, "frame_id", (double)f.frame_id);
    add_num(img, "tick", (double)f.tick);
    add_num(img, "sim_time_s", f.sim_time_s);
    add_num(img, "speed_mps", f.speed_mps);
    add_num(img, "visibility_m", f.visibility_m);
    cJSON *cam = cJSON_AddObjectToObject(img, "camera");
    add_num(cam, "fx", f.cam.fx);
    add_num(cam, "fy", f.cam.fy);
    add_num(cam, "cx", f.cam.cx);
    add_num(cam, "cy", f.cam.cy);
    double pos[3] = {f.cam.position.x(), f.cam.position.y(), f.cam.position.z()};
    double rot[9];
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            rot[r * 3 + k] = f.cam.R(r, k);
    cJSON_AddItemToObject(cam, "position", num_array(pos, 3));
    cJSON_AddItemToObject(cam, "rotation", num_array(rot, 9));
    add_num(cam, "exposure_s", f.cam.exposure_s);
    add_num(cam, "pixel_m", f.cam.pixel_m);
    cJSON *oov = cJSON_AddArrayToObject(img, "out_of_view");
    for (size_t i = 0; i < f.gt.size(); ++i) {
        const GtPedestrian &g = f.gt[i];
        cJSON *e = cJSON_CreateObject();
        add_num(e, "gt_index", (double)i);
        add_num(e, "ped_id", g.ped_id);
        add_num(e, "distance_m", g.distance_m);
        cJSON_AddItemToObject(e, "world", num_array(g.world, 3));
        if (!g.in_view) {
            cJSON_AddItemToArray(oov, e);
            continue;
        }
        double bbox[4] = {g.box[0], g.box[1], g.box[2], g.box[3]};
        add_num(e, "id", (double)c.next_ann++);
        add_num(e, "image_id", (double)image_id);
        add_num(e, "category_id", 1);
        cJSON_AddItemToObject(e, "bbox", num_array(bbox, 4));
        add_num(e, "area", (double)g.box[2] * (double)g.box[3]);
        add_num(e, "iscrowd", 0);
        add_num(e, "ignore", gt_ignored(g) ? 1 : 0);
        add_num(e, "visible_fraction", g.visible_fraction);
        cJSON_AddItemToArray(c.annotations, e);
    }
    cJSON_AddItemToArray(c.images, img);
    ++c.frames;
}

void DatasetWriter::finish(long ticks)
{
    if (poses_) {
        int rc = std::fclose(poses_);
        poses_ = nullptr;
        if (rc != 0)
            throw std::runtime_error("cannot write poses.csv in " + dir_);
    }
    cJSON *idx = cJSON_CreateObject();
    cJSON_AddStringToObject(idx, "format", "cpobu-dataset");
    add_num(idx, "version", kDatasetVersion);
    cJSON_AddStringToObject(idx, "name", sc_.name.c_str());
    add_num(idx, "seed", (double)seed_);
    add_num(idx, "rate_hz", sc_.rate_hz);
    add_num(idx, "camera_hz", sc_.camera_hz);
    add_num(idx, "ticks", (double)ticks);
    cJSON_AddStringToObject(idx, "scenario", "scenario.json");
    cJSON_AddStringToObject(idx, "poses", "poses.csv");
    cJSON *cams = cJSON_AddArrayToObject(idx, "cameras");
    for (auto &kv : cams_) {
        std::string n = camera_name(kv.first);
        write_json((fs::path(dir_) / (n + ".json")).string(), kv.second->coco);
        cJSON *c = cJSON_CreateObject();
        cJSON_AddStringToObject(c, "name", n.c_str());
        add_num(c, "vehicle_id", kv.first);
        cJSON_AddStringToObject(c, "role", kv.second->role.c_str());
        add_num(c, "frames", (double)kv.second->frames);
        cJSON_AddStringToObject(c, "images", n.c_str());
        cJSON_AddStringToObject(c, "coco", (n + ".json").c_str());
        cJSON_AddItemToArray(cams, c);
    }
    write_json((fs::path(dir_) / "dataset.json").string(), idx);
    cJSON_Delete(idx);
}

long run_export(Simulation &sim, const Scenario &sc, const std::string &dir, long max_frames)
{
    DatasetWriter w(dir, sc, sim.seed());
    const long duration_ticks = (long)std::llround(sc.duration_s * sc.rate_hz);
    std::vector<StateRecord> states;
    std::vector<FrameRecord> frames;
    std::map<int, long> per_camera; /* frames written per vehicle id */
    long k = 0;
    auto done = [&]() {
        if (max_frames <= 0)
            return k >= duration_ticks;
        if (per_camera.size() < sim.cameras().size())
            return sim.cameras().empty();
        for (const auto &kv : per_camera)
            if (kv.second < max_frames)
                return false;
        return true;
    };
    for (; !done(); ++k) {
        sim.states(states);
        w.add_states(states);
        if (sim.camera_due()) {
            sim.render_cameras(frames);
            for (const auto &f : frames)
                if (max_frames <= 0 || per_camera[f.vehicle_id] < max_frames) {
                    w.add_frame(f);
                    ++per_camera[f.vehicle_id];
                }
        }
        sim.step();
    }
    w.finish(k);
    return k;
}

} // namespace cpw
