/* The OBU core: one vehicle's on-board unit, helper or ego, as a library.
 *
 * Driven from outside: the caller sets the time (obu_set_time) before it
 * lets LCM dispatch (lcm_handle) and before obu_tick, so tests run the same
 * code with fake time over memq://. The daemon (main.c) is a loop of
 * "wait for traffic until obu_next_wakeup, set time, handle, tick".
 *
 * Layout: obu_ctx_t (obu_ctx.h) is what both roles share; helper_t and
 * ego_t are the roles' own state, each seeing only the shared part; the
 * megabytes of frame buffers are an obu_frames_t the caller owns
 * (statically) and passes to obu_init, so obu_t itself is small and
 * zeroed whole, and only the buffers of the role played are ever touched.
 * After obu_init nothing is allocated (LCM's own receive path aside). */
#ifndef OBU_OBU_H
#define OBU_OBU_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "cp_detections_t.h"
#include "cp_frame_fragment_t.h"
#include "cp_ground_truth_t.h"
#include "cp_object_list_t.h"
#include "cp_ota_packet_t.h"
#include "ego.h"
#include "helper.h"
#include "obu_config.h"
#include "obu_ctx.h"
#include "obu_events.h"
#include "obu_limits.h"

/* The frame buffers of whichever role the OBU plays. */
typedef union {
    helper_frames_t helper;
    ego_frames_t ego;
} obu_frames_t;

typedef struct obu {
    obu_ctx_t ctx;
    lcm_subscription_t *subs[6];
    int n_subs;
    /* Decode scratch (kilobytes each: kept off the stack). */
    cp_ota_packet_t rx_ota;
    cp_frame_fragment_t rx_frag;
    cp_ground_truth_t rx_gt;
    cp_detections_t rx_dets;
    cp_fused_objects_t rx_fused;
    cp_object_list_t rx_list;
    /* The role played; the other stays zero. */
    helper_t helper;
    ego_t ego;
} obu_t;

/* Returns 0, or a negative cp_err_t (bad config, codec or LCM failure).
 * frames must outlive the OBU. */
int obu_init(obu_t *o, int32_t id, obu_role_t role, const obu_config_t *cfg, lcm_t *lc,
             obu_time_t now, obu_frames_t *frames);
void obu_fini(obu_t *o);
void obu_set_time(obu_t *o, obu_time_t now);
/* Runs the timers due at the set time (beacons, grant periods, ego cycle phases). */
void obu_tick(obu_t *o);
/* Monotonic time of the next timer. */
int64_t obu_next_wakeup(const obu_t *o);
/* Replaces the clock used for durations inside a step (tests: fake time). */
void obu_set_clock(obu_t *o, obu_clock_fn clock, void *clock_ctx);

/* Neighbour entry by id (NULL if unknown or silent longer than silent_ms). */
const nbr_entry_t *obu_neighbour(const obu_t *o, int32_t id);
/* Logs the counters of the OBU and of its role (at shutdown). */
void obu_log_counters(const obu_t *o, int signal, int64_t lcm_errors);

#endif
