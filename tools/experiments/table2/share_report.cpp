/* share.json and share.md (share_report.h). */
#include "share_report.h"

#include <cstdio>
#include <memory>

#include "report.h"
#include "stats.h"

namespace t2 {

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE *)>;

std::string g6(double v)
{
    char b[40];
    (void)std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

double ratio(int64_t a, int64_t b)
{
    return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
}

/* Per-episode oracle (ground) recall of one mode, episodes with region pedestrians. */
std::vector<double> per_episode(const std::vector<EpisodeResult> &eps, int s, bool ground)
{
    std::vector<double> r;
    for (const EpisodeResult &e : eps) {
        const Acc &a = e.share[static_cast<std::size_t>(s)].acc;
        if (a.n_roi > 0)
            r.push_back(ratio(ground ? a.g_tp : a.tp, a.n_roi));
    }
    return r;
}

struct ModeRow {
    Metrics m;
    Interval ci, g_ci;
    double bytes_per_helper_s = 0, blocks_per_helper_s = 0, served_per_cycle = 0, list_loss = 0, frag_loss = 0;
    ShareAcc sum;
};

ModeRow row_of(const std::vector<const EpisodeResult *> &eps, int s, int resamples, uint64_t seed)
{
    ModeRow r;
    std::vector<double> tp, gtp, den;
    for (const EpisodeResult *e : eps) {
        const ShareAcc &a = e->share[static_cast<std::size_t>(s)];
        r.sum.add(a);
        tp.push_back(static_cast<double>(a.acc.tp));
        gtp.push_back(static_cast<double>(a.acc.g_tp));
        den.push_back(static_cast<double>(a.acc.n_roi));
    }
    r.m = metrics_of(r.sum.acc);
    r.ci = bootstrap_ratio(tp, den, resamples, seed);
    r.g_ci = bootstrap_ratio(gtp, den, resamples, seed + 1);
    /* A served helper-cycle is one helper for one second. */
    r.bytes_per_helper_s = ratio(r.sum.bytes, r.sum.served);
    r.blocks_per_helper_s = ratio(r.sum.blocks, r.sum.served);
    r.served_per_cycle = eps.empty() ? 0.0 : static_cast<double>(r.sum.served) / (static_cast<double>(eps.size()) * kCycles);
    r.list_loss = ratio(r.sum.lists_lost, r.sum.lists_sent);
    r.frag_loss = ratio(r.sum.frags_lost, r.sum.frags_sent);
    return r;
}

std::string ci_json(const Interval &i)
{
    return "[" + g6(i.lo) + ", " + g6(i.hi) + "]";
}

/* One mode in one distance band: the ego with one helper there, pooled
 * over helper-frames, its 95 % bootstrap CI over episodes. */
struct DistRow {
    Acc acc;
    Interval ci, g_ci;
    int64_t sent = 0, lost = 0;
};

DistRow dist_row_of(const std::vector<EpisodeResult> &eps, int s, int b, int resamples, uint64_t seed)
{
    DistRow r;
    std::vector<double> tp, gtp, den;
    for (const EpisodeResult &e : eps) {
        const ShareAcc &a = e.share[static_cast<std::size_t>(s)];
        const Acc &x = a.pair_by_dist[static_cast<std::size_t>(b)];
        r.acc.add(x);
        r.sent += a.sent_by_dist[static_cast<std::size_t>(b)];
        r.lost += a.lost_by_dist[static_cast<std::size_t>(b)];
        tp.push_back(static_cast<double>(x.tp));
        gtp.push_back(static_cast<double>(x.g_tp));
        den.push_back(static_cast<double>(x.n_roi));
    }
    r.ci = bootstrap_ratio(tp, den, resamples, seed);
    r.g_ci = bootstrap_ratio(gtp, den, resamples, seed + 1);
    return r;
}

/* The pairs reported: (a, b) as a - b. */
constexpr int kPairs[][2] = {{1, 0}, {2, 0}, {3, 0}, {2, 1}, {3, 2}};

} // namespace

