/* The experiment's outputs from the per-episode sums: DIR/table2.json
 * (schema in the README), DIR/table2.md (the paper's Tables I and II side
 * by side with ours) and DIR/episodes.jsonl (one line per episode: its
 * draw, every method's choices and recall). */
#ifndef T2_REPORT_H
#define T2_REPORT_H

#include <string>
#include <vector>

#include "runner.h"

namespace t2 {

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
