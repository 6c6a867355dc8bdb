/* One UE's (re)selection: its own transmitted subframes from its log, a
 * fresh counter (36.321 5.14.1.1), the 36.213 procedure over what it sensed
 * (sps.c), and the grant; docs/sidelink.md sections 2.1 and 2.2. Shared by the
 * offline highway and the live emulator. */
#ifndef SL_RESELECT_H
#define SL_RESELECT_H

#include "sensing.h"
#include "sps.h"

typedef struct {
    const sl_sps_cfg_t *sps;
    int64_t *own;            /* SL_TXLOG_CAP scratch entries */
    sl_sps_work_t *work;
} sl_reselect_ctx_t;

typedef struct {
    int64_t now;
    int l_subch, rri_ms, prio;
    const int64_t *avoid;
    int n_avoid;
    int retx;                /* also reserve a blind retransmission */
} sl_reselect_req_t;

/* Selects from sense[0..n_sense) and installs the grant in mac. When nothing
 * survives the exclusions (all subframes half-duplex), a random resource of
 * the window is taken and 1 is returned; else 0. pick gets the diagnostics. */
int sl_reselect(const sl_reselect_ctx_t *c, const sl_txlog_t *own_log, const sl_sense_t *sense,
                int n_sense, const sl_reselect_req_t *r, cp_rng_t *rng, sl_sps_mac_t *mac,
                sl_sps_pick_t *pick);

#endif /* SL_RESELECT_H */
