/* The measurement behind cp-eval: detections for every image of a COCO data
 * set (from a model, or a results file), matched against the ground truth
 * (metrics.h), summarised as precision / recall / F1 at a score threshold,
 * mean IoU of matched boxes, VOC all-point AP50 and counts; a PR curve and
 * images with boxes drawn on request. */
#ifndef CP_DETECT_EVAL_RUN_H
#define CP_DETECT_EVAL_RUN_H

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "coco.h"
#include "metrics.h"

namespace cpd {

struct EvalReport {
    Counts at_score;            /* at the score threshold */
    double ap50 = 0;
    long long n_images = 0;
    long long n_ignored_gt = 0;
    long long n_det_all = 0;    /* non-ignored detections at any score (for AP) */
    std::vector<double> pr_recall, pr_precision;
};

/* Matches dets[k] against gt.images[k] at IoU 0.5 (AP over all detections,
 * counts at score_thr). Returns 0 or a negative cp_err_t with err set. */
int evaluate(const CocoGt &gt, const std::vector<std::vector<Box>> &dets, float score_thr, EvalReport &r,
             std::string &err);

/* Reads images_dir/im.file_name as 8-bit BGR. Returns 0, or CP_ERR_IO with
 * err naming the file. */
int read_image(const std::string &images_dir, const CocoImage &im, cv::Mat &img, std::string &err);

/* Writes a PR curve PNG (drawn with OpenCV). */
int write_pr_plot(const std::string &path, const EvalReport &r, const std::string &title, std::string &err);

/* Writes img with ground truth (green, ignored grey) and detections at or
 * above score_thr (red) to path. */
int write_drawn(const std::string &path, const cv::Mat &img, const std::vector<GtBox> &gt,
                const std::vector<Box> &dets, float score_thr, std::string &err);

} // namespace cpd

#endif
