/* Ground tracks of one camera (ground_track.h). */
#include "ground_track.h"

#include <algorithm>

namespace cpd {

namespace {

struct Pair {
    double d;
    std::size_t point, track;
};

} // namespace

void GroundTracks::update(const Eigen::Vector2d *pts, const bool *ok, std::size_t n, std::int64_t t_us,
                          const TrackParams &p, Eigen::Vector2d *vel, TrackOut *out)
{
    n = std::min(n, kMaxDetections);
    for (std::size_t i = 0; i < n; ++i) {
        vel[i] = Eigen::Vector2d::Zero();
        if (out)
            out[i] = TrackOut();
    }
    if (n_ > 0 && t_us <= last_us_)
        return;   /* out of order or repeated: nothing to learn */
    last_us_ = t_us;
    /* Drop the tracks unseen too long. */
    std::size_t w = 0;
    for (std::size_t k = 0; k < n_; ++k)
        if (static_cast<double>(t_us - t_[k].t_us) * 1e-6 <= p.max_gap_s)
            t_[w++] = t_[k];
    n_ = w;
    /* Gated pairs against the predictions, nearest first. */
    std::array<Pair, kMaxDetections * 4> pairs;
    std::size_t np = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!ok[i])
            continue;
        for (std::size_t k = 0; k < n_ && np < pairs.size(); ++k) {
            const double dt = static_cast<double>(t_us - t_[k].t_us) * 1e-6;
            const double d = (pts[i] - (t_[k].pos + t_[k].vel * dt)).norm();
            if (d < p.gate_m)
                pairs[np++] = Pair{d, i, k};
        }
    }
    std::sort(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(np),
              [](const Pair &a, const Pair &b) { return a.d < b.d; });
    std::array<bool, kMaxDetections> point_used{}, track_used{};
    for (std::size_t j = 0; j < np; ++j) {
        const Pair &pr = pairs[j];
        if (point_used[pr.point] || track_used[pr.track])
            continue;
        point_used[pr.point] = track_used[pr.track] = true;
        Track &tr = t_[pr.track];
        const double dt = static_cast<double>(t_us - tr.t_us) * 1e-6;
        Eigen::Vector2d v = (pts[pr.point] - tr.pos) / dt;
        if (tr.hits > 0)
            v = tr.vel * (1.0 - p.smooth) + v * p.smooth;
        const double sp = v.norm();
        if (sp > p.max_speed_mps)
            v *= p.max_speed_mps / sp;
        tr.vel = v;
        tr.pos = pts[pr.point];
        tr.t_us = t_us;
        ++tr.hits;
        if (tr.hits >= p.min_hits)
            vel[pr.point] = tr.vel;
        if (out)
            out[pr.point] = TrackOut{tr.id, t_us - tr.first_us, tr.hits >= p.min_hits};
    }
    /* New tracks for the points left over. */
    for (std::size_t i = 0; i < n; ++i) {
        if (!ok[i] || point_used[i] || n_ >= t_.size())
            continue;
        Track &tr = t_[n_++];
        tr = Track();
        tr.pos = pts[i];
        tr.t_us = tr.first_us = t_us;
        tr.id = next_id_;
        next_id_ = next_id_ >= kMaxTrackId ? 0 : next_id_ + 1;
        if (out)
            out[i] = TrackOut{tr.id, 0, false};
    }
}

} // namespace cpd
