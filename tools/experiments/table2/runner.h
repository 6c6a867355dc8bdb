/* One episode of the experiment from scene to sums: render, decide per
 * cycle for every method, deliver and damage the chosen helpers' frames,
 * detect (cached), fuse exactly the ego and the M granted helpers frame by
 * frame (paired by capture tick), evaluate with the fixed denominator; and
 * the hindsight bound over every M-set. */
#ifndef T2_RUNNER_H
#define T2_RUNNER_H

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "channel.h"
#include "evaluate.h"
#include "frame_detector.h"
#include "methods.h"
#include "scene.h"
#include "share.h"
#include "sprites.h"

namespace t2 {

struct RunConfig {
    uint64_t seed = 1;
    int episodes = 300;
    int random_draws = 20;      /* fresh random sets per decision, averaged */
    bool table1 = true;         /* the perfect-channel single-helper table */
    int table1_episodes = -1;   /* on the first K episodes only (-1: all) */
    DetectorSetup det;
    std::string cache_dir;      /* detections on disk per episode ("" = none) */
    std::string scene_dir;      /* cp-world dataset exports per episode ("" = render in memory) */
    bool share = false;         /* frames against object lists (share.h) */
    Method share_base = Method::PaperExact;   /* whose choice the share modes use */
};

/* Table I columns (perfect channel): the paper's exact choice ordered by
 * distance, H1 the farthest. */
enum Table1Col { kT1Ego = 0, kT1H3, kT1H2, kT1H1, kT1EgoH3, kT1EgoH2, kT1EgoH1, kT1Cols };
const char *table1_name(int col);

struct EpisodeResult {
    EpisodeInfo info;
    int n_ped = 0;
    std::array<Acc, kMethods> acc;      /* random: the sum over its draws */
    std::array<bool, kMethods> ran{};   /* false: the method is not available */
    int64_t bound_tp = 0;
    std::array<Choice, kCycles> bound_sets;        /* the best three-set of each cycle */
    /* Region pedestrian-frames each helper alone adds to the ego per cycle
     * (its frames with an even third of the slots): who was worth having. */
    std::array<std::array<int, kVehicles>, kCycles> helper_found{};
    std::array<Acc, kT1Cols> table1;
    std::array<std::array<Choice, kCycles>, kMethods> choices;
    std::array<int, kMethods> max_sources{};   /* the most sources fused into one frame */
    /* channel and detection accounting */
    int64_t frags_sent = 0, frags_lost = 0;   /* over the deliveries of every method */
    int64_t frames_detected = 0;
    double detect_ms = 0;
    std::vector<std::string> notes;     /* unavailable methods, once each */
    ShareSums share{};                  /* with cfg.share */
};

/* Everything one worker thread owns. */
struct Worker {
    FrameDetector det;
    FrameChannel chan;
    DetectCache cache;
    std::unique_ptr<sel_workspace_t> ws;
    const LinkModel *link = nullptr;
    const cpw::SpriteSet *sprites = nullptr;
    int init(const RunConfig &cfg, const LinkModel &l, const cpw::SpriteSet &s, std::string &err);
};

int run_episode(const RunConfig &cfg, Worker &w, int index, EpisodeResult &out, std::string &err);

/* The detection cache file of an episode ("" without a cache dir) and the
 * tag that says what its detections depend on. */
std::string cache_file(const RunConfig &cfg, int index);
std::string cache_tag(const RunConfig &cfg, int index);

/* The detections of helper `vehicle` at frame f as the ego gets them with
 * `slots` per period (perfect: no channel loss); null when nothing arrived.
 * Exposed for the tests. */
const cpd::Detections *helper_detections(const RunConfig &cfg, Worker &w, const Scene &sc, int f, int vehicle,
                                         int slots, bool perfect, Delivery *delivery, std::string &err);
/* The ego's own detections at frame f. */
const cpd::Detections *ego_detections(Worker &w, const Scene &sc, int f, std::string &err);
/* Vehicle v's detections of its own, undamaged frame f (what a helper in
 * objects mode perceives; cached like the ego's). */
const cpd::Detections *own_detections(Worker &w, const Scene &sc, int f, int vehicle, std::string &err);

/* Band vs full-frame recall on clean camera frames, by box height. */
constexpr int kHeightBins = 6;
struct BandCheck {
    static constexpr double edges[kHeightBins + 1] = {0, 40, 60, 90, 130, 200, 1e9};
    int64_t n[kHeightBins] = {}, band_tp[kHeightBins] = {}, full_tp[kHeightBins] = {};
    int64_t band_det = 0, full_det = 0, frames = 0;
    double band_ms = 0, full_ms = 0;          /* over the frames detected in this run */
    int64_t band_timed = 0, full_timed = 0;   /* those frames (the rest came from the cache) */
};
int band_check_episode(const RunConfig &cfg, Worker &w, FrameDetector &full, int index, BandCheck &bc,
                       std::string &err);

} // namespace t2

#endif
