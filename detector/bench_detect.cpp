/* cp-bench-detect: the detector's benchmark, run by
 * tools/bench/detector.sh, never by CI. Measures on this machine, in one run:
 *  1. per-stage latency (pre, forward, post) median and p95 at the default
 *     input, one frame per call and batches of 4 frames per forward, next to
 *     the raw cv::dnn::Net::forward time of the same network;
 *  2. frames per second of the cp-detect engine (JPEG decode + detect +
 *     fusion + publish) for the ego plus three helper streams, each offered
 *     at --rate Hz, with the frames detected and dropped;
 *  3. small-pedestrian recall vs time for tiling settings: real person crops
 *     (the regression boxes of bus.jpg) pasted at heights 40..200 px into
 *     640x480 synthetic road frames, written as a COCO set (images + gt.json
 *     in --out) so cp-eval can re-measure it, recall at IoU 0.5, score 0.25.
 * Prints plain "key value" lines and a JSON summary; nothing is hard-coded. */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cp_config.h"
#include "cp_log.h"
#include "cp_time.h"
#include "camera.h"
#include "camera_lcm.h"
#include "coco.h"
#include "cp_camera_frame_t.h"
#include "cp_helper_frame_t.h"
#include "detect_config.h"
#include "detect_node.h"
#include "eval_run.h"
#include "model.h"
#include "model_resolve.h"

#include "cp_rng.h"

using namespace cpd;

namespace {

struct Dist {
    double median, p95, mean;
};

Dist dist(std::vector<double> v)
{
    Dist d{0, 0, 0};
    if (v.empty())
        return d;
    std::sort(v.begin(), v.end());
    d.median = v[v.size() / 2];
    d.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1)];
    for (double x : v)
        d.mean += x;
    d.mean /= static_cast<double>(v.size());
    return d;
}

std::string cache_dir()
{
    const char *h = std::getenv("CPOBU_HOME");
    if (h && *h)
        return h;
    const char *home = std::getenv("HOME");
    return std::string(home ? home : ".") + "/.cache/cpobu";
}

int load(const char *model, int input, const DetectorParams &p, Detector &d)
{
    ModelSpec spec;
    std::string err;
    if (resolve_model(model, "", input, "", spec, err) < 0 || d.load(spec, p, err) < 0) {
        std::fprintf(stderr, "cp-bench-detect: %s\n", err.c_str());
        return -1;
    }
    return 0;
}

