/* Oracle max-IoU fusion (definition in fusion_oracle.h). */
#include "fusion_oracle.h"

#include <algorithm>
#include <array>

#include "cp_err.h"

namespace cpd {

int oracle_fuse(const OracleSource *src, int n, float iou_thr, Counts &c, OraclePed *peds_out,
                std::size_t *n_peds)
{
    if (!src || n < 1)
        return CP_ERR_ARG;
    std::array<OraclePed, kMaxOraclePeds> peds;
    std::size_t np = 0;
    long long fp = 0;
    std::array<std::int8_t, kMaxDetections> st;
    std::array<float, kMaxOraclePeds> gi;
    std::array<int, kMaxOraclePeds> gd;
    for (int s = 0; s < n; ++s) {
        if (!src[s].dets || (src[s].ng && !src[s].gt) || src[s].ng > kMaxOraclePeds)
            return CP_ERR_ARG;
        const Detections &d = *src[s].dets;
        const int rc = match_image(d.v.data(), d.n, src[s].gt, src[s].ng, iou_thr, st.data(), gi.data(), gd.data());
        if (rc < 0)
            return rc;
        for (std::size_t i = 0; i < d.n; ++i)
            if (st[i] == kDetFp)
                ++fp;
        for (std::size_t j = 0; j < src[s].ng; ++j) {
            const GtBox &g = src[s].gt[j];
            if (g.ignore)
                continue;
            float raw = 0.0f;
            for (std::size_t i = 0; i < d.n; ++i)
                raw = std::max(raw, iou(d[i], g.box));
            std::size_t k = 0;
            while (k < np && peds[k].ped_id != g.id)
                ++k;
            if (k == np) {
                if (np >= peds.size())
                    return CP_ERR_FULL;
                peds[np++] = OraclePed{g.id, 0.0f, 0.0f, -1};
            }
            OraclePed &p = peds[k];
            p.best_iou = std::max(p.best_iou, raw);
            if (gd[j] >= 0 && gi[j] > p.iou_s) {
                p.iou_s = gi[j];
                p.source = s;
            }
        }
    }
    ++c.n_frames;
    c.n_gt += static_cast<long long>(np);
    for (std::size_t k = 0; k < np; ++k)
        if (peds[k].source >= 0) {
            ++c.tp;
            c.iou_sum += peds[k].iou_s;
        }
    long long tp_here = 0;
    for (std::size_t k = 0; k < np; ++k)
        tp_here += peds[k].source >= 0;
    c.n_det += tp_here + fp;
    if (peds_out)
        std::copy(peds.begin(), peds.begin() + static_cast<std::ptrdiff_t>(np), peds_out);
    if (n_peds)
        *n_peds = np;
    return 0;
}

} // namespace cpd
