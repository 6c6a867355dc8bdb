/* Offline Monte-Carlo highway for validating the SPS emulation against the
 * analytical model (docs/sidelink.md, "Offline highway"): vehicles on a
 * ring road (no edge effects, like the model's infinite line) with lanes and
 * speeds, periodic packets with Mode 4 SPS (sps.c), optionally one blind
 * HARQ retransmission each, every packet decided at every receiver within
 * SL_HW_MAX_BIN_M (highway_rx.c), counted in 25 m distance bins after a
 * warm-up. Pure and seedable; the caller owns the (large) state.
 *
 * Two halves that split cleanly: the SPS side (arrivals, selections,
 * transmissions) fills one block of SL_HW_BLOCK_SF subframes with the
 * transmissions and the positions they were sent from; the reception side
 * decides a finished block with its own generator seeded from (seed, block
 * number). With threads = 2 a second thread decides block b while the
 * first runs block b + 1; the result is identical for 1 and 2 threads. */
#ifndef SL_HIGHWAY_SIM_H
#define SL_HIGHWAY_SIM_H

#include <pthread.h>
#include <stdint.h>

#include "grid.h"
#include "pathloss.h"
#include "reception.h"
#include "sensing.h"
#include "sps.h"

#define SL_HW_MAX_VEH    8192
#define SL_HW_BIN_M      25.0
#define SL_HW_NBINS      21            /* 0, 25, ..., 500 m */
#define SL_HW_MAX_BIN_M  (SL_HW_BIN_M * (SL_HW_NBINS - 1) + SL_HW_BIN_M / 2)
#define SL_HW_SENSE_CAP  65536
#define SL_HW_MAX_TX_SF  512           /* transmissions in one subframe */
#define SL_HW_LANE_W_M   4.0
#define SL_HW_CELL_M     50.0
#define SL_HW_MAX_ROAD_M 100000.0
#define SL_HW_MAX_CELLS  2000          /* SL_HW_MAX_ROAD_M / SL_HW_CELL_M */
#define SL_HW_BLOCK_SF   100           /* one movement period per block */
#define SL_HW_BLOCK_TX   (SL_HW_BLOCK_SF * SL_HW_MAX_TX_SF / 2)
#define SL_HW_CAL        256           /* calendar of pending transmissions */
#define SL_HW_HARQ_WORDS (SL_HW_MAX_VEH / 64)

_Static_assert(SL_HW_MAX_CELLS * (long)SL_HW_CELL_M >= (long)SL_HW_MAX_ROAD_M, "cells cover the road"); /* integer: clang wants an integer constant */
_Static_assert(SL_HW_CAL > SL_SPS_MAX_T2 + SL_SPS_RETX_MAX_GAP, "calendar spans a window");

typedef struct {
    double density;         /* veh/m over all lanes              */
    double rate_hz;         /* 10 -> RRI 100 ms, 20 -> 50 ms     */
    double tx_power_dbm;
    int subchannels;        /* model S: 2 or 4                   */
    int bandwidth_mhz;      /* 10 or 20                          */
    int packet_bytes;
    double road_m;
    int lanes;
    double duration_s;      /* measured time after the warm-up   */
    double warmup_s;
    uint64_t seed;
    double sensing_dbm;     /* P_sen and the unraised RSRP threshold */
    double sigma_db;
    double prob_keep;
    double speed_mps;       /* mean speed; half the lanes drive each way */
    double speed_sd_mps;
    int harq;               /* 1: one blind retransmission per packet */
    double interf_cut_db;   /* interferers whose mean power is this far
                               below the noise are ignored; 0 = none    */
    int threads;            /* 1, or 2: reception on a second thread  */
    double rssi_floor_dbm;  /* weakest signal in the S-RSSI; NaN = P_sen */
} sl_hw_cfg_t;

typedef struct {
    int64_t n[SL_HW_NBINS];                      /* packet-receiver pairs */
    int64_t out[SL_HW_NBINS][SL_RX_NOUTCOMES];  /* by sl_rx_outcome_t    */
    double cbr;             /* mean over selections of N_e/N (eq. 34 sense) */
    double occupancy;       /* sub-channel slots sent / slots on the grid  */
    double sa_frac, sb_frac, raises; /* means over selections: |S_A|, |S_B| / M_total, 3 dB raises */
    int64_t packets;        /* transmitted after the warm-up (initials)   */
    int64_t retx;           /* retransmissions among them                 */
    int64_t selections, keeps, sense_truncated, sps_failures, tx_overflow;
    int n_vehicles;
    double interf_cut_m;    /* the cut as a distance (0 = none)           */
} sl_hw_result_t;

/* One transmission of a block. */
typedef enum { SL_HW_TX_SINGLE = 0, SL_HW_TX_INITIAL = 1, SL_HW_TX_RETX = 2 } sl_hw_tx_kind_t;
typedef struct {
    int32_t ue;
    int8_t subch, n_subch;
    uint8_t kind;           /* sl_hw_tx_kind_t                           */
    uint8_t counted;        /* the packet's initial is in the measured time */
    float tx_dbm, tx_mw;
} sl_hw_tx_t;

typedef struct {
    int64_t t0;                          /* first subframe               */
    int n_sf;
    int sf_start[SL_HW_BLOCK_SF + 1];    /* subframe t0 + i: tx[sf_start[i] .. sf_start[i+1]) */
    int n_tx;
    sl_hw_tx_t tx[SL_HW_BLOCK_TX];
    double x[SL_HW_MAX_VEH], y[SL_HW_MAX_VEH];   /* positions during the block */
} sl_hw_block_t;

