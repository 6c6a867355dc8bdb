/* Helper role: answers help requests, and while granted streams its camera
 * frames as stripe fragments within the granted slots per period, or, with
 * share = objects, sends its own perception as object lists under the
 * generation rules (helper_objects.c, docs/object_lists.md). While it
 * streams, its camera frames set the rhythm: a grant period starts at each
 * capture, the beacon and any Ack go with the frame, so all it sends falls
 * in one burst after the capture and the sidelink's reservations (placed
 * when new data arrives, within the delay budget) stay there. */
#ifndef OBU_HELPER_H
#define OBU_HELPER_H

#include <stdint.h>

#include "cp_camera_model_t.h"
#include "cp_frame_fragment_t.h"
#include "cp_grant_t.h"
#include "cp_help_request_t.h"
#include "binding.h"
#include "cp_object_list.h"
#include "cp_object_list_t.h"
#include "cp_seq.h"
#include "cpm_rules.h"
#include "obu_ctx.h"
#include "stripes.h"

/* The helper's frame buffers (megabytes): owned by the caller of obu_init,
 * never zeroed, filled frame by frame. */
typedef struct {
    stripe_set_t stripes;       /* the frame in flight, cut and coded */
    uint8_t rgb[OBU_MAX_FRAME_W * OBU_MAX_FRAME_H * 3];
} helper_frames_t;

typedef struct {
    obu_ctx_t *o;               /* the OBU's shared state */
    helper_frames_t *fr;
    int granted;                /* a grant naming us is valid */
    int32_t ego_id;
    int64_t grant_seq;
    int32_t slots;              /* granted slots per period */
    int32_t slot_bits;
    int64_t period_ns;
    int64_t valid_until_ns;     /* monotonic, converted from the wall-clock window */
    int64_t next_period_ns;
    int64_t budget_bits;        /* what this grant period can still carry */
    bind_t bind;                /* requests Acked and grants obeyed, per ego (binding.h) */
    int ack_pending;            /* an Ack waits for the next frame (streaming) */
    int64_t ack_request_id;
    int32_t ack_ego_id;
    int64_t ack_due_ns;         /* sent by then whether a frame came or not */
    /* stream */
    int quality;                /* current JPEG quality (rate control) */
    int frag_header_bytes;      /* air bytes of a fragment besides its payload */
    int have_frame;             /* stripes holds a frame not yet fully sent */
    int manifest_due;           /* security on: its manifest goes before the next fragment */
    int next_stripe;
    int64_t frame_id, capture_utime;
    int64_t frame_start_ns;     /* when the frame in flight was taken */
    cp_camera_model_t camera;   /* of the frame being sent, scaled to its size */
    int64_t last_frame_bits;    /* air cost of the newest encoded frame */
    int64_t nominal_frame_bits; /* air cost of the newest frame at the nominal quality */
    double camera_hz;           /* measured camera rate */
    int64_t last_camera_ns;
    /* counters */
    int64_t grants, frames_sent, frames_dropped, frames_skipped, fragments_sent, encode_failures,
        requests_answered;
    int64_t requests_unknown;   /* requests from an ego not established by its beacons */
    int64_t budget_exhausted;   /* periods that ended with fragments left */
    int64_t periods_at_capture; /* grant periods begun at a camera frame */
    cp_frame_fragment_t tx_frag; /* encode scratch (kilobytes: kept off the stack) */
    /* objects mode (helper_objects.c) */
    cp_object_list_t percept;   /* newest own perception (OBJECTS_<id>), referenced to the camera */
    int have_percept;           /* percept holds a checked list */
    int percept_fresh;          /* ... that no list sent yet was built from */
    int64_t percept_ns;         /* its arrival */
    cpm_rules_t cpm;            /* what was sent when (cpm_rules.h) */
    cp_object_list_t tx_list;   /* the list being sent */
    uint8_t list_air[CP_OTA_PACKET_T_MAX_BYTES];
    int64_t list_seq;           /* lists sent, the list's seq */
    cp_seq_track_t percept_seq; /* OBJECTS_<id> seq: gaps are what the bus lost */
    int64_t percepts_rx, percepts_refused[OBJL_N_REASONS], percepts_not_own, percepts_stale;
    int64_t lists_sent, lists_empty, lists_trimmed, lists_no_budget, list_objects_sent;
} helper_t;

/* What air_bytes take from a grant's budget: whole sub-channel slots of
 * slot_bits (the sidelink packs the queue into each reserved occurrence,
 * so a packet does not round up to a whole resource); bits as they are
 * when slot_bits is not positive. */
static inline int64_t helper_slot_cost_bits(int64_t slot_bits, int air_bytes)
{
    int64_t bits = (int64_t)air_bytes * 8;
    return slot_bits > 0 ? (bits + slot_bits - 1) / slot_bits * slot_bits : bits;
}

void helper_init(helper_t *h, obu_ctx_t *o, helper_frames_t *frames);
void helper_on_request(helper_t *h, const cp_help_request_t *req);
void helper_on_grant(helper_t *h, const cp_grant_t *g);
/* A camera frame of this vehicle (jpeg points into the receive buffer). */
void helper_on_camera(helper_t *h, int64_t frame_id, int64_t capture_utime,
                      const cp_camera_model_t *camera, const uint8_t *jpeg, int len);
/* OBJECTS_<id>: the vehicle's own cp-detect's newest perception (raw
 * encoding: anything may be in it). objects mode only. */
void helper_on_percept(helper_t *h, const void *buf, int len);
void helper_tick(helper_t *h);
int64_t helper_next_wakeup(const helper_t *h);
/* Bits per grant period the stream needs at the measured camera rate
 * (objects mode: one list, helper_objects.c). */
int64_t helper_demand_bits(const helper_t *h);
/* Logs the helper's counters (at shutdown). */
void helper_log_counters(const helper_t *h);

#endif
