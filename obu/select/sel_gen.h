/* Random selection instances with the paper's experiment distributions
 * (section "Simulation": N = 10 volunteers, M = 3, Beta-distributed packet
 * error rates, exponentially distributed mean delays, random positions and
 * speeds). Used by the tests, the benchmark and the experiment driver; the
 * numeric choices the paper leaves open are the defaults below. */
#ifndef SEL_GEN_H
#define SEL_GEN_H

#include "cp_rng.h"
#include "select.h"

typedef struct {
    int n;                    /* volunteers (candidates) (10) */
    int n_other;              /* extra non-candidate vehicles that only occlude (0) */
    int M;                    /* (3) */
    int lanes;                /* lanes 0..lanes-1, ego in lane 0 (3) */
    double x_min, x_max;      /* positions uniform in [x_min, x_max] m (-20, 150) */
    double v_min, v_max;      /* speeds uniform, m/s (5, 30) */
    double beta_mean;         /* Beta(mean * conc, (1 - mean) * conc) (0.2) */
    double beta_conc;         /* (10: Beta(2, 8)) */
    double delay_mean_ms;     /* E[D_i] ~ Exp(mean) (30) */
    double demand_min, demand_max; /* bits per period, uniform (60000, 120000) */
    int slots;                /* rb.slots (200) */
    int channel_aware;        /* (0) */
    sel_coverage_t coverage;  /* (union) */
} sel_gen_cfg_t;

void sel_gen_defaults(sel_gen_cfg_t *cfg);
/* One instance from cfg (instance defaults otherwise), ids 0..n+n_other-1. */
void sel_gen_instance(const sel_gen_cfg_t *cfg, cp_rng_t *rng, sel_instance_t *inst);
/* The same vehicles in need mode, on the road they drive (lanes 3.5 m wide,
 * 1.5 m sidewalks on both sides): grid over x in [0, 150) m, ego speed
 * U(5, 25) m/s, one fog visibility for the scene from {clear, 100, 50, 30} m
 * (a vehicle has its own, from the same set, with probability 0.3), headings
 * U(-3, 3) deg, sidewalks 0.02 pedestrians/m^2, 0-2 crossings 4 m wide at
 * U(20, 140) m with 0.02 /m^2, 0-6 sightings on the road with age U(0, 4) s
 * and weight U(0.3, 1), and for half of the vehicles a measured frame
 * delivery (1 - beta + N(0, 0.15), clamped to [0, 1]) over U{1..20} frames. */
void sel_gen_need_instance(const sel_gen_cfg_t *cfg, cp_rng_t *rng, sel_instance_t *inst);

#endif /* SEL_GEN_H */
