/* The share comparison's outputs (share.h), beside table2.json:
 * DIR/share.json (schema in the README) and DIR/share.md (the comparison
 * table, recall by channel load, the paired differences). */
#ifndef T2_SHARE_REPORT_H
#define T2_SHARE_REPORT_H

#include <string>
#include <vector>

#include "runner.h"

namespace t2 {

int write_share_report(const RunConfig &cfg, const std::vector<EpisodeResult> &eps, int resamples,
                       const std::string &dir, std::string &err);

} // namespace t2

#endif
