/* Helper selection and sidelink resource allocation (cp_select).
 *
 * Implements docs/selection.md: step 1 selects at most M helpers maximising
 * F1, either the paper's road coverage F1 = w_cov*a*f1 - w_blur*f2/(M*b_ref)
 * (paper eqs. f1, f2, problem (falpha), with the contract's sign and pulse
 * fixes) or the need-aware expected covered weight (select_need.h); step 2
 * splits the sub-channel slots maximising F2 (paper f3, f4, problem (fw), with
 * the demand cap and a fixed throughput reference); the joint problem
 * maximises F1 + F2 over both.
 *
 * The library does no I/O and reads no clock of its own: time comes from an
 * injected clock. Every array is sized by the capacities below and lives in a
 * caller-owned sel_workspace_t; sel_solve never allocates. */
#ifndef SEL_SELECT_H
#define SEL_SELECT_H

#include <stddef.h>
#include <stdint.h>

#include "cp_err.h"
#include "cp_limits.h"

/* ---- capacities --------------------------------------------------------- */
#define SEL_MAX_VEHICLES CP_MAX_CANDIDATES  /* vehicles in one instance (all occlude) */
#define SEL_MAX_SELECT   CP_MAX_HELPERS     /* upper bound on M                      */
#define SEL_MAX_POP      128                /* GA population                          */

_Static_assert(SEL_MAX_VEHICLES == 64, "the GA bitset chromosome is one uint64_t");
_Static_assert(SEL_MAX_SELECT <= SEL_MAX_VEHICLES, "M cannot exceed the vehicles");

/* ---- instance (spec section 1) ----------------------------------------- */
typedef enum {
    SEL_COVERAGE_UNION = 0,   /* integral of g over the (q-weighted) union (default) */
    SEL_COVERAGE_SUM = 1      /* the paper's literal sum of pulses                  */
} sel_coverage_t;

typedef struct {
    double exposure_s;        /* 0.01   */
    double focal_m;           /* 0.004  */
    double pixel_m;           /* 3.0e-6 */
    double depth_m;           /* 20.0   */
} sel_camera_t;

typedef struct {
    double coverage;          /* 1.0 */
    double blur;              /* 0.3 */
    double throughput;        /* 1.0 */
    double energy;            /* 0.2 */
} sel_weights_t;

#include "select_need.h"     /* the need mode's inputs and capacities */

typedef struct {
    int32_t id;               /* unique, >= 0 */
    double x, y;              /* m, vehicle centre relative to the ego, +x ahead, +y left
                                 (E: Ack/beacon position; X: generated volunteer) */
    int32_t lane;             /* paper mode: occlusion is within a lane */
    double speed_mps;         /* >= 0 (E: Ack/beacon speed) */
    double beta;              /* packet error rate in [0, 1) (E: beacon loss estimate) */
    double mean_delay_ms;     /* E[D_i] >= 0 */
    double tx_power_dbm;
    double demand_bits;       /* >= 0, bits per period */
    int candidate;            /* non-zero: volunteered (Ack arrived) */
    int has_visibility;       /* non-zero: visibility_m below overrides the instance's */
    double visibility_m;      /* > 0 when has_visibility. Paper mode: the visual range
                                 T_i, m. Need mode: the fog visibility at the vehicle, m,
                                 fed to the calibrated reach curve (1e6 = clear) */
    /* Need mode only (defaults in brackets): */
    double heading_deg;       /* camera heading from +x, CCW, deg (0) (E: Ack pose) */
    double hfov_deg;          /* camera horizontal field of view, (0, 180) deg (60) */
    double length_m, width_m; /* footprint for occlusion, > 0 (4.5, 1.8) */
    double frame_delivery;    /* measured share of frame stripes delivered, [0, 1] (0)
                                 (E: reassembly; X: the delivered share of its frames) */
    int32_t frame_count;      /* frames behind frame_delivery, >= 0 (0: prior only) */
} sel_vehicle_t;

typedef struct {
    int32_t slots;            /* sub-channel slots per period, >= 0 (400) */
    double slot_bits;         /* > 0 (1544) */
    double slot_s;            /* > 0 (0.001) */
    double period_s;          /* > 0 (0.1) */
} sel_rb_t;

