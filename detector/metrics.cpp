/* Matching, counts and VOC all-point AP (rules in metrics.h). */
#include "metrics.h"

#include <algorithm>
#include <array>
#include <numeric>

#include "cp_err.h"
#include "cp_limits.h"

namespace cpd {

namespace {
constexpr std::size_t kMaxGt = CP_MAX_PEDESTRIANS * 4;
}

int match_image(const Box *dets, std::size_t nd, const GtBox *gt, std::size_t ng, float iou_thr,
                std::int8_t *det_state, float *gt_iou, int *gt_det)
{
    if (nd > kMaxCandidates || ng > kMaxGt)
        return CP_ERR_FULL;
    std::array<std::uint16_t, kMaxCandidates> order;
    std::iota(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(nd), std::uint16_t{0});
    std::stable_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(nd),
                     [dets](std::uint16_t a, std::uint16_t b) { return dets[a].score > dets[b].score; });
    for (std::size_t j = 0; j < ng; ++j) {
        gt_iou[j] = 0.0f;
        gt_det[j] = -1;
    }
    for (std::size_t k = 0; k < nd; ++k) {
        const std::size_t i = order[k];
        float best = 0.0f, best_ign = 0.0f;
        int bj = -1;
        for (std::size_t j = 0; j < ng; ++j) {
            const float v = iou(dets[i], gt[j].box);
            if (gt[j].ignore) {
                best_ign = std::max(best_ign, v);
            } else if (gt_det[j] < 0 && v > best) {
                best = v;
                bj = static_cast<int>(j);
            }
        }
        if (bj >= 0 && best >= iou_thr) {
            det_state[i] = kDetTp;
            gt_det[bj] = static_cast<int>(i);
            gt_iou[bj] = best;
        } else if (best_ign >= iou_thr) {
            det_state[i] = kDetIgnored;
        } else {
            det_state[i] = kDetFp;
        }
    }
    return 0;
}

int count_image(const Box *dets, std::size_t nd, const GtBox *gt, std::size_t ng, float iou_thr,
                float score_thr, Counts &c)
{
    std::array<Box, kMaxCandidates> kept;
    std::size_t nk = 0;
    for (std::size_t i = 0; i < nd && nk < kept.size(); ++i)
        if (dets[i].score >= score_thr)
            kept[nk++] = dets[i];
    std::array<std::int8_t, kMaxCandidates> st;
    std::array<float, kMaxGt> gi;
    std::array<int, kMaxGt> gd;
    const int rc = match_image(kept.data(), nk, gt, ng, iou_thr, st.data(), gi.data(), gd.data());
    if (rc < 0)
        return rc;
    ++c.n_frames;
    for (std::size_t j = 0; j < ng; ++j)
        if (!gt[j].ignore)
            ++c.n_gt;
    for (std::size_t i = 0; i < nk; ++i) {
        if (st[i] == kDetIgnored) {
            ++c.n_ignored_det;
            continue;
        }
        ++c.n_det;
        if (st[i] == kDetTp)
            ++c.tp;
    }
    for (std::size_t j = 0; j < ng; ++j)
        if (gd[j] >= 0)
            c.iou_sum += gi[j];
    return 0;
}

double ap_all_point(std::vector<ScoredHit> &hits, long long n_gt, std::vector<double> *recall,
                    std::vector<double> *precision)
{
    std::stable_sort(hits.begin(), hits.end(), [](const ScoredHit &a, const ScoredHit &b) { return a.score > b.score; });
    std::vector<double> rec(hits.size()), prec(hits.size());
    long long tp = 0, fp = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
        if (hits[i].tp)
            ++tp;
        else
            ++fp;
        rec[i] = n_gt > 0 ? static_cast<double>(tp) / static_cast<double>(n_gt) : 0.0;
        prec[i] = static_cast<double>(tp) / static_cast<double>(tp + fp);
    }
    if (recall)
        *recall = rec;
    if (precision)
        *precision = prec;
    if (n_gt <= 0 || hits.empty())
        return 0.0;
    /* mpre[i] = max precision at recall >= rec[i]; AP = sum (r_i - r_{i-1}) * mpre_i. */
    std::vector<double> mpre(prec);
    for (std::size_t i = mpre.size() - 1; i > 0; --i)
        mpre[i - 1] = std::max(mpre[i - 1], mpre[i]);
    double ap = 0.0, prev_r = 0.0;
    for (std::size_t i = 0; i < rec.size(); ++i) {
        if (rec[i] > prev_r) {
            ap += (rec[i] - prev_r) * mpre[i];
            prev_r = rec[i];
        }
    }
    return ap;
}

} // namespace cpd
