/* cp-eval's measurement, PR plot and drawn images. */
#include "eval_run.h"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cp_err.h"

namespace cpd {

namespace {

int save_image(const std::string &path, const cv::Mat &img, std::string &err)
{
    try {
        if (cv::imwrite(path, img))
            return 0;
        err = "cannot write " + path;
    } catch (const cv::Exception &e) {
        err = "cannot write " + path + ": " + e.msg;
    }
    return CP_ERR_IO;
}

} // namespace

int evaluate(const CocoGt &gt, const std::vector<std::vector<Box>> &dets, float score_thr, EvalReport &r,
             std::string &err)
{
    r = EvalReport();
    if (dets.size() != gt.images.size()) {
        err = "internal: detections for " + std::to_string(dets.size()) + " of " +
              std::to_string(gt.images.size()) + " images";
        return CP_ERR_ARG;
    }
    std::vector<ScoredHit> hits;
    std::vector<std::int8_t> st;
    std::vector<float> gi;
    std::vector<int> gd;
    long long n_gt = 0;
    for (std::size_t k = 0; k < gt.images.size(); ++k) {
        const CocoImage &im = gt.images[k];
        const std::vector<Box> &d = dets[k];
        if (d.size() > kMaxCandidates) {
            err = im.file_name + ": " + std::to_string(d.size()) + " detections, more than " +
                  std::to_string(kMaxCandidates);
            return CP_ERR_FULL;
        }
        st.assign(d.size(), kDetFp);
        gi.assign(im.gt.size(), 0.0f);
        gd.assign(im.gt.size(), -1);
        int rc = match_image(d.data(), d.size(), im.gt.data(), im.gt.size(), 0.5f, st.data(), gi.data(), gd.data());
        if (rc == 0)
            rc = count_image(d.data(), d.size(), im.gt.data(), im.gt.size(), 0.5f, score_thr, r.at_score);
        if (rc < 0) {
            err = im.file_name + ": too many ground-truth boxes to match";
            return rc;
        }
        for (std::size_t i = 0; i < d.size(); ++i)
            if (st[i] != kDetIgnored)
                hits.push_back(ScoredHit{d[i].score, st[i] == kDetTp});
        for (const GtBox &g : im.gt) {
            if (g.ignore)
                ++r.n_ignored_gt;
            else
                ++n_gt;
        }
    }
    r.n_images = static_cast<long long>(gt.images.size());
    r.n_det_all = static_cast<long long>(hits.size());
    r.ap50 = ap_all_point(hits, n_gt, &r.pr_recall, &r.pr_precision);
    return 0;
}

int read_image(const std::string &images_dir, const CocoImage &im, cv::Mat &img, std::string &err)
{
    const std::string path = images_dir + "/" + im.file_name;
    try {
        img = cv::imread(path, cv::IMREAD_COLOR);
    } catch (const cv::Exception &) {
        img.release();
    }
    if (img.empty()) {
        err = "cannot read image " + path;
        return CP_ERR_IO;
    }
    return 0;
}

int write_pr_plot(const std::string &path, const EvalReport &r, const std::string &title, std::string &err)
{
    const int W = 640, H = 480, L = 60, R = 20, T = 40, B = 50;
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    const cv::Scalar ink(40, 40, 40), grid(220, 220, 220), curve(200, 80, 20);
    auto px = [&](double rec, double prec) {
        return cv::Point(L + static_cast<int>(rec * (W - L - R)), H - B - static_cast<int>(prec * (H - T - B)));
    };
    for (int i = 0; i <= 10; ++i) {
        const double f = i / 10.0;
        cv::line(img, px(f, 0), px(f, 1), grid, 1);
        cv::line(img, px(0, f), px(1, f), grid, 1);
        char lab[8];
        std::snprintf(lab, sizeof lab, "%.1f", f);
        if (i % 2 == 0) {
            cv::putText(img, lab, px(f, 0) + cv::Point(-10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1);
            cv::putText(img, lab, px(0, f) + cv::Point(-35, 5), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1);
        }
    }
    cv::rectangle(img, px(0, 1), px(1, 0), ink, 1);
    for (std::size_t i = 1; i < r.pr_recall.size(); ++i)
        cv::line(img, px(r.pr_recall[i - 1], r.pr_precision[i - 1]), px(r.pr_recall[i], r.pr_precision[i]), curve, 2,
                 cv::LINE_AA);
    char head[160];
    std::snprintf(head, sizeof head, "%s  AP50 %.4f  (%lld det, %lld gt)", title.c_str(), r.ap50, r.n_det_all,
                  r.at_score.n_gt);
    cv::putText(img, head, cv::Point(L, 25), cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
    cv::putText(img, "recall", cv::Point(W / 2 - 20, H - 12), cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
    cv::putText(img, "precision", cv::Point(2, T - 8), cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
    return save_image(path, img, err);
}

int write_drawn(const std::string &path, const cv::Mat &img, const std::vector<GtBox> &gt,
                const std::vector<Box> &dets, float score_thr, std::string &err)
{
    cv::Mat out = img.clone();
    auto rect = [](const Box &b) {
        return cv::Rect(static_cast<int>(b.x), static_cast<int>(b.y), static_cast<int>(b.w), static_cast<int>(b.h));
    };
    for (const GtBox &g : gt)
        cv::rectangle(out, rect(g.box), g.ignore ? cv::Scalar(150, 150, 150) : cv::Scalar(0, 200, 0), 2);
    for (const Box &b : dets) {
        if (b.score < score_thr)
            continue;
        cv::rectangle(out, rect(b), cv::Scalar(0, 0, 230), 1);
        char s[16];
        std::snprintf(s, sizeof s, "%.2f", static_cast<double>(b.score));
        cv::putText(out, s, cv::Point(static_cast<int>(b.x), std::max(10, static_cast<int>(b.y) - 2)),
                    cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 230), 1);
    }
    return save_image(path, out, err);
}

} // namespace cpd
