#include "gt_store.h"

namespace cpd {

void GtStore::init()
{
    e_.assign(static_cast<std::size_t>(kVehicles * kGtRing), Entry());
    vid_.assign(static_cast<std::size_t>(kVehicles), kNoVehicle);
    used_at_.assign(static_cast<std::size_t>(kVehicles), 0);
    puts_ = 0;
}

std::size_t GtStore::index(int ring, std::int64_t frame_id)
{
    return static_cast<std::size_t>(ring * kGtRing) + static_cast<std::size_t>(((frame_id % kGtRing) + kGtRing) % kGtRing);
}

bool GtStore::put(const cp_ground_truth_t &g)
{
    int ring = -1;
    for (int v = 0; v < kVehicles && ring < 0; ++v)
        if (vid_[static_cast<std::size_t>(v)] == g.vehicle_id)
            ring = v;
    for (int v = 0; v < kVehicles && ring < 0; ++v)
        if (vid_[static_cast<std::size_t>(v)] == kNoVehicle) {
            vid_[static_cast<std::size_t>(v)] = g.vehicle_id;
            ring = v;
        }
    bool evicted = false;
    if (ring < 0) {                      /* the ring written longest ago */
        ring = 0;
        for (int v = 1; v < kVehicles; ++v)
            if (used_at_[static_cast<std::size_t>(v)] < used_at_[static_cast<std::size_t>(ring)])
                ring = v;
        vid_[static_cast<std::size_t>(ring)] = g.vehicle_id;
        for (int k = 0; k < kGtRing; ++k)
            e_[static_cast<std::size_t>(ring * kGtRing + k)].used = false;
        evicted = true;
    }
    used_at_[static_cast<std::size_t>(ring)] = ++puts_;
    Entry &e = e_[index(ring, g.frame_id)];
    e.used = true;
    e.gt = g;
    return evicted;
}

const cp_ground_truth_t *GtStore::find(int vehicle_id, std::int64_t frame_id) const
{
    for (int v = 0; v < kVehicles; ++v) {
        if (vid_[static_cast<std::size_t>(v)] != vehicle_id)
            continue;
        const Entry &e = e_[index(v, frame_id)];
        return e.used && e.gt.frame_id == frame_id ? &e.gt : nullptr;
    }
    return nullptr;
}

} // namespace cpd
