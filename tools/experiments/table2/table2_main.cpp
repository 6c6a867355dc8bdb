/* cp-table2: the offline, reproducible Table II experiment (README.md).
 *   cp-table2 --out DIR [--episodes N] [--seed S] [--threads T] [--draws R]
 *             [--bootstrap B] [--detector band|full] [--band-check K] [--no-table1]
 *             [--share]
 * Episodes are shared out to T worker threads (each with its own detector,
 * channel and caches); results do not depend on T. */
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "cp_err.h"
#include "cp_time.h"
#include "report.h"
#include "runner.h"
#include "share_report.h"

namespace {

void usage(std::FILE *f)
{
    std::fprintf(f, "usage: cp-table2 --out DIR [--episodes N] [--seed S] [--threads T] [--draws R]\n"
                    "                 [--bootstrap B] [--detector band|full] [--band-check K] [--no-table1]\n"
                    "                 [--sprites DIR] [--cache DIR] [--scenes DIR] [--report-every K]\n"
                    "                 [--table1-episodes K] [--share]\n"
                    "  --share  also compare frame and object-list sharing (share.json, share.md)\n");
}

bool parse_long(const char *s, long lo, long hi, long *out)
{
    char *end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (!s[0] || *end || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

double now_s()
{
    return static_cast<double>(cp_mono_now()) / 1e9;
}

} // namespace

int main(int argc, char **argv)
{
    t2::RunConfig cfg;
    std::string out, sprites_dir;
    long threads = 2, resamples = 10000, band_check = 0, report_every = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : nullptr;
        long x = 0;
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        } else if (a == "--no-table1") {
            cfg.table1 = false;
            continue;
        } else if (a == "--share") {
            cfg.share = true;
            continue;
        }
        if (!v) {
            std::fprintf(stderr, "cp-table2: %s needs a value\n", a.c_str());
            return 2;
        }
        ++i;
        if (a == "--out") {
            out = v;
        } else if (a == "--cache") {
            cfg.cache_dir = v;
        } else if (a == "--table1-episodes" && parse_long(v, 0, 100000, &x)) {
            cfg.table1_episodes = static_cast<int>(x);
        } else if (a == "--scenes") {
            cfg.scene_dir = v;
        } else if (a == "--report-every" && parse_long(v, 0, 100000, &x)) {
            report_every = x;
        } else if (a == "--sprites") {
            sprites_dir = v;
        } else if (a == "--episodes" && parse_long(v, 1, 100000, &x)) {
            cfg.episodes = static_cast<int>(x);
        } else if (a == "--seed" && parse_long(v, 0, 0x7fffffffL, &x)) {
            cfg.seed = static_cast<uint64_t>(x);
        } else if (a == "--threads" && parse_long(v, 1, 16, &x)) {
            threads = x;
        } else if (a == "--draws" && parse_long(v, 1, 1000, &x)) {
            cfg.random_draws = static_cast<int>(x);
        } else if (a == "--bootstrap" && parse_long(v, 100, 1000000, &x)) {
            resamples = x;
        } else if (a == "--band-check" && parse_long(v, 0, 100000, &x)) {
            band_check = x;
        } else if (a == "--detector" && (!std::strcmp(v, "band") || !std::strcmp(v, "full"))) {
            cfg.det.mode = !std::strcmp(v, "band") ? t2::DetectMode::Band : t2::DetectMode::Full;
        } else {
            std::fprintf(stderr, "cp-table2: bad option or value: %s %s\n", a.c_str(), v);
            usage(stderr);
            return 2;
        }
    }
    if (out.empty()) {
        usage(stderr);
        return 2;
    }
    (void)::mkdir(out.c_str(), 0755);
    if (!cfg.cache_dir.empty())
        (void)::mkdir(cfg.cache_dir.c_str(), 0755);
    if (!cfg.scene_dir.empty())
        (void)::mkdir(cfg.scene_dir.c_str(), 0755);
    if (sprites_dir.empty()) {
        const char *home = std::getenv("CPOBU_HOME");
        const char *h = std::getenv("HOME");
        sprites_dir = home && *home ? std::string(home) + "/world/sprites"
                                    : std::string(h ? h : ".") + "/.cache/cpobu/world/sprites";
    }
    cpw::SpriteSet sprites;
    try {
        sprites = cpw::load_sprites(sprites_dir);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "cp-table2: sprites: %s (run tools/setup.sh)\n", e.what());
        return 2;
    }
    std::string err;
    t2::LinkModel link;
    if (link.init(err) < 0) {
        std::fprintf(stderr, "cp-table2: %s\n", err.c_str());
        return 1;
    }
    cfg.det.threads = threads > 1 ? 1 : 2;   /* parallel over episodes, or OpenCV's two threads */
    std::vector<std::unique_ptr<t2::Worker>> workers;
    for (long t = 0; t < threads; ++t) {
        workers.push_back(std::make_unique<t2::Worker>());
        if (workers.back()->init(cfg, link, sprites, err) < 0) {
            std::fprintf(stderr, "cp-table2: %s\n", err.c_str());
            return 2;
        }
    }
    cv::setNumThreads(static_cast<int>(cfg.det.threads));
    std::fprintf(stderr, "cp-table2: %d episodes, seed %llu, %ld threads, %d random draws, detector %s, out %s\n",
                 cfg.episodes, static_cast<unsigned long long>(cfg.seed), threads, cfg.random_draws,
                 cfg.det.mode == t2::DetectMode::Band ? "band" : "full", out.c_str());
    const double t0 = now_s();

    /* Band vs full-frame recall on the first K episodes' clean frames. */
    t2::BandCheck bc;
    const int bc_eps = static_cast<int>(std::min<long>(band_check, cfg.episodes));
    if (bc_eps > 0) {
        t2::FrameDetector full;
        t2::DetectorSetup fs = cfg.det;
        fs.mode = t2::DetectMode::Full;
        t2::DetectorSetup bs = cfg.det;
        bs.mode = t2::DetectMode::Band;
        t2::RunConfig bcfg = cfg;
        bcfg.det = bs;
        t2::Worker bw;
        if (full.load(fs, err) < 0 || bw.init(bcfg, link, sprites, err) < 0) {
            std::fprintf(stderr, "cp-table2: %s\n", err.c_str());
            return 2;
        }
        for (int e = 0; e < bc_eps; ++e) {
            if (t2::band_check_episode(bcfg, bw, full, e, bc, err) < 0) {
                std::fprintf(stderr, "cp-table2: %s\n", err.c_str());
                return 1;
            }
            std::fprintf(stderr, "cp-table2: band check %d/%d episodes, %.0f s\n", e + 1, bc_eps, now_s() - t0);
        }
    }

    std::vector<t2::EpisodeResult> res(static_cast<std::size_t>(cfg.episodes));
    std::atomic<int> next{0}, done{0}, failed{0};
    std::vector<char> ok(static_cast<std::size_t>(cfg.episodes), 0);
    std::size_t reported = 0;
    std::mutex mu;
    std::string first_err;
    const double t1 = now_s();
    auto work = [&](t2::Worker *w) {
        for (;;) {
            const int e = next++;
            if (e >= cfg.episodes || failed.load())
                return;
            std::string why;
            if (t2::run_episode(cfg, *w, e, res[static_cast<std::size_t>(e)], why) < 0) {
                std::lock_guard<std::mutex> g(mu);
                if (!failed++)
                    first_err = why;
                return;
            }
            const int d = ++done;
            std::lock_guard<std::mutex> g(mu);
            ok[static_cast<std::size_t>(e)] = 1;
            const double el = now_s() - t1;
            std::fprintf(stderr, "cp-table2: episode %d/%d done, %.0f s elapsed, about %.0f s left\n", d,
                         cfg.episodes, el, el / d * (cfg.episodes - d));
            /* Every report_every episodes of the finished prefix, a report of
             * that prefix (a long run leaves numbers behind as it goes). */
            std::size_t prefix = 0;
            while (prefix < ok.size() && ok[prefix])
                ++prefix;
            if (report_every > 0 && prefix >= reported + static_cast<std::size_t>(report_every) && prefix < ok.size()) {
                reported = prefix;
                t2::ReportInfo part;
                part.resamples = static_cast<int>(resamples);
                part.wall_s = now_s() - t0;
                part.threads = static_cast<int>(threads);
                part.band = bc_eps > 0 ? &bc : nullptr;
                part.band_episodes = bc_eps;
                const std::vector<t2::EpisodeResult> head(res.begin(), res.begin() + static_cast<std::ptrdiff_t>(prefix));
                std::string why2;
                if (t2::write_report(cfg, head, part, out, why2) < 0 ||
                    (cfg.share && t2::write_share_report(cfg, head, part.resamples, out, why2) < 0))
                    std::fprintf(stderr, "cp-table2: partial report: %s\n", why2.c_str());
                else
                    std::fprintf(stderr, "cp-table2: partial report of the first %zu episodes in %s\n", prefix, out.c_str());
            }
        }
    };
    std::vector<std::thread> pool;
    for (auto &w : workers)
        pool.emplace_back(work, w.get());
    for (auto &t : pool)
        t.join();
    if (failed) {
        std::fprintf(stderr, "cp-table2: %s\n", first_err.c_str());
        return 1;
    }
    t2::ReportInfo info;
    info.resamples = static_cast<int>(resamples);
    info.wall_s = now_s() - t0;
    info.threads = static_cast<int>(threads);
    info.band = bc_eps > 0 ? &bc : nullptr;
    info.band_episodes = bc_eps;
    if (t2::write_report(cfg, res, info, out, err) < 0 ||
        (cfg.share && t2::write_share_report(cfg, res, info.resamples, out, err) < 0)) {
        std::fprintf(stderr, "cp-table2: %s\n", err.c_str());
        return 1;
    }
    std::fprintf(stderr, "cp-table2: wrote %s/table2.json, table2.md, episodes.jsonl in %.0f s\n", out.c_str(),
                 info.wall_s);
    return 0;
}
