/* Internals of cp_select shared between its files (not installed). */
#ifndef SEL_PRIV_H
#define SEL_PRIV_H

#include "select.h"

#define SEL_P_MAX_W 0.2               /* P_max of the energy normalisation, W (23 dBm) */
#define SEL_DEFAULT_POP 32
#define SEL_DEFAULT_GENERATIONS 40
#define SEL_DEFAULT_STALL 8
#define SEL_GA_SEED_ABOVE 16          /* more candidates: the GA starts from the greedy set */
#define SEL_DEFAULT_MARGIN_NS 20000
#define SEL_DEFAULT_CHECK_EVERY 16

/* Solve context: everything a solver needs besides the workspace. */
typedef struct {
    const sel_instance_t *inst;
    const sel_params_t *p;
    sel_workspace_t *ws;
    int all_q_one;        /* union coverage reduces to the plain interval union */
    int deadline_hit;
    int64_t ticks;        /* sel_out_of_time calls (one per evaluation attempt) */
    int64_t next_check;   /* ticks value at which to read the clock again */
} sel_ctx_t;

/* instance.c: writes a one-line message to err (if non-NULL), returns code. */
int sel_fail(char *err, size_t errlen, int code, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
int sel_validate_need(const sel_instance_t *inst, char *err, size_t errlen);

/* objective.c */
void sel_prepare(const sel_instance_t *inst, sel_workspace_t *ws);
double sel_cover(const sel_ctx_t *c, uint64_t bits);         /* a * f1 */
double sel_F1(sel_ctx_t *c, uint64_t bits);                  /* counts an evaluation */
double sel_alloc_exact(const sel_ctx_t *c, uint64_t bits, int32_t *w); /* returns F2 */
double sel_F2(const sel_ctx_t *c, uint64_t bits, const int32_t *w);
double sel_value(sel_ctx_t *c, uint64_t bits);              /* F1, or F1 + F2* if joint */
double sel_objective(sel_ctx_t *c, uint64_t bits);          /* sel_value, memoised */
int sel_seen(const sel_ctx_t *c, uint64_t bits);            /* in the memo? */
double sel_f1_metres(sel_ctx_t *c, uint64_t bits);          /* f1 itself, for reports */
void sel_alloc_uniform(const sel_ctx_t *c, uint64_t bits, int32_t *w);
void sel_alloc_random(const sel_ctx_t *c, uint64_t bits, int32_t *w);
/* Deadline: call once per evaluation attempt; true once the injected clock
 * passed deadline - margin (read on the first call, then every check_every
 * calls; sticky). */
int sel_out_of_time(sel_ctx_t *c);
int sel_popcount(uint64_t x);

/* ga.c */
uint64_t sel_ga_select(sel_ctx_t *c);
double sel_ga_alloc(sel_ctx_t *c, uint64_t bits, int32_t *w);

/* exact.c: *optimal is 1 when the result is proven optimal. */
int sel_exact(sel_ctx_t *c, uint64_t *best, int *optimal);
int sel_enumerate(sel_ctx_t *c, uint64_t *best, int *optimal);

/* calibration.c: the reach curve of one fog visibility (p at the measured
 * distances, evaluated at d * dscale; 0 from range_m on). */
#define SEL_REACH_POINTS 9
#define SEL_REACH_BUCKETS_PER_M 1
#define SEL_REACH_BUCKETS 41               /* 0..41 m */
typedef struct {
    double p[SEL_REACH_POINTS];
    double dscale, range_m;
    uint8_t seg[SEL_REACH_BUCKETS];        /* bucket -> segment, to skip the search */
} sel_reach_row_t;
void sel_reach_row(double visibility_m, sel_reach_row_t *row);
extern const double sel_reach_d[SEL_REACH_POINTS];   /* the measured distances, m */
#define SEL_REACH_BLIND_M 3.46                       /* the ground enters the frame */

/* p of the row at camera distance d_m (inline: the need mode's inner loop). */
static inline double sel_reach_row_prob(const sel_reach_row_t *row, double d_m)
{
    if (!(d_m >= 0 && d_m < row->range_m))
        return 0.0;
    const double d = d_m * row->dscale;
    if (!(d > SEL_REACH_BLIND_M) || d >= sel_reach_d[SEL_REACH_POINTS - 1])
        return 0.0;
    if (d < sel_reach_d[0])
        return row->p[0] * (d - SEL_REACH_BLIND_M) / (sel_reach_d[0] - SEL_REACH_BLIND_M);
    int lo = row->seg[(int)(d * SEL_REACH_BUCKETS_PER_M)];   /* then at most a step or two */
    while (sel_reach_d[lo + 1] <= d)
        lo++;
    const double t = (d - sel_reach_d[lo]) / (sel_reach_d[lo + 1] - sel_reach_d[lo]);
    return row->p[lo] + t * (row->p[lo + 1] - row->p[lo]);
}

/* need.c: one camera of the sensor model (the ego's when self == -1). */
typedef struct {
    double x, y, c, s, hl, hw;   /* footprint centre, heading cos/sin, half length/width */
    double rx, ry, lx, ly;       /* camera to its right- and leftmost corners */
    double near2;                /* squared distance from the camera to the footprint */
} sel_occ_t;

typedef struct {
    int self;                    /* vehicle index, -1 = the ego */
    double cx, cy, ux, uy;       /* camera position and heading unit vector */
    double cos_half;             /* cos(hfov / 2) */
    sel_reach_row_t reach;       /* its fog's reach curve (reach.range_m: 0 beyond) */
    double blur;                 /* blur factor of its relative speed */
    int n_occ;
    sel_occ_t occ[SEL_MAX_VEHICLES + 1];
} sel_cam_t;

/* Every footprint once per instance: feet[0] the ego's, feet[j + 1] vehicle j's. */
typedef struct {
    double x, y, c, s, hl, hw, rad;   /* centre, heading cos/sin, half length/width, half diagonal */
} sel_foot_t;
void sel_feet(const sel_instance_t *inst, sel_foot_t *feet);
/* Occluders within the camera's range (every_occluder: all of them). */
void sel_cam_setup(const sel_instance_t *inst, const sel_foot_t *feet, int i, sel_cam_t *cam, int every_occluder);
void sel_cam_init(const sel_instance_t *inst, const sel_foot_t *feet, int i, sel_cam_t *cam);
double sel_cam_prob(const sel_cam_t *cam, double x, double y);
int sel_cam_hidden(const sel_cam_t *cam, double x, double y);

/* need.c: the grid (sel_prepare calls it in need mode) and G. */
void sel_need_prepare(const sel_instance_t *inst, sel_workspace_t *ws);
double sel_need_cover(const sel_ctx_t *c, uint64_t bits);      /* G(S) */
double sel_need_gain(const sel_workspace_t *ws, int k);       /* marginal of k on g_wm */
void sel_need_add(sel_workspace_t *ws, int k, double *save);  /* g_wm *= (1 - r_k); save old (or NULL) */
void sel_need_undo(sel_workspace_t *ws, int k, const double *save);
void sel_need_reset(sel_workspace_t *ws, int k);              /* g_wm = g_w on k's cells */
uint64_t sel_need_greedy(sel_ctx_t *c);

/* baseline.c */
uint64_t sel_greedy(sel_ctx_t *c);
uint64_t sel_baseline(sel_ctx_t *c, sel_algo_t algo);

#endif /* SEL_PRIV_H */