int write_share_report(const RunConfig &cfg, const std::vector<EpisodeResult> &eps, int resamples,
                       const std::string &dir, std::string &err)
{
    std::vector<const EpisodeResult *> all;
    for (const EpisodeResult &e : eps)
        all.push_back(&e);
    std::array<ModeRow, kShares> rows;
    for (int s = 0; s < kShares; ++s)
        rows[static_cast<std::size_t>(s)] = row_of(all, s, resamples, cfg.seed * 71 + static_cast<uint64_t>(s) * 2);
    /* By channel load. */
    std::array<std::array<ModeRow, kShares>, kNumDensities> by_load;
    std::array<int, kNumDensities> n_load{};
    for (int l = 0; l < kNumDensities; ++l) {
        std::vector<const EpisodeResult *> sub;
        for (const EpisodeResult &e : eps)
            if (e.info.density_level == l)
                sub.push_back(&e);
        n_load[static_cast<std::size_t>(l)] = static_cast<int>(sub.size());
        for (int s = 0; s < kShares; ++s)
            by_load[static_cast<std::size_t>(l)][static_cast<std::size_t>(s)] =
                row_of(sub, s, resamples, cfg.seed * 73 + static_cast<uint64_t>(l * kShares + s) * 2);
    }
    /* By the helper's distance to the ego. */
    std::array<std::array<DistRow, kShares>, kDistBands> by_dist;
    for (int b = 0; b < kDistBands; ++b)
        for (int s = 0; s < kShares; ++s)
            by_dist[static_cast<std::size_t>(b)][static_cast<std::size_t>(s)] =
                dist_row_of(eps, s, b, resamples, cfg.seed * 83 + static_cast<uint64_t>(b * kShares + s) * 2);
    std::array<std::array<Paired, 2>, sizeof kPairs / sizeof kPairs[0]> pairs;
    for (std::size_t p = 0; p < pairs.size(); ++p)
        for (int g = 0; g < 2; ++g)
            pairs[p][static_cast<std::size_t>(g)] =
                paired(per_episode(eps, kPairs[p][0], g == 1), per_episode(eps, kPairs[p][1], g == 1), resamples,
                       cfg.seed * 79 + p * 2 + static_cast<uint64_t>(g));

    const std::string jpath = dir + "/share.json";
    File j(std::fopen(jpath.c_str(), "w"), std::fclose);
    if (!j) {
        err = "cannot write " + jpath;
        return -1;
    }
    std::FILE *o = j.get();
    std::fprintf(o, "{\n  \"format\": \"cpobu-table2-share\",\n  \"version\": 1,\n  \"episodes\": %zu,\n", eps.size());
    std::fprintf(o, "  \"seed\": %llu,\n  \"base_method\": \"%s\",\n  \"bootstrap_resamples\": %d,\n",
                 static_cast<unsigned long long>(cfg.seed), method_name(cfg.share_base), resamples);
    auto mode_json = [&](const ModeRow &r) {
        std::fprintf(o,
                     "{\"recall\": %s, \"recall_ci95\": %s, \"precision\": %s, \"f1\": %s, \"ap50\": %s, "
                     "\"ground_recall\": %s, \"ground_recall_ci95\": %s, \"ground_precision\": %s, \"ground_f1\": %s, "
                     "\"bytes_per_helper_s\": %s, \"blocks_per_helper_s\": %s, \"helpers_served_per_cycle\": %s, "
                     "\"served_helper_cycles\": %lld, \"roi_pedestrian_frames\": %lld, \"tp\": %lld, \"ground_tp\": %lld, "
                     "\"lists_sent\": %lld, \"lists_lost\": %lld, \"lists_unfit\": %lld, \"list_loss\": %s, "
                     "\"fragments_sent\": %lld, \"fragments_lost\": %lld, \"fragment_loss\": %s}",
                     g6(r.m.recall).c_str(), ci_json(r.ci).c_str(), g6(r.m.precision).c_str(), g6(r.m.f1).c_str(),
                     g6(r.m.ap50).c_str(), g6(r.m.g_recall).c_str(), ci_json(r.g_ci).c_str(),
                     g6(r.m.g_precision).c_str(), g6(r.m.g_f1).c_str(), g6(r.bytes_per_helper_s).c_str(),
                     g6(r.blocks_per_helper_s).c_str(), g6(r.served_per_cycle).c_str(),
                     static_cast<long long>(r.sum.served), static_cast<long long>(r.sum.acc.n_roi),
                     static_cast<long long>(r.sum.acc.tp), static_cast<long long>(r.sum.acc.g_tp),
                     static_cast<long long>(r.sum.lists_sent), static_cast<long long>(r.sum.lists_lost),
                     static_cast<long long>(r.sum.lists_unfit), g6(r.list_loss).c_str(),
                     static_cast<long long>(r.sum.frags_sent), static_cast<long long>(r.sum.frags_lost),
                     g6(r.frag_loss).c_str());
    };
    std::fprintf(o, "  \"modes\": {\n");
    for (int s = 0; s < kShares; ++s) {
        std::fprintf(o, "    \"%s\": ", share_name(static_cast<Share>(s)));
        mode_json(rows[static_cast<std::size_t>(s)]);
        std::fprintf(o, "%s\n", s + 1 < kShares ? "," : "");
    }
    std::fprintf(o, "  },\n  \"by_load\": [\n");
    for (int l = 0; l < kNumDensities; ++l) {
        std::fprintf(o, "    {\"density\": %s, \"episodes\": %d, \"modes\": {", g6(kDensities[l]).c_str(),
                     n_load[static_cast<std::size_t>(l)]);
        for (int s = 0; s < kShares; ++s) {
            std::fprintf(o, "%s\"%s\": ", s ? ", " : "", share_name(static_cast<Share>(s)));
            mode_json(by_load[static_cast<std::size_t>(l)][static_cast<std::size_t>(s)]);
        }
        std::fprintf(o, "}}%s\n", l + 1 < kNumDensities ? "," : "");
    }
    std::fprintf(o, "  ],\n  \"by_distance\": [\n");
    for (int b = 0; b < kDistBands; ++b) {
        std::fprintf(o, "    {\"min_m\": %s, \"max_m\": %s, \"modes\": {", g6(b ? kDistBandMaxM[b - 1] : 0.0).c_str(),
                     b + 1 < kDistBands ? g6(kDistBandMaxM[b]).c_str() : "null");
        for (int s = 0; s < kShares; ++s) {
            const DistRow &r = by_dist[static_cast<std::size_t>(b)][static_cast<std::size_t>(s)];
            std::fprintf(o,
                         "%s\"%s\": {\"recall\": %s, \"recall_ci95\": %s, \"ground_recall\": %s, "
                         "\"ground_recall_ci95\": %s, \"roi_pedestrian_frames\": %lld, \"tp\": %lld, \"ground_tp\": %lld, "
                         "\"sent\": %lld, \"lost\": %lld, \"loss\": %s}",
                         s ? ", " : "", share_name(static_cast<Share>(s)), g6(r.acc.recall()).c_str(),
                         ci_json(r.ci).c_str(), g6(ratio(r.acc.g_tp, r.acc.n_roi)).c_str(), ci_json(r.g_ci).c_str(),
                         static_cast<long long>(r.acc.n_roi), static_cast<long long>(r.acc.tp),
                         static_cast<long long>(r.acc.g_tp), static_cast<long long>(r.sent),
                         static_cast<long long>(r.lost), g6(ratio(r.lost, r.sent)).c_str());
        }
        std::fprintf(o, "}}%s\n", b + 1 < kDistBands ? "," : "");
    }
    std::fprintf(o, "  ],\n  \"paired\": {\n");
    for (std::size_t p = 0; p < pairs.size(); ++p)
        for (int g = 0; g < 2; ++g) {
            const Paired &x = pairs[p][static_cast<std::size_t>(g)];
            std::fprintf(o, "    \"%s_vs_%s%s\": {\"mean\": %s, \"ci95\": %s, \"wins\": %d, \"ties\": %d, \"losses\": %d}%s\n",
                         share_name(static_cast<Share>(kPairs[p][0])), share_name(static_cast<Share>(kPairs[p][1])),
                         g ? "_ground" : "", g6(x.mean).c_str(), ci_json(x.ci).c_str(), x.wins, x.ties, x.losses,
                         p + 1 < pairs.size() || g == 0 ? "," : "");
        }
    std::fprintf(o, "  }\n}\n");

    const std::string mpath = dir + "/share.md";
    File m(std::fopen(mpath.c_str(), "w"), std::fclose);
    if (!m) {
        err = "cannot write " + mpath;
        return -1;
    }
    o = m.get();
    std::fprintf(o, "# Frames vs object lists (%zu episodes, seed %llu, base method %s)\n\n", eps.size(),
                 static_cast<unsigned long long>(cfg.seed), method_name(cfg.share_base));
    std::fprintf(o, "| mode | recall [95 %% CI] | precision | F1 | AP50 | ground recall [95 %% CI] | ground precision | "
                    "ground F1 | bytes / helper / s | blocks / helper / s | helpers served | list loss | fragment loss |\n");
    std::fprintf(o, "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int s = 0; s < kShares; ++s) {
        const ModeRow &r = rows[static_cast<std::size_t>(s)];
        std::fprintf(o, "| %s | %.3f [%.3f, %.3f] | %.3f | %.3f | %.3f | %.3f [%.3f, %.3f] | %.3f | %.3f | %.0f | %.1f | %.2f | %s | %s |\n",
                     share_name(static_cast<Share>(s)), r.m.recall, r.ci.lo, r.ci.hi, r.m.precision, r.m.f1, r.m.ap50,
                     r.m.g_recall, r.g_ci.lo, r.g_ci.hi, r.m.g_precision, r.m.g_f1, r.bytes_per_helper_s,
                     r.blocks_per_helper_s, r.served_per_cycle,
                     r.sum.lists_sent ? g6(r.list_loss).c_str() : "-", r.sum.frags_sent ? g6(r.frag_loss).c_str() : "-");
    }
    std::fprintf(o, "\nOracle recall by channel load (background vehicles/m; pooled, 95 %% bootstrap CI over that load's episodes):\n\n");
    std::fprintf(o, "| load | episodes | region ped-frames |");
    for (int s = 0; s < kShares; ++s)
        std::fprintf(o, " %s |", share_name(static_cast<Share>(s)));
    std::fprintf(o, "\n|---|---|---|");
    for (int s = 0; s < kShares; ++s)
        std::fprintf(o, "---|");
    std::fprintf(o, "\n");
    for (int l = 0; l < kNumDensities; ++l) {
        const auto &br = by_load[static_cast<std::size_t>(l)];
        std::fprintf(o, "| %.2f | %d | %lld |", kDensities[l], n_load[static_cast<std::size_t>(l)],
                     static_cast<long long>(br[0].sum.acc.n_roi));
        for (int s = 0; s < kShares; ++s)
            std::fprintf(o, " %.3f [%.3f, %.3f] |", br[static_cast<std::size_t>(s)].m.recall,
                         br[static_cast<std::size_t>(s)].ci.lo, br[static_cast<std::size_t>(s)].ci.hi);
        std::fprintf(o, "\n");
    }
    std::fprintf(o, "\nThe ego with one served helper, by that helper's distance to the ego (oracle recall over the "
                    "region pedestrian-frames of its helper-frames, 95 %% bootstrap CI over episodes; loss: fragments "
                    "in frames mode, lists in objects modes):\n\n");
    std::fprintf(o, "| distance (m) |");
    for (int s = 0; s < kShares; ++s)
        std::fprintf(o, " %s: ped-frames | recall | loss |", share_name(static_cast<Share>(s)));
    std::fprintf(o, "\n|---|");
    for (int s = 0; s < kShares; ++s)
        std::fprintf(o, "---|---|---|");
    std::fprintf(o, "\n");
    for (int b = 0; b < kDistBands; ++b) {
        if (b + 1 < kDistBands)
            std::fprintf(o, "| %.0f-%.0f |", b ? kDistBandMaxM[b - 1] : 0.0, kDistBandMaxM[b]);
        else
            std::fprintf(o, "| > %.0f |", kDistBandMaxM[b - 1]);
        for (int s = 0; s < kShares; ++s) {
            const DistRow &r = by_dist[static_cast<std::size_t>(b)][static_cast<std::size_t>(s)];
            std::fprintf(o, " %lld | %.3f [%.3f, %.3f] | %s |", static_cast<long long>(r.acc.n_roi), r.acc.recall(),
                         r.ci.lo, r.ci.hi, r.sent ? g6(ratio(r.lost, r.sent)).c_str() : "-");
        }
        std::fprintf(o, "\n");
    }
    std::fprintf(o, "\nPaired per-episode recall differences (episodes with region pedestrians):\n\n");
    std::fprintf(o, "| A vs B | rule | mean | 95 %% CI | wins / ties / losses |\n|---|---|---|---|---|\n");
    for (std::size_t p = 0; p < pairs.size(); ++p)
        for (int g = 0; g < 2; ++g) {
            const Paired &x = pairs[p][static_cast<std::size_t>(g)];
            std::fprintf(o, "| %s vs %s | %s | %+.4f | [%+.4f, %+.4f] | %d / %d / %d |\n",
                         share_name(static_cast<Share>(kPairs[p][0])), share_name(static_cast<Share>(kPairs[p][1])),
                         g ? "ground" : "oracle", x.mean, x.ci.lo, x.ci.hi, x.wins, x.ties, x.losses);
        }
    return 0;
}

} // namespace t2
