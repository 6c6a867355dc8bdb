/* Replay mode: publishes a dataset folder (cp-world's export
 * or converted footage, layout in README.md) with the same messages live mode
 * sends: the JPEG bytes straight from the files, the camera model and truth
 * from the COCO file, vehicle states from poses.csv. */
#include "dataset.h"
#include "live.h"

#include <cjson/cJSON.h>

#include "cp_err.h"
#include "cp_limits.h"
#include "cp_time.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace cpw {

namespace fs = std::filesystem;

namespace {

constexpr long kMaxTicks = 100000000;          /* 115 days at 10 Hz; nothing is sized by it */
constexpr std::size_t kMaxRecords = 10000000;  /* states, images or annotations in one file */
constexpr std::size_t kMaxLineBytes = 4096;    /* one poses.csv line */
constexpr std::size_t kMaxJsonBytes = 512u << 20; /* one COCO or index file */
constexpr int kMaxImageSide = 16384;
constexpr long long path_id_lo = -(1LL << 52), path_id_hi = 1LL << 52;   /* exact in a double */

using JsonPtr = std::unique_ptr<cJSON, decltype(&cJSON_Delete)>;

[[noreturn]] void bad(const std::string &file, const std::string &field, const std::string &msg)
{
    throw std::runtime_error(file + ": " + field + ": " + msg);
}

JsonPtr read_json(const std::string &path)
{
    std::vector<unsigned char> b = read_file_bytes(path, kMaxJsonBytes);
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

double need_finite(const cJSON *o, const char *key, const std::string &file, const std::string &where)
{
    const double v = need_num(o, key, file, where);
    if (!std::isfinite(v))
        bad(file, where + "." + key, "must be finite");
    return v;
}

double opt_num(const cJSON *o, const char *key, double def)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : def;
}

/* Integer fields: finite, whole and within [lo, hi] before any cast (a
 * double outside the target type's range is undefined behaviour to cast). */
long long whole(double v, long long lo, long long hi, const std::string &file, const std::string &field)
{
    if (!std::isfinite(v) || v != std::floor(v) || v < (double)lo || v > (double)hi)
        bad(file, field, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return (long long)v;
}

long long need_int(const cJSON *o, const char *key, long long lo, long long hi, const std::string &file,
                   const std::string &where)
{
    return whole(need_num(o, key, file, where), lo, hi, file, where + "." + key);
}

long long opt_int(const cJSON *o, const char *key, long long def, long long lo, long long hi, const std::string &file,
                  const std::string &where)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? whole(v->valuedouble, lo, hi, file, where + "." + key) : def;
}

double opt_finite(const cJSON *o, const char *key, double def, const std::string &file, const std::string &where)
{
    const double v = opt_num(o, key, def);
    if (!std::isfinite(v))
        bad(file, where + "." + key, "must be finite");
    return v;
}

/* A file named inside the dataset must stay inside it: no absolute path, no
 * "..", no symbolic link leading out (checked on the resolved path). */
std::string inside(const std::string &dir, const std::string &rel, const std::string &file, const std::string &field)
{
    const fs::path r(rel);
    if (rel.empty() || r.is_absolute() || r.has_root_name())
        bad(file, field, "must be a relative path inside the dataset folder");
    for (const fs::path &part : r)
        if (part == "..")
            bad(file, field, "must not contain '..'");
    std::error_code ec;
    const fs::path base = fs::weakly_canonical(fs::path(dir), ec);
    const fs::path full = fs::weakly_canonical(fs::path(dir) / r, ec);
    if (ec)
        bad(file, field, "cannot resolve " + (fs::path(dir) / r).string());
    auto b = base.begin(), f = full.begin();
    for (; b != base.end(); ++b, ++f)
        if (f == full.end() || *f != *b)
            bad(file, field, "leads outside the dataset folder (" + full.string() + ")");
    return (fs::path(dir) / r).string();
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
        if (!std::isfinite(e->valuedouble))
            bad(file, where + "." + key + "[" + std::to_string(i) + "]", "must be finite");
        out[i] = e->valuedouble;
    }
}

/* Records are read into flat lists first; the per-tick index is sized by
 * the records that exist, never by the tick count a file declares. */
struct Pending {
    std::vector<StateRecord> states;
    std::vector<std::pair<FrameRecord, std::string>> frames;
};

void read_poses(const std::string &path, const Dataset &ds, Pending &pd)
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
        if (line.size() > kMaxLineBytes)
            bad(path, "line " + std::to_string(ln), "longer than " + std::to_string(kMaxLineBytes) + " bytes");
        StateRecord s;
        int n = std::sscanf(line.c_str(), "%ld,%lf,%d,%d,%lf,%lf,%lf,%lf,%d,%lf,%lf", &s.tick, &s.sim_time_s,
                            &s.vehicle_id, &s.role, &s.x, &s.y, &s.heading_rad, &s.speed_mps, &s.lane, &s.length_m,
                            &s.width_m);
        if (n != 11 || s.tick < 0 || s.tick >= ds.ticks)
            bad(path, "line " + std::to_string(ln), "expected 11 comma-separated fields with 0 <= tick < ticks");
        if (!std::isfinite(s.sim_time_s) || !std::isfinite(s.x) || !std::isfinite(s.y) ||
            !std::isfinite(s.heading_rad) || !std::isfinite(s.speed_mps) || !std::isfinite(s.length_m) ||
            !std::isfinite(s.width_m))
            bad(path, "line " + std::to_string(ln), "every number must be finite");
        if (pd.states.size() >= kMaxRecords)
            bad(path, "line " + std::to_string(ln), "more than " + std::to_string(kMaxRecords) + " states");
        pd.states.push_back(s);
    }
}

