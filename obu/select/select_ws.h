/* The caller-owned workspace of sel_solve (included by select.h). Its size
 * is fixed by the capacities; the fields are private to cp_select and may
 * change between versions: declare one (static) and pass it, never touch it. */
#ifndef SEL_SELECT_WS_H
#define SEL_SELECT_WS_H

#include <stdint.h>

#include "cp_rng.h"

#define SEL_CACHE_SIZE 1024   /* GA fitness memo, power of two */

typedef struct {
    /* Feasible candidates, sorted by interval start (then end): index k. */
    int n_cand;
    int M;
    int16_t vidx[SEL_MAX_VEHICLES];     /* k -> vehicle index in the instance */
    double lo[SEL_MAX_VEHICLES], hi[SEL_MAX_VEHICLES];
    double elo[SEL_MAX_VEHICLES], ehi[SEL_MAX_VEHICLES]; /* exp(-a lo), exp(-a hi) */
    double q[SEL_MAX_VEHICLES];         /* coverage weight */
    double blur_px[SEL_MAX_VEHICLES];   /* b_i */
    double cost[SEL_MAX_VEHICLES];      /* w_blur * b_i / (M b_ref) */
    double cap_bits[SEL_MAX_VEHICLES];  /* slot_bits * (1 - beta_i) */
    double power_w[SEL_MAX_VEHICLES];
    /* Evaluation. */
    int64_t evals;
    uint32_t stamp;                     /* cache generation of this solve */
    uint32_t cache_stamp[SEL_CACHE_SIZE];
    uint64_t cache_key[SEL_CACHE_SIZE];
    double cache_val[SEL_CACHE_SIZE];
    /* Selection GA. */
    cp_rng_t rng;
    uint64_t pop[2][SEL_MAX_POP];
    double fit[2][SEL_MAX_POP];
    /* Allocation GA. */
    int32_t apop[2][SEL_MAX_POP][SEL_MAX_SELECT];
    double afit[2][SEL_MAX_POP];
    /* Exact: interval DP and branch and bound. */
    int16_t order[SEL_MAX_VEHICLES];    /* k sorted by (hi, lo) */
    double dp[SEL_MAX_SELECT + 1][SEL_MAX_VEHICLES];
    int16_t parent[SEL_MAX_SELECT + 1][SEL_MAX_VEHICLES];
    double gain[SEL_MAX_SELECT + 1][SEL_MAX_VEHICLES];
    int16_t stack[SEL_MAX_SELECT + 1];
    /* Scratch. */
    double pts[2 * SEL_MAX_SELECT + 2];
    int32_t slots[SEL_MAX_SELECT];
    /* Throughput reference of F2 (bits/s), fixed per instance. */
    double thr_ref_bps;
    /* Need mode: the grid's cell weights, and per candidate k its entries
     * [first[k], first[k + 1]) of (cell, r_kc = q_k p_k(c)) with r > 0. */
    int g_nx, g_ny, g_cells, g_dropped;
    double g_total;                        /* sum of the weights */
    double g_w[SEL_GRID_MAX_CELLS];
    double g_wm[SEL_GRID_MAX_CELLS];       /* w_c * prod (1 - r) of the set being evaluated */
    int32_t g_first[SEL_MAX_VEHICLES + 1];
    uint16_t g_cell[SEL_GRID_MAX_ENTRIES];
    double g_r[SEL_GRID_MAX_ENTRIES];
    double g_save[SEL_GRID_MAX_ENTRIES];   /* branch and bound: g_wm before each addition */
} sel_workspace_t;

#endif /* SEL_SELECT_WS_H */