/* 1. stage latency */
int bench_stages(const char *model, const cv::Mat &frame, int runs, std::string &json)
{
    for (int batch : {1, 4}) {
        DetectorParams p;
        p.batch_max = batch;
        Detector d;
        if (load(model, 0, p, d) < 0)
            return -1;
        std::vector<double> pre, fwd, post, total, raw;
        cv::Mat frames[kMaxBatchFrames] = {frame, frame, frame, frame};
        Detections out[kMaxBatchFrames];
        StageTimes t[kMaxBatchFrames];
        std::string err;
        for (int r = -3; r < runs; ++r) {
            const cp_mono_ns_t t0 = cp_mono_now();
            if (d.detect(frames, batch, out, t, err) < 0) {
                std::fprintf(stderr, "cp-bench-detect: %s\n", err.c_str());
                return -1;
            }
            const double call_ms = static_cast<double>(cp_mono_now() - t0) / 1e6;
            if (r < 0)
                continue;
            /* Per call: the batch's total in each stage. */
            pre.push_back(t[0].pre_ms * batch);
            fwd.push_back(t[0].forward_ms * batch);
            post.push_back(t[0].post_ms * batch);
            total.push_back(call_ms);
        }
        const Dist a = dist(pre), b = dist(fwd), c = dist(post), e = dist(total);
        std::printf("stages batch %d (%s, input %d, %d runs): per call pre %.2f/%.2f fwd %.1f/%.1f post %.2f/%.2f "
                    "total %.1f/%.1f ms (median/p95); per frame total %.1f ms\n",
                    batch, model, d.spec().input, runs, a.median, a.p95, b.median, b.p95, c.median, c.p95, e.median,
                    e.p95, e.median / batch);
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "%s\"batch%d\": {\"input\": %d, \"runs\": %d, \"pre_ms_median\": %.3f, \"pre_ms_p95\": %.3f, "
                      "\"forward_ms_median\": %.3f, \"forward_ms_p95\": %.3f, \"post_ms_median\": %.3f, "
                      "\"post_ms_p95\": %.3f, \"call_ms_median\": %.3f, \"call_ms_p95\": %.3f, "
                      "\"per_frame_ms_median\": %.3f}",
                      json.empty() ? "" : ", ", batch, d.spec().input, runs, a.median, a.p95, b.median, b.p95,
                      c.median, c.p95, e.median, e.p95, e.median / batch);
        json += buf;
    }
    /* Raw forward: the network alone on a prepared blob. */
    ModelSpec spec;
    std::string err;
    if (resolve_model(model, "", 0, "", spec, err) < 0)
        return -1;
    cv::dnn::Net net = spec.family == Family::DarknetYolo ? cv::dnn::readNetFromDarknet(spec.file_a, spec.file_b)
                       : spec.family == Family::Yolov8Onnx ? cv::dnn::readNetFromONNX(spec.file_a)
                                                            : cv::dnn::readNetFromTensorflow(spec.file_a, spec.file_b);
    cv::Mat in;
    cv::resize(frame, in, cv::Size(spec.input, spec.input));
    cv::Mat blob = cv::dnn::blobFromImage(in, 1 / 255.0, cv::Size(), cv::Scalar(), true, false);
    std::vector<cv::Mat> outs;
    std::vector<double> raw;
    const auto names = net.getUnconnectedOutLayersNames();
    for (int r = -3; r < runs; ++r) {
        net.setInput(blob);
        const cp_mono_ns_t t0 = cp_mono_now();
        net.forward(outs, names);
        if (r >= 0)
            raw.push_back(static_cast<double>(cp_mono_now() - t0) / 1e6);
    }
    const Dist r = dist(raw);
    std::printf("raw Net::forward (%s, input %d, %d runs): %.1f/%.1f ms (median/p95)\n", model, spec.input, runs,
                r.median, r.p95);
    char buf[160];
    std::snprintf(buf, sizeof buf, ", \"raw_forward_ms_median\": %.3f, \"raw_forward_ms_p95\": %.3f", r.median, r.p95);
    json += buf;
    return 0;
}

