/* Selection for every method through cp_select (methods.h). */
#include "methods.h"

#include <cmath>

#include "need_select.h"

namespace t2 {

const char *method_name(Method m)
{
    switch (m) {
    case Method::PaperGa: return "paper_ga";
    case Method::PaperExact: return "paper_exact";
    case Method::Need: return "need";
    case Method::Random: return "random";
    case Method::Nearest: return "nearest";
    case Method::Farthest: return "farthest";
    case Method::Slowest: return "slowest";
    case Method::Ego: return "ego";
    case Method::NeedFlat: return "need_flat";
    }
    return "?";
}

void paper_instance(const Decision &d, sel_instance_t &in)
{
    const TickFrames &tf = d.scene->frames[static_cast<std::size_t>(d.frame)];
    const cpw::StateRecord &ego = tf.states[kEgoId];
    sel_instance_defaults(&in);
    in.M = kM;
    in.visibility_m = d.scene->info.visibility_m;
    in.decay_per_m = 0.02;
    in.coverage = SEL_COVERAGE_UNION;
    in.channel_aware = 1;
    in.max_delay_ms = 100;
    in.ego_lane = ego.lane;
    in.ego_speed_mps = ego.speed_mps;
    in.rb.slots = kRbSlots;
    in.rb.slot_bits = kSlotBits;
    in.rb.slot_s = 0.001;
    in.rb.period_s = kPeriodS;
    in.n_vehicles = 0;
    const double ch = std::cos(ego.heading_rad), sh = std::sin(ego.heading_rad);
    for (int id = 1; id <= kHelpers; ++id) {
        const cpw::StateRecord &s = tf.states[static_cast<std::size_t>(id)];
        const double dx = s.x - ego.x, dy = s.y - ego.y;
        sel_vehicle_t *v = &in.vehicles[in.n_vehicles++];
        sel_vehicle_defaults(v, id, dx * ch + dy * sh);
        v->y = -dx * sh + dy * ch;
        v->lane = s.lane;
        v->speed_mps = s.speed_mps;
        v->beta = d.link->slot_per(d.scene->info.density_level, std::hypot(dx, dy));
        if (v->beta >= 1.0)
            v->beta = 0.999;
        v->mean_delay_ms = 20;
        v->tx_power_dbm = 20;
        /* The helper's demand: its frame within 200 ms (obu helper.c). */
        v->demand_bits = static_cast<double>(d.frame_bits[id]) * kPeriodS / 0.2;
        v->candidate = 1;
        v->has_visibility = 1;
        v->visibility_m = d.scene->info.visibility_m;
    }
}

namespace {

void take(const sel_result_t &r, Choice &out)
{
    out.n = r.n_selected;
    for (int k = 0; k < r.n_selected; ++k) {
        out.ids[k] = r.selected[k];
        out.slots[k] = r.slots[k];
    }
}

} // namespace

int allocate(const sel_instance_t &inst, const int32_t *ids, int n, sel_workspace_t *ws, Choice &out)
{
    sel_result_t r;
    const int rc = sel_evaluate(&inst, ids, n, nullptr, ws, &r);
    if (rc < 0)
        return rc;
    take(r, out);
    return 0;
}

int choose(Method m, const Decision &d, uint64_t seed, sel_workspace_t *ws, Choice &out, std::string &err)
{
    out = Choice();
    if (m == Method::Ego)
        return 0;
    sel_instance_t inst;
    paper_instance(d, inst);
    if (m == Method::Need || m == Method::NeedFlat) {
        int32_t ids[SEL_MAX_SELECT];
        int n = 0;
        const int rc = need_choose(d, inst, seed, m == Method::NeedFlat, ws, ids, &n, err);
        if (rc < 0)
            return rc;
        return allocate(inst, ids, n, ws, out);
    }
    sel_params_t p;
    sel_params_defaults(&p);
    p.seed = seed;
    switch (m) {
    case Method::PaperGa: p.algo = SEL_ALGO_GA; break;
    case Method::PaperExact: p.algo = SEL_ALGO_EXACT; break;
    case Method::Random: p.algo = SEL_ALGO_RANDOM; break;
    case Method::Nearest: p.algo = SEL_ALGO_NEAREST; break;
    case Method::Farthest: p.algo = SEL_ALGO_FARTHEST; break;
    case Method::Slowest: p.algo = SEL_ALGO_SLOWEST; break;
    default: err = "unknown method"; return CP_ERR_ARG;
    }
    sel_result_t r;
    const int rc = sel_solve(&inst, &p, ws, &r);
    if (rc < 0) {
        err = std::string(method_name(m)) + ": sel_solve: " + cp_strerror(rc);
        return rc;
    }
    take(r, out);
    return 0;
}

} // namespace t2
