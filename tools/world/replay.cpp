/* Replay mode (issue 6 item 5): publishes a dataset folder (cp-world's export
 * or converted footage, layout in README.md) with the same messages live mode
 * sends: the JPEG bytes straight from the files, the camera model and truth
 * from the COCO file, vehicle states from poses.csv. */
#include "dataset.h"
#include "live.h"

#include <cjson/cJSON.h>

#include "cp_err.h"
#include "cp_time.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace cpw {

namespace fs = std::filesystem;

namespace {

using JsonPtr = std::unique_ptr<cJSON, decltype(&cJSON_Delete)>;

[[noreturn]] void bad(const std::string &file, const std::string &field, const std::string &msg)
{
    throw std::runtime_error(file + ": " + field + ": " + msg);
}

JsonPtr read_json(const std::string &path)
{
    std::vector<unsigned char> b = read_file_bytes(path);
    JsonPtr j(cJSON_ParseWithLength(reinterpret_cast<const char *>(b.data()), b.size()), cJSON_Delete);
    if (!j)
        throw std::runtime_error(path + ": not valid JSON");
    return j;
}

double need_num(const cJSON *o, const char *key, const std::string &file, const std::string &where)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(v))
        bad(file, where + "." + key, "missing or not a number");
    return v->valuedouble;
}

double opt_num(const cJSON *o, const char *key, double def)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : def;
}

void read_array(const cJSON *o, const char *key, double *out, int n, const std::string &file,
                const std::string &where)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != n)
        bad(file, where + "." + key, "must be an array of " + std::to_string(n) + " numbers");
    for (int i = 0; i < n; ++i) {
        const cJSON *e = cJSON_GetArrayItem(a, i);
        if (!cJSON_IsNumber(e))
            bad(file, where + "." + key + "[" + std::to_string(i) + "]", "not a number");
        out[i] = e->valuedouble;
    }
}

void read_poses(const std::string &path, Dataset &ds)
{
    std::ifstream f(path);
    if (!f)
        return; /* optional: footage without vehicle states */
    std::string line;
    std::getline(f, line);
    long ln = 1;
    while (std::getline(f, line)) {
        ++ln;
        if (line.empty())
            continue;
        StateRecord s;
        int n = std::sscanf(line.c_str(), "%ld,%lf,%d,%d,%lf,%lf,%lf,%lf,%d,%lf,%lf", &s.tick, &s.sim_time_s,
                            &s.vehicle_id, &s.role, &s.x, &s.y, &s.heading_rad, &s.speed_mps, &s.lane, &s.length_m,
                            &s.width_m);
        if (n != 11 || s.tick < 0 || s.tick >= ds.ticks)
            bad(path, "line " + std::to_string(ln), "expected 11 comma-separated fields with 0 <= tick < ticks");
        ds.states[(size_t)s.tick].push_back(s);
    }
}

