/* The selection methods of Table II, each choosing M = 3 of the ten
 * volunteers at the start of every cycle through cp_select (obu/select):
 *
 * - paper_ga, paper_exact: the paper's objective (coverage, blur, then the
 *   slot split) with the inputs the live ego gives it (obu/core/ego.c):
 *   positions and speeds from the beacons, beta = the analytical model's
 *   one-slot (beacon) error rate at the distance and the episode's load,
 *   visual range T = the fog visibility, delay 20 ms, demand = the helper's
 *   nominal frame bits per period for a frame within 200 ms;
 * - need: the need-aware grid objective (need_select.h);
 * - random: M candidates uniformly at random (a fresh draw per decision);
 * - nearest, farthest, slowest: the paper's baselines;
 * - ego: no helper;
 * - need_flat: a diagnosis, not a method under test: the need objective with
 *   flat urgency (every cell of the region weighs the same, as the region of
 *   interest's recall does), to show what the default urgency costs here.
 * Every method's slots come from cp_select's exact allocator on the paper's
 * instance, so methods differ only in whom they pick. */
#ifndef T2_METHODS_H
#define T2_METHODS_H

#include <cstdint>
#include <string>
#include <vector>

#include "c_deps.h"
#include "channel.h"
#include "evaluate.h"
#include "scene.h"

namespace t2 {

enum class Method { PaperGa = 0, PaperExact, Need, Random, Nearest, Farthest, Slowest, Ego, NeedFlat };
constexpr int kMethods = 9;
constexpr int kM = 3;

const char *method_name(Method m);

struct Choice {
    int n = 0;
    int32_t ids[SEL_MAX_SELECT] = {};
    int32_t slots[SEL_MAX_SELECT] = {};
};

/* What a selector may know at a decision: the scene's states at frame f
 * (not the pedestrians), the link model, the helpers' frame sizes, and
 * what this method's own fused detections showed in earlier cycles. */
struct Decision {
    const Scene *scene = nullptr;
    int frame = 0;                               /* frame index of the decision */
    const LinkModel *link = nullptr;
    int64_t frame_bits[kVehicles] = {};          /* by vehicle id */
    const std::vector<FusedPoint> *history = nullptr;
    /* Per helper: the share of stripes that arrived over the frames this
     * method received from it so far, and how many frames that is. */
    double delivered[kVehicles] = {};
    int frames_seen[kVehicles] = {};
};

/* The paper's instance at a decision (rules above). */
void paper_instance(const Decision &d, sel_instance_t &inst);

/* Chooses for method m (seed drives the GA and random). Returns 0, or a
 * negative cp_err_t with err set (need: not available in this build). */
int choose(Method m, const Decision &d, uint64_t seed, sel_workspace_t *ws, Choice &out, std::string &err);

/* Slots the exact allocator gives a given set on the paper's instance. */
int allocate(const sel_instance_t &inst, const int32_t *ids, int n, sel_workspace_t *ws, Choice &out);

} // namespace t2

#endif
