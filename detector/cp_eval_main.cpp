/* cp-eval: measures a person detector on a COCO-format folder. Thin main
 * over eval_run.h / model.h (arguments: cp_cli.h over the detector's config
 * table); prints one JSON object on stdout.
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
#include "cp_cli.h"
#include "detect_config.h"
#include "eval_run.h"
#include "model.h"
#include "model_resolve.h"

namespace {

const cp_cli_opt_t kOpts[] = {
    {"--images", nullptr, "DIR", "folder of the images (file_name in COCO.json is relative to it); required"},
    {"--gt", nullptr, "COCO.json", "ground truth, COCO format; required"},
    {"--model", nullptr, "NAME|PATH", "the detector (default yolov3-tiny); excludes --dets"},
    {"--dets", nullptr, "RESULTS.json", "take detections from a COCO results file instead of a model"},
    {"--score", nullptr, "S", "score threshold of precision, recall, f1 (default 0.25)"},
    {"--min-score", nullptr, "S", "the detector's own threshold for the AP curve (default 0.05)"},
    {"--category", nullptr, "NAME", "the COCO category measured (default person)"},
    {"--plot", nullptr, "PR.png", "write the precision-recall plot"},
    {"--draw", nullptr, "DIR", "write every image with its boxes drawn"},
    {"--save-dets", nullptr, "RESULTS.json", "write the detections as a COCO results file"},
};

struct Args {
    cpd::DetectConfig *cfg = nullptr;
    const cp_cfg_entry_t *tab = nullptr;
    std::size_t ntab = 0;
    std::string images, gt_path, dets_path, plot, draw, save, category = "person";
    double score = 0.25, min_score = 0.05;
    bool model_given = false;
};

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

int on_option(void *ctx, const char *flag, const char *v, char *err, std::size_t errlen)
{
    Args &a = *static_cast<Args *>(ctx);
    const std::string f = flag;
    if (f == "--score" || f == "--min-score") {
        if (!parse_unit(v, f == "--score" ? a.score : a.min_score)) {
            std::snprintf(err, errlen, "needs a number in [0,1], got '%s'", v);
            return -1;
        }
        return 0;
    }
    if (f == "--model") {
        a.model_given = true;
        return cp_config_set(a.tab, a.ntab, a.cfg, "model", v, err, errlen) == 0 ? 0 : -1;
    }
    std::string *dst = f == "--images" ? &a.images : f == "--gt" ? &a.gt_path : f == "--dets" ? &a.dets_path
                       : f == "--plot" ? &a.plot : f == "--draw" ? &a.draw : f == "--save-dets" ? &a.save
                                                                               : &a.category;
    *dst = v;
    return 0;
}

int check(void *ctx, char *err, std::size_t errlen)
{
    const Args &a = *static_cast<Args *>(ctx);
    std::string e;
    if (a.images.empty() || a.gt_path.empty())
        e = "--images and --gt are required";
    else if (!a.dets_path.empty() && a.model_given)
        e = "--dets and --model exclude each other";
    else if (!is_dir(a.images))
        e = "--images: not a folder: " + a.images;
    else if (!a.draw.empty() && !is_dir(a.draw))
        e = "--draw: not a folder: " + a.draw;
    std::snprintf(err, errlen, "%s", e.c_str());
    return e.empty() ? 0 : -1;
}

/* Measures and prints the JSON report: 0, or 2 with one line on stderr. */
int run(const Args &args, const cpd::DetectConfig &cfg)
{
    const std::string &images = args.images, &gt_path = args.gt_path, &dets_path = args.dets_path,
                      &plot = args.plot, &draw = args.draw, &save = args.save, &category = args.category;
    const double score = args.score, min_score = args.min_score;
    std::string e;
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

} // namespace

int main(int argc, char **argv)
{
    /* OpenCV's own log lines would break the one-line error rule; its
     * failures reach us as exceptions and are reported there. */
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    cpd::DetectConfig cfg;
    cp_cli_t cli;
    if (!cpd::config_cli(cfg, "cp-eval", cli))
        return 1;
    Args args;
    args.cfg = &cfg;
    args.tab = cli.table;
    args.ntab = cli.n_table;
    cli.synopsis = "--images DIR --gt COCO.json [options]";
    cli.about = "Runs the model over the images of COCO.json, or takes detections from a COCO results file, and\n"
                "prints JSON metrics: precision, recall, f1 at --score, mean_iou of matched boxes, ap50 (VOC\n"
                "all-point, IoU 0.5), counts. iscrowd/ignore boxes count neither as hits nor misses.";
    cli.opts = kOpts;
    cli.n_opts = sizeof kOpts / sizeof kOpts[0];
    cli.on_option = on_option;
    cli.check = check;
    cli.ctx = &args;
    const int prc = cp_cli_parse(&cli, argc, argv);
    if (prc != CP_CLI_RUN)
        return prc;
    return run(args, cfg);
}
