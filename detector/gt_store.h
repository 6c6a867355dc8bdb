/* cp-detect's ground-truth store: the newest kGtRing ground-truth frames of
 * each of up to CP_MAX_VEHICLES vehicles (GT_<vehicle>), looked up by
 * (vehicle, frame) when a frame of that vehicle is evaluated. Vehicle v
 * owns one ring; a new vehicle takes a free ring; truth of vehicles beyond
 * the capacity is not kept. Sized once (init), nothing allocated after. */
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
    /* Keeps g (already validated: 0 <= n <= CP_MAX_PEDESTRIANS). False when
     * the store holds CP_MAX_VEHICLES other vehicles already. */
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
};

} // namespace cpd

#endif
