/* Oracle and ground-plane evaluation with the fixed denominator (evaluate.h). */
#include "evaluate.h"

#include <array>
#include <bitset>

#include "cp_err.h"
#include "cp_time.h"
#include "fusion_eval.h"
#include "fusion_ground.h"
#include "fusion_oracle.h"

namespace t2 {

namespace {

constexpr float kIouThr = 0.5f;
static_assert(kHelpers + 1 <= 16, "fusions of at most 16 sources");

struct SourceGt {
    std::vector<cpd::GtBox> gt;
};

void gt_of(const CameraFrame &c, std::vector<cpd::GtBox> &out)
{
    out.clear();
    for (const cpw::GtPedestrian &g : c.gt) {
        if (!g.in_view)
            continue;
        cpd::GtBox b;
        b.box.x = g.box[0];
        b.box.y = g.box[1];
        b.box.w = g.box[2];
        b.box.h = g.box[3];
        b.ignore = cpw::gt_ignored(g);
        b.id = g.ped_id;
        out.push_back(b);
    }
}

/* The world's camera model is the detector's camera type (tools/world
 * vehicle_camera.h). */
const cpd::Camera &camera_of(const cpw::CameraModel &m)
{
    return m;
}

/* Scenario index of the pedestrian with this id (ids are 0..n-1 by
 * construction, but do not rely on it). */
int ped_index(const Scene &sc, int ped_id)
{
    for (std::size_t i = 0; i < sc.sc.pedestrians.size(); ++i)
        if (sc.sc.pedestrians[i].id == ped_id)
            return static_cast<int>(i);
    return -1;
}

} // namespace

void Acc::add(const Acc &o)
{
    n_roi += o.n_roi;
    tp += o.tp;
    tp_all += o.tp_all;
    n_det += o.n_det;
    iou_sum += o.iou_sum;
    hits.insert(hits.end(), o.hits.begin(), o.hits.end());
    g_tp += o.g_tp;
    g_det += o.g_det;
}

uint64_t roi_mask(const Scene &sc, int f)
{
    uint64_t m = 0;
    for (std::size_t i = 0; i < sc.sc.pedestrians.size() && i < 64; ++i)
        if (in_roi(sc, f, static_cast<int>(i)))
            m |= 1ULL << i;
    return m;
}

bool has_roi_truth(const Scene &sc, int f, int v)
{
    for (const cpw::GtPedestrian &g : sc.frames[static_cast<std::size_t>(f)].cam[static_cast<std::size_t>(v)].gt) {
        const int i = ped_index(sc, g.ped_id);
        if (g.in_view && !cpw::gt_ignored(g) && i >= 0 && i < 64 && in_roi(sc, f, i))
            return true;
    }
    return false;
}

uint64_t found_mask(const Scene &sc, int f, const Source &s)
{
    if (!s.dets || s.dets->n == 0)
        return 0;
    const CameraFrame &c = sc.frames[static_cast<std::size_t>(f)].cam[static_cast<std::size_t>(s.vehicle)];
    std::vector<cpd::GtBox> gt;
    gt_of(c, gt);
    std::array<std::int8_t, cpd::kMaxDetections> st{};
    std::vector<float> gi(gt.size() + 1);
    std::vector<int> gd(gt.size() + 1);
    if (cpd::match_image(s.dets->v.data(), s.dets->n, gt.data(), gt.size(), kIouThr, st.data(), gi.data(),
                         gd.data()) < 0)
        return 0;
    uint64_t m = 0;
    for (std::size_t j = 0; j < gt.size(); ++j) {
        const int i = ped_index(sc, gt[j].id);
        if (gd[j] >= 0 && !gt[j].ignore && i >= 0 && i < 64 && in_roi(sc, f, i))
            m |= 1ULL << i;
    }
    return m;
}

int eval_tick(const Scene &sc, int f, const Source *srcs, int n, Acc &acc, std::vector<FusedPoint> *fused)
{
    const TickFrames &tf = sc.frames[static_cast<std::size_t>(f)];
    const cpd::Detections none;
    /* Oracle. */
    std::vector<std::vector<cpd::GtBox>> gts(static_cast<std::size_t>(n));
    std::vector<cpd::OracleSource> os(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        gt_of(tf.cam[static_cast<std::size_t>(srcs[k].vehicle)], gts[static_cast<std::size_t>(k)]);
        os[static_cast<std::size_t>(k)].dets = srcs[k].dets ? srcs[k].dets : &none;
        os[static_cast<std::size_t>(k)].gt = gts[static_cast<std::size_t>(k)].data();
        os[static_cast<std::size_t>(k)].ng = gts[static_cast<std::size_t>(k)].size();
    }
    cpd::Counts c;
    std::array<cpd::OraclePed, cpd::kMaxOraclePeds> peds;
    std::size_t np = 0;
    int rc = cpd::oracle_fuse(os.data(), n, kIouThr, c, peds.data(), &np);
    if (rc < 0)
        return rc;
    const uint64_t roi = roi_mask(sc, f);
    acc.n_roi += static_cast<int64_t>(std::bitset<64>(roi).count());
    acc.n_det += c.n_det;
    /* The winning detection's score of each pedestrian (for AP), from the
     * same one-to-one matching the oracle made in the winning source. */
    std::vector<std::vector<int>> gdet(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const auto &g = gts[static_cast<std::size_t>(k)];
        const cpd::Detections &d = *os[static_cast<std::size_t>(k)].dets;
        std::array<std::int8_t, cpd::kMaxDetections> st{};
        std::vector<float> gi(g.size() + 1);
        gdet[static_cast<std::size_t>(k)].assign(g.size() + 1, -1);
        rc = cpd::match_image(d.v.data(), d.n, g.data(), g.size(), kIouThr, st.data(), gi.data(),
                              gdet[static_cast<std::size_t>(k)].data());
        if (rc < 0)
            return rc;
        for (std::size_t i = 0; i < d.n; ++i)
            if (st[i] == cpd::kDetFp)
                acc.hits.push_back({d[i].score, false});
    }
    for (std::size_t k = 0; k < np; ++k) {
        const cpd::OraclePed &p = peds[k];
        if (p.source < 0)
            continue;
        ++acc.tp_all;
        const int i = ped_index(sc, p.ped_id);
        if (i < 0 || i >= 64 || !(roi >> i & 1ULL))
            continue;
        ++acc.tp;
        acc.iou_sum += p.iou_s;
        const auto &g = gts[static_cast<std::size_t>(p.source)];
        float score = 0;
        for (std::size_t j = 0; j < g.size(); ++j)
            if (g[j].id == p.ped_id && gdet[static_cast<std::size_t>(p.source)][j] >= 0)
                score = (*os[static_cast<std::size_t>(p.source)].dets)[static_cast<std::size_t>(
                                                                            gdet[static_cast<std::size_t>(p.source)][j])]
                            .score;
        acc.hits.push_back({score, true});
    }
    /* Ground-plane fusion. */
    std::vector<cpd::Camera> cams(static_cast<std::size_t>(n));
    std::vector<cpd::FusionInput> in(static_cast<std::size_t>(n));
    int m = 0;
    for (int k = 0; k < n; ++k) {
        if (k > 0 && !srcs[k].dets)
            continue;   /* nothing of that helper's frame arrived */
        cams[static_cast<std::size_t>(m)] =
            srcs[k].camera ? *srcs[k].camera : camera_of(tf.cam[static_cast<std::size_t>(srcs[k].vehicle)].cam);
        in[static_cast<std::size_t>(m)].source_id = srcs[k].vehicle;
        in[static_cast<std::size_t>(m)].camera = &cams[static_cast<std::size_t>(m)];
        in[static_cast<std::size_t>(m)].dets = os[static_cast<std::size_t>(k)].dets;
        ++m;
    }
    cpd::FusedList fl;
    rc = cpd::fuse_ground(in.data(), m, cpd::FusionParams(), fl);
    if (rc < 0)
        return rc;
    std::vector<cpd::WorldPed> wp(sc.sc.pedestrians.size());
    const CameraFrame &ego = tf.cam[kEgoId];
    for (std::size_t i = 0; i < wp.size(); ++i) {
        wp[i].ped_id = sc.sc.pedestrians[i].id;
        wp[i].x = tf.ped_xy[i][0];
        wp[i].y = tf.ped_xy[i][1];
        wp[i].ignore = !(i < 64 && (roi >> i & 1ULL));
        for (const cpw::GtPedestrian &g : ego.gt)
            if (g.ped_id == wp[i].ped_id && g.in_view) {
                wp[i].has_ego_box = true;
                wp[i].ego_box.x = g.box[0];
                wp[i].ego_box.y = g.box[1];
                wp[i].ego_box.w = g.box[2];
                wp[i].ego_box.h = g.box[3];
            }
    }
    cpd::Counts gc;
    long long n_iou = 0;
    rc = cpd::eval_fused(fl, wp.data(), wp.size(), cpd::FusionParams().gate_m, gc, &n_iou);
    if (rc < 0)
        return rc;
    acc.g_tp += gc.tp;
    acc.g_det += gc.n_det;
    if (fused)
        for (std::size_t k = 0; k < fl.n; ++k)
            fused->push_back({fl.v[k].world.x(), fl.v[k].world.y(), fl.v[k].confidence, tf.tick});
    return 0;
}

} // namespace t2
