/* Offline Monte-Carlo highway for validating the SPS emulation against the
 * analytical model (specs/sidelink.md sections 1, 2.1 and 3): vehicles on a
 * ring road (no edge effects, like the model's infinite line) with lanes and
 * speeds, periodic packets with Mode 4 SPS (sps.c), every packet decided at
 * every receiver within SL_HW_MAX_BIN_M with reception.c, counted in 25 m
 * distance bins after a warm-up. Pure and seedable; the caller owns the
 * (large) state. */
#ifndef SL_HIGHWAY_SIM_H
#define SL_HIGHWAY_SIM_H

#include <stdint.h>

#include "grid.h"
#include "pathloss.h"
#include "reception.h"
#include "sensing.h"
#include "sps.h"

#define SL_HW_MAX_VEH    4096
#define SL_HW_BIN_M      25.0
#define SL_HW_NBINS      21            /* 0, 25, ..., 500 m */
#define SL_HW_MAX_BIN_M  (SL_HW_BIN_M * (SL_HW_NBINS - 1) + SL_HW_BIN_M / 2)
#define SL_HW_SENSE_CAP  65536
#define SL_HW_MAX_TX_SF  512           /* transmissions in one subframe */
#define SL_HW_LANE_W_M   4.0
#define SL_HW_CELL_M     50.0
#define SL_HW_MAX_CELLS  400           /* 20 km of road */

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
} sl_hw_cfg_t;

typedef struct {
    int64_t n[SL_HW_NBINS];                      /* packet-receiver pairs */
    int64_t out[SL_HW_NBINS][SL_RX_NOUTCOMES];  /* by sl_rx_outcome_t    */
    double cbr;             /* mean over selections of N_e/N (eq. 34 sense) */
    int64_t packets;        /* transmitted after the warm-up          */
    int64_t selections, keeps, sense_truncated, sps_failures;
    int n_vehicles;
} sl_hw_result_t;

typedef struct {
    sl_ue_t ue[SL_HW_MAX_VEH];
    sl_txlog_t log[SL_HW_MAX_VEH];
    sl_sps_mac_t mac[SL_HW_MAX_VEH];
    double vx[SL_HW_MAX_VEH];
    int phase[SL_HW_MAX_VEH];
    uint8_t pending[SL_HW_MAX_VEH];
    int64_t tx_at[SL_HW_MAX_VEH];   /* last subframe the vehicle sent in */
    sl_sense_t sense[SL_HW_SENSE_CAP];
    int64_t own[SL_TXLOG_CAP];
    sl_sps_work_t work;
    sl_pl_table_t pl;
    sl_tx_t txs[SL_HW_MAX_TX_SF];
    int tx_ue[SL_HW_MAX_TX_SF];
    double dist[SL_HW_MAX_TX_SF];
    int cell_start[SL_HW_MAX_CELLS + 1];   /* vehicles by 50 m cell of x */
    int cell_veh[SL_HW_MAX_VEH];
    int n_cells;
    sl_grid_t grid;
    sl_sps_cfg_t sps;
    cp_rng_t rng;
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

#endif /* SL_HIGHWAY_SIM_H */
