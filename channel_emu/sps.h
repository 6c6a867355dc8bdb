/* LTE-V2X Mode 4 sensing-based semi-persistent scheduling.
 * PHY: the candidate-set procedure of TS 36.213 14.1.1.6 (docs/sidelink.md
 * section 1.3: candidates in [n+T1, n+T2], 1000-subframe sensing window,
 * half-duplex exclusion, RSRP exclusion with 3 dB raises until 20 % of the
 * candidates remain, the lowest-RSSI 20 % as S_B, uniform final pick).
 * MAC: the reselection counter and keep probability of 36.321 5.14.1.1 as
 * read in [W], [O], [N] (section 1.2).
 *
 * Pure: the caller hands in its sensing history (what it decoded or measured
 * in the last 1000 subframes) and its own transmitted subframes; time is a
 * subframe number; randomness comes from the caller's cp_rng_t; storage is
 * the caller's sl_sps_work_t. */
#ifndef SL_SPS_H
#define SL_SPS_H

#include <stdint.h>

#include "cp_rng.h"
#include "grid.h"

#define SL_SENSE_WINDOW   1000  /* subframes sensed, 10 * P_step            */
#define SL_SPS_MAX_T2     100   /* upper end of the selection window        */
#define SL_SPS_MAX_CAND   (SL_SPS_MAX_T2 * SL_MAX_SUBCH)
#define SL_SPS_MAX_PERIODS 13   /* restrictResourceReservationPeriod values */
#define SL_SPS_MAX_RAISES 40    /* 3 dB raises before giving up on RSRP     */
#define SL_P_STEP         100   /* FDD                                      */

/* One transmission the UE sensed in its window. */
typedef struct {
    int64_t subframe;   /* t_m                                              */
    float rx_dbm;       /* received power over the packet's RBs (RSRP proxy) */
    int16_t rri_ms;     /* reservation announced in its SCI, 0 = none        */
    int8_t subch;       /* first sub-channel                                 */
    int8_t n_subch;     /* sub-channels used                                 */
    int8_t prio;        /* prio_RX, 1..8                                     */
    int8_t decoded;     /* SCI decoded, so its reservation is known          */
} sl_sense_t;

typedef struct {
    int n_subch;                    /* sub-channels per subframe             */
    int t1;                         /* T1, 1..4                              */
    int t2_max;                     /* T2 upper end, 20..100; T2 = min(this, RRI) */
    double thresh_dbm[8][8];        /* Th[prio_TX-1][prio_RX-1], total power */
    double raise_db;                /* step 7 raise, 3 dB                    */
    double min_frac;                /* 0.2: |S_A| and |S_B| fraction         */
    double noise_dbm;               /* per sub-channel, enters the RSSI      */
    double prob_keep;               /* probResourceKeep                      */
    int periods_ms[SL_SPS_MAX_PERIODS]; /* allowed reservation periods (HD)  */
    int n_periods;
} sl_sps_cfg_t;

/* Defaults: T1 = 1, T2 <= 100, every threshold = thresh_dbm, 3 dB, 20 %,
 * P_keep 0 (a reservation lasts the mean counter, the model's tau = lambda), periods
 * {20, 50, 100}. */
void sl_sps_cfg_default(sl_sps_cfg_t *cfg, const sl_grid_t *g, double thresh_dbm);

/* SL-ThresPSSCH-RSRP index 0..66 to dBm (per RE): 0 -inf, 66 +inf. */
double sl_sps_rsrp_index_dbm(int index);

typedef struct {
    int64_t now;        /* n, subframe of the trigger                        */
    int l_subch;        /* L_subCH                                           */
    int rri_ms;         /* P_rsvp_TX in ms (= subframes)                     */
    int prio;           /* prio_TX 1..8                                      */
    int c_resel;        /* 10 * SL_RESOURCE_RESELECTION_COUNTER              */
    const int64_t *avoid; /* subframes excluded outright (the UE's other     */
    int n_avoid;          /* resources: one TB per subframe), may be NULL    */
    int retx;           /* also pick a blind HARQ retransmission resource    */
} sl_sps_req_t;