/* 2. ego + 3 helpers through the engine, offered at rate Hz each, for secs. */
int bench_streams(const char *model, const cv::Mat &frame, double rate, double secs, int batch, std::string &json)
{
    std::size_t n;
    const cp_cfg_entry_t *tab = detect_config_table(&n);
    DetectConfig cfg;
    char err[128];
    if (cp_config_defaults(tab, n, &cfg) < 0)
        return -1;
    std::snprintf(cfg.model, sizeof cfg.model, "%s", model);
    cfg.batch_max = batch;
    lcm_t *lc = lcm_create("memq://");
    DetectNode node;
    std::string e;
    cp_log_level = CP_LOG_ERROR;
    if (!lc || node.init(cfg, 1, lc, e) < 0) {
        std::fprintf(stderr, "cp-bench-detect: %s\n", e.c_str());
        return -1;
    }
    (void)err;
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", frame, jpeg);
    const Camera cam = make_camera(640, 480, 1.047, 0, 0, 1.5, 0, 0.02);
    /* Encoded messages: one ego camera frame, three helper frames. */
    std::vector<std::vector<std::uint8_t>> msgs(4);
    for (int s = 0; s < 4; ++s) {
        if (s == 0) {
            cp_camera_frame_t m;
            std::memset(&m, 0, sizeof m);
            m.vehicle_id = 1;
            camera_to_msg(cam, m.camera);
            m.jpeg_size = static_cast<int32_t>(jpeg.size());
            m.jpeg = jpeg.data();
            msgs[0].resize(static_cast<std::size_t>(cp_camera_frame_t_encoded_size(&m)));
            (void)cp_camera_frame_t_encode(msgs[0].data(), 0, static_cast<int>(msgs[0].size()), &m);
        } else {
            cp_helper_frame_t m;
            std::memset(&m, 0, sizeof m);
            m.ego_id = 1;
            m.helper_id = 10 + s;
            camera_to_msg(cam, m.camera);
            m.jpeg_size = static_cast<int32_t>(jpeg.size());
            m.jpeg = jpeg.data();
            msgs[static_cast<std::size_t>(s)].resize(static_cast<std::size_t>(cp_helper_frame_t_encoded_size(&m)));
            (void)cp_helper_frame_t_encode(msgs[static_cast<std::size_t>(s)].data(), 0,
                                           static_cast<int>(msgs[static_cast<std::size_t>(s)].size()), &m);
        }
    }
    const cp_mono_ns_t period = static_cast<cp_mono_ns_t>(1e9 / rate);
    const cp_mono_ns_t start = cp_mono_now(), end = start + static_cast<cp_mono_ns_t>(secs * 1e9);
    /* Streams are staggered by a quarter period; arrivals due by now are
     * delivered before each step, as the daemon's drain does. */
    cp_mono_ns_t next[4];
    for (int s = 0; s < 4; ++s)
        next[s] = start + s * period / 4;
    long long offered = 0;
    std::vector<double> step_ms;
    while (cp_mono_now() < end) {
        const cp_mono_ns_t now = cp_mono_now();
        for (int s = 0; s < 4; ++s)
            while (next[s] <= now) {
                if (s == 0)
                    node.on_camera(msgs[0].data(), static_cast<int>(msgs[0].size()), now);
                else
                    node.on_helper(msgs[static_cast<std::size_t>(s)].data(),
                                   static_cast<int>(msgs[static_cast<std::size_t>(s)].size()), now);
                next[s] += period;
                ++offered;
            }
        const cp_mono_ns_t t0 = cp_mono_now();
        const int done = node.step(t0);
        if (done > 0)
            step_ms.push_back(static_cast<double>(cp_mono_now() - t0) / 1e6 / done);
        while (lcm_handle_timeout(lc, 0) > 0) {
        }
        if (done == 0) {
            cp_mono_ns_t soonest = next[0];
            for (int s = 1; s < 4; ++s)
                soonest = std::min(soonest, next[s]);
            (void)cp_sleep_until(std::min(soonest, end), nullptr);
        }
    }
    const double el = static_cast<double>(cp_mono_now() - start) / 1e9;
    const DetectStats &st = node.stats();
    const Dist d = dist(step_ms);
    std::printf("streams ego+3 helpers at %.1f Hz each, batch_max %d, %.1f s: offered %lld (%.1f fps), detected %lld "
                "(%.2f fps), dropped %lld, fused %lld, per-frame engine time %.1f/%.1f ms (median/p95), max "
                "wait %.1f ms, max arrival->published latency %.1f ms\n",
                rate, batch, el, offered, static_cast<double>(offered) / el, st.frames_detected,
                static_cast<double>(st.frames_detected) / el, st.dropped, st.fused_cycles, d.median, d.p95,
                st.max_wait_ms, st.max_latency_ms);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s\"streams_batch%d\": {\"rate_hz_per_stream\": %.2f, \"seconds\": %.2f, \"offered\": %lld, "
                  "\"detected\": %lld, \"detected_fps\": %.3f, \"dropped\": %lld, \"fused_cycles\": %lld, "
                  "\"per_frame_ms_median\": %.3f, \"per_frame_ms_p95\": %.3f, \"max_wait_ms\": %.1f, \"max_latency_ms\": %.1f}",
                  json.empty() ? "" : ", ", batch, rate, el, offered, st.frames_detected,
                  static_cast<double>(st.frames_detected) / el, st.dropped, st.fused_cycles, d.median, d.p95,
                  st.max_wait_ms, st.max_latency_ms);
    json += buf;
    lcm_destroy(lc);
    return 0;
}

