/* Live camera rates: the cameras that matter at the scenario's camera rate,
 * the rest at a low rate. What matters is the ego's camera and the helpers
 * the ego granted (EGO_CYCLE_<ego>.selected_ids): their frames are detected
 * and, for helpers, sent over the air. The granted helpers' cameras are
 * phased apart within the camera period (helper k of n at floor(k * P / n)
 * of P ticks), as triggered cameras would be, so their frames go on the air
 * in separate bursts. Pure: ticks in, due cameras out. */
#ifndef CPW_CAMERA_FOCUS_H
#define CPW_CAMERA_FOCUS_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cpw {

class CameraFocus {
public:
    /* ids and ego flags of the cameras (Simulation::cameras() order);
     * period_ticks P = rate_hz / camera_hz (>= 1); low_every: a camera out
     * of focus renders every low_every periods (1 = all at the full rate). */
    void init(const std::vector<int> &ids, const std::vector<bool> &ego, long period_ticks, long low_every);
    /* The granted helpers, in any order; ids without a camera are ignored.
     * Returns true when the set changed. */
    bool set_focus(const int32_t *ids, int n);
    /* Camera ci (index) renders at this tick. */
    bool due(std::size_t ci, long tick) const;
    /* Fills mask (one entry per camera) for this tick; returns how many are due. */
    int due_mask(long tick, std::vector<char> &mask) const;
    bool full_rate(std::size_t ci) const { return full_[ci] != 0; }
    long phase(std::size_t ci) const { return phase_[ci]; }
    /* "ego 0, helpers 1 3 4 at 10 Hz (phases 0 1 2 of 3 ticks), 7 others at 1 Hz" */
    std::string describe(double rate_hz) const;

private:
    void place();
    std::vector<int> ids_;
    std::vector<char> ego_, focus_, full_;
    std::vector<long> phase_;
    long period_ = 1, low_every_ = 1;
};

} // namespace cpw

#endif