void read_camera(const std::string &dir, const std::string &name, const std::string &coco_file, int vehicle_id,
                 const Dataset &ds, Pending &pd, const std::string &index_file, const std::string &index_where)
{
    const std::string path = inside(dir, coco_file, index_file, index_where + ".coco");
    (void)inside(dir, name, index_file, index_where + ".images");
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
        g.ped_id = (int32_t)opt_int(e, "ped_id", -1, INT32_MIN, INT32_MAX, path, where);
        g.distance_m = (float)opt_finite(e, "distance_m", 0, path, where);
        g.world[0] = g.world[1] = g.world[2] = 0;
        if (cJSON_GetObjectItemCaseSensitive(e, "world"))
            read_array(e, "world", g.world, 3, path, where);
        if (in_view) {
            double b[4];
            read_array(e, "bbox", b, 4, path, where);
            for (int k = 0; k < 4; ++k)
                g.box[k] = (float)b[k];
            g.visible_fraction = (float)opt_finite(e, "visible_fraction", 1.0, path, where);
        }
        long idx = (long)opt_int(e, "gt_index", order, 0, kMaxRecords, path, where);
        ++order;
        by_image[image_id].push_back({idx, g});
    };
    int i = 0;
    for (const cJSON *a = anns ? anns->child : nullptr; a; a = a->next, ++i) {
        std::string where = "annotations[" + std::to_string(i) + "]";
        if (i >= (int)kMaxRecords)
            bad(path, "annotations", "more than " + std::to_string(kMaxRecords) + " entries");
        add_gt((long)need_int(a, "image_id", path_id_lo, path_id_hi, path, where), a, true, where);
    }
    i = 0;
    for (const cJSON *im = images->child; im; im = im->next, ++i) {
        std::string where = "images[" + std::to_string(i) + "]";
        if (i >= (int)kMaxRecords)
            bad(path, "images", "more than " + std::to_string(kMaxRecords) + " entries");
        long id = (long)need_int(im, "id", path_id_lo, path_id_hi, path, where);
        const cJSON *oov = cJSON_GetObjectItemCaseSensitive(im, "out_of_view");
        int k = 0;
        for (const cJSON *e = oov ? oov->child : nullptr; e; e = e->next, ++k)
            add_gt(id, e, false, where + ".out_of_view[" + std::to_string(k) + "]");
        FrameRecord f;
        f.vehicle_id = vehicle_id;
        f.frame_id = (int64_t)opt_int(im, "frame_id", i, 0, INT64_C(1) << 52, path, where);
        const double def_tick = std::floor((double)i * ds.rate_hz / ds.camera_hz);
        f.tick = (long)opt_int(im, "tick", std::isfinite(def_tick) && def_tick < (double)ds.ticks ? (long long)def_tick : -1,
                               0, ds.ticks - 1, path, where);
        if (f.tick < 0)
            bad(path, where + ".tick", "outside 0 .. ticks-1 of dataset.json");
        f.sim_time_s = opt_finite(im, "sim_time_s", (double)f.tick / ds.rate_hz, path, where);
        f.speed_mps = opt_finite(im, "speed_mps", 0, path, where);
        f.visibility_m = opt_finite(im, "visibility_m", 0, path, where);
        f.cam.width = (int)need_int(im, "width", 1, kMaxImageSide, path, where);
        f.cam.height = (int)need_int(im, "height", 1, kMaxImageSide, path, where);
        const cJSON *c = cJSON_GetObjectItemCaseSensitive(im, "camera");
        if (!cJSON_IsObject(c))
            bad(path, where + ".camera", "missing (fx, fy, cx, cy, position, rotation)");
        f.cam.fx = need_finite(c, "fx", path, where + ".camera");
        f.cam.fy = need_finite(c, "fy", path, where + ".camera");
        f.cam.cx = need_finite(c, "cx", path, where + ".camera");
        f.cam.cy = need_finite(c, "cy", path, where + ".camera");
        double pos[3], rot[9];
        read_array(c, "position", pos, 3, path, where + ".camera");
        read_array(c, "rotation", rot, 9, path, where + ".camera");
        for (int r = 0; r < 3; ++r) {
            f.cam.position[r] = pos[r];
            for (int q = 0; q < 3; ++q)
                f.cam.R(r, q) = rot[r * 3 + q];
        }
        f.cam.exposure_s = opt_finite(c, "exposure_s", 0, path, where + ".camera");
        f.cam.pixel_m = opt_finite(c, "pixel_m", 0, path, where + ".camera");
        auto &list = by_image[id];
        std::stable_sort(list.begin(), list.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
        for (auto &p : list)
            f.gt.push_back(p.second);
        const cJSON *fn = cJSON_GetObjectItemCaseSensitive(im, "file_name");
        if (!cJSON_IsString(fn))
            bad(path, where + ".file_name", "missing or not a string");
        const std::string file = inside(dir, (fs::path(name) / fn->valuestring).string(), path, where + ".file_name");
        pd.frames.emplace_back(std::move(f), file);
    }
}

} // namespace