/* 3. small pedestrians. */
cv::Mat road_background(cp_rng_t &rng)
{
    cv::Mat bg(480, 640, CV_8UC3);
    const int horizon = 200 + static_cast<int>(cp_rng_range(&rng, 0, 40));
    for (int y = 0; y < 480; ++y) {
        cv::Vec3b c;
        if (y < horizon) {   /* sky to haze */
            const double f = y / static_cast<double>(horizon);
            c = cv::Vec3b(static_cast<uchar>(230 - 40 * f), static_cast<uchar>(200 - 30 * f), static_cast<uchar>(170 - 20 * f));
        } else {             /* asphalt, darker near */
            const double f = (y - horizon) / static_cast<double>(480 - horizon);
            const uchar g = static_cast<uchar>(140 - 60 * f);
            c = cv::Vec3b(g, g, static_cast<uchar>(g + 5));
        }
        bg.row(y).setTo(c);
    }
    cv::Mat noise(480, 640, CV_16SC3);
    cv::RNG cvrng(cp_rng_u64(&rng));   /* seeded from the logged seed */
    cvrng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(6));
    cv::Mat bg16;
    bg.convertTo(bg16, CV_16SC3);
    bg16 += noise;
    bg16.convertTo(bg, CV_8UC3);
    /* Lane markings converge to the horizon. */
    cv::line(bg, cv::Point(320, horizon), cv::Point(100, 479), cv::Scalar(220, 220, 220), 3);
    cv::line(bg, cv::Point(320, horizon), cv::Point(560, 479), cv::Scalar(220, 220, 220), 3);
    return bg;
}

int make_small_set(const std::string &out, int per_height, CocoGt &gt, cp_rng_t &rng)
{
    const cv::Mat bus = cv::imread(cache_dir() + "/testdata/bus.jpg");
    if (bus.empty()) {
        std::fprintf(stderr, "cp-bench-detect: no bus.jpg (run tools/setup.sh)\n");
        return -1;
    }
    /* The three whole people of bus.jpg (regression boxes, test_detector_model). */
    const cv::Rect people[3] = {cv::Rect(45, 400, 164, 488), cv::Rect(201, 426, 133, 377), cv::Rect(686, 468, 124, 412)};
    const int heights[5] = {40, 60, 90, 130, 200};
    gt = CocoGt();
    gt.category_id = 1;
    mkdir(out.c_str(), 0755);
    long long id = 0;
    for (int hi = 0; hi < 5; ++hi)
        for (int k = 0; k < per_height; ++k) {
            cv::Mat img = road_background(rng);
            const cv::Rect &src = people[k % 3];
            const int h = heights[hi];
            const int w = std::max(4, static_cast<int>(std::lround(h * src.width / static_cast<double>(src.height))));
            const int foot = std::min(479, 260 + static_cast<int>(cp_rng_range(&rng, 0, 200)));
            const int x = static_cast<int>(cp_rng_range(&rng, 10, 630 - w));
            const int y = std::max(0, foot - h);
            cv::Mat crop;
            cv::resize(bus(src), crop, cv::Size(w, std::min(h, 480 - y)), 0, 0, cv::INTER_AREA);
            crop.copyTo(img(cv::Rect(x, y, crop.cols, crop.rows)));
            CocoImage ci;
            ci.id = ++id;
            char name[64];
            std::snprintf(name, sizeof name, "h%03d_%03d.jpg", h, k);
            ci.file_name = name;
            ci.width = 640;
            ci.height = 480;
            GtBox g;
            g.box.x = static_cast<float>(x);
            g.box.y = static_cast<float>(y);
            g.box.w = static_cast<float>(crop.cols);
            g.box.h = static_cast<float>(crop.rows);
            g.id = static_cast<int>(id);
            ci.gt.push_back(g);
            if (!cv::imwrite(out + "/" + name, img, {cv::IMWRITE_JPEG_QUALITY, 90}))
                return -1;
            gt.images.push_back(ci);
        }
    /* COCO ground truth for cp-eval. */
    FILE *f = std::fopen((out + "/gt.json").c_str(), "w");
    if (!f)
        return -1;
    std::fprintf(f, "{\"images\": [");
    for (std::size_t i = 0; i < gt.images.size(); ++i)
        std::fprintf(f, "%s{\"id\": %lld, \"file_name\": \"%s\", \"width\": 640, \"height\": 480}", i ? ", " : "",
                     gt.images[i].id, gt.images[i].file_name.c_str());
    std::fprintf(f, "],\n\"annotations\": [");
    for (std::size_t i = 0; i < gt.images.size(); ++i) {
        const Box &b = gt.images[i].gt[0].box;
        std::fprintf(f, "%s{\"id\": %lld, \"image_id\": %lld, \"category_id\": 1, \"bbox\": [%.0f, %.0f, %.0f, %.0f], \"iscrowd\": 0}",
                     i ? ",\n" : "", gt.images[i].id, gt.images[i].id, static_cast<double>(b.x),
                     static_cast<double>(b.y), static_cast<double>(b.w), static_cast<double>(b.h));
    }
    std::fprintf(f, "],\n\"categories\": [{\"id\": 1, \"name\": \"person\"}]}\n");
    return std::fclose(f) == 0 ? 0 : -1;
}

