/* Frames against object lists on the same episodes (share.h). */
#include "share.h"

#include <cmath>

#include "cp_err.h"
#include "object_share.h"
#include "runner.h"

namespace t2 {

const char *share_name(Share s)
{
    switch (s) {
    case Share::Frames: return "frames";
    case Share::Objects: return "objects";
    case Share::ObjectsAll: return "objects_all";
    case Share::Mix: return "mix";
    }
    return "?";
}

void ShareAcc::add(const ShareAcc &o)
{
    acc.add(o.acc);
    served += o.served;
    bytes += o.bytes;
    blocks += o.blocks;
    lists_sent += o.lists_sent;
    lists_lost += o.lists_lost;
    lists_unfit += o.lists_unfit;
    frags_sent += o.frags_sent;
    frags_lost += o.frags_lost;
    for (int b = 0; b < kDistBands; ++b) {
        pair_by_dist[static_cast<std::size_t>(b)].add(o.pair_by_dist[static_cast<std::size_t>(b)]);
        sent_by_dist[static_cast<std::size_t>(b)] += o.sent_by_dist[static_cast<std::size_t>(b)];
        lost_by_dist[static_cast<std::size_t>(b)] += o.lost_by_dist[static_cast<std::size_t>(b)];
    }
}

int dist_band(double distance_m)
{
    for (int b = 0; b < kDistBands - 1; ++b)
        if (distance_m <= kDistBandMaxM[b])
            return b;
    return kDistBands - 1;
}

namespace {

double distance_to_ego(const Scene &sc, int f, int v)
{
    const auto &st = sc.frames[static_cast<std::size_t>(f)].states;
    return std::hypot(st[static_cast<std::size_t>(v)].x - st[kEgoId].x,
                      st[static_cast<std::size_t>(v)].y - st[kEgoId].y);
}

bool in_choice(const Choice &c, int id)
{
    for (int k = 0; k < c.n; ++k)
        if (c.ids[k] == id)
            return true;
    return false;
}

/* What each helper sends in one mode: a frame (true) or a list. */
struct Plan {
    Choice grant;                       /* ids and slots per period */
    bool frame[kVehicles] = {};
};

/* Storage of the sources of one fused frame. */
struct Fused {
    Source src[kVehicles];
    cpd::Detections list_dets[kVehicles];
    cpd::Camera list_cam[kVehicles];
    cp_object_list_t sent, got;
    int n = 0;
};

int run_plan(const RunConfig &cfg, Worker &w, const Scene &sc, int f0, const Plan &plan, ShareAcc &acc,
             Fused &fz, std::string &err)
{
    bool served[kVehicles] = {};
    for (int f = f0; f < f0 + kFramesPerCycle; ++f) {
        const int tick = sc.frames[static_cast<std::size_t>(f)].tick;
        fz.n = 0;
        fz.src[fz.n++] = Source{kEgoId, ego_detections(w, sc, f, err), nullptr};
        if (!fz.src[0].dets)
            return CP_ERR_STATE;
        for (int k = 0; k < plan.grant.n; ++k) {
            const int v = plan.grant.ids[k], slots = plan.grant.slots[k];
            if (slots <= 0)
                continue;   /* granted nothing: not served */
            Source &s = fz.src[fz.n];
            s = Source{v, nullptr, nullptr};
            const std::size_t band = static_cast<std::size_t>(dist_band(distance_to_ego(sc, f, v)));
            if (plan.frame[v]) {
                Delivery d;
                s.dets = helper_detections(cfg, w, sc, f, v, slots, false, &d, err);
                if (!s.dets && !err.empty())
                    return CP_ERR_STATE;
                if (d.n_sent > 0)
                    served[v] = true;
                acc.bytes += d.air_bytes;
                acc.blocks += d.blocks;
                acc.frags_sent += d.n_sent;
                acc.frags_lost += d.n_lost - (d.n_frag - d.n_sent);
                acc.sent_by_dist[band] += d.n_sent;
                acc.lost_by_dist[band] += d.n_lost - (d.n_frag - d.n_sent);
            } else {
                const cpd::Detections *own = own_detections(w, sc, f, v, err);
                if (!own)
                    return CP_ERR_STATE;
                build_list(sc, f, v, *own, fz.sent);
                const ListDelivery ld = deliver_list(*w.link, cfg.seed, sc.info, v, tick, distance_to_ego(sc, f, v),
                                                     slots, fz.sent, fz.got);
                if (!ld.fits) {
                    ++acc.lists_unfit;
                } else {
                    served[v] = true;
                    ++acc.lists_sent;
                    acc.bytes += ld.air_bytes;
                    acc.blocks += ld.blocks;
                    acc.lists_lost += ld.lost;
                    ++acc.sent_by_dist[band];
                    acc.lost_by_dist[band] += ld.lost;
                }
                s = list_source(v, ld, fz.got, fz.list_dets[v], fz.list_cam[v]);
            }
            const Source pair[2] = {fz.src[0], s};
            const int prc = eval_tick(sc, f, pair, 2, acc.pair_by_dist[band], nullptr);
            if (prc < 0) {
                err = "share evaluation (by distance) failed";
                return prc;
            }
            ++fz.n;
        }
        const int rc = eval_tick(sc, f, fz.src, fz.n, acc.acc, nullptr);
        if (rc < 0) {
            err = "share evaluation failed";
            return rc;
        }
    }
    for (int v = 1; v <= kHelpers; ++v)
        acc.served += served[v];
    return 0;
}

} // namespace

int share_cycle(const RunConfig &cfg, Worker &w, const Scene &sc, int c, const Decision &dec, const Choice &base,
                ShareSums &out, std::string &err)
{
    const int f0 = c * kFramesPerCycle;
    sel_instance_t inst;
    paper_instance(dec, inst);
    inst.M = kHelpers;
    /* Each helper's objects-mode demand from its perception at the decision. */
    cp_object_list_t l;
    for (int k = 0; k < inst.n_vehicles; ++k) {
        sel_vehicle_t &v = inst.vehicles[k];
        if (in_choice(base, v.id))
            continue;
        const cpd::Detections *own = own_detections(w, sc, f0, v.id, err);
        if (!own)
            return CP_ERR_STATE;
        build_list(sc, f0, v.id, *own, l);
        v.demand_bits = list_demand_bits(l.n);
    }
    sel_instance_t lists = inst;   /* every helper sends lists */
    for (int k = 0; k < lists.n_vehicles; ++k)
        if (in_choice(base, lists.vehicles[k].id)) {
            const cpd::Detections *own = own_detections(w, sc, f0, lists.vehicles[k].id, err);
            if (!own)
                return CP_ERR_STATE;
            build_list(sc, f0, lists.vehicles[k].id, *own, l);
            lists.vehicles[k].demand_bits = list_demand_bits(l.n);
        }
    int32_t all[kHelpers];
    for (int k = 0; k < kHelpers; ++k)
        all[k] = k + 1;
    std::array<Plan, kShares> plan;
    plan[static_cast<std::size_t>(Share::Frames)].grant = base;
    for (int k = 0; k < base.n; ++k)
        plan[static_cast<std::size_t>(Share::Frames)].frame[base.ids[k]] = true;
    int rc = 0;
    if ((rc = allocate(lists, base.ids, base.n, w.ws.get(), plan[static_cast<std::size_t>(Share::Objects)].grant)) < 0 ||
        (rc = allocate(lists, all, kHelpers, w.ws.get(), plan[static_cast<std::size_t>(Share::ObjectsAll)].grant)) < 0 ||
        (rc = allocate(inst, all, kHelpers, w.ws.get(), plan[static_cast<std::size_t>(Share::Mix)].grant)) < 0) {
        err = "share: allocation failed";
        return rc;
    }
    for (int k = 0; k < base.n; ++k)
        plan[static_cast<std::size_t>(Share::Mix)].frame[base.ids[k]] = true;
    auto fz = std::make_unique<Fused>();
    for (int s = 0; s < kShares; ++s)
        if ((rc = run_plan(cfg, w, sc, f0, plan[static_cast<std::size_t>(s)], out[static_cast<std::size_t>(s)], *fz,
                           err)) < 0)
            return rc;
    return 0;
}

} // namespace t2
