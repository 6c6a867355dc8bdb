/* Camera rates and phases for live runs (camera_focus.h). */
#include "camera_focus.h"

#include <algorithm>
#include <cstdio>

namespace cpw {

void CameraFocus::init(const std::vector<int> &ids, const std::vector<bool> &ego, long period_ticks,
                       long low_every)
{
    ids_ = ids;
    ego_.assign(ids.size(), 0);
    for (std::size_t i = 0; i < ids.size() && i < ego.size(); ++i)
        ego_[i] = ego[i] ? 1 : 0;
    focus_.assign(ids.size(), 0);
    period_ = std::max(1L, period_ticks);
    low_every_ = std::max(1L, low_every);
    place();
}

bool CameraFocus::set_focus(const int32_t *ids, int n)
{
    std::vector<char> f(ids_.size(), 0);
    for (int k = 0; k < n; ++k)
        for (std::size_t i = 0; i < ids_.size(); ++i)
            if (ids_[i] == ids[k] && !ego_[i])
                f[i] = 1;
    if (f == focus_)
        return false;
    focus_ = f;
    place();
    return true;
}

/* Ego cameras at phase 0; focused helpers spread over the period in id
 * order; the others spread over their long period by index. */
void CameraFocus::place()
{
    const std::size_t n = ids_.size();
    full_.assign(n, 0);
    phase_.assign(n, 0);
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < n; ++i) {
        if (ego_[i])
            full_[i] = 1;
        else if (focus_[i])
            order.push_back(i);
    }
    std::sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) { return ids_[a] < ids_[b]; });
    for (std::size_t k = 0; k < order.size(); ++k) {
        full_[order[k]] = 1;
        phase_[order[k]] = static_cast<long>(k) * period_ / static_cast<long>(order.size());
    }
    const long slow = period_ * low_every_;
    for (std::size_t i = 0; i < n; ++i)
        if (!full_[i])
            phase_[i] = static_cast<long>(i) % slow;
}

bool CameraFocus::due(std::size_t ci, long tick) const
{
    if (ci >= ids_.size() || tick < 0)
        return false;
    const long p = full_[ci] ? period_ : period_ * low_every_;
    return ((tick - phase_[ci]) % p + p) % p == 0;
}

int CameraFocus::due_mask(long tick, std::vector<char> &mask) const
{
    mask.assign(ids_.size(), 0);
    int n = 0;
    for (std::size_t i = 0; i < ids_.size(); ++i)
        if (due(i, tick)) {
            mask[i] = 1;
            ++n;
        }
    return n;
}

std::string CameraFocus::describe(double rate_hz) const
{
    std::string ego, helpers, phases;
    int others = 0;
    char b[64];
    for (std::size_t i = 0; i < ids_.size(); ++i) {
        std::snprintf(b, sizeof b, " %d", ids_[i]);
        if (ego_[i]) {
            ego += b;
        } else if (full_[i]) {
            helpers += b;
            std::snprintf(b, sizeof b, " %ld", phase_[i]);
            phases += b;
        } else {
            ++others;
        }
    }
    const double full_hz = rate_hz / static_cast<double>(period_);
    std::string s = "ego" + ego + (helpers.empty() ? std::string(", no granted helper") : ", helpers" + helpers);
    std::snprintf(b, sizeof b, " at %.3g Hz", full_hz);
    s += b;
    if (!helpers.empty()) {
        std::snprintf(b, sizeof b, " (helper phases%s of %ld ticks)", phases.c_str(), period_);
        s += b;
    }
    std::snprintf(b, sizeof b, ", %d others at %.3g Hz", others, full_hz / static_cast<double>(low_every_));
    return s + b;
}

} // namespace cpw