struct TileCase {
    const char *name;
    int input;
    TileSpec tiles;
};

int bench_small(const char *model, const std::string &out, int per_height, std::uint64_t seed, std::string &json)
{
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    CocoGt gt;
    if (make_small_set(out, per_height, gt, rng) < 0)
        return -1;
    std::printf("small-pedestrian set: %zu frames in %s (seed %llu), %d per height 40/60/90/130/200 px\n",
                gt.images.size(), out.c_str(), static_cast<unsigned long long>(seed), per_height);
    std::vector<TileCase> cases;
    TileSpec full;
    cases.push_back({"full-416", 416, full});
    cases.push_back({"full-608", 608, full});
    TileSpec g22;
    g22.rows = 2;
    g22.cols = 2;
    g22.overlap = 0.2f;
    cases.push_back({"full+2x2-416", 416, g22});
    TileSpec band;
    band.rows = 1;
    band.cols = 2;
    band.overlap = 0.2f;
    band.roi_y0 = 0.3f;
    band.roi_y1 = 1.0f;
    cases.push_back({"full+band1x2-416", 416, band});
    TileSpec g33 = g22;
    g33.rows = 3;
    g33.cols = 3;
    cases.push_back({"full+3x3-416", 416, g33});
    std::string rows;
    for (const TileCase &c : cases) {
        DetectorParams p;
        p.tiles = c.tiles;
        Detector d;
        if (load(model, c.input, p, d) < 0)
            return -1;
        std::vector<std::vector<Box>> dets(gt.images.size());
        std::vector<double> ms;
        std::string err;
        for (std::size_t i = 0; i < gt.images.size(); ++i) {
            cv::Mat img = cv::imread(out + "/" + gt.images[i].file_name);
            Detections o;
            StageTimes t;
            const cp_mono_ns_t t0 = cp_mono_now();
            if (d.detect(&img, 1, &o, &t, err) < 0) {
                std::fprintf(stderr, "cp-bench-detect: %s\n", err.c_str());
                return -1;
            }
            ms.push_back(static_cast<double>(cp_mono_now() - t0) / 1e6);
            dets[i].assign(o.v.begin(), o.v.begin() + static_cast<std::ptrdiff_t>(o.n));
        }
        /* Recall per height at score 0.25, IoU 0.5. */
        std::printf("  %-18s inputs %d  %.1f ms/frame (median)  recall", c.name, d.last_inputs(), dist(ms).median);
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s{\"case\": \"%s\", \"network_inputs\": %d, \"ms_per_frame_median\": %.2f, \"recall\": {",
                      rows.empty() ? "" : ", ", c.name, d.last_inputs(), dist(ms).median);
        rows += buf;
        for (int hi = 0; hi < 5; ++hi) {
            CocoGt part;
            part.category_id = 1;
            std::vector<std::vector<Box>> pd;
            for (std::size_t i = static_cast<std::size_t>(hi * per_height);
                 i < static_cast<std::size_t>((hi + 1) * per_height); ++i) {
                part.images.push_back(gt.images[i]);
                pd.push_back(dets[i]);
            }
            EvalReport r;
            (void)evaluate(part, pd, 0.25f, r, err);
            const int h[5] = {40, 60, 90, 130, 200};
            std::printf("  %dpx %.0f%%", h[hi], 100.0 * r.at_score.recall());
            std::snprintf(buf, sizeof buf, "%s\"%d\": %.4f", hi ? ", " : "", h[hi], r.at_score.recall());
            rows += buf;
        }
        EvalReport all;
        (void)evaluate(gt, dets, 0.25f, all, err);
        std::printf("  | all: recall %.3f precision %.3f AP50 %.3f\n", all.at_score.recall(), all.at_score.precision(),
                    all.ap50);
        std::snprintf(buf, sizeof buf, "}, \"recall_all\": %.4f, \"precision_all\": %.4f, \"ap50\": %.4f}",
                      all.at_score.recall(), all.at_score.precision(), all.ap50);
        rows += buf;
    }
    json += std::string(json.empty() ? "" : ", ") + "\"small_pedestrians\": [" + rows + "]";
    return 0;
}

} // namespace