typedef struct {
    int M;                    /* 0..SEL_MAX_SELECT (3) */
    sel_objective_t objective;/* paper (default) or need */
    double visibility_m;      /* > 0 (60). Paper mode: T, the common visual range.
                                 Need mode: the fog visibility at the ego, m (and the
                                 default of every vehicle); 1e6 or more is clear */
    double decay_per_m;       /* a >= 0 (0.02) */
    sel_coverage_t coverage;  /* union */
    int channel_aware;        /* q_i = 1 - beta_i when set (0) */
    double max_delay_ms;      /* feasibility: mean_delay_ms <= this (100) */
    sel_camera_t camera;
    sel_weights_t weights;    /* each >= 0 */
    double blur_ref_speed_mps;/* > 0 (30) */
    int32_t ego_lane;         /* 0 */
    double ego_speed_mps;     /* 15; need mode: urgency (time to reach) and the ego's
                                 blur; the paper's objectives do not use it */
    int n_vehicles;           /* 0..SEL_MAX_VEHICLES */
    sel_vehicle_t vehicles[SEL_MAX_VEHICLES];
    sel_rb_t rb;
    sel_need_t need;          /* need mode only (select_need.h) */
} sel_instance_t;

/* Fills every field with the contract's defaults (paper objective, need
 * inputs at their defaults, no sidewalks, crossings, sightings) and no vehicles. */
void sel_instance_defaults(sel_instance_t *inst);
/* One vehicle with the per-vehicle defaults (id, x as given; lane 0, y 0,
 * speed 0, beta 0, delay 0, 23 dBm, demand 80000 bits, candidate true,
 * heading 0, hfov 60, 4.5 x 1.8 m, no frames measured). */
void sel_vehicle_defaults(sel_vehicle_t *v, int32_t id, double x);

/* Checks ranges, duplicate ids and capacities. Returns 0, or a negative
 * cp_err_t with a one-line message naming the bad field (e.g.
 * "vehicles[2].beta: 1.2 outside [0, 1)") in err when err != NULL. */
int sel_validate(const sel_instance_t *inst, char *err, size_t errlen);

/* ---- parameters ---------------------------------------------------------- */
typedef enum {
    SEL_ALGO_GA = 0,          /* the paper's method (anytime) */
    SEL_ALGO_EXACT,           /* enumeration / interval DP / branch and bound */
    SEL_ALGO_GREEDY,          /* best marginal gain while positive */
    SEL_ALGO_RANDOM,          /* M feasible candidates uniformly at random */
    SEL_ALGO_NEAREST,         /* smallest x >= 0 (close-car) */
    SEL_ALGO_FARTHEST,        /* largest x (far-car) */
    SEL_ALGO_SLOWEST,         /* smallest speed (slow-car) */
    SEL_ALGO_ENUM             /* exhaustive enumeration (the reference; small N) */
} sel_algo_t;

typedef enum {
    SEL_ALLOC_EXACT = 0,      /* exact separable-concave optimum */
    SEL_ALLOC_GA,             /* GA over integer slot vectors (anytime) */
    SEL_ALLOC_UNIFORM,        /* equal split, remainder to the lowest ids */
    SEL_ALLOC_RANDOM          /* each slot to a uniformly random helper */
} sel_alloc_t;

/* Injected monotonic clock, ns (cp_mono_now in the daemon, a fake in tests). */
typedef int64_t (*sel_clock_fn)(void *ctx);

typedef struct {
    sel_algo_t algo;
    sel_alloc_t alloc;
    int joint;                /* maximise F1 + max_w F2 over S (ga, exact, greedy) */
    uint64_t seed;            /* GA and random baselines. The PRNG is seeded with it at
                                 the start of every solve, so the same seed gives the
                                 same random set: vary it per decision to draw afresh
                                 (sel_cycle_seed) */
    int pop;                  /* GA population, 2..SEL_MAX_POP; 0 = scaled with the
                                 number of feasible candidates (default) */
    int generations;          /* GA generations, >= 1 */
    int64_t deadline_ns;      /* absolute monotonic time; used only with now_ns */
    int64_t margin_ns;        /* stop at deadline - margin (default 20 us) */
    int check_every;          /* evaluations between clock reads, >= 1 (16) */
    sel_clock_fn now_ns;      /* NULL: no deadline, no elapsed time */
    void *clock_ctx;
    int stall_generations;    /* GA: stop after this many generations without a
                                 better best; 0 = run all generations; -1 = scaled
                                 with the number of feasible candidates (default) */
} sel_params_t;

/* algo ga, alloc exact, two-step, seed 1, pop and stall scaled with N,
 * default generations, no clock. */
void sel_params_defaults(sel_params_t *p);

/* A per-decision seed from a run seed and a decision counter (splitmix64 of
 * both): the random baseline draws afresh each cycle, reproducibly per run. */
uint64_t sel_cycle_seed(uint64_t run_seed, uint64_t cycle);