void read_camera(const std::string &dir, const std::string &name, const std::string &coco_file, int vehicle_id,
                 Dataset &ds)
{
    const std::string path = (fs::path(dir) / coco_file).string();
    JsonPtr j = read_json(path);
    const cJSON *images = cJSON_GetObjectItemCaseSensitive(j.get(), "images");
    const cJSON *anns = cJSON_GetObjectItemCaseSensitive(j.get(), "annotations");
    if (!cJSON_IsArray(images))
        bad(path, "images", "missing or not an array");
    std::map<long, std::vector<std::pair<long, GtPedestrian>>> by_image;
    long order = 0;
    auto add_gt = [&](long image_id, const cJSON *e, bool in_view, const std::string &where) {
        GtPedestrian g;
        g.in_view = in_view;
        g.ped_id = (int32_t)opt_num(e, "ped_id", -1);
        g.distance_m = (float)opt_num(e, "distance_m", 0);
        g.world[0] = g.world[1] = g.world[2] = 0;
        if (cJSON_GetObjectItemCaseSensitive(e, "world"))
            read_array(e, "world", g.world, 3, path, where);
        if (in_view) {
            double b[4];
            read_array(e, "bbox", b, 4, path, where);
            for (int k = 0; k < 4; ++k)
                g.box[k] = (float)b[k];
            g.visible_fraction = (float)opt_num(e, "visible_fraction", 1.0);
        }
        long idx = (long)opt_num(e, "gt_index", (double)order);
        ++order;
        by_image[image_id].push_back({idx, g});
    };
    int i = 0;
    for (const cJSON *a = anns ? anns->child : nullptr; a; a = a->next, ++i) {
        std::string where = "annotations[" + std::to_string(i) + "]";
        add_gt((long)need_num(a, "image_id", path, where), a, true, where);
    }
    i = 0;
    for (const cJSON *im = images->child; im; im = im->next, ++i) {
        std::string where = "images[" + std::to_string(i) + "]";
        long id = (long)need_num(im, "id", path, where);
        const cJSON *oov = cJSON_GetObjectItemCaseSensitive(im, "out_of_view");
        int k = 0;
        for (const cJSON *e = oov ? oov->child : nullptr; e; e = e->next, ++k)
            add_gt(id, e, false, where + ".out_of_view[" + std::to_string(k) + "]");
        FrameRecord f;
        f.vehicle_id = vehicle_id;
        f.frame_id = (int64_t)opt_num(im, "frame_id", (double)i);
        f.tick = (long)opt_num(im, "tick", (double)i * ds.rate_hz / ds.camera_hz);
        f.sim_time_s = opt_num(im, "sim_time_s", (double)f.tick / ds.rate_hz);
        f.speed_mps = opt_num(im, "speed_mps", 0);
        f.visibility_m = opt_num(im, "visibility_m", 0);
        f.cam.width = (int)need_num(im, "width", path, where);
        f.cam.height = (int)need_num(im, "height", path, where);
        const cJSON *c = cJSON_GetObjectItemCaseSensitive(im, "camera");
        if (!cJSON_IsObject(c))
            bad(path, where + ".camera", "missing (fx, fy, cx, cy, position, rotation)");
        f.cam.fx = need_num(c, "fx", path, where + ".camera");
        f.cam.fy = need_num(c, "fy", path, where + ".camera");
        f.cam.cx = need_num(c, "cx", path, where + ".camera");
        f.cam.cy = need_num(c, "cy", path, where + ".camera");
        double pos[3], rot[9];
        read_array(c, "position", pos, 3, path, where + ".camera");
        read_array(c, "rotation", rot, 9, path, where + ".camera");
        for (int r = 0; r < 3; ++r) {
            f.cam.centre[r] = pos[r];
            for (int q = 0; q < 3; ++q)
                f.cam.R_cw(r, q) = rot[r * 3 + q];
        }
        f.cam.exposure_s = opt_num(c, "exposure_s", 0);
        f.cam.pixel_m = opt_num(c, "pixel_m", 0);
        auto &list = by_image[id];
        std::stable_sort(list.begin(), list.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        for (auto &p : list)
            f.gt.push_back(p.second);
        const cJSON *fn = cJSON_GetObjectItemCaseSensitive(im, "file_name");
        if (!cJSON_IsString(fn))
            bad(path, where + ".file_name", "missing or not a string");
        if (f.tick < 0 || f.tick >= ds.ticks)
            bad(path, where + ".tick", "outside 0 .. ticks-1 of dataset.json");
        ds.frames[(size_t)f.tick].push_back(f);
        ds.frame_files[(size_t)f.tick].push_back((fs::path(dir) / name / fn->valuestring).string());
    }
}

} // namespace

std::vector<unsigned char> read_file_bytes(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw std::runtime_error("cannot open " + path);
    std::vector<unsigned char> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return b;
}

