#include "gt_store.h"

namespace cpd {

void GtStore::init()
{
    e_.assign(static_cast<std::size_t>(kVehicles * kGtRing), Entry());
    vid_.assign(static_cast<std::size_t>(kVehicles), kNoVehicle);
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
    if (ring < 0)
        return false;
    Entry &e = e_[index(ring, g.frame_id)];
    e.used = true;
    e.gt = g;
    return true;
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