/* ---- workspace (caller-owned, fixed size) ------------------------------- */
#include "select_ws.h"        /* defines sel_workspace_t; its fields are private */

/* ---- result ------------------------------------------------------------- */
typedef struct {
    int n_selected;
    int32_t selected[SEL_MAX_SELECT];   /* ids, sorted ascending */
    int32_t slots[SEL_MAX_SELECT];      /* w_i of selected[k] */
    double F1, f1, f2;                  /* step 1 (f1 in m, f2 in pixels) */
    double F2;                          /* step 2 */
    double F;                           /* F1 + F2 */
    double goodput_bps;                 /* sum zeta_i */
    double energy_j;                    /* sum e_i */
    int64_t evaluations;                /* objective evaluations (both steps) */
    int deadline_hit;                   /* stopped at the deadline: best so far */
    int64_t elapsed_ns;                 /* by the injected clock; -1 without one */
    int select_optimal;                 /* selection proven optimal for its objective */
    int alloc_optimal;                  /* allocation proven optimal for the selection */
    sel_objective_t objective;          /* the instance's */
    /* Need mode (0 in paper mode): */
    double need_covered;                /* G(S), expected covered weight */
    double need_total;                  /* sum_c w_c */
    int grid_cells;                     /* cells with w_c > 0 */
    int grid_dropped;                   /* (helper, cell) pairs beyond SEL_GRID_MAX_ENTRIES */
} sel_result_t;

/* Exhaustive enumeration visits at most this many subsets (else CP_ERR_RANGE). */
#define SEL_ENUM_LIMIT (1L << 22)

/* Solves the instance. Returns 0, or CP_ERR_ARG (NULL pointer, bad params),
 * CP_ERR_RANGE (invalid instance, see sel_validate; exact joint too large
 * to enumerate). Never allocates; reads the clock only through p->now_ns. */
int sel_solve(const sel_instance_t *inst, const sel_params_t *p,
              sel_workspace_t *ws, sel_result_t *res);

/* Evaluates one given selection (vehicle ids, any order, n <= M) and, when
 * slots != NULL, the given allocation (slots[k] for ids[k]); slots == NULL
 * uses the exact allocation. Fills res like sel_solve (evaluations = 1).
 * Returns CP_ERR_RANGE for an invalid instance or an id that is unknown,
 * repeated, not a feasible candidate, or more than M ids or slots. */
int sel_evaluate(const sel_instance_t *inst, const int32_t *ids, int n,
                 const int32_t *slots, sel_workspace_t *ws, sel_result_t *res);

/* Coverage interval I_i = [lo, hi] of vehicle index i (spec section 2, with
 * occlusion by every vehicle and the ego in its lane). Returns 0 or CP_ERR_RANGE. */
int sel_interval(const sel_instance_t *inst, int i, double *lo, double *hi);

/* ---- need mode: the sensor model (select_need.h) ------------------------- */
/* Detection probability of the project's detector for a pedestrian at ground
 * distance d_m from the camera in fog of visibility visibility_m (>= 1e6:
 * clear), blur aside: the calibrated curve of calibration.c. */
double sel_reach_prob(double d_m, double visibility_m);
/* Factor (0..1] by which motion blur scales detection, for a camera moving at
 * rel_speed_mps relative to the watched scene with the given exposure. */
double sel_blur_factor(double rel_speed_mps, double exposure_s, double ped_height_m);
/* p_i at ground point (x, y) for vehicle index i (0..n_vehicles), or for the
 * ego when i == -1: wedge, occlusion by every other vehicle (and the ego),
 * reach, blur. The delivery weight q_i is not included. Returns 0 or
 * CP_ERR_RANGE (bad index, invalid instance). */
int sel_detect_prob(const sel_instance_t *inst, int i, double x, double y, double *p);
/* Is (x, y) hidden from vehicle i's camera (i == -1: the ego's) by another
 * vehicle's footprint? 1, 0, or CP_ERR_RANGE. */
int sel_occluded(const sel_instance_t *inst, int i, double x, double y);
/* q_i of vehicle index i (the formula in select_need.h); -1 for a bad index. */
double sel_delivery_weight(const sel_instance_t *inst, int i);

/* Names for the CLI and logs; parse returns 0 or CP_ERR_UNKNOWN. */
const char *sel_algo_name(sel_algo_t a);
const char *sel_alloc_name(sel_alloc_t a);
const char *sel_objective_name(sel_objective_t o);
int sel_algo_parse(const char *s, sel_algo_t *out);
int sel_alloc_parse(const char *s, sel_alloc_t *out);
int sel_objective_parse(const char *s, sel_objective_t *out);

#endif /* SEL_SELECT_H */
