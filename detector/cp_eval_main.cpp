/* cp-eval: measures a person detector on a COCO-format folder (issue 5 item
 * 5). Thin main over eval_run.h / model.h; prints one JSON object on stdout.
 * Exit 0 on success, 2 on bad arguments or input, 1 on an internal failure. */
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <opencv2/core/utils/logger.hpp>

#include "coco.h"
#include "detect_config.h"
#include "eval_run.h"
#include "model.h"
#include "model_resolve.h"

namespace {

const char *kUsage =
    "usage: cp-eval --images DIR --gt COCO.json [--model NAME|PATH] [--dets RESULTS.json]\n"
    "               [--score S] [--category person] [--plot PR.png] [--draw DIR]\n"
    "               [--save-dets RESULTS.json] [--min-score S] [--config FILE] [--set k=v]...\n"
    "Runs the model (default yolov3-tiny) over the images of COCO.json (file_name relative to\n"
    "DIR), or takes detections from a COCO results file, and prints JSON metrics: precision,\n"
    "recall, f1 at score S (default 0.25), mean_iou of matched boxes, ap50 (VOC all-point,\n"
    "IoU 0.5), counts. iscrowd/ignore boxes count neither as hits nor misses. --min-score is\n"
    "the detector's own threshold for the AP curve (default 0.05). Settings (--set):\n";

int usage_error(const std::string &msg)
{
    std::fprintf(stderr, "cp-eval: %s (see --help)\n", msg.c_str());
    return 2;
}

bool parse_unit(const char *s, double &v)
{
    char *end = nullptr;
    v = std::strtod(s, &end);
    return end != s && *end == '\0' && std::isfinite(v) && v >= 0.0 && v <= 1.0;
}

bool is_dir(const std::string &p)
{
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

void json_string(const char *key, const std::string &v, bool comma)
{
    std::printf("  \"%s\": \"", key);
    for (char ch : v) {
        if (ch == '"' || ch == '\\')
            std::printf("\\%c", ch);
        else if (static_cast<unsigned char>(ch) < 0x20)
            std::printf("\\u%04x", ch);
        else
            std::putchar(ch);
    }
    std::printf("\"%s\n", comma ? "," : "");
}

} // namespace

int main(int argc, char **argv)
{
    /* OpenCV's own log lines would break the one-line error rule; its
     * failures reach us as exceptions and are reported there. */
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    std::size_t ntab;
    const cp_cfg_entry_t *tab = cpd::detect_config_table(&ntab);
    cpd::DetectConfig cfg;
    if (cp_config_defaults(tab, ntab, &cfg) < 0)
        return 1;
    std::string images, gt_path, dets_path, plot, draw, save, category = "person";
    double score = 0.25, min_score = 0.05;
    cpd::ConfigArgs cargs;
    std::string e;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const bool has = i + 1 < argc;
        if (!std::strcmp(a, "-h") || !std::strcmp(a, "--help")) {
            std::fputs(kUsage, stdout);
            cp_config_print_help(tab, ntab, stdout);
            return 0;
        }
        if (!has)
            return usage_error(std::string("option '") + a + "' needs a value");
        const char *v = argv[++i];
        if (!std::strcmp(a, "--images")) images = v;
        else if (!std::strcmp(a, "--gt")) gt_path = v;
        else if (!std::strcmp(a, "--dets")) dets_path = v;
        else if (!std::strcmp(a, "--plot")) plot = v;
        else if (!std::strcmp(a, "--draw")) draw = v;
        else if (!std::strcmp(a, "--save-dets")) save = v;
        else if (!std::strcmp(a, "--category")) category = v;
        else if (!std::strcmp(a, "--score")) {
            if (!parse_unit(v, score))
                return usage_error(std::string("--score needs a number in [0,1], got '") + v + "'");
        } else if (!std::strcmp(a, "--min-score")) {
            if (!parse_unit(v, min_score))
                return usage_error(std::string("--min-score needs a number in [0,1], got '") + v + "'");
        } else {
            const int taken = cpd::config_option(cfg, cargs, a, v, e);
            if (taken < 0) {
                std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
                return 2;
            }
            if (taken == 0)
                return usage_error(std::string("unknown option '") + a + "'");
        }
    }
    if (cpd::config_finish(cfg, cargs, e) < 0) {
        std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
        return 2;
    }
    if (images.empty() || gt_path.empty())
        return usage_error("--images and --gt are required");
    if (!dets_path.empty() && cargs.model)
        return usage_error("--dets and --model exclude each other");
    if (!is_dir(images))
        return usage_error(std::string("--images: not a folder: ") + images.c_str());
    if (!draw.empty() && !is_dir(draw))
        return usage_error(std::string("--draw: not a folder: ") + draw.c_str());

