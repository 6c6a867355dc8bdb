/* Tracks of one camera's pedestrians on the ground, for motion
 * compensation: each detected frame's foot points (fusion_ground.h) are
 * associated with the tracks predicted to the frame's capture time (gated,
 * nearest first, one point per track), and a matched track's velocity is
 * the smoothed displacement over the time between its frames, bounded by a
 * pedestrian's top speed. A point's velocity is that of its track once the
 * track has been seen min_hits times, else zero (a new track does not move
 * anything). Each track has an id, a running number wrapped into
 * [0, kMaxTrackId], kept while the track is tracked (an object list's
 * object_id, docs/object_lists.md), and the capture time it was first seen
 * at. One source's frames come in capture order, so time only moves
 * forward here. Fixed capacity, no allocation. */
#ifndef CP_DETECT_GROUND_TRACK_H
#define CP_DETECT_GROUND_TRACK_H

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "box.h"

namespace cpd {

struct TrackParams {
    double gate_m = 1.5;          /* association gate around the prediction (m) */
    double max_speed_mps = 3.0;   /* velocities are clipped to this (m/s) */
    double smooth = 0.4;          /* weight of a new velocity measurement, 0..1 */
    double max_gap_s = 0.6;       /* a track unseen this long is dropped (s) */
    int min_hits = 2;             /* matches before a track's velocity is used */
};

constexpr int kMaxTrackId = 32767;   /* ids fit the list's int16 object_id */

/* What update() tells of each point's track. */
struct TrackOut {
    int id = -1;               /* the track's id; -1: invalid point or ignored frame */
    std::int64_t age_us = 0;   /* capture time - the track's first capture (us) */
    bool has_velocity = false; /* the track has min_hits: vel is its estimate */
};

class GroundTracks {
public:
    /* Forgets the tracks; ids keep counting, so an id is not reused soon. */
    void reset() { n_ = 0; }
    /* One frame captured at t_us: pts[i] valid where ok[i]; vel[i] gets the
     * velocity to compensate point i with (zero for invalid points). A frame
     * older than the newest one seen is ignored (velocities zero). out, when
     * given, gets each point's track (a new track for an unmatched point). */
    void update(const Eigen::Vector2d *pts, const bool *ok, std::size_t n, std::int64_t t_us, const TrackParams &p,
                Eigen::Vector2d *vel, TrackOut *out = nullptr);
    std::size_t size() const { return n_; }

private:
    struct Track {
        Eigen::Vector2d pos = Eigen::Vector2d::Zero(), vel = Eigen::Vector2d::Zero();
        std::int64_t t_us = 0, first_us = 0;
        int hits = 0;
        int id = 0;
    };
    std::array<Track, kMaxDetections> t_{};
    std::size_t n_ = 0;
    std::int64_t last_us_ = 0;
    int next_id_ = 0;
};

} // namespace cpd

#endif
