/* JSON, Markdown and per-episode lines of the experiment (report.h). */
#include "report.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "stats.h"

namespace t2 {

double f1_of(double p, double r)
{
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

Metrics metrics_of(const Acc &a)
{
    Metrics m;
    m.recall = a.recall();
    m.precision = a.n_det ? static_cast<double>(a.tp_all) / static_cast<double>(a.n_det) : 0.0;
    m.f1 = f1_of(m.precision, m.recall);
    std::vector<cpd::ScoredHit> h = a.hits;
    m.ap50 = cpd::ap_all_point(h, a.n_roi);
    m.iou_tp = a.tp ? a.iou_sum / static_cast<double>(a.tp) : 0.0;
    m.iou_paper = a.n_roi ? a.iou_sum / static_cast<double>(a.n_roi) : 0.0;
    m.g_recall = a.n_roi ? static_cast<double>(a.g_tp) / static_cast<double>(a.n_roi) : 0.0;
    m.g_precision = a.g_det ? static_cast<double>(a.g_tp) / static_cast<double>(a.g_det) : 0.0;
    m.g_f1 = f1_of(m.g_precision, m.g_recall);
    return m;
}

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE *)>;

std::string num(double v)
{
    if (!std::isfinite(v))
        return "null";
    char b[40];
    (void)std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

std::string ci(const Interval &i)
{
    return "[" + num(i.lo) + ", " + num(i.hi) + "]";
}

std::string f3(double v)
{
    char b[32];
    (void)std::snprintf(b, sizeof b, "%.3f", v);
    return b;
}

} // namespace

int write_report(const RunConfig &cfg, const std::vector<EpisodeResult> &eps, const ReportInfo &info,
                 const std::string &dir, std::string &err)
{
    const int n = static_cast<int>(eps.size());
    std::array<Acc, kMethods> pooled;
    std::array<bool, kMethods> avail;
    avail.fill(true);
    std::array<Acc, kT1Cols> t1;
    int64_t bound_tp = 0, n_roi = 0, frags_sent = 0, frags_lost = 0, frames_det = 0;
    double det_ms = 0;
    std::vector<std::string> notes;
    for (const EpisodeResult &e : eps) {
        for (int m = 0; m < kMethods; ++m) {
            pooled[static_cast<std::size_t>(m)].add(e.acc[static_cast<std::size_t>(m)]);
            avail[static_cast<std::size_t>(m)] = avail[static_cast<std::size_t>(m)] && e.ran[static_cast<std::size_t>(m)];
        }
        for (int k = 0; k < kT1Cols; ++k)
            t1[static_cast<std::size_t>(k)].add(e.table1[static_cast<std::size_t>(k)]);
        bound_tp += e.bound_tp;
        n_roi += e.acc[static_cast<std::size_t>(Method::Ego)].n_roi;
        frags_sent += e.frags_sent;
        frags_lost += e.frags_lost;
        frames_det += e.frames_detected;
        det_ms += e.detect_ms;
        for (const std::string &s : e.notes)
            if (notes.empty() || notes.back() != s)
                notes.push_back(s);
    }
    /* Per-episode recall of every method (episodes with region pedestrians). */
    std::array<std::vector<double>, kMethods> rec, tp, den;
    for (const EpisodeResult &e : eps)
        for (int m = 0; m < kMethods; ++m) {
            const Acc &a = e.acc[static_cast<std::size_t>(m)];
            tp[static_cast<std::size_t>(m)].push_back(static_cast<double>(a.tp));
            den[static_cast<std::size_t>(m)].push_back(static_cast<double>(a.n_roi));
            if (e.acc[static_cast<std::size_t>(Method::Ego)].n_roi > 0)
                rec[static_cast<std::size_t>(m)].push_back(a.recall());
        }
    std::array<Metrics, kMethods> met;
    for (int m = 0; m < kMethods; ++m) {
        met[static_cast<std::size_t>(m)] = metrics_of(pooled[static_cast<std::size_t>(m)]);
        met[static_cast<std::size_t>(m)].recall_ci =
            bootstrap_ratio(tp[static_cast<std::size_t>(m)], den[static_cast<std::size_t>(m)], info.resamples,
                            cfg.seed * 31 + static_cast<uint64_t>(m));
    }
    const double bound = n_roi ? static_cast<double>(bound_tp) / static_cast<double>(n_roi) : 0.0;
    const double r_rand = met[static_cast<std::size_t>(Method::Random)].recall;

    const std::string jpath = dir + "/table2.json";
    File j(std::fopen(jpath.c_str(), "w"), std::fclose);
    if (!j) {
        err = "cannot write " + jpath;
        return -1;
    }
    std::FILE *o = j.get();
    std::fprintf(o, "{\n  \"format\": \"cpobu-table2\",\n  \"version\": 1,\n  \"episodes\": %d,\n", n);
    std::fprintf(o, "  \"seed\": %llu,\n  \"random_draws\": %d,\n  \"bootstrap_resamples\": %d,\n",
                 static_cast<unsigned long long>(cfg.seed), cfg.random_draws, info.resamples);
    std::fprintf(o, "  \"paired_episodes\": %zu,\n  \"roi_pedestrian_frames\": %lld,\n",
                 rec[0].size(), static_cast<long long>(n_roi));
    std::fprintf(o, "  \"methods\": {\n");
    for (int m = 0; m < kMethods; ++m) {
        const Metrics &x = met[static_cast<std::size_t>(m)];
        std::fprintf(o, "    \"%s\": ", method_name(static_cast<Method>(m)));
        if (!avail[static_cast<std::size_t>(m)])
            std::fprintf(o, "null");
        else
            std::fprintf(o,
                         "{\"recall\": %s, \"precision\": %s, \"f1\": %s, \"ap50\": %s, \"iou_tp\": %s, "
                         "\"iou_paper\": %s, \"recall_ci95\": %s}",
                         num(x.recall).c_str(), num(x.precision).c_str(), num(x.f1).c_str(), num(x.ap50).c_str(),
                         num(x.iou_tp).c_str(), num(x.iou_paper).c_str(), ci(x.recall_ci).c_str());
        std::fprintf(o, "%s\n", m + 1 < kMethods ? "," : "");
    }
    std::fprintf(o, "  },\n  \"ground_fusion\": {\n");
    for (int m = 0; m < kMethods; ++m) {
        const Metrics &x = met[static_cast<std::size_t>(m)];
        std::fprintf(o, "    \"%s\": ", method_name(static_cast<Method>(m)));
        if (!avail[static_cast<std::size_t>(m)])
            std::fprintf(o, "null");
        else
            std::fprintf(o, "{\"recall\": %s, \"precision\": %s, \"f1\": %s}", num(x.g_recall).c_str(),
                         num(x.g_precision).c_str(), num(x.g_f1).c_str());
        std::fprintf(o, "%s\n", m + 1 < kMethods ? "," : "");
    }
    std::fprintf(o, "  },\n  \"paired\": {\n");
    bool first = true;
    for (int a = 0; a < kMethods; ++a)
        for (int b = 0; b < kMethods; ++b) {
            if (a == b || !avail[static_cast<std::size_t>(a)] || !avail[static_cast<std::size_t>(b)])
                continue;
            const Paired p = paired(rec[static_cast<std::size_t>(a)], rec[static_cast<std::size_t>(b)], info.resamples,
                                    cfg.seed * 1009 + static_cast<uint64_t>(a * kMethods + b));
            std::fprintf(o, "%s    \"%s_vs_%s\": {\"mean\": %s, \"ci95\": %s, \"wins\": %d, \"ties\": %d, \"losses\": %d}",
                         first ? "" : ",\n", method_name(static_cast<Method>(a)), method_name(static_cast<Method>(b)),
                         num(p.mean).c_str(), ci(p.ci).c_str(), p.wins, p.ties, p.losses);
            first = false;
        }
    std::fprintf(o, "\n  },\n  \"bound_recall\": %s,\n  \"gap_closed\": {\n", num(bound).c_str());
    first = true;
    for (int m = 0; m < kMethods; ++m) {
        if (!avail[static_cast<std::size_t>(m)])
            continue;
        const double g = bound - r_rand > 0 ? (met[static_cast<std::size_t>(m)].recall - r_rand) / (bound - r_rand) : 0.0;
        std::fprintf(o, "%s    \"%s\": %s", first ? "" : ",\n", method_name(static_cast<Method>(m)), num(g).c_str());
        first = false;
    }
    std::fprintf(o, "\n  },\n  \"table1_episodes\": %d,\n  \"table1\": {\n",
                 cfg.table1_episodes < 0 || cfg.table1_episodes >= n ? n : cfg.table1_episodes);
    for (int k = 0; k < kT1Cols; ++k) {
        const Metrics x = metrics_of(t1[static_cast<std::size_t>(k)]);
        std::fprintf(o, "    \"%s\": {\"recall\": %s, \"precision\": %s, \"f1\": %s, \"iou_tp\": %s, \"iou_paper\": %s}%s\n",
                     table1_name(k), num(x.recall).c_str(), num(x.precision).c_str(), num(x.f1).c_str(),
                     num(x.iou_tp).c_str(), num(x.iou_paper).c_str(), k + 1 < kT1Cols ? "," : "");
    }
    std::fprintf(o, "  },\n  \"channel\": {\"fragments_sent\": %lld, \"fragments_lost\": %lld, \"fragment_loss\": %s},\n",
                 static_cast<long long>(frags_sent), static_cast<long long>(frags_lost),
                 num(frags_sent ? static_cast<double>(frags_lost) / static_cast<double>(frags_sent) : 0.0).c_str());
    std::fprintf(o, "  \"detector\": {\"mode\": \"%s\", \"band_rows\": [%s, %s], \"frames_detected\": %lld, "
                    "\"ms_per_frame\": %s},\n",
                 cfg.det.mode == DetectMode::Band ? "band" : "full", num(cfg.det.band_y0 * 480).c_str(),
                 num(cfg.det.band_y1 * 480 - 1).c_str(), static_cast<long long>(frames_det),
                 num(frames_det ? det_ms / static_cast<double>(frames_det) : 0.0).c_str());
    if (info.band) {
        const BandCheck &bc = *info.band;
        std::fprintf(o, "  \"band_check\": {\"episodes\": %d, \"frames\": %lld, \"band_ms\": %s, \"full_ms\": %s, \"bins\": [",
                     info.band_episodes, static_cast<long long>(bc.frames),
                     bc.band_timed ? num(bc.band_ms / static_cast<double>(bc.band_timed)).c_str() : "null",
                     bc.full_timed ? num(bc.full_ms / static_cast<double>(bc.full_timed)).c_str() : "null");
        for (int b = 0; b < kHeightBins; ++b)
            std::fprintf(o, "%s{\"min_px\": %s, \"max_px\": %s, \"n\": %lld, \"band_recall\": %s, \"full_recall\": %s}",
                         b ? ", " : "", num(BandCheck::edges[b]).c_str(),
                         BandCheck::edges[b + 1] > 1e8 ? "null" : num(BandCheck::edges[b + 1]).c_str(),
                         static_cast<long long>(bc.n[b]),
                         num(bc.n[b] ? static_cast<double>(bc.band_tp[b]) / static_cast<double>(bc.n[b]) : 0).c_str(),
                         num(bc.n[b] ? static_cast<double>(bc.full_tp[b]) / static_cast<double>(bc.n[b]) : 0).c_str());
        std::fprintf(o, "]},\n");
    }
    std::fprintf(o, "  \"unavailable\": {");
    first = true;
    for (int m = 0; m < kMethods; ++m)
        if (!avail[static_cast<std::size_t>(m)]) {
            std::string why = "not available";
            for (const std::string &s : notes)
                if (s.rfind("need", 0) == 0 && (m == static_cast<int>(Method::Need) || m == static_cast<int>(Method::NeedFlat)))
                    why = s;
                else if (s.rfind(method_name(static_cast<Method>(m)), 0) == 0)
                    why = s;
            std::fprintf(o, "%s\"%s\": \"%s\"", first ? "" : ", ", method_name(static_cast<Method>(m)), why.c_str());
            first = false;
        }
    std::fprintf(o, "},\n  \"wall_s\": %s,\n  \"threads\": %d\n}\n", num(info.wall_s).c_str(), info.threads);
    j.reset();

    /* Per-episode lines. */
    const std::string epath = dir + "/episodes.jsonl";
    File e(std::fopen(epath.c_str(), "w"), std::fclose);
    if (!e) {
        err = "cannot write " + epath;
        return -1;
    }
    for (const EpisodeResult &r : eps) {
        std::fprintf(e.get(), "{\"index\": %d, \"seed\": %llu, \"visibility_m\": %s, \"ego_speed_mps\": %s, "
                              "\"density\": %s, \"pedestrians\": %d, \"roi\": %lld, \"bound_tp\": %lld, \"methods\": {",
                     r.info.index, static_cast<unsigned long long>(r.info.seed), num(r.info.visibility_m).c_str(),
                     num(r.info.ego_speed_mps).c_str(), num(kDensities[r.info.density_level]).c_str(), r.n_ped,
                     static_cast<long long>(r.acc[static_cast<std::size_t>(Method::Ego)].n_roi),
                     static_cast<long long>(r.bound_tp));
        for (int m = 0; m < kMethods; ++m) {
            const Acc &a = r.acc[static_cast<std::size_t>(m)];
            std::fprintf(e.get(), "%s\"%s\": {\"recall\": %s, \"tp\": %lld, \"n_roi\": %lld, \"max_sources\": %d, \"sets\": [",
                         m ? ", " : "", method_name(static_cast<Method>(m)),
                         r.ran[static_cast<std::size_t>(m)] ? num(a.recall()).c_str() : "null", static_cast<long long>(a.tp),
                         static_cast<long long>(a.n_roi), r.max_sources[static_cast<std::size_t>(m)]);
            for (int c = 0; c < kCycles; ++c) {
                const Choice &ch = r.choices[static_cast<std::size_t>(m)][static_cast<std::size_t>(c)];
                std::fprintf(e.get(), "%s[", c ? ", " : "");
                for (int k = 0; k < ch.n; ++k)
                    std::fprintf(e.get(), "%s%d", k ? ", " : "", ch.ids[k]);
                std::fprintf(e.get(), "]");
            }
            std::fprintf(e.get(), "]}");
        }
        std::fprintf(e.get(), "}, \"bound_sets\": [");
        for (int c = 0; c < kCycles; ++c) {
            const Choice &ch = r.bound_sets[static_cast<std::size_t>(c)];
            std::fprintf(e.get(), "%s[", c ? ", " : "");
            for (int k = 0; k < ch.n; ++k)
                std::fprintf(e.get(), "%s%d", k ? ", " : "", ch.ids[k]);
            std::fprintf(e.get(), "]");
        }
        std::fprintf(e.get(), "], \"helper_found\": [");
        for (int c = 0; c < kCycles; ++c) {
            std::fprintf(e.get(), "%s[", c ? ", " : "");
            for (int h = 1; h <= kHelpers; ++h)
                std::fprintf(e.get(), "%s%d", h > 1 ? ", " : "", r.helper_found[static_cast<std::size_t>(c)][static_cast<std::size_t>(h)]);
            std::fprintf(e.get(), "]");
        }
        std::fprintf(e.get(), "]}\n");
    }
    e.reset();

    /* Markdown: the paper's tables next to ours. */
    const std::string mpath = dir + "/table2.md";
    File md(std::fopen(mpath.c_str(), "w"), std::fclose);
    if (!md) {
        err = "cannot write " + mpath;
        return -1;
    }
    std::FILE *w = md.get();
    std::fprintf(w, "# Table II, measured (%d episodes, seed %llu)\n\n", n, static_cast<unsigned long long>(cfg.seed));
    std::fprintf(w, "Oracle fusion rule (the paper's), fixed denominator: %lld region-of-interest pedestrian-frames; "
                    "random = mean of %d fresh draws per decision; 95 %% intervals by bootstrap over episodes (%d resamples).\n\n",
                 static_cast<long long>(n_roi), cfg.random_draws, info.resamples);
    std::fprintf(w, "## Table II: selection over the lossy channel\n\n");
    std::fprintf(w, "| | paper: ours | paper: random | paper: close-car | paper: far-car |\n|---|---|---|---|---|\n");
    std::fprintf(w, "| IoU | 0.83 | 0.55 | 0.31 | 0.49 |\n| Recall | 0.40 | 0.27 | 0.15 | 0.24 |\n| F1 | 0.57 | 0.40 | 0.24 | 0.38 |\n\n");
    std::fprintf(w, "| method | recall [95 %% CI] | precision | F1 | AP50 | IoU (TP) | IoU (paper: miss = 0) | ground-plane recall | gap closed |\n");
    std::fprintf(w, "|---|---|---|---|---|---|---|---|---|\n");
    for (int m = 0; m < kMethods; ++m) {
        const Metrics &x = met[static_cast<std::size_t>(m)];
        if (!avail[static_cast<std::size_t>(m)]) {
            std::fprintf(w, "| %s | not available | | | | | | | |\n", method_name(static_cast<Method>(m)));
            continue;
        }
        const double g = bound - r_rand > 0 ? (x.recall - r_rand) / (bound - r_rand) : 0.0;
        std::fprintf(w, "| %s | %s [%s, %s] | %s | %s | %s | %s | %s | %s | %s |\n", method_name(static_cast<Method>(m)),
                     f3(x.recall).c_str(), f3(x.recall_ci.lo).c_str(), f3(x.recall_ci.hi).c_str(), f3(x.precision).c_str(),
                     f3(x.f1).c_str(), f3(x.ap50).c_str(), f3(x.iou_tp).c_str(), f3(x.iou_paper).c_str(),
                     f3(x.g_recall).c_str(), f3(g).c_str());
    }
    std::fprintf(w, "| hindsight best M-set | %s | | | | | | | 1.000 |\n\n", f3(bound).c_str());
    std::fprintf(w, "Paired recall differences (per episode, %zu episodes with region pedestrians):\n\n", rec[0].size());
    std::fprintf(w, "| A vs B | mean | 95 %% CI | wins / ties / losses |\n|---|---|---|---|\n");
    for (Method a : {Method::Need, Method::PaperGa, Method::PaperExact, Method::NeedFlat})
        for (int b = 0; b < kMethods; ++b) {
            const int ai = static_cast<int>(a);
            if (ai == b || !avail[static_cast<std::size_t>(ai)] || !avail[static_cast<std::size_t>(b)])
                continue;
            if (a == Method::PaperExact && b != static_cast<int>(Method::Random))
                continue;
            if (a == Method::NeedFlat && b != static_cast<int>(Method::Random) && b != static_cast<int>(Method::Need) &&
                b != static_cast<int>(Method::PaperGa))
                continue;
            const Paired p = paired(rec[static_cast<std::size_t>(ai)], rec[static_cast<std::size_t>(b)], info.resamples,
                                    cfg.seed * 1009 + static_cast<uint64_t>(ai * kMethods + b));
            std::fprintf(w, "| %s vs %s | %+.4f | [%+.4f, %+.4f] | %d / %d / %d |\n", method_name(a),
                         method_name(static_cast<Method>(b)), p.mean, p.ci.lo, p.ci.hi, p.wins, p.ties, p.losses);
        }
    std::fprintf(w, "\n## Table I: the ego and the paper's three helpers over a perfect channel\n\n");
    std::fprintf(w, "H1..H3: the helpers the paper's objective (exact) picks each cycle, H1 the farthest; %s.\n\n",
                 cfg.table1_episodes < 0 || cfg.table1_episodes >= n
                     ? "every episode"
                     : ("the first " + std::to_string(cfg.table1_episodes) + " episodes").c_str());
    std::fprintf(w, "| | ego | H3 | H2 | H1 | ego+H3 | ego+H2 | ego+H1 |\n|---|---|---|---|---|---|---|---|\n");
    std::fprintf(w, "| paper IoU | 0.42 | 0.68 | 0.74 | 0.43 | 0.76 | 0.86 | 0.59 |\n");
    std::fprintf(w, "| paper recall | 0.224 | 0.343 | 0.373 | 0.208 | 0.382 | 0.435 | 0.304 |\n");
    std::fprintf(w, "| paper F1 | 0.36 | 0.501 | 0.533 | 0.347 | 0.544 | 0.591 | 0.462 |\n");
    const char *rows[] = {"IoU (TP)", "recall", "F1"};
    for (int r = 0; r < 3; ++r) {
        std::fprintf(w, "| ours %s |", rows[r]);
        for (int k = 0; k < kT1Cols; ++k) {
            const Metrics x = metrics_of(t1[static_cast<std::size_t>(k)]);
            std::fprintf(w, " %s |", f3(r == 0 ? x.iou_tp : r == 1 ? x.recall : x.f1).c_str());
        }
        std::fprintf(w, "\n");
    }
    std::fprintf(w, "\nChannel: %lld fragments sent, %.4f lost. Detector: %s, %lld frames detected, %.1f ms per frame.\n",
                 static_cast<long long>(frags_sent),
                 frags_sent ? static_cast<double>(frags_lost) / static_cast<double>(frags_sent) : 0.0,
                 cfg.det.mode == DetectMode::Band ? "band" : "full frame", static_cast<long long>(frames_det),
                 frames_det ? det_ms / static_cast<double>(frames_det) : 0.0);
    for (const std::string &s : notes)
        std::fprintf(w, "\nNote: %s.\n", s.c_str());
    return 0;
}

} // namespace t2
