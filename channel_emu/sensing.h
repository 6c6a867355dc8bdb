/* What one UE sensed in its last 1000 subframes, rebuilt on demand from the
 * other UEs' transmission logs (docs/sidelink.md section 2.1 step 2): every logged
 * transmission in the window gives a received power with a fresh shadowing
 * draw (independent per link and packet, section 2.1); its SCI counts as
 * decoded at or above P_sen. Building it only when a UE (re)selects keeps the
 * cost per selection instead of per subframe and receiver. */
#ifndef SL_SENSING_H
#define SL_SENSING_H

#include <stdint.h>

#include "cp_rng.h"
#include "pathloss.h"
#include "sps.h"

#define SL_TXLOG_CAP 64   /* transmissions kept per UE: >= 1 s at 50 Hz */

typedef struct {
    int64_t subframe;
    int16_t rri_ms;      /* announced reservation, 0 = released */
    int8_t subch, n_subch, prio;
} sl_txrec_t;

typedef struct {
    sl_txrec_t rec[SL_TXLOG_CAP];
    int head;            /* next write position */
    int count;
} sl_txlog_t;

void sl_txlog_reset(sl_txlog_t *l);
void sl_txlog_push(sl_txlog_t *l, const sl_txrec_t *r);
/* Writes the subframes of the log within [from, to) into out (cap entries);
 * returns how many. */
int sl_txlog_subframes(const sl_txlog_t *l, int64_t from, int64_t to, int64_t *out, int cap);

/* A UE as the sensing sees it. */
typedef struct {
    double x, y;         /* position (m) */
    double tx_dbm;
    const sl_txlog_t *log;
    int active;          /* 0: skipped */
} sl_ue_t;

typedef struct {
    double sensing_dbm;  /* SCI decoding floor                        */
    double floor_dbm;    /* weaker signals are dropped (RSSI noise)   */
    double sigma_db;
    double wrap_m;       /* ring road length, 0 = open plane          */
    const sl_pl_table_t *pl;
} sl_sensing_cfg_t;

/* Distance between two positions, on the ring if wrap_m > 0. */
double sl_distance(double x1, double y1, double x2, double y2, double wrap_m);

/* Fills out[] (cap entries) with what UE self sensed in [now-1000, now-1];
 * returns the count (truncated at cap). */
int sl_sensing_collect(const sl_sensing_cfg_t *cfg, const sl_ue_t *ues, int n_ues, int self,
                       int64_t now, cp_rng_t *rng, sl_sense_t *out, int cap);

/* The same over the UEs listed in cand[0..n_cand) only (the caller's
 * neighbourhood: every UE that can reach the floor must be listed). */
int sl_sensing_collect_from(const sl_sensing_cfg_t *cfg, const sl_ue_t *ues, const int *cand,
                            int n_cand, int self, int64_t now, cp_rng_t *rng, sl_sense_t *out,
                            int cap);

#endif /* SL_SENSING_H */