/* Reception side: its generator, counters and scratch. */
typedef struct {
    cp_rng_t rng;
    int64_t n[SL_HW_NBINS];
    int64_t out[SL_HW_NBINS][SL_RX_NOUTCOMES];
    int64_t txing[SL_HW_MAX_VEH];                  /* last subframe sent in (HD) */
    uint64_t harq_ok[SL_HW_MAX_VEH][SL_HW_HARQ_WORDS]; /* first attempt decoded, by sender */
    int cell_start[SL_HW_MAX_CELLS + 1];
    int cell_veh[SL_HW_MAX_VEH];
    int cell_fill[SL_HW_MAX_CELLS];
    int64_t cell_stamp[SL_HW_MAX_CELLS];
    int cells[SL_HW_MAX_CELLS];                    /* the subframe's receiver cells */
    int order[SL_HW_MAX_TX_SF];                    /* the subframe's txs by x */
    double ox[SL_HW_MAX_TX_SF];
    int want[SL_HW_MAX_TX_SF];
    double want_dbm[SL_HW_MAX_TX_SF], want_mw[SL_HW_MAX_TX_SF], want_d[SL_HW_MAX_TX_SF];
    int reach[SL_HW_MAX_TX_SF];                    /* the others within the cut */
    double reach_d[SL_HW_MAX_TX_SF];               /* their |dx|, -1 once drawn */
    double reach_dy[SL_HW_MAX_TX_SF];
} sl_hw_rx_t;

/* Everything a block's reception needs besides the block itself. */
typedef struct {
    const sl_hw_cfg_t *cfg;
    const sl_grid_t *grid;
    const sl_pl_table_t *pl;
    const sl_shadow_table_t *sh;
    int nv, n_cells;
    double cut_m;           /* interferers beyond are ignored; >= road/2: none */
    double noise_dbm[SL_MAX_SUBCH + 1];   /* by sub-channels of the packet */
    double noise_mw[SL_MAX_SUBCH + 1];
    int64_t block_no;
} sl_hw_rx_ctx_t;

/* Decides every counted packet of block b at every receiver within
 * SL_HW_MAX_BIN_M and adds the outcomes to rx. */
void sl_hw_rx_block(const sl_hw_rx_ctx_t *c, const sl_hw_block_t *b, sl_hw_rx_t *rx);

typedef struct {
    sl_ue_t ue[SL_HW_MAX_VEH];
    sl_txlog_t log[SL_HW_MAX_VEH];
    sl_sps_mac_t mac[SL_HW_MAX_VEH];
    double vx[SL_HW_MAX_VEH];
    int phase[SL_HW_MAX_VEH];
    int by_phase[SL_HW_MAX_VEH];          /* vehicles sorted by phase     */
    int phase_start[SL_SPS_MAX_T2 + 1];
    int cal_head[SL_HW_CAL], cal_next[SL_HW_MAX_VEH];     /* initials due */
    int retx_head[SL_HW_CAL], retx_next[SL_HW_MAX_VEH];   /* retransmissions due */
    int64_t retx_at[SL_HW_MAX_VEH];
    int8_t retx_subch[SL_HW_MAX_VEH];
    int16_t retx_announce[SL_HW_MAX_VEH];
    uint8_t retx_counted[SL_HW_MAX_VEH];
    uint8_t pending[SL_HW_MAX_VEH];
    sl_sense_t sense[SL_HW_SENSE_CAP];
    int near[SL_HW_MAX_VEH];              /* sensing neighbourhood        */
    int64_t own[SL_TXLOG_CAP];
    sl_sps_work_t work;
    sl_pl_table_t pl;
    sl_shadow_table_t sh;
    int cell_start[SL_HW_MAX_CELLS + 1];   /* vehicles by 50 m cell of x */
    int cell_veh[SL_HW_MAX_VEH];
    int cell_fill[SL_HW_MAX_CELLS];
    int n_cells;
    sl_grid_t grid;
    sl_sps_cfg_t sps;
    cp_rng_t rng;
    /* the pipeline: the SPS side fills blk[fill], the reception side
     * decides the other one */
    sl_hw_block_t blk[2];
    sl_hw_rx_t rx;
    pthread_t worker;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int job;            /* block index handed to the worker, -1 none */
    int busy, quit;
    sl_hw_rx_ctx_t rx_ctx;
} sl_hw_state_t;

/* The spec's main configuration on a 5 km, 3-lane ring, 20 s after 5 s. */
void sl_hw_cfg_default(sl_hw_cfg_t *c);
/* 0 or CP_ERR_RANGE with a one-line reason in why (may be NULL). */
int sl_hw_cfg_check(const sl_hw_cfg_t *c, const char **why);

/* Runs the whole simulation. Returns 0 or a negative cp_err_t. */
int sl_hw_run(const sl_hw_cfg_t *c, sl_hw_state_t *st, sl_hw_result_t *res);

/* Per-bin ratios of a result: pdr and each error over the pairs of the bin
 * (NaN when the bin is empty). */
void sl_hw_bin_ratios(const sl_hw_result_t *r, int bin, double *pdr, double *hd,
                      double *sen, double *pro, double *col);

/* The distance at which the path loss reaches pl_db. */
double sl_hw_distance_at_loss_m(double pl_db);

#endif /* SL_HIGHWAY_SIM_H */