Dataset load_dataset(const std::string &dir)
{
    Dataset ds;
    ds.dir = dir;
    const std::string ip = (fs::path(dir) / "dataset.json").string();
    JsonPtr idx = read_json(ip);
    const cJSON *fmt = cJSON_GetObjectItemCaseSensitive(idx.get(), "format");
    if (!cJSON_IsString(fmt) || std::string(fmt->valuestring) != "cpobu-dataset")
        bad(ip, "format", "must be \"cpobu-dataset\"");
    if ((int)need_num(idx.get(), "version", ip, "(top)") != kDatasetVersion)
        bad(ip, "version", "unsupported (this cp-world reads " + std::to_string(kDatasetVersion) + ")");
    ds.rate_hz = need_num(idx.get(), "rate_hz", ip, "(top)");
    ds.camera_hz = opt_num(idx.get(), "camera_hz", ds.rate_hz);
    ds.ticks = (long)need_num(idx.get(), "ticks", ip, "(top)");
    if (!(ds.rate_hz > 0) || ds.ticks < 1 || ds.ticks > 100000000)
        bad(ip, "rate_hz/ticks", "must be positive");
    const cJSON *nm = cJSON_GetObjectItemCaseSensitive(idx.get(), "name");
    ds.name = cJSON_IsString(nm) ? nm->valuestring : dir;
    ds.states.resize((size_t)ds.ticks);
    ds.frames.resize((size_t)ds.ticks);
    ds.frame_files.resize((size_t)ds.ticks);
    read_poses((fs::path(dir) / "poses.csv").string(), ds);
    const cJSON *cams = cJSON_GetObjectItemCaseSensitive(idx.get(), "cameras");
    if (!cJSON_IsArray(cams) || cJSON_GetArraySize(cams) < 1)
        bad(ip, "cameras", "missing or empty");
    int i = 0;
    for (const cJSON *c = cams->child; c; c = c->next, ++i) {
        std::string where = "cameras[" + std::to_string(i) + "]";
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(c, "name");
        if (!cJSON_IsString(n))
            bad(ip, where + ".name", "missing or not a string");
        int vid = (int)need_num(c, "vehicle_id", ip, where);
        const cJSON *coco = cJSON_GetObjectItemCaseSensitive(c, "coco");
        const cJSON *images = cJSON_GetObjectItemCaseSensitive(c, "images");
        std::string name = cJSON_IsString(images) ? images->valuestring : n->valuestring;
        read_camera(dir, name, cJSON_IsString(coco) ? coco->valuestring : std::string(n->valuestring) + ".json",
                    vid, ds);
    }
    return ds;
}

int run_replay(const Dataset &ds, lcm_t *lc, const RunOptions &opt, const volatile sig_atomic_t *stop, RunStats *st)
{
    long ticks = ds.ticks;
    if (opt.duration_s > 0)
        ticks = std::min(ticks, (long)std::llround(opt.duration_s * ds.rate_hz));
    const bool paced = opt.realtime_factor > 0;
    cp_period_t period;
    cp_period_init(&period, cp_mono_now(), paced ? (cp_mono_ns_t)(1e9 / (ds.rate_hz * opt.realtime_factor)) : 1);
    Publisher pub(lc);
    int rc = 0;
    for (long k = 0; k < ticks; ++k) {
        if (stop && *stop) {
            st->stopped = true;
            break;
        }
        const int64_t capture = cp_wall_now();
        for (const auto &s : ds.states[(size_t)k])
            (void)pub.state(s, cp_wall_now());
        const auto &fr = ds.frames[(size_t)k];
        for (size_t i = 0; i < fr.size(); ++i) {
            std::vector<unsigned char> jpeg;
            try {
                jpeg = read_file_bytes(ds.frame_files[(size_t)k][i]);
            } catch (const std::exception &) {
                rc = CP_ERR_IO;
                continue;
            }
            int64_t now = cp_wall_now();
            (void)pub.frame(fr[i], jpeg.data(), jpeg.size(), now, capture);
            (void)pub.truth(fr[i], now);
        }
        if (!fr.empty())
            ++st->camera_ticks;
        ++st->ticks;
        if (paced && k + 1 < ticks && cp_period_wait(&period, stop) != 0) {
            st->stopped = true;
            break;
        }
    }
    return finish_run(st, period, pub, rc);
}

} // namespace cpw
