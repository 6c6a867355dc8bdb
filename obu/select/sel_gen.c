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

static double fog(cp_rng_t *r)
{
    static const double vis[] = {1e6, 100.0, 50.0, 30.0};
    return vis[cp_rng_range(r, 0, 3)];
}

void sel_gen_need_instance(const sel_gen_cfg_t *cfg, cp_rng_t *rng, sel_instance_t *inst)
{
    sel_gen_instance(cfg, rng, inst);
    inst->objective = SEL_OBJECTIVE_NEED;
    sel_need_t *n = &inst->need;
    const double lane_w = 3.5, walk = 1.5;
    const double right = -lane_w / 2, left = lane_w * (cfg->lanes > 0 ? cfg->lanes : 1) - lane_w / 2;
    n->x_min_m = 0.0;
    n->x_max_m = 150.0;
    n->y_min_m = right - walk;
    n->y_max_m = left + walk;
    n->n_sidewalks = 2;
    n->sidewalks[0] = (sel_band_t){right - walk, right, 0.02};
    n->sidewalks[1] = (sel_band_t){left, left + walk, 0.02};
    n->n_crossings = (int)cp_rng_range(rng, 0, 2);
    for (int k = 0; k < n->n_crossings; k++) {
        const double x = uni(rng, 20.0, 140.0);
        n->crossings[k] = (sel_band_t){x - 2.0, x + 2.0, 0.02};
    }
    n->n_sightings = (int)cp_rng_range(rng, 0, 6);
    for (int k = 0; k < n->n_sightings; k++)
        n->sightings[k] = (sel_sighting_t){uni(rng, 0.0, 150.0), uni(rng, right, left), uni(rng, 0.0, 4.0),
                                           uni(rng, 0.3, 1.0)};
    inst->ego_speed_mps = uni(rng, 5.0, 25.0);
    inst->visibility_m = fog(rng);
    for (int i = 0; i < inst->n_vehicles; i++) {
        sel_vehicle_t *v = &inst->vehicles[i];
        v->heading_deg = uni(rng, -3.0, 3.0);
        if (cp_rng_uniform(rng) < 0.3) {
            v->has_visibility = 1;
            v->visibility_m = fog(rng);
        }
        if (cp_rng_uniform(rng) < 0.5) {
            const double d = 1.0 - v->beta + 0.15 * cp_rng_normal(rng);
            v->frame_delivery = d < 0 ? 0.0 : (d > 1 ? 1.0 : d);
            v->frame_count = (int32_t)cp_rng_range(rng, 1, 20);
        }
    }
}
