/* Live mode: the World stepped in (scaled) real time, publishing as it goes.
 * Rendering happens inside the tick, so a tick whose cameras take longer than
 * the period shows up as a slip, not as drift. */
#include "live.h"

#include "cp_err.h"
#include "cp_log.h"
#include "cp_time.h"
#include "world_events.h"

#include <algorithm>
#include <cmath>

namespace cpw {

int finish_run(RunStats *st, const cp_period_t &period, const Publisher &pub, int rc)
{
    st->slips = period.slips;
    st->max_late_ns = period.max_late_ns;
    st->pub = pub.counters();
    return st->pub.errors ? CP_ERR_IO : rc;
}

int run_live(Simulation &sim, lcm_t *lc, const RunOptions &opt, const volatile sig_atomic_t *stop, RunStats *st)
{
    const Scenario &sc = sim.world().scenario();
    const double dur = opt.duration_s > 0 ? opt.duration_s : sc.duration_s;
    const long ticks = (long)std::llround(dur * sc.rate_hz);
    const bool paced = opt.realtime_factor > 0;
    cp_period_t period;
    cp_period_init(&period, cp_mono_now(), paced ? (cp_mono_ns_t)(1e9 / (sc.rate_hz * opt.realtime_factor)) : 1);
    Publisher pub(lc);
    std::vector<StateRecord> states;
    std::vector<FrameRecord> frames;
    int rc = 0;
    for (long k = 0; k < ticks; ++k) {
        if (stop && *stop) {
            st->stopped = true;
            break;
        }
        const cp_wall_us_t capture = cp_wall_now();
        sim.states(states);
        for (const auto &s : states)
            (void)pub.state(s, cp_wall_now());
        if (sim.camera_due()) {
            cp_mono_ns_t t0 = cp_mono_now();
            sim.render_cameras(frames);
            const double ms = (double)(cp_mono_now() - t0) / 1e6;
            st->render_ms_max = std::max(st->render_ms_max, ms);
            st->render_ms_sum += ms;
            for (const auto &f : frames) {
                int64_t now = cp_wall_now();
                if (pub.frame(f, f.jpeg.data(), f.jpeg.size(), now, capture) < 0)
                    CP_WARN(EV_PUBLISH_FAIL, "CAM_%d frame %lld not published", f.vehicle_id, (long long)f.frame_id);
                (void)pub.truth(f, now);
            }
            ++st->camera_ticks;
        }
        sim.step();
        ++st->ticks;
        if (opt.service)   /* the tick came round: healthy */
            cp_service_kick(opt.service, cp_mono_now(), 1);
        if (paced && k + 1 < ticks && cp_period_wait(&period, stop) != 0) {
            st->stopped = true;
            break;
        }
    }
    return finish_run(st, period, pub, rc);
}

} // namespace cpw
