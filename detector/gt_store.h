/* cp-detect's ground-truth store: the newest kGtRing ground-truth frames of
 * each of up to CP_MAX_VEHICLES vehicles (GT_<vehicle>), looked up by
 * (vehicle, frame) when a frame of that vehicle is evaluated. Vehicle v
 * owns one ring; a new vehicle takes a free ring, else the ring of the
 * vehicle whose truth came longest ago (counted): vehicles come and go, the
 * store never fills for good. Sized once (init), nothing allocated after. */
#ifndef CP_DETECT_GT_STORE_H
#define CP_DETECT_GT_STORE_H

#include <cstdint>
#include <vector>

#include "cp_ground_truth_t.h"
#include "cp_limits.h"

namespace cpd {

constexpr int kGtRing = 16;  /* ground-truth frames kept per vehicle */

class GtStore {
public:
    void init();
    /* Keeps g (already validated: 0 <= n <= CP_MAX_PEDESTRIANS). Returns
     * true when it took the ring of another vehicle to do so. */
    bool put(const cp_ground_truth_t &g);
    /* The truth of (vehicle_id, frame_id), or null. */
    const cp_ground_truth_t *find(int vehicle_id, std::int64_t frame_id) const;

private:
    struct Entry {
        bool used = false;
        cp_ground_truth_t gt{};
    };
    static constexpr int kVehicles = CP_MAX_VEHICLES;
    static constexpr int kNoVehicle = -2147483647 - 1;
    static std::size_t index(int ring, std::int64_t frame_id);
    std::vector<Entry> e_;     /* kVehicles rings of kGtRing */
    std::vector<int> vid_;     /* vehicle id owning each ring */
    std::vector<std::uint64_t> used_at_;   /* put count when each ring was last written */
    std::uint64_t puts_ = 0;
};

} // namespace cpd

#endif
