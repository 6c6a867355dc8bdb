/* What the two roles of an OBU share: identity, configuration, the time
 * set from outside, the vehicle's own state, the neighbour table, the JPEG
 * codec, the transmit path and the counters. The roles (helper.h, ego.h)
 * each hold a pointer to it and see nothing of each other. */
#ifndef OBU_CTX_H
#define OBU_CTX_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "cp_ota_packet_t.h"
#include "cp_rng.h"
#include "cp_vehicle_state_t.h"
#include "jpeg_codec.h"
#include "neighbours.h"
#include "obu_config.h"
#include "obu_limits.h"
#include "obu_sec.h"
#include "plausibility.h"
#include "cp_seq.h"

typedef struct {
    int64_t mono_ns;    /* CLOCK_MONOTONIC, deadlines and periods */
    int64_t wall_us;    /* wall clock, message stamps only */
} obu_time_t;

typedef struct {
    int64_t rx_total, rx_malformed, rx_unknown_kind, rx_bad_sender, rx_not_for_me;
    int64_t tx_packets, tx_bytes, tx_errors;
    int64_t beacons_rx;
    int64_t implausible[PLAUS_N_REASONS];   /* beacons that failed a check, by reason */
    int64_t own_state_bad;                  /* own vehicle states refused */
    cp_seq_track_t bus_rx;                  /* OTA_RX rx_seq: gaps are what the bus lost */
    cp_seq_track_t cam_rx, state_rx;        /* CAM_<id> and VEH_STATE_<id> seq: the same for the
                                               simulator's (or the vehicle's) local channels */
} obu_counters_t;

/* Clock for durations inside one step (phase timings, the solver's
 * deadline): cp_mono_now in the daemon, a fake in tests. */
typedef int64_t (*obu_clock_fn)(void *ctx);

/* The transmit path's state (obu_tx.h). */
typedef struct {
    int64_t ota_seq;
    int64_t beacon_seq;
    int64_t next_beacon_ns;
    int skip_beacons;           /* periodic beacons replaced by control messages */
    int64_t beacons_aligned;    /* beacons moved to go with a frame */
    int stream_slots;           /* granted stream slots per period, 0 when not streaming */
    cp_ota_packet_t ota;                    /* envelope being sent */
    uint8_t inner[CP_OTA_MAX_BYTES];        /* encoded inner message (any role's scratch) */
    uint8_t buf[CP_OTA_MAX_BYTES + 256];    /* encoded envelope */
} obu_tx_t;

typedef struct obu_ctx {
    int32_t id;
    obu_role_t role;
    obu_config_t cfg;
    obu_resolved_t rs;
    lcm_t *lc;
    obu_time_t now;
    obu_clock_fn clock;
    void *clock_ctx;
    cp_rng_t rng;
    jpeg_codec_t codec;

    cp_vehicle_state_t self;
    int have_self;
    double gt_visibility_m;     /* from GT_<id>, < 0 until seen */

    nbr_table_t nb;
    obu_tx_t tx;
    obu_counters_t cnt;
    obu_sec_t sec;              /* signatures and manifests (obu_sec.h) */
} obu_ctx_t;

/* The OBU's own visual range estimate (m). */
static inline double obu_visual_range(const obu_ctx_t *c)
{
    if (c->cfg.visibility_from_gt && c->gt_visibility_m > 0.0)
        return c->gt_visibility_m;
    return c->cfg.visual_range_m;
}

static inline int64_t obu_clock_now(const obu_ctx_t *c) { return c->clock(c->clock_ctx); }

/* Silence after which a neighbour counts as gone (ns). */
static inline int64_t obu_silent_ns(const obu_ctx_t *c) { return c->cfg.silent_ms * 1000000LL; }

#endif
