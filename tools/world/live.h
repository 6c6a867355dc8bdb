/* Live and replay runs on LCM. One tick per 1/rate_hz of
 * scenario time; a tick's wall period is that divided by the realtime factor
 * (<= 0: as fast as possible), on CLOCK_MONOTONIC absolute deadlines with
 * slips counted. Each tick publishes VEH_STATE_<id> for every vehicle and, on
 * camera ticks, CAM_<id> then GT_<id> for every camera. */
#ifndef CPW_LIVE_H
#define CPW_LIVE_H

#include "dataset.h"
#include "publish.h"
#include "simulation.h"

#include <lcm/lcm.h>

#include "cp_service.h"
#include "cp_time.h"

#include <csignal>
#include <cstdint>

namespace cpw {

struct RunOptions {
    double duration_s = 0;       /* scenario seconds; 0 = the scenario's / dataset's own */
    double realtime_factor = 1;  /* <= 0: unpaced */
    /* Live: > 0 renders at camera_hz only the ego's camera and the helpers
     * its cycle reports (EGO_CYCLE_*) name, phased apart, and the others
     * at this rate (camera_focus.h); 0 keeps the scenario's schedule. */
    double low_camera_hz = 0;
    cp_service_t *service = nullptr;  /* fed once per tick when set (cp_service.h) */
};

struct RunStats {
    long ticks = 0;
    long camera_ticks = 0;
    long focus_changes = 0;      /* live focus: granted-helper sets seen */
    int64_t slips = 0;
    int64_t max_late_ns = 0;
    double render_ms_max = 0;
    double render_ms_sum = 0;    /* over camera ticks: mean = sum / camera_ticks */
    PublishCounters pub;
    bool stopped = false;        /* ended by the stop flag */
};

/* Closes a run's statistics (slips, lateness, publish counters); returns
 * rc, or CP_ERR_IO when any publication failed. Shared by live and replay. */
int finish_run(RunStats *st, const cp_period_t &period, const Publisher &pub, int rc);

/* Runs the simulation until duration or *stop; returns 0 or a negative cp_err_t. */
int run_live(Simulation &sim, lcm_t *lc, const RunOptions &opt, const volatile sig_atomic_t *stop, RunStats *st);

/* Publishes a dataset folder in its own timing; returns 0 or a negative cp_err_t. */
int run_replay(const Dataset &ds, lcm_t *lc, const RunOptions &opt, const volatile sig_atomic_t *stop,
               RunStats *st);

} // namespace cpw

#endif
