/* Fused objects vs ground-truth world positions (rule in fusion_eval.h). */
#include "fusion_eval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "cp_err.h"

namespace cpd {

int eval_fused(const FusedList &fused, const WorldPed *peds, std::size_t n, double gate_m, Counts &c,
               long long *n_iou)
{
    constexpr std::size_t kMaxPeds = 4 * CP_MAX_PEDESTRIANS;
    if (n > kMaxPeds || (n && !peds))
        return CP_ERR_ARG;
    std::array<std::uint16_t, CP_MAX_FUSED> order;
    std::iota(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(fused.n), std::uint16_t{0});
    std::stable_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(fused.n),
                     [&fused](std::uint16_t a, std::uint16_t b) {
                         return fused.v[a].confidence > fused.v[b].confidence;
                     });
    std::array<bool, kMaxPeds> taken{};
    ++c.n_frames;
    for (std::size_t j = 0; j < n; ++j)
        c.n_gt += !peds[j].ignore;
    for (std::size_t k = 0; k < fused.n; ++k) {
        const FusedObject &o = fused.v[order[k]];
        double best = gate_m, best_ign = gate_m;
        int bj = -1;
        bool near_ignored = false;
        for (std::size_t j = 0; j < n; ++j) {
            const double d = std::hypot(o.world.x() - peds[j].x, o.world.y() - peds[j].y);
            if (peds[j].ignore) {
                if (d < best_ign) {
                    best_ign = d;
                    near_ignored = true;
                }
            } else if (!taken[j] && d < best) {
                best = d;
                bj = static_cast<int>(j);
            }
        }
        if (bj >= 0) {
            taken[static_cast<std::size_t>(bj)] = true;
            ++c.tp;
            ++c.n_det;
            const WorldPed &p = peds[bj];
            if (p.has_ego_box && o.in_ego_image) {
                c.iou_sum += iou(o.box, p.ego_box);
                if (n_iou)
                    ++*n_iou;
            }
        } else if (near_ignored) {
            ++c.n_ignored_det;
        } else {
            ++c.n_det;
        }
    }
    return 0;
}

} // namespace cpd
