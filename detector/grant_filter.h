/* Which helpers cp-detect may fuse: those the ego granted in its newest
 * cycle report (EGO_CYCLE_<ego>, cp_ego_cycle_t.selected_ids), so the fused
 * result is the ego plus at most its M current helpers, never a helper of
 * an earlier grant whose frames are still arriving. A report names at most
 * CP_MAX_HELPERS; one that is malformed, names another ego or claims more
 * is counted and changes nothing. With no report for kGrantHoldNs (the ego
 * stopped) no helper is fused. */
#ifndef CP_DETECT_GRANT_FILTER_H
#define CP_DETECT_GRANT_FILTER_H

#include <array>
#include <cstdint>

#include "cp_limits.h"
#include "cp_time.h"

namespace cpd {

constexpr cp_mono_ns_t kGrantHoldNs = 5 * CP_NS_PER_S;

class GrantFilter {
public:
    /* One raw EGO_CYCLE_<ego> payload; returns false when it was refused,
     * else sets *seq (when given) to the report's number. */
    bool on_cycle(const void *buf, int len, int ego_id, cp_mono_ns_t now, std::int64_t *seq = nullptr);
    /* helper_id is in the newest grant and that grant is not older than kGrantHoldNs. */
    bool allows(int helper_id, cp_mono_ns_t now) const;
    int size() const { return n_; }
    long long reports() const { return reports_; }
    long long refused() const { return refused_; }

private:
    std::array<int, CP_MAX_HELPERS> ids_{};
    int n_ = 0;
    bool have_ = false;
    cp_mono_ns_t at_ = 0;
    long long reports_ = 0, refused_ = 0;
};

} // namespace cpd

#endif