int main(int argc, char **argv)
{
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    const char *model = "yolov3-tiny";
    int runs = 30, per_height = 20;
    double rate = 10.0, secs = 10.0;
    std::uint64_t seed = 1;
    std::string out = "/tmp/cpobu-small-peds";
    bool do_stages = true, do_streams = true, do_small = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : nullptr;
        if (a == "--model" && v) model = argv[++i];
        else if (a == "--runs" && v) runs = std::atoi(argv[++i]);
        else if (a == "--per-height" && v) per_height = std::atoi(argv[++i]);
        else if (a == "--rate" && v) rate = std::atof(argv[++i]);
        else if (a == "--seconds" && v) secs = std::atof(argv[++i]);
        else if (a == "--seed" && v) seed = std::strtoull(argv[++i], nullptr, 10);
        else if (a == "--out" && v) out = argv[++i];
        else if (a == "--only" && v) {
            const std::string w = argv[++i];
            do_stages = w == "stages";
            do_streams = w == "streams";
            do_small = w == "small";
        } else {
            std::fprintf(stderr,
                         "usage: cp-bench-detect [--model NAME|PATH] [--runs N] [--rate HZ] [--seconds S]\n"
                         "       [--per-height N] [--seed N] [--out DIR] [--only stages|streams|small]\n");
            return 2;
        }
    }
    if (runs < 1 || per_height < 1 || !(rate > 0) || !(secs > 0))
        return 2;
    cv::setNumThreads(2);
    cv::Mat bus = cv::imread(cache_dir() + "/testdata/bus.jpg"), frame;
    if (bus.empty()) {
        std::fprintf(stderr, "cp-bench-detect: no bus.jpg (run tools/setup.sh)\n");
        return 2;
    }
    cv::resize(bus, frame, cv::Size(640, 480));
    std::printf("cp-bench-detect: model %s, frame 640x480 (bus.jpg resized), cv threads %d\n", model,
                cv::getNumThreads());
    std::string json;
    if (do_stages && bench_stages(model, frame, runs, json) < 0)
        return 1;
    if (do_streams && (bench_streams(model, frame, rate, secs, 1, json) < 0 ||
                       bench_streams(model, frame, rate, secs, 4, json) < 0))
        return 1;
    if (do_small && bench_small(model, out, per_height, seed, json) < 0)
        return 1;
    std::printf("JSON {\"model\": \"%s\", %s}\n", model, json.c_str());
    return 0;
}