    cpd::CocoGt gt;
    if (cpd::coco_load_gt(gt_path, category, gt, e) < 0) {
        std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
        return 2;
    }
    std::vector<std::vector<cpd::Box>> dets(gt.images.size());
    std::string model_label;
    double pre = 0, fwd = 0, post = 0;
    long long inputs = 0;
    if (!dets_path.empty()) {
        if (cpd::coco_load_results(dets_path, gt, dets, e) < 0) {
            std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
            return 2;
        }
        model_label = "results:" + dets_path;
    } else {
        cpd::ModelSpec spec;
        if (cpd::resolve_model(cfg.model, cfg.models_dir, static_cast<int>(cfg.input_size), cfg.person_classes, spec,
                               e) < 0) {
            std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
            return 2;
        }
        cpd::DetectorParams dp = cpd::detector_params(cfg);
        dp.score_thr = static_cast<float>(min_score);
        cpd::Detector det;
        if (det.load(spec, dp, e) < 0) {
            std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
            return 2;
        }
        model_label = spec.name;
        for (std::size_t k = 0; k < gt.images.size(); ++k) {
            cv::Mat img;
            if (cpd::read_image(images, gt.images[k], img, e) < 0) {
                std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
                return 2;
            }
            cpd::Detections d;
            cpd::StageTimes t;
            if (det.detect(&img, 1, &d, &t, e) < 0) {
                std::fprintf(stderr, "cp-eval: %s: %s\n", gt.images[k].file_name.c_str(), e.c_str());
                return 2;
            }
            pre += t.pre_ms;
            fwd += t.forward_ms;
            post += t.post_ms;
            inputs += det.last_inputs();
            dets[k].assign(d.v.begin(), d.v.begin() + static_cast<std::ptrdiff_t>(d.n));
        }
    }
    if (!draw.empty())
        for (std::size_t k = 0; k < gt.images.size(); ++k) {
            cv::Mat img;
            if (cpd::read_image(images, gt.images[k], img, e) < 0) {
                std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
                return 2;
            }
            if (cpd::write_drawn(draw + "/" + std::to_string(gt.images[k].id) + ".jpg", img, gt.images[k].gt, dets[k],
                                 static_cast<float>(score), e) < 0) {
                std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
                return 2;
            }
        }
    if (!save.empty() && cpd::coco_write_results(save, gt, dets, e) < 0) {
        std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
        return 2;
    }
    cpd::EvalReport r;
    if (cpd::evaluate(gt, dets, static_cast<float>(score), r, e) < 0) {
        std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
        return 2;
    }
    if (!plot.empty() && cpd::write_pr_plot(plot, r, model_label, e) < 0) {
        std::fprintf(stderr, "cp-eval: %s\n", e.c_str());
        return 2;
    }
    const cpd::Counts &c = r.at_score;
    std::printf("{\n");
    std::printf("  \"precision\": %.6f,\n  \"recall\": %.6f,\n  \"f1\": %.6f,\n", c.precision(), c.recall(), c.f1());
    std::printf("  \"mean_iou\": %.6f,\n  \"ap50\": %.6f,\n", c.mean_iou(), r.ap50);
    std::printf("  \"n_images\": %lld,\n  \"n_gt\": %lld,\n  \"n_det\": %lld,\n  \"tp\": %lld,\n  \"fp\": %lld,\n",
                r.n_images, c.n_gt, c.n_det, c.tp, c.n_det - c.tp);
    std::printf("  \"n_ignored_gt\": %lld,\n  \"n_ignored_det\": %lld,\n  \"n_det_ap\": %lld,\n", r.n_ignored_gt,
                c.n_ignored_det, r.n_det_all);
    std::printf("  \"score\": %.4f,\n  \"iou_threshold\": 0.5,\n", score);
    if (dets_path.empty() && r.n_images > 0) {
        const double n = static_cast<double>(r.n_images);
        std::printf("  \"pre_ms\": %.3f,\n  \"forward_ms\": %.3f,\n  \"post_ms\": %.3f,\n", pre / n, fwd / n, post / n);
        std::printf("  \"network_inputs_per_image\": %.3f,\n", static_cast<double>(inputs) / n);
    }
    json_string("category", category, true);
    json_string("model", model_label, false);
    std::printf("}\n");
    return 0;
}