std::vector<unsigned char> read_file_bytes(const std::string &path, std::size_t max_bytes)
{
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw std::runtime_error("cannot open " + path);
    std::vector<unsigned char> b;
    char chunk[65536];
    while (f) {
        f.read(chunk, sizeof chunk);
        const std::size_t got = (std::size_t)f.gcount();
        if (b.size() + got > max_bytes)
            throw std::runtime_error(path + ": larger than " + std::to_string(max_bytes) + " bytes");
        b.insert(b.end(), chunk, chunk + got);
    }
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
    if (need_num(idx.get(), "version", ip, "(top)") != kDatasetVersion)
        bad(ip, "version", "unsupported (this cp-world reads " + std::to_string(kDatasetVersion) + ")");
    ds.rate_hz = need_finite(idx.get(), "rate_hz", ip, "(top)");
    ds.camera_hz = opt_finite(idx.get(), "camera_hz", ds.rate_hz, ip, "(top)");
    if (!(ds.rate_hz > 0 && ds.rate_hz <= 1000) || !(ds.camera_hz > 0 && ds.camera_hz <= 1000))
        bad(ip, "rate_hz/camera_hz", "must be in (0, 1000]");
    ds.ticks = (long)need_int(idx.get(), "ticks", 1, kMaxTicks, ip, "(top)");
    const cJSON *nm = cJSON_GetObjectItemCaseSensitive(idx.get(), "name");
    ds.name = cJSON_IsString(nm) ? nm->valuestring : dir;
    Pending pd;
    read_poses((fs::path(dir) / "poses.csv").string(), ds, pd);
    const cJSON *cams = cJSON_GetObjectItemCaseSensitive(idx.get(), "cameras");
    if (!cJSON_IsArray(cams) || cJSON_GetArraySize(cams) < 1)
        bad(ip, "cameras", "missing or empty");
    int i = 0;
    for (const cJSON *c = cams->child; c; c = c->next, ++i) {
        std::string where = "cameras[" + std::to_string(i) + "]";
        const cJSON *n = cJSON_GetObjectItemCaseSensitive(c, "name");
        if (!cJSON_IsString(n))
            bad(ip, where + ".name", "missing or not a string");
        int vid = (int)need_int(c, "vehicle_id", 0, INT32_MAX, ip, where);
        const cJSON *coco = cJSON_GetObjectItemCaseSensitive(c, "coco");
        const cJSON *images = cJSON_GetObjectItemCaseSensitive(c, "images");
        std::string name = cJSON_IsString(images) ? images->valuestring : n->valuestring;
        read_camera(dir, name, cJSON_IsString(coco) ? coco->valuestring : std::string(n->valuestring) + ".json",
                    vid, ds, pd, ip, where);
    }
    /* The per-tick index up to the last tick that has a record. */
    long last = -1;
    for (const StateRecord &st : pd.states)
        last = std::max(last, st.tick);
    for (const auto &fr : pd.frames)
        last = std::max(last, fr.first.tick);
    ds.states.resize((size_t)(last + 1));
    ds.frames.resize((size_t)(last + 1));
    ds.frame_files.resize((size_t)(last + 1));
    for (StateRecord &st : pd.states)
        ds.states[(size_t)st.tick].push_back(st);
    for (auto &fr : pd.frames) {
        const size_t k = (size_t)fr.first.tick;
        ds.frames[k].push_back(std::move(fr.first));
        ds.frame_files[k].push_back(std::move(fr.second));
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
        static const std::vector<StateRecord> no_states;
        static const std::vector<FrameRecord> no_frames;
        const bool indexed = (size_t)k < ds.frames.size();   /* ticks past the last record are empty */
        for (const auto &s : indexed ? ds.states[(size_t)k] : no_states)
            (void)pub.state(s, cp_wall_now());
        const auto &fr = indexed ? ds.frames[(size_t)k] : no_frames;
        for (size_t i = 0; i < fr.size(); ++i) {
            std::vector<unsigned char> jpeg;
            try {
                jpeg = read_file_bytes(ds.frame_files[(size_t)k][i], CP_MAX_JPEG_BYTES);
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
        if (opt.service)
            cp_service_kick(opt.service, cp_mono_now(), 1);
        if (paced && k + 1 < ticks && cp_period_wait(&period, stop) != 0) {
            st->stopped = true;
            break;
        }
    }
    return finish_run(st, period, pub, rc);
}

} // namespace cpw
