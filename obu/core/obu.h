/* The OBU core: one vehicle's on-board unit, helper or ego, as a library.
 *
 * Driven from outside: the caller sets the time (obu_set_time) before it
 * lets LCM dispatch (lcm_handle) and before obu_tick, so tests run the same
 * code with fake time over memq://. The daemon (main.c) is a loop of
 * "wait for traffic until obu_next_wakeup, set time, handle, tick".
 *
 * Everything is sized by compile-time capacities and lives in obu_t; after
 * obu_init nothing is allocated (LCM's own receive path aside). */
#ifndef OBU_OBU_H
#define OBU_OBU_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "cp_beacon_t.h"
#include "cp_detections_t.h"
#include "cp_frame_fragment_t.h"
#include "cp_ground_truth_t.h"
#include "cp_ota_packet_t.h"
#include "cp_rng.h"
#include "cp_vehicle_state_t.h"
#include "ego.h"
#include "helper.h"
#include "jpeg_codec.h"
#include "link_est.h"
#include "obu_config.h"
#include "obu_limits.h"

/* Event ids of the OBU's log lines (stable: tests and log readers match them). */
enum {
    OBU_EV_START = 100,
    OBU_EV_STOP,
    OBU_EV_MALFORMED = 110,     /* undecodable message on a subscribed channel */
    OBU_EV_UNKNOWN_KIND,        /* OTA packet with an unknown inner type */
    OBU_EV_BAD_SENDER,          /* inner sender id disagrees with the envelope */
    OBU_EV_TABLE_FULL,
    OBU_EV_REQUEST = 120,       /* ego sent a help request */
    OBU_EV_DECISION,            /* ego decided: helpers and slots */
    OBU_EV_MISS,                /* ego cycle missed its deadline */
    OBU_EV_NO_STATE,            /* no own vehicle state yet */
    OBU_EV_GRANTED = 130,       /* helper got a grant */
    OBU_EV_GRANT_END,
    OBU_EV_FRAME_DROP,          /* helper dropped a frame it could not send in time */
    OBU_EV_ENCODE_FAIL,
    OBU_EV_FRAME_DONE = 140,    /* ego closed a helper frame */
    OBU_EV_FRAGMENT_BAD,
    OBU_EV_SELECT_FAIL
};

typedef struct {
    int64_t mono_ns;    /* CLOCK_MONOTONIC, deadlines and periods */
    int64_t wall_us;    /* wall clock, message stamps only */
} obu_time_t;

/* What the OBU knows of another vehicle, from its beacons. */
typedef struct {
    int32_t id;          /* -1 = free */
    cp_beacon_t last;    /* newest beacon */
    int64_t last_rx_ns;
} obu_neighbour_t;

typedef struct {
    int64_t rx_total, rx_malformed, rx_unknown_kind, rx_bad_sender, rx_not_for_me;
    int64_t tx_packets, tx_bytes, tx_errors;
    int64_t beacons_rx;
} obu_counters_t;

/* Clock for durations inside one step (phase timings, the solver's
 * deadline): cp_mono_now in the daemon, a fake in tests. */
typedef int64_t (*obu_clock_fn)(void *ctx);

typedef struct obu {
    int32_t id;
    obu_clock_fn clock;
    void *clock_ctx;
    obu_role_t role;
    obu_config_t cfg;
    obu_resolved_t rs;
    lcm_t *lc;
    obu_time_t now;
    cp_rng_t rng;
    jpeg_codec_t codec;

    cp_vehicle_state_t self;
    int have_self;
    double gt_visibility_m;     /* from GT_<id>, < 0 until seen */

    int64_t ota_seq;
    int64_t beacon_seq;
    int64_t next_beacon_ns;
    int skip_beacons;           /* periodic beacons replaced by control messages */

    obu_neighbour_t nb[OBU_MAX_NEIGHBOURS];
    link_est_t links;
    obu_counters_t cnt;

    lcm_subscription_t *subs[6];
    int n_subs;
    cp_ota_packet_t ota_tx;                 /* envelope being sent */
    uint8_t inner_buf[CP_OTA_MAX_BYTES];    /* encoded inner message */
    uint8_t tx_buf[CP_OTA_MAX_BYTES + 256]; /* encoded envelope */
    /* Decode and encode scratch (kilobytes each: kept off the stack). */
    cp_ota_packet_t rx_ota;
    cp_frame_fragment_t rx_frag, tx_frag;
    cp_ground_truth_t rx_gt;
    cp_detections_t rx_dets;

    /* The roles' state comes last and each role initialises its own, so the
     * frame buffers of the role a process does not play are never touched
     * (they cost address space, not resident memory). */
    helper_t helper;
    ego_t ego;
} obu_t;

/* Returns 0, or a negative cp_err_t (bad config, codec or LCM failure). */
int obu_init(obu_t *o, int32_t id, obu_role_t role, const obu_config_t *cfg, lcm_t *lc,
             obu_time_t now);
void obu_fini(obu_t *o);
void obu_set_time(obu_t *o, obu_time_t now);
/* Runs the timers due at o->now (beacons, grant periods, ego cycle phases). */
void obu_tick(obu_t *o);
/* Monotonic time of the next timer. */
int64_t obu_next_wakeup(const obu_t *o);

/* The OBU's own visual range estimate (m). */
double obu_visual_range(const obu_t *o);
/* Neighbour entry by id (NULL if unknown or silent longer than silent_ms). */
const obu_neighbour_t *obu_neighbour(const obu_t *o, int32_t id);

/* Wraps an encoded inner message and publishes it on OTA_TX, with the
 * OBU's current SPS reservation request (obu_reservation). */
int obu_send_ota(obu_t *o, int32_t dst, const void *inner, int len, int air_bytes);
/* A control message (Ack, request, grant) goes out at once and takes the
 * place of the next periodic beacon, so the OBU's packet rate, and with it
 * its semi-persistent reservation, stays that of its beacons. */
int obu_send_control(obu_t *o, const void *inner, int len);
/* The reservation the OBU asks of the sidelink: one resource of S
 * sub-channels per beacon period for beacons and control, plus the granted
 * stream slots rounded up to whole resources while streaming. */
void obu_reservation(const obu_t *o, int *rsv_slots, int *rri_ms);
/* Sends a beacon; request_id -1 for a periodic one. */
int obu_send_beacon(obu_t *o, int64_t request_id);

#endif
