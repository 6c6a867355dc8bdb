/* Frame sharing against object-list sharing (docs/object_lists.md) on the
 * same episodes, channel draws and detections, for one base method's
 * choice each cycle (paper_exact by default):
 *
 * - frames:      the base method's M helpers send frames with its slots
 *                (what Table II measures for that method);
 * - objects:     the same M helpers send object lists (object_share.h),
 *                slots from the exact allocator for the lists' demand;
 * - objects_all: every volunteer sends lists, slots from the exact
 *                allocator for all of them (who fits is "served");
 * - mix:         the base method's M helpers send frames and every other
 *                volunteer lists, one exact allocation over both demands.
 *
 * A helper's demand in objects mode is one list per frame interval, sized
 * from its perception at the decision's frame (list_demand_bits). Every
 * mode is fused with the ego's own detections and scored by eval_tick
 * (oracle rule and ground-plane fusion, the fixed denominator). */
#ifndef T2_SHARE_H
#define T2_SHARE_H

#include <array>
#include <cstdint>
#include <string>

#include "evaluate.h"
#include "methods.h"
#include "scene.h"

namespace t2 {

enum class Share { Frames = 0, Objects, ObjectsAll, Mix };
constexpr int kShares = 4;
const char *share_name(Share s);

/* The split by distance: a served helper's frames (or lists) by its
 * distance to the ego, bands up to these bounds (m). */
constexpr int kDistBands = 4;
constexpr double kDistBandMaxM[kDistBands] = {25.0, 50.0, 100.0, 1e9};
int dist_band(double distance_m);

/* One mode's sums over cycles (and episodes). */
struct ShareAcc {
    Acc acc;
    int64_t served = 0;        /* helper-cycles granted and able to send (a helper served for 1 s) */
    int64_t bytes = 0;         /* air bytes the served helpers put on the air */
    int64_t blocks = 0;        /* sub-channel slots those bytes occupy */
    int64_t lists_sent = 0, lists_lost = 0, lists_unfit = 0;
    int64_t frags_sent = 0, frags_lost = 0;
    /* By the helper's distance band: the ego fused with that one helper
     * (the oracle rule and ground fusion, the fixed denominator, per
     * helper-frame), and what it put on the air and lost there (fragments
     * in frames mode, lists in objects mode). */
    std::array<Acc, kDistBands> pair_by_dist;
    std::array<int64_t, kDistBands> sent_by_dist{}, lost_by_dist{};
    void add(const ShareAcc &o);
};
using ShareSums = std::array<ShareAcc, kShares>;

struct RunConfig;
struct Worker;

/* Runs every share mode over the two frames of cycle c, the base method
 * having chosen `base` at dec. Returns 0 or a negative cp_err_t (err set). */
int share_cycle(const RunConfig &cfg, Worker &w, const Scene &sc, int c, const Decision &dec, const Choice &base,
                ShareSums &out, std::string &err);

} // namespace t2

#endif
