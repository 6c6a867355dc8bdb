/* One episode, every method (runner.h). */
#include "runner.h"

#include <algorithm>
#include <bitset>
#include <cstdio>
#include <cmath>
#include <map>

#include "cp_err.h"
#include "cp_time.h"
#include "need_select.h"

namespace t2 {

namespace {

uint64_t mix(uint64_t a, uint64_t b)
{
    uint64_t z = a ^ (b + 0x9e3779b97f4a7c15ULL + (a << 6) + (a >> 2));
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

uint64_t decision_seed(uint64_t run_seed, int episode, int cycle, int stream)
{
    return mix(mix(mix(run_seed, static_cast<uint64_t>(episode)), static_cast<uint64_t>(cycle)),
               static_cast<uint64_t>(stream));
}

double link_distance(const Scene &sc, int f, int vehicle)
{
    const auto &st = sc.frames[static_cast<std::size_t>(f)].states;
    return std::hypot(st[static_cast<std::size_t>(vehicle)].x - st[kEgoId].x,
                      st[static_cast<std::size_t>(vehicle)].y - st[kEgoId].y);
}

int slots_of(const Choice &c, int id)
{
    for (int k = 0; k < c.n; ++k)
        if (c.ids[k] == id)
            return c.slots[k];
    return 0;
}

int64_t popcount(uint64_t m)
{
    return static_cast<int64_t>(std::bitset<64>(m).count());
}

} // namespace

std::string cache_tag(const RunConfig &cfg, int index)
{
    char tag[200];
    (void)std::snprintf(tag, sizeof tag, "cpobu-table2-cache v1 seed=%llu episode=%d mode=%d band=%.4f-%.4f score=%.3f",
                        static_cast<unsigned long long>(cfg.seed), index, static_cast<int>(cfg.det.mode),
                        static_cast<double>(cfg.det.band_y0), static_cast<double>(cfg.det.band_y1),
                        static_cast<double>(cfg.det.score));
    return tag;
}

std::string cache_file(const RunConfig &cfg, int index)
{
    if (cfg.cache_dir.empty())
        return "";
    char name[32];
    (void)std::snprintf(name, sizeof name, "/e%05d.bin", index);
    return cfg.cache_dir + name;
}

const char *table1_name(int col)
{
    static const char *const names[kT1Cols] = {"ego", "H3", "H2", "H1", "ego+H3", "ego+H2", "ego+H1"};
    return col >= 0 && col < kT1Cols ? names[col] : "?";
}

int Worker::init(const RunConfig &cfg, const LinkModel &l, const cpw::SpriteSet &s, std::string &err)
{
    link = &l;
    sprites = &s;
    ws = std::make_unique<sel_workspace_t>();
    int rc = det.load(cfg.det, err);
    if (rc < 0)
        return rc;
    return chan.init(err);
}

const cpd::Detections *own_detections(Worker &w, const Scene &sc, int f, int vehicle, std::string &err)
{
    const TickFrames &tf = sc.frames[static_cast<std::size_t>(f)];
    FrameKey key;   /* quality 0: the camera's own JPEG, no loss */
    key.vehicle = vehicle;
    key.tick = tf.tick;
    if (const cpd::Detections *d = w.cache.find(key)) {
        ++w.cache.hits;
        return d;
    }
    ++w.cache.misses;
    cpd::Detections d;
    if (w.det.detect(tf.cam[static_cast<std::size_t>(vehicle)].bgr, d, err) < 0)
        return nullptr;
    return &w.cache.put(key, d);
}

const cpd::Detections *ego_detections(Worker &w, const Scene &sc, int f, std::string &err)
{
    return own_detections(w, sc, f, kEgoId, err);
}

const cpd::Detections *helper_detections(const RunConfig &cfg, Worker &w, const Scene &sc, int f, int vehicle,
                                         int slots, bool perfect, Delivery *delivery, std::string &err)
{
    const TickFrames &tf = sc.frames[static_cast<std::size_t>(f)];
    const cv::Mat &bgr = tf.cam[static_cast<std::size_t>(vehicle)].bgr;
    Delivery d = w.chan.deliver(*w.link, cfg.seed, sc.info, vehicle, tf.tick, link_distance(sc, f, vehicle), slots,
                                bgr);
    if (perfect) {   /* only what the allocation could not send is missing */
        d.lost = LostMask{};
        d.n_lost = d.n_frag - d.n_sent;
        for (int k = d.n_sent; k < d.n_frag; ++k)
            d.lost[static_cast<std::size_t>(k / 64)] |= 1ULL << (k % 64);
    }
    if (delivery)
        *delivery = d;
    err.clear();
    if (!d.any_received())
        return nullptr;
    FrameKey key;
    key.vehicle = vehicle;
    key.tick = tf.tick;
    key.quality = d.quality;
    key.lost = d.lost;
    if (const cpd::Detections *c = w.cache.find(key)) {
        ++w.cache.hits;
        return c;
    }
    ++w.cache.misses;
    const cv::Mat img = w.chan.reassemble(vehicle, tf.tick, d, bgr);
    cpd::Detections det;
    if (w.det.detect(img, det, err) < 0)
        return nullptr;
    return &w.cache.put(key, det);
}

namespace {

/* The sources of a fusion: the ego and the chosen helpers' frames at f. */
struct DeliveryLog {
    double share[kVehicles] = {};   /* sum over frames of the delivered share */
    int frames[kVehicles] = {};
};

int fuse_sources(const RunConfig &cfg, Worker &w, const Scene &sc, int f, const Choice &c, bool with_ego,
                 bool perfect, Source *src, int *n, EpisodeResult *res, std::string &err,
                 DeliveryLog *log = nullptr)
{
    *n = 0;
    if (with_ego) {
        src[0].vehicle = kEgoId;
        src[0].dets = ego_detections(w, sc, f, err);
        if (!src[0].dets)
            return CP_ERR_STATE;
        *n = 1;
    }
    for (int k = 0; k < c.n; ++k) {
        Delivery d;
        Source &s = src[(*n)++];
        s.vehicle = c.ids[k];
        s.dets = helper_detections(cfg, w, sc, f, c.ids[k], c.slots[k], perfect, &d, err);
        if (!s.dets && !err.empty())
            return CP_ERR_STATE;
        if (log && d.n_frag > 0) {
            log->share[c.ids[k]] += static_cast<double>(d.n_frag - d.n_lost) / d.n_frag;
            ++log->frames[c.ids[k]];
        }
        if (res) {
            res->frags_sent += d.n_sent;
            res->frags_lost += d.n_lost - (d.n_frag - d.n_sent);
        }
    }
    return 0;
}

} // namespace

int run_episode(const RunConfig &cfg, Worker &w, int index, EpisodeResult &out, std::string &err)
{
    out = EpisodeResult();
    auto scene = std::make_unique<Scene>();
    scene->sc = make_episode(cfg.seed, index, scene->info);
    out.info = scene->info;
    out.n_ped = static_cast<int>(scene->sc.pedestrians.size());
    int rc = render_scene(*scene, *w.sprites, cfg.scene_dir, err);
    if (rc < 0) {
        err = "episode " + std::to_string(index) + ": rendering failed: " + err;
        return rc;
    }
    w.cache.clear();
    w.chan.clear();
    const std::string tag = cache_tag(cfg, index), path = cache_file(cfg, index);
    if (!path.empty())
        (void)w.cache.load(path, tag);   /* absent or stale: detect afresh */
    const long long miss0 = w.cache.misses;
    const double ms0 = w.det.ms_total();
    const long long fr0 = w.det.frames();
    const Scene &sc = *scene;
    std::array<std::vector<FusedPoint>, kMethods> history;
    std::array<DeliveryLog, kMethods> dlog;
    std::vector<FusedPoint> scratch;
    out.ran.fill(true);
    Source src[kM + 1];
    int ns = 0;
    for (int c = 0; c < kCycles; ++c) {
        const int f0 = c * kFramesPerCycle;
        Decision dec;
        dec.scene = &sc;
        dec.frame = f0;
        dec.link = w.link;
        for (int id = 1; id <= kHelpers; ++id)
            dec.frame_bits[id] = w.chan.frame_bits(id, sc.frames[static_cast<std::size_t>(f0)].tick,
                                                   sc.frames[static_cast<std::size_t>(f0)].cam[static_cast<std::size_t>(id)].bgr);
        int64_t best_cycle = 0;   /* the most any method found this cycle */
        for (int mi = 0; mi < kMethods; ++mi) {
            const Method m = static_cast<Method>(mi);
            const int draws = m == Method::Random ? cfg.random_draws : 1;
            for (int r = 0; r < draws; ++r) {
                dec.history = &history[static_cast<std::size_t>(mi)];
                const DeliveryLog &dl = dlog[static_cast<std::size_t>(mi)];
                for (int id = 0; id < kVehicles; ++id) {
                    dec.frames_seen[id] = dl.frames[id];
                    dec.delivered[id] = dl.frames[id] ? dl.share[id] / dl.frames[id] : 0.0;
                }
                Choice ch;
                std::string why;
                rc = choose(m, dec, decision_seed(cfg.seed, index, c, mi * 1000 + r), w.ws.get(), ch, why);
                if (rc < 0) {
                    if (m != Method::Need && m != Method::NeedFlat) {
                        err = "episode " + std::to_string(index) + ": " + why;
                        return rc;
                    }
                    if (out.ran[static_cast<std::size_t>(mi)])
                        out.notes.push_back(why);
                    out.ran[static_cast<std::size_t>(mi)] = false;
                    continue;
                }
                if (r == 0)
                    out.choices[static_cast<std::size_t>(mi)][static_cast<std::size_t>(c)] = ch;
                Acc &acc = out.acc[static_cast<std::size_t>(mi)];
                const int64_t tp0 = acc.tp;
                for (int f = f0; f < f0 + kFramesPerCycle; ++f) {
                    rc = fuse_sources(cfg, w, sc, f, ch, true, false, src, &ns, m == Method::Random ? nullptr : &out,
                                      err, r == 0 ? &dlog[static_cast<std::size_t>(mi)] : nullptr);
                    if (rc < 0)
                        return rc;
                    out.max_sources[static_cast<std::size_t>(mi)] = std::max(out.max_sources[static_cast<std::size_t>(mi)], ns);
                    scratch.clear();
                    rc = eval_tick(sc, f, src, ns, acc, r == 0 ? &history[static_cast<std::size_t>(mi)] : &scratch);
                    if (rc < 0) {
                        err = "episode " + std::to_string(index) + ": evaluation failed";
                        return rc;
                    }
                }
                best_cycle = std::max(best_cycle, acc.tp - tp0);
            }
        }
        if (cfg.share) {
            rc = share_cycle(cfg, w, sc, c, dec,
                             out.choices[static_cast<std::size_t>(cfg.share_base)][static_cast<std::size_t>(c)], out.share,
                             err);
            if (rc < 0) {
                err = "episode " + std::to_string(index) + ": " + err;
                return rc;
            }
        }
        /* The hindsight bound: every M-set of the volunteers with its exact
         * allocation, by the union of per-source found pedestrians. */
        sel_instance_t inst;
        paper_instance(dec, inst);
        std::map<FrameKey, uint64_t> masks;
        uint64_t ego_mask[kFramesPerCycle];
        for (int k = 0; k < kFramesPerCycle; ++k) {
            Source e{kEgoId, ego_detections(w, sc, f0 + k, err)};
            ego_mask[k] = found_mask(sc, f0 + k, e);
        }
        int64_t best_set_tp = -1;
        for (int a = 1; a <= kHelpers; ++a)
            for (int b = a + 1; b <= kHelpers; ++b)
                for (int d = b + 1; d <= kHelpers; ++d) {
                    const int32_t ids[kM] = {a, b, d};
                    Choice ch;
                    rc = allocate(inst, ids, kM, w.ws.get(), ch);
                    if (rc < 0) {
                        err = "episode " + std::to_string(index) + ": allocation of a bound set failed";
                        return rc;
                    }
                    int64_t tp = 0;
                    for (int k = 0; k < kFramesPerCycle; ++k) {
                        uint64_t m = ego_mask[k];
                        for (int h = 0; h < ch.n; ++h) {
                            if (!has_roi_truth(sc, f0 + k, ch.ids[h]))
                                continue;   /* nothing it could find counts: no need to detect */
                            Delivery dl;
                            const cpd::Detections *dd =
                                helper_detections(cfg, w, sc, f0 + k, ch.ids[h], ch.slots[h], false, &dl, err);
                            if (!dd && !err.empty())
                                return CP_ERR_STATE;
                            FrameKey key{ch.ids[h], sc.frames[static_cast<std::size_t>(f0 + k)].tick, dl.quality, dl.lost};
                            auto it = masks.find(key);
                            if (it == masks.end())
                                it = masks.emplace(key, found_mask(sc, f0 + k, Source{ch.ids[h], dd})).first;
                            m |= it->second;
                        }
                        tp += popcount(m & roi_mask(sc, f0 + k));
                    }
                    if (tp > best_set_tp) {
                        best_set_tp = tp;
                        out.bound_sets[static_cast<std::size_t>(c)] = ch;
                    }
                    best_cycle = std::max(best_cycle, tp);
                }
        out.bound_tp += best_cycle;
        /* What each helper alone adds to the ego (an even third of the slots). */
        for (int h = 1; h <= kHelpers; ++h)
            for (int k = 0; k < kFramesPerCycle; ++k) {
                if (!has_roi_truth(sc, f0 + k, h))
                    continue;
                Delivery dl;
                const cpd::Detections *dd = helper_detections(cfg, w, sc, f0 + k, h, kRbSlots / kM, false, &dl, err);
                if (!dd && !err.empty())
                    return CP_ERR_STATE;
                out.helper_found[static_cast<std::size_t>(c)][static_cast<std::size_t>(h)] += static_cast<int>(
                    popcount(found_mask(sc, f0 + k, Source{h, dd}) & ~ego_mask[k]));
            }
        /* Table I: the paper's exact choice over a perfect channel. */
        if (cfg.table1 && (cfg.table1_episodes < 0 || index < cfg.table1_episodes)) {
            const Choice &pe = out.choices[static_cast<std::size_t>(Method::PaperExact)][static_cast<std::size_t>(c)];
            std::vector<int> order(pe.ids, pe.ids + pe.n);
            std::sort(order.begin(), order.end(), [&](int x, int y) {
                return link_distance(sc, f0, x) > link_distance(sc, f0, y);   /* H1 = farthest */
            });
            for (int f = f0; f < f0 + kFramesPerCycle; ++f) {
                Choice none;
                rc = fuse_sources(cfg, w, sc, f, none, true, true, src, &ns, nullptr, err);
                if (rc < 0 || (rc = eval_tick(sc, f, src, ns, out.table1[kT1Ego], nullptr)) < 0)
                    return rc;
                for (std::size_t k = 0; k < order.size() && k < 3; ++k) {
                    Choice one;
                    one.n = 1;
                    one.ids[0] = order[k];
                    one.slots[0] = slots_of(pe, order[k]);
                    const int alone = kT1H1 - static_cast<int>(k), with = kT1EgoH1 - static_cast<int>(k);
                    rc = fuse_sources(cfg, w, sc, f, one, false, true, src, &ns, nullptr, err);
                    if (rc < 0 || (rc = eval_tick(sc, f, src, ns, out.table1[static_cast<std::size_t>(alone)], nullptr)) < 0)
                        return rc;
                    rc = fuse_sources(cfg, w, sc, f, one, true, true, src, &ns, nullptr, err);
                    if (rc < 0 || (rc = eval_tick(sc, f, src, ns, out.table1[static_cast<std::size_t>(with)], nullptr)) < 0)
                        return rc;
                }
            }
        }
    }
    if (!path.empty() && w.cache.misses > miss0 && w.cache.save(path, tag) < 0) {
        err = "cannot write the detection cache " + path;
        return CP_ERR_IO;
    }
    out.frames_detected = w.det.frames() - fr0;
    out.detect_ms = w.det.ms_total() - ms0;
    return 0;
}

constexpr double BandCheck::edges[kHeightBins + 1];

int band_check_episode(const RunConfig &cfg, Worker &w, FrameDetector &full, int index, BandCheck &bc,
                       std::string &err)
{
    auto scene = std::make_unique<Scene>();
    scene->sc = make_episode(cfg.seed, index, scene->info);
    int rc = render_scene(*scene, *w.sprites, cfg.scene_dir, err);
    if (rc < 0) {
        err = "band check: rendering failed: " + err;
        return rc;
    }
    /* The camera's own frames: quality 0 for the band, -1 for the full
     * frame, in the episode's detection cache (reruns detect nothing). */
    const std::string tag = cache_tag(cfg, index), path = cache_file(cfg, index);
    w.cache.clear();
    if (!path.empty())
        (void)w.cache.load(path, tag);
    const long long miss0 = w.cache.misses;
    auto cached = [&](FrameDetector &d, int quality, const CameraFrame &c, int v, int tick, double &ms,
                      cpd::Detections &out) {
        FrameKey key;
        key.vehicle = v;
        key.tick = tick;
        key.quality = quality;
        if (const cpd::Detections *hit = w.cache.find(key)) {
            out = *hit;
            return 0;
        }
        ++w.cache.misses;
        const double t0 = d.ms_total();
        const int r = d.detect(c.bgr, out, err);
        ms += d.ms_total() - t0;
        ++(quality == 0 ? bc.band_timed : bc.full_timed);
        if (r == 0)
            (void)w.cache.put(key, out);
        return r;
    };
    for (int f = 0; f < kFrameTicks; ++f)
        for (int v = 0; v < kVehicles; ++v) {
            const CameraFrame &c = scene->frames[static_cast<std::size_t>(f)].cam[static_cast<std::size_t>(v)];
            const int tick = scene->frames[static_cast<std::size_t>(f)].tick;
            cpd::Detections db, dfull;
            if (cached(w.det, 0, c, v, tick, bc.band_ms, db) < 0 || cached(full, -1, c, v, tick, bc.full_ms, dfull) < 0)
                return CP_ERR_STATE;
            ++bc.frames;
            bc.band_det += static_cast<int64_t>(db.n);
            bc.full_det += static_cast<int64_t>(dfull.n);
            std::vector<cpd::GtBox> gt;
            for (const cpw::GtPedestrian &g : c.gt)
                if (g.in_view && !cpw::gt_ignored(g)) {
                    cpd::GtBox b;
                    b.box.x = g.box[0];
                    b.box.y = g.box[1];
                    b.box.w = g.box[2];
                    b.box.h = g.box[3];
                    b.id = g.ped_id;
                    gt.push_back(b);
                }
            std::vector<float> gi(gt.size() + 1);
            std::vector<int> gb(gt.size() + 1), gf(gt.size() + 1);
            std::array<std::int8_t, cpd::kMaxDetections> st{};
            if (cpd::match_image(db.v.data(), db.n, gt.data(), gt.size(), 0.5f, st.data(), gi.data(), gb.data()) < 0 ||
                cpd::match_image(dfull.v.data(), dfull.n, gt.data(), gt.size(), 0.5f, st.data(), gi.data(),
                                 gf.data()) < 0)
                return CP_ERR_STATE;
            for (std::size_t j = 0; j < gt.size(); ++j) {
                int bin = 0;
                while (bin + 1 < kHeightBins && gt[j].box.h >= BandCheck::edges[bin + 1])
                    ++bin;
                ++bc.n[bin];
                bc.band_tp[bin] += gb[j] >= 0;
                bc.full_tp[bin] += gf[j] >= 0;
            }
        }
    if (!path.empty() && w.cache.misses > miss0 && w.cache.save(path, tag) < 0) {
        err = "cannot write the detection cache " + path;
        return CP_ERR_IO;
    }
    return 0;
}

} // namespace t2
