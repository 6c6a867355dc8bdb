/* Analytical PDR model of LTE-V2X Mode 4 (Gonzalez-Martin et al., IEEE TVT
 * 68(2), 2019), as implemented in the authors' code; docs/sidelink.md
 * section 2 (equations 6-35) with the reference numbers of section 3.
 *
 * Pure: no clock, no heap, no global state. sl_analytical_eval() gives the
 * packet delivery ratio and its four mutually exclusive error terms (eq. 6)
 * for one Tx-Rx distance; sl_analytical_table_t is a caller-owned,
 * fixed-size table the ego's link estimator fills once per configuration and
 * then queries in O(1). */
#ifndef SL_ANALYTICAL_H
#define SL_ANALYTICAL_H

/* Table range and step: distances 0..SL_TABLE_MAX_M at SL_TABLE_STEP_M. */
#define SL_TABLE_MAX_M  1000
#define SL_TABLE_STEP_M 5
#define SL_TABLE_N      (SL_TABLE_MAX_M / SL_TABLE_STEP_M + 1)

typedef struct {
    double density_veh_per_m; /* beta, vehicles per metre of road (0, 1]        */
    double rate_hz;           /* lambda, packets per second per vehicle, 1..100  */
    double tx_power_dbm;      /* P_t, no antenna gains                           */
    int subchannels;          /* S: 2 (12 data RBs, r=0.5) or 4 (10 RBs, r=0.7)  */
    int packet_bytes;         /* 1..SL_ANALYTICAL_MAX_BYTES: one sub-channel     */
    double noise_dbm;         /* N over the data RBs; NaN = from S (sec. 2.1)    */
    double sensing_dbm;       /* P_sen, decoding floor and exclusion threshold   */
    double shadow_sigma_db;   /* sigma of the log-normal shadowing               */
    double spsr_factor;       /* the factor 2 of eq. (32.1), documented default 2 */
    int harq;                 /* 1: one blind retransmission per packet (not in
                                 the paper; docs/sidelink.md "HARQ")          */
} sl_analytical_cfg_t;

/* The BLER curves of the model are for 190-byte transport blocks. */
#define SL_ANALYTICAL_MAX_BYTES 190

typedef struct {
    double pdr;    /* 1 - p_hd - p_sen - p_pro - p_col (eq. 6)       */
    double p_hd;   /* half duplex (eq. 6.1)                           */
    double p_sen;  /* below the sensing power (eq. 6.2)               */
    double p_pro;  /* propagation, BLER at SNR (eq. 6.3)              */
    double p_col;  /* collision, BLER at SINR (eq. 6.4)               */
    double cbr;    /* channel busy ratio of the Step-2 model (eq. 34) */
} sl_analytical_point_t;

typedef struct {
    sl_analytical_cfg_t cfg;                 /* configuration it was built for */
    sl_analytical_point_t pt[SL_TABLE_N];    /* pt[i] at i * SL_TABLE_STEP_M m  */
    int valid;                               /* 1 after a successful init      */
} sl_analytical_table_t;

/* The spec's main configuration: 0.1 veh/m, 10 Hz, 20 dBm, S = 4, 190 B,
 * noise from S, -90.5 dBm, sigma 3 dB, factor 2. */
void sl_analytical_cfg_default(sl_analytical_cfg_t *cfg);

/* 0, or a negative cp_err_t (CP_ERR_ARG for NULL, CP_ERR_RANGE for a value
 * out of range). */
int sl_analytical_cfg_check(const sl_analytical_cfg_t *cfg);

/* Evaluates the model at one Tx-Rx distance (m, >= 0). Returns 0 or a
 * negative cp_err_t; out is untouched on error. */
int sl_analytical_eval(const sl_analytical_cfg_t *cfg, double distance_m,
                       sl_analytical_point_t *out);

/* Evaluates n distances with one model set-up (cheaper than n calls of
 * sl_analytical_eval). Returns 0 or a negative cp_err_t. */
int sl_analytical_eval_many(const sl_analytical_cfg_t *cfg, const double *distance_m, int n,
                            sl_analytical_point_t *out);

/* Fills the table for 0..SL_TABLE_MAX_M m. Returns 0 or a negative cp_err_t
 * (the table is then marked invalid). No heap; about 200 kB of stack; 64 ms
 * at 0.1 veh/m and 168 ms at 0.3 veh/m on the (loaded) development machine,
 * so call it at start-up or on a load change, not per packet. */
int sl_analytical_table_init(sl_analytical_table_t *t, const sl_analytical_cfg_t *cfg);

/* Packet error rate 1 - PDR at a distance, linear interpolation between the
 * table points, O(1). Distances beyond SL_TABLE_MAX_M use the last point,
 * negative ones the first. Returns 1.0 for an invalid table. */
double sl_analytical_table_per(const sl_analytical_table_t *t, double distance_m);

/* The whole point at a distance, interpolated like sl_analytical_table_per.
 * Returns 0 or CP_ERR_STATE for an invalid table. */
int sl_analytical_table_point(const sl_analytical_table_t *t, double distance_m,
                              sl_analytical_point_t *out);

/* Channel busy ratio of the Step-2 model (eq. 34) for cfg, cheap (no
 * distance terms). Returns 0 or a negative cp_err_t. */
int sl_analytical_cbr(const sl_analytical_cfg_t *cfg, double *cbr);

/* The density (veh/m) at which the model's CBR equals cbr, the rest of cfg
 * fixed: lets the ego turn a measured channel load (LINK_STATS cbr) into the
 * model's density. Bisection on the monotone CBR(beta) over (0, 1] veh/m.
 * Returns 0, or CP_ERR_RANGE when cbr is outside what (0, 1] veh/m gives. */
int sl_analytical_density_for_cbr(const sl_analytical_cfg_t *cfg, double cbr,
                                  double *density_veh_per_m);

#endif /* SL_ANALYTICAL_H */
