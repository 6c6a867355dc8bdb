/* Ego role: once per cycle decides whether it needs help, broadcasts a help
 * request, collects Acks for a window, estimates each volunteer's packet
 * error rate, selects helpers and allocates slots within the decision
 * deadline (selector library, fixed memory), broadcasts the grant and a
 * cycle report; all along it reassembles arriving helper frames and hands
 * them to cp-detect on HELPER_FRAME_<id>. */
#ifndef OBU_EGO_H
#define OBU_EGO_H

#include <stdint.h>

#include "cp_beacon_t.h"
#include "cp_fused_objects_t.h"
#include "cp_ego_cycle_t.h"
#include "cp_frame_fragment_t.h"
#include "cp_grant_t.h"
#include "cp_helper_frame_t.h"
#include "cp_object_list.h"
#include "cp_ota_packet_t.h"
#include "need_inputs.h"
#include "obu_ctx.h"
#include "reassembly.h"
#include "select.h"
#include "sl_analytical.h"

/* The ego's frame buffers (megabytes): owned by the caller of obu_init,
 * never zeroed as a whole (reasm_init resets what it needs). */
typedef struct {
    reasm_t reasm;                              /* helper frames in flight */
    uint8_t hf_jpeg[CP_MAX_JPEG_BYTES];         /* a reassembled frame, re-encoded */
    uint8_t hf_buf[CP_MAX_JPEG_BYTES + 4096];   /* its helper_frame_t encoding */
} ego_frames_t;

typedef enum { EGO_IDLE = 0, EGO_COLLECT } ego_phase_t;

typedef struct {
    int32_t id;
    cp_beacon_t ack;
    int64_t rx_ns;
} ego_ack_t;

typedef struct {
    obu_ctx_t *o;               /* the OBU's shared state */
    ego_frames_t *fr;
    ego_phase_t phase;
    int64_t cycle;              /* cycles started */
    int64_t request_id;
    int64_t request_ns;         /* when it was sent */
    int64_t next_cycle_ns;
    int64_t cycle_start_ns;
    int64_t window_end_ns;
    int n_acks;
    ego_ack_t acks[CP_MAX_CANDIDATES];
    int64_t acks_dropped;       /* Acks beyond the capacity */
    int64_t acks_unestablished; /* Acks from senders not established or in quarantine */
    int64_t acks_other_ego;     /* Acks naming another ego */
    /* Helpers granted lately and until when their fragments are taken
     * (monotonic): fragments of any other sender are not reassembled. */
    struct {
        int32_t id;
        int64_t until_ns;
        int64_t heard_ns;       /* its last fragment or list (0: none yet) */
    } grantees[2 * CP_MAX_HELPERS];
    int64_t replacements;       /* re-decisions after a granted helper was lost */
    /* The request the decision in force was taken under, and its Acks: a
     * cycle that hears no Ack at all (its request lost) decides from these
     * instead of granting nobody, while the helpers still hold that request
     * (binding.h: two cycles and a window). */
    int64_t bound_request_id, bound_request_ns;
    int bound_n_acks;
    ego_ack_t bound_acks[CP_MAX_CANDIDATES];
    int64_t decisions_on_bound; /* cycles decided so */
    int64_t fragments_ungranted;
    /* Object lists from the air (objects mode helpers), passed on to
     * cp-detect on HELPER_OBJECTS_<id> once checked. */
    int64_t lists_rx, lists_ungranted, lists_refused[OBJL_N_REASONS], lists_published;
    uint8_t list_buf[2 * CP_OTA_PACKET_T_MAX_BYTES];   /* a list's full LCM encoding */

    sel_instance_t inst;
    sel_params_t params;
    sel_workspace_t ws;
    sel_result_t res;           /* the decision taken */
    sel_result_t solver_res;    /* what the solver chose this cycle */
    int kept_previous;          /* the decision kept last cycle's helpers */
    int prev_n;
    int32_t prev_ids[SEL_MAX_SELECT];
    int64_t decisions_kept;
    sl_analytical_table_t prior;
    need_inputs_t need;         /* sightings and frame delivery for the need objective */

    cp_grant_t grant;
    cp_ego_cycle_t report;

    int64_t own_persons;        /* persons in the newest own-camera detections */
    int64_t own_det_ns;

    /* accounting */
    int64_t misses, slips, cycles_helped, cycles_skipped;
    int32_t max_total_us;
    int64_t frames_published, frames_whole, frames_partial;

    /* reassembled-frame output */
    cp_helper_frame_t hf;
    uint8_t report_buf[4096];
    int64_t hf_seq;
} ego_t;

/* Returns 0 or a negative cp_err_t (the analytical prior failed). */
int ego_init(ego_t *e, obu_ctx_t *o, ego_frames_t *frames);
void ego_on_ack(ego_t *e, const cp_beacon_t *b);
void ego_on_fragment(ego_t *e, const cp_frame_fragment_t *f);
/* An object list addressed to this ego (decoded from its air encoding):
 * only from a helper it granted lately, only when it passes objl_check;
 * published on HELPER_OBJECTS_<id>. */
void ego_on_object_list(ego_t *e, const cp_object_list_t *l);
void ego_on_own_persons(ego_t *e, int persons);
/* FUSED_<ego>: the fused pedestrians become the need objective's sightings. */
void ego_on_fused(ego_t *e, const cp_fused_objects_t *m);
void ego_tick(ego_t *e);
int64_t ego_next_wakeup(const ego_t *e);
/* Logs the ego's counters and the reassembly's (at shutdown). */
void ego_log_counters(const ego_t *e);

#endif
