/* The need objective's inputs (need_select.h), filled the way the header
 * of obu/select/select_need.h asks the offline experiment to:
 * - grid: the region of interest in the ego's frame (0..kRoiAheadM ahead of
 *   the ego camera, the road and its shoulders), 2 m cells;
 * - prior: the generator's densities (episode.h): half of the expected
 *   pedestrians anywhere on the corridor, a quarter on each shoulder's
 *   walking strip; the generator has no marked crossings, so none;
 * - sightings: this method's ground-plane fused objects of the previous
 *   cycles, at their capture positions, aged by capture time, weighted by
 *   fused confidence (newest first, at most SEL_MAX_SIGHTINGS);
 * - vehicles: pose and speed from the states, camera 45 degrees, footprint
 *   4.5 x 1.8 m, the fog visibility, beta as in the paper's instance, and
 *   frame_delivery = the delivered share of the frames received from it. */
#include "need_select.h"

#include <algorithm>
#include <cmath>

#include "methods.h"

#if T2_HAVE_NEED

namespace t2 {

bool need_available()
{
    return true;
}

namespace {

/* Expected pedestrians of the generator per m^2 (episode.cpp): 9 people on
 * average, half anywhere over 145 m x 14.5 m, a quarter on the two 1.5 m
 * strips 5.5-7 m from the centre, a quarter crossing anywhere. */
constexpr double kMeanPeds = 9.0;
constexpr double kSpanM = 145.0;
constexpr double kBaseDensity = (0.5 + 0.25) * kMeanPeds / (kSpanM * 2 * kHalfCorridorM);
constexpr double kStripDensity = 0.25 * kMeanPeds / (kSpanM * 2 * 1.5);

} // namespace

int need_choose(const Decision &d, const sel_instance_t &paper, uint64_t seed, bool flat_urgency, sel_workspace_t *ws,
                int32_t *ids, int *n, std::string &err)
{
    *n = 0;
    sel_instance_t in = paper;
    const TickFrames &tf = d.scene->frames[static_cast<std::size_t>(d.frame)];
    const cpw::StateRecord &ego = tf.states[kEgoId];
    in.objective = SEL_OBJECTIVE_NEED;
    sel_need_t &g = in.need;
    const double cam_x = 1.2;   /* camera ahead of the vehicle centre */
    g.x_min_m = cam_x;
    g.x_max_m = cam_x + kRoiAheadM;
    g.y_min_m = -kHalfCorridorM - ego.y;
    g.y_max_m = kHalfCorridorM - ego.y;
    g.cell_x_m = 2.0;
    g.cell_y_m = 2.0;
    if (flat_urgency) {
        g.urgency = SEL_URGENCY_DISTANCE;
        in.decay_per_m = 0.0;
    }
    g.ego_hfov_deg = 45;
    g.ego_length_m = 4.5;
    g.ego_width_m = 1.8;
    g.mount_x_m = cam_x;
    g.base_density_per_m2 = kBaseDensity;
    g.n_sidewalks = 2;
    g.sidewalks[0] = sel_band_t{5.5 - ego.y, 7.0 - ego.y, kStripDensity};
    g.sidewalks[1] = sel_band_t{-7.0 - ego.y, -5.5 - ego.y, kStripDensity};
    g.n_crossings = 0;
    g.n_sightings = 0;
    if (d.history) {
        for (auto it = d.history->rbegin(); it != d.history->rend() && g.n_sightings < SEL_MAX_SIGHTINGS; ++it) {
            sel_sighting_t &s = g.sightings[g.n_sightings++];
            s.x_m = it->x - ego.x;
            s.y_m = it->y - ego.y;
            s.age_s = std::max(0.0, (tf.tick - it->tick) / 10.0);
            s.weight = it->confidence;
        }
    }
    for (int k = 0; k < in.n_vehicles; ++k) {
        sel_vehicle_t &v = in.vehicles[k];
        v.heading_deg = 0;
        v.hfov_deg = 45;
        v.length_m = 4.5;
        v.width_m = 1.8;
        v.frame_count = d.frames_seen[v.id];
        v.frame_delivery = d.delivered[v.id];
        v.visibility_m = d.scene->info.visibility_m;
    }
    in.visibility_m = d.scene->info.visibility_m;
    sel_params_t p;
    sel_params_defaults(&p);
    p.algo = SEL_ALGO_GA;
    p.seed = seed;
    sel_result_t r;
    const int rc = sel_solve(&in, &p, ws, &r);
    if (rc < 0) {
        char why[160] = "";
        (void)sel_validate(&in, why, sizeof why);
        err = std::string("need: sel_solve: ") + cp_strerror(rc) + (why[0] ? std::string(" (") + why + ")" : "");
        return rc;
    }
    *n = r.n_selected;
    std::copy(r.selected, r.selected + r.n_selected, ids);
    return 0;
}

} // namespace t2

#else

namespace t2 {

bool need_available()
{
    return false;
}

int need_choose(const Decision &, const sel_instance_t &, uint64_t, bool, sel_workspace_t *, int32_t *, int *n,
                std::string &err)
{
    *n = 0;
    err = "need: the grid objective is not in this build of obu/select";
    return CP_ERR_STATE;
}

} // namespace t2

#endif
