/* Random instances after the paper's section "Simulation"; see sel_gen.h. */
#include "sel_gen.h"

void sel_gen_defaults(sel_gen_cfg_t *cfg)
{
    *cfg = (sel_gen_cfg_t){.n = 10, .n_other = 0, .M = 3, .lanes = 3, .x_min = -20.0, .x_max = 150.0,
                           .v_min = 5.0, .v_max = 30.0, .beta_mean = 0.2, .beta_conc = 10.0,
                           .delay_mean_ms = 30.0, .demand_min = 60000.0, .demand_max = 120000.0,
                           .slots = 200, .channel_aware = 0, .coverage = SEL_COVERAGE_UNION};
}

static double uni(cp_rng_t *r, double lo, double hi)
{
    return lo + (hi - lo) * cp_rng_uniform(r);
}

void sel_gen_instance(const sel_gen_cfg_t *cfg, cp_rng_t *rng, sel_instance_t *inst)
{
    sel_instance_defaults(inst);
    inst->M = cfg->M;
    inst->channel_aware = cfg->channel_aware;
    inst->coverage = cfg->coverage;
    inst->rb.slots = cfg->slots;
    int n = cfg->n + cfg->n_other;
    if (n > SEL_MAX_VEHICLES)
        n = SEL_MAX_VEHICLES;
    inst->n_vehicles = n;
    for (int i = 0; i < n; i++) {
        sel_vehicle_t *v = &inst->vehicles[i];
        sel_vehicle_defaults(v, i, uni(rng, cfg->x_min, cfg->x_max));
        v->lane = cfg->lanes > 1 ? (int32_t)cp_rng_range(rng, 0, cfg->lanes - 1) : 0;
        v->y = 3.5 * v->lane;
        v->speed_mps = uni(rng, cfg->v_min, cfg->v_max);
        double b = cp_rng_beta(rng, cfg->beta_mean * cfg->beta_conc, (1.0 - cfg->beta_mean) * cfg->beta_conc);
        v->beta = b < 0.999 ? b : 0.999;
        v->mean_delay_ms = cp_rng_exponential(rng, cfg->delay_mean_ms);
        v->demand_bits = uni(rng, cfg->demand_min, cfg->demand_max);
        v->candidate = i < cfg->n;
    }
}
