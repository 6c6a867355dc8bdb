#include "grant_filter.h"

#include "cp_ego_cycle_t.h"
#include "cp_log.h"
#include "detect_events.h"

namespace cpd {

static_assert(CP_EGO_CYCLE_T_MAX_HELPERS == CP_MAX_HELPERS, "ego_cycle_t.selected_ids holds CP_MAX_HELPERS");

bool GrantFilter::on_cycle(const void *buf, int len, int ego_id, cp_mono_ns_t now, std::int64_t *seq)
{
    ++reports_;
    cp_ego_cycle_t m;
    if (cp_ego_cycle_t_decode(buf, 0, len, &m) < 0 || m.ego_id != ego_id || m.n_selected < 0 ||
        m.n_selected > CP_MAX_HELPERS) {
        if (refused_++ % 100 == 0)
            CP_WARN(EV_BAD_MSG, "EGO_CYCLE_%d: cycle report malformed, for another ego, naming more than %d "
                    "helpers; the grant is unchanged (%lld so far)",
                    ego_id, CP_MAX_HELPERS, refused_);
        return false;
    }
    n_ = m.n_selected;
    for (int k = 0; k < n_; ++k)
        ids_[static_cast<std::size_t>(k)] = m.selected_ids[k];
    have_ = true;
    at_ = now;
    if (seq)
        *seq = m.seq;
    return true;
}

bool GrantFilter::allows(int helper_id, cp_mono_ns_t now) const
{
    if (!have_ || now - at_ > kGrantHoldNs)
        return false;
    for (int k = 0; k < n_; ++k)
        if (ids_[static_cast<std::size_t>(k)] == helper_id)
            return true;
    return false;
}

} // namespace cpd
