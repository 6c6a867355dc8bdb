/* WINNER+ B1 line-of-sight path loss with the free-space floor at 5.91 GHz,
 * and log-normal shadowing; docs/sidelink.md section 1 ("Path loss",
 * "Shadowing"), as in [A] get_PL_SH.m and [O] computeAnalyticalPathloss. */
#ifndef SL_PATHLOSS_H
#define SL_PATHLOSS_H

#include <math.h>

#include "cp_rng.h"

#define SL_CARRIER_GHZ   5.91   /* f_c                                  */
#define SL_ANTENNA_M     1.5    /* h_Tx = h_Rx                          */
#define SL_PL_MIN_D_M    3.0    /* distances are clamped at >= 3 m      */
#define SL_SHADOW_SIGMA_DB 3.0  /* sigma of the log-normal shadowing    */

/* Breakpoint distance d_BP = 4 h_Tx h_Rx f_c / c (177.3 m). */
double sl_pathloss_breakpoint_m(void);

/* Path loss in dB at distance d_m (any sign; |d| is used, clamped at 3 m). */
double sl_pathloss_db(double d_m);

/* dBm to mW; exp() is about twice as fast as pow(10, x/10). */
static inline double sl_dbm_to_mw(double dbm)
{
    return exp(dbm * 0.23025850929940458);   /* ln(10) / 10 */
}

/* One shadowing draw X ~ N(0, sigma^2) in dB. */
double sl_shadowing_db(cp_rng_t *rng, double sigma_db);

/* Fast channel tables for the simulators, caller-owned:
 * - path loss at 1/SL_PL_TABLE_RES m up to SL_PL_TABLE_MAX_M, linear
 *   interpolation (error < 0.02 dB), exact formula beyond;
 * - the inverse normal CDF at SL_NORM_TABLE_N equal steps of u, so a
 *   shadowing draw is one uniform and one interpolation; in the outermost
 *   two bins (|x| > 3.5 sigma, probability 1/2048) the inverse CDF is
 *   solved exactly, so the tails are exact. */
#define SL_PL_TABLE_MAX_M 4000
#define SL_PL_TABLE_RES   4
#define SL_PL_TABLE_N     (SL_PL_TABLE_MAX_M * SL_PL_TABLE_RES + 2)
#define SL_NORM_TABLE_N   4096
typedef struct {
    float db[SL_PL_TABLE_N];
    float lin[SL_PL_TABLE_N];          /* 10^(-PL/10): received share of P_t */
    float inv_norm[SL_NORM_TABLE_N + 1];
} sl_pl_table_t;
void sl_pathloss_table_init(sl_pl_table_t *t);
double sl_pathloss_fast_db(const sl_pl_table_t *t, double d_m);
/* One shadowing draw N(0, sigma^2) in dB from the table. */
double sl_shadowing_fast_db(const sl_pl_table_t *t, cp_rng_t *rng, double sigma_db);

/* 10^(-PL(d)/10), interpolated like sl_pathloss_fast_db (exact beyond the
 * table): the linear-domain gain, so a summed interference needs no exp(). */
double sl_pathloss_fast_gain(const sl_pl_table_t *t, double d_m);

/* Shadowing for one sigma in dB and as the linear factor 10^(-X/10) of the
 * same draw, so a received power is available both ways without exp() or
 * log10(). Outer bins exact as in sl_shadowing_fast_db. */
typedef struct {
    double sigma_db;
    float db[SL_NORM_TABLE_N + 1];
    float lin[SL_NORM_TABLE_N + 1];
} sl_shadow_table_t;
void sl_shadow_table_init(sl_shadow_table_t *s, const sl_pl_table_t *t, double sigma_db);
/* One draw X: *x_db = X, *lin = 10^(-X/10). */
void sl_shadow_draw(const sl_shadow_table_t *s, cp_rng_t *rng, double *x_db, double *lin);

#endif /* SL_PATHLOSS_H */
