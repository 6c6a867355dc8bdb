/* Live mode: the World stepped in (scaled) real time, publishing as it goes.
 * Rendering happens inside the tick, so a tick whose cameras take longer than
 * the period shows up as a slip, not as drift. */
#include "live.h"

#include "camera_focus.h"
#include "cp_channels.h"
#include "cp_ego_cycle_t.h"
#include "cp_err.h"
#include "cp_lcm.h"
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

namespace {

/* Live focus: the ego's cycle reports name the granted helpers. */
struct Focus {
    CameraFocus cams;
    bool on = false;
    bool changed = false;
    long bad = 0;
    cp_ego_cycle_t msg{};
};

void on_cycle(const lcm_recv_buf_t *rb, const char *, void *user)
{
    Focus &f = *static_cast<Focus *>(user);
    if (cp_ego_cycle_t_decode(rb->data, 0, static_cast<int>(rb->data_size), &f.msg) < 0 || f.msg.n_selected < 0 ||
        f.msg.n_selected > CP_EGO_CYCLE_T_MAX_HELPERS) {
        if (f.bad++ == 0)
            CP_WARN(EV_BAD_CYCLE, "undecodable EGO_CYCLE report (%u bytes) ignored", rb->data_size);
        return;
    }
    if (!f.msg.needed_help)
        return;   /* no decision this cycle: the grant standing is unchanged */
    f.changed |= f.cams.set_focus(f.msg.selected_ids, f.msg.n_selected);
}

/* Sets up the focus when asked for; returns false when the scenario's
 * rates do not allow it (camera period not a whole number of ticks). */
bool focus_init(Focus &f, const Simulation &sim, lcm_t *lc, const RunOptions &opt)
{
    const Scenario &sc = sim.world().scenario();
    if (opt.low_camera_hz <= 0 || !lc)
        return true;
    const double per = sc.rate_hz / sc.camera_hz;
    const long P = std::lround(per);
    if (P < 1 || std::fabs(per - (double)P) > 1e-6)
        return false;
    const long low = std::max(1L, std::lround(sc.camera_hz / opt.low_camera_hz));
    std::vector<int> ids;
    std::vector<bool> ego;
    for (size_t vi : sim.cameras()) {
        const VehicleSpec &v = *sim.world().vehicles()[vi].spec;
        ids.push_back(v.id);
        ego.push_back(v.role == Role::Ego);
    }
    f.cams.init(ids, ego, P, low);
    f.on = lcm_subscribe(lc, CP_CH_EGO_CYCLE ".*", on_cycle, &f) != nullptr;
    if (f.on)
        CP_INFO(EV_CAMERA_FOCUS, "camera focus: %s", f.cams.describe(sc.rate_hz).c_str());
    return f.on;
}

} // namespace

int run_live(Simulation &sim, lcm_t *lc, const RunOptions &opt, const volatile sig_atomic_t *stop, RunStats *st)
{
    const Scenario &sc = sim.world().scenario();
    Focus focus;
    if (!focus_init(focus, sim, lc, opt)) {
        CP_ERROR(EV_CAMERA_FOCUS, "camera focus needs rate_hz a whole multiple of camera_hz (%g / %g)", sc.rate_hz,
                 sc.camera_hz);
        return CP_ERR_ARG;
    }
    std::vector<char> mask;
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
        if (focus.on) {   /* the newest cycle reports, without waiting */
            while (cp_lcm_handle_once(lc, cp_mono_now()) > 0) {
            }
            if (focus.changed) {
                focus.changed = false;
                ++st->focus_changes;
                CP_INFO(EV_CAMERA_FOCUS, "camera focus: %s", focus.cams.describe(sc.rate_hz).c_str());
            }
        }
        const cp_wall_us_t capture = cp_wall_now();
        sim.states(states);
        for (const auto &s : states)
            (void)pub.state(s, cp_wall_now());
        const bool due = focus.on ? focus.cams.due_mask(sim.world().tick(), mask) > 0 : sim.camera_due();
        if (due) {
            cp_mono_ns_t t0 = cp_mono_now();
            if (focus.on)
                sim.render_cameras(frames, mask);
            else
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