#define SL_SPS_RETX_MAX_GAP 15  /* retransmission at most 15 subframes after
                                   the initial transmission (Rel-14)         */

typedef struct {
    int64_t subframe;   /* chosen resource: subframe y ...                   */
    int subch;          /* ... and first sub-channel x                       */
    int m_total;        /* candidates                                        */
    int n_hd;           /* candidates excluded by half duplex               */
    int n_rsrp0;        /* candidates RSRP-excluded at the unraised threshold */
    int n_sa;           /* |S_A| after the exclusions                        */
    int n_sb;           /* |S_B|                                             */
    int raises;         /* 3 dB raises applied                               */
    int retx_gap;       /* retransmission 1..15 subframes after, 0 = none    */
    int retx_subch;     /* its first sub-channel                             */
} sl_sps_pick_t;

typedef struct {
    double phase_mw[SL_SPS_MAX_T2][SL_MAX_SUBCH]; /* S-RSSI summed over the
                                   monitored subframes of each phase (mod step) */
    int phase_cnt[SL_SPS_MAX_T2];
    uint8_t unmonitored[SL_SENSE_WINDOW];      /* by t - (now - 1000)      */
    uint8_t phase_of[SL_SENSE_WINDOW];         /* phase (mod step) of t    */
    uint8_t hd[SL_SPS_MAX_T2];                 /* per candidate subframe    */
    uint8_t excl[SL_SPS_MAX_CAND];
    float marg[SL_SPS_MAX_CAND];               /* strongest RSRP margin     */
    int16_t idx[SL_SPS_MAX_CAND];
    float metric[SL_SPS_MAX_CAND];
    uint32_t key[SL_SPS_MAX_CAND];
} sl_sps_work_t;

/* Runs the PHY procedure and the MAC's final pick (and, with req.retx, the
 * retransmission's: uniform among the S_B candidates 1..15 subframes after
 * the chosen one, else among the rest of S_A, else none). sense: n_sense entries of
 * the window [now-1000, now-1] (others are ignored); own_tx: subframes the
 * UE transmitted in (not monitored). Returns 0 or a negative cp_err_t. */
int sl_sps_select(const sl_sps_cfg_t *cfg, const sl_sps_req_t *req,
                  const sl_sense_t *sense, int n_sense,
                  const int64_t *own_tx, int n_own,
                  sl_sps_work_t *w, cp_rng_t *rng, sl_sps_pick_t *out);

/* MAC state of one UE's grant. */
typedef struct {
    int has_grant;
    int reselect;       /* the next packet triggers a reselection            */
    int64_t next_tx;    /* next reserved subframe                            */
    int subch, l_subch;
    int retx_gap, retx_subch;   /* blind retransmission, gap 0 = none     */
    int rri_ms;
    int counter;        /* SL_RESOURCE_RESELECTION_COUNTER                   */
    int64_t selections; /* telemetry                                         */
    int64_t keeps;
} sl_sps_mac_t;

/* Counter draw: U[5,15] for RRI >= 100 ms, U[10,30] for 50, U[25,75] for 20. */
int sl_sps_counter_draw(cp_rng_t *rng, int rri_ms);

void sl_sps_mac_reset(sl_sps_mac_t *m);

/* Installs a pick as the grant with the counter the request was made for
 * (req.c_resel = 10 * counter). */
void sl_sps_mac_grant(sl_sps_mac_t *m, const sl_sps_pick_t *pick, int l_subch,
                      int rri_ms, int counter);

/* Transmission on the grant at next_tx: at the last one of the counter, keep
 * the resource with prob_keep (new counter) or schedule a reselection. Moves
 * next_tx one RRI on. Returns the RRI to announce in this SCI (0 when the
 * resource is released). */
int sl_sps_mac_on_tx(sl_sps_mac_t *m, const sl_sps_cfg_t *cfg, cp_rng_t *rng);

#endif /* SL_SPS_H */
