/* The experiment's outputs from the per-episode sums: DIR/table2.json
 * (schema in the README), DIR/table2.md (the paper's Tables I and II side
 * by side with ours) and DIR/episodes.jsonl (one line per episode: its
 * draw, every method's choices and recall). */
#ifndef T2_REPORT_H
#define T2_REPORT_H

#include <string>
#include <vector>

#include "runner.h"
#include "stats.h"

namespace t2 {

/* A method's pooled metrics (README "Fusion, the denominator, the metrics"). */
struct Metrics {
    double recall = 0, precision = 0, f1 = 0, ap50 = 0, iou_tp = 0, iou_paper = 0;
    Interval recall_ci;
    double g_recall = 0, g_precision = 0, g_f1 = 0;
};
double f1_of(double p, double r);
Metrics metrics_of(const Acc &a);

struct ReportInfo {
    int resamples = 10000;
    double wall_s = 0;
    int threads = 1;
    const BandCheck *band = nullptr;   /* null: not measured in this run */
    int band_episodes = 0;
};

int write_report(const RunConfig &cfg, const std::vector<EpisodeResult> &eps, const ReportInfo &info,
                 const std::string &dir, std::string &err);

} // namespace t2

#endif
