#include "detect_eval.h"

#include <algorithm>
#include <array>

#include "fusion_eval.h"
#include "fusion_oracle.h"

namespace cpd {

std::size_t gt_boxes(const cp_ground_truth_t &g, double min_visible, GtBox *out)
{
    std::size_t n = 0;
    const int np = std::clamp<int>(g.n, 0, CP_MAX_PEDESTRIANS);
    for (int i = 0; i < np; ++i) {
        const cp_gt_pedestrian_t &p = g.pedestrians[i];
        if (!p.in_view || !(p.box[2] > 0) || !(p.box[3] > 0))
            continue;
        GtBox b;
        b.box.x = p.box[0];
        b.box.y = p.box[1];
        b.box.w = p.box[2];
        b.box.h = p.box[3];
        b.id = p.ped_id;
        b.ignore = p.visible_fraction < min_visible;
        out[n++] = b;
    }
    return n;
}

void eval_frame(const cp_ground_truth_t &g, const Detections &dets, double min_visible, float iou, Counts &c)
{
    std::array<GtBox, CP_MAX_PEDESTRIANS> boxes;
    const std::size_t ng = gt_boxes(g, min_visible, boxes.data());
    (void)count_image(dets.v.data(), dets.n, boxes.data(), ng, iou, 0.0f, c);
}

namespace {

/* Adds the in-view pedestrians of one frame's truth to the world list
 * (one entry per pedestrian id, its best visibility over the frames; the
 * ego's frame also gives its image box). */
void add_world_peds(const cp_ground_truth_t &g, bool ego, WorldPed *peds, float *best_vis, std::size_t &np)
{
    const int gn = std::clamp<int>(g.n, 0, CP_MAX_PEDESTRIANS);
    for (int i = 0; i < gn; ++i) {
        const cp_gt_pedestrian_t &p = g.pedestrians[i];
        if (!p.in_view)
            continue;
        std::size_t j = 0;
        while (j < np && peds[j].ped_id != p.ped_id)
            ++j;
        if (j == np) {
            if (np >= kMaxOraclePeds)
                continue;
            peds[np] = WorldPed();
            peds[np].ped_id = p.ped_id;
            peds[np].x = p.world[0];
            peds[np].y = p.world[1];
            best_vis[np] = 0.0f;
            ++np;
        }
        best_vis[j] = std::max(best_vis[j], p.visible_fraction);
        if (ego) {
            peds[j].has_ego_box = true;
            peds[j].ego_box.x = p.box[0];
            peds[j].ego_box.y = p.box[1];
            peds[j].ego_box.w = p.box[2];
            peds[j].ego_box.h = p.box[3];
        }
    }
}

} // namespace

void eval_fusion(const FusionFrame *frames, int n, const FusedList &fused, double min_visible, float iou,
                 double fused_gate_m, Counts &oracle, Counts &fused_counts, long long *fused_n_iou)
{
    constexpr std::size_t kPeds = kMaxOraclePeds;
    constexpr std::size_t kFrames = 1 + CP_MAX_HELPERS;
    std::array<OracleSource, kFrames> os;
    std::array<std::array<GtBox, CP_MAX_PEDESTRIANS>, kFrames> boxes;
    std::array<WorldPed, kPeds> peds;
    std::array<float, kPeds> best_vis;
    std::size_t np = 0;
    int no = 0;
    for (int k = 0; k < n && k < static_cast<int>(kFrames); ++k) {
        const cp_ground_truth_t *g = frames[k].gt;
        if (!g)
            continue;
        const std::size_t ng = gt_boxes(*g, min_visible, boxes[static_cast<std::size_t>(no)].data());
        os[static_cast<std::size_t>(no)] = OracleSource{frames[k].dets, boxes[static_cast<std::size_t>(no)].data(), ng};
        ++no;
        add_world_peds(*g, k == 0, peds.data(), best_vis.data(), np);
    }
    for (std::size_t j = 0; j < np; ++j)
        peds[j].ignore = best_vis[j] < min_visible;
    (void)oracle_fuse(os.data(), no, iou, oracle, nullptr, nullptr);
    (void)eval_fused(fused, peds.data(), np, fused_gate_m, fused_counts, fused_n_iou);
}

} // namespace cpd
