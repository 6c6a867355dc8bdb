/* Instance defaults, validation, visual ranges and the algorithm names
 * (docs/selection.md sections 2 to 4). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "sel_priv.h"

void sel_instance_defaults(sel_instance_t *inst)
{
    memset(inst, 0, sizeof *inst);
    inst->M = 3;
    inst->visibility_m = 60.0;
    inst->decay_per_m = 0.02;
    inst->coverage = SEL_COVERAGE_UNION;
    inst->channel_aware = 0;
    inst->max_delay_ms = 100.0;
    inst->camera = (sel_camera_t){0.01, 0.004, 3.0e-6, 20.0};
    inst->weights = (sel_weights_t){1.0, 0.3, 1.0, 0.2};
    inst->blur_ref_speed_mps = 30.0;
    inst->ego_lane = 0;
    inst->ego_speed_mps = 15.0;
    inst->n_vehicles = 0;
    inst->rb = (sel_rb_t){400, 1544.0, 0.001, 0.1};
    inst->objective = SEL_OBJECTIVE_PAPER;
    sel_need_t *n = &inst->need;
    n->x_min_m = 0.0;
    n->x_max_m = 150.0;
    n->y_min_m = -7.0;
    n->y_max_m = 7.0;
    n->cell_x_m = 2.0;
    n->cell_y_m = 2.0;
    n->urgency = SEL_URGENCY_TIME;
    n->horizon_s = 4.0;
    n->ego_hfov_deg = 60.0;
    n->ego_length_m = 4.5;
    n->ego_width_m = 1.8;
    n->mount_x_m = 1.2;
    n->ped_height_m = 1.7;
    n->scene_speed_mps = 0.0;
    n->base_density_per_m2 = 0.002;
    n->sighting_sigma_m = 1.0;
    n->walk_speed_mps = 1.5;
    n->sighting_memory_s = 5.0;
    n->delivery_prior_frames = 5.0;
}

void sel_vehicle_defaults(sel_vehicle_t *v, int32_t id, double x)
{
    memset(v, 0, sizeof *v);
    v->id = id;
    v->x = x;
    v->tx_power_dbm = 23.0;
    v->demand_bits = 80000.0;
    v->candidate = 1;
    v->heading_deg = 0.0;
    v->hfov_deg = 60.0;
    v->length_m = 4.5;
    v->width_m = 1.8;
    v->frame_delivery = 0.0;
    v->frame_count = 0;
}

int sel_fail(char *err, size_t errlen, int code, const char *fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        (void)vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return code;
}

/* lo <= v < hi or lo <= v <= hi, finite. */
static int in_range(double v, double lo, double hi, int hi_open)
{
    if (!isfinite(v) || v < lo)
        return 0;
    return hi_open ? v < hi : v <= hi;
}

#define BIG 1e12
#define CHECK(cond, ...) do { if (!(cond)) return sel_fail(err, errlen, CP_ERR_RANGE, __VA_ARGS__); } while (0)

int sel_validate(const sel_instance_t *in, char *err, size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!in)
        return sel_fail(err, errlen, CP_ERR_RANGE, "instance: NULL");
    CHECK(in->M >= 0 && in->M <= SEL_MAX_SELECT, "M: %d outside [0, %d]", in->M, SEL_MAX_SELECT);
    CHECK(in->visibility_m > 0 && in->visibility_m <= BIG, "visibility_m: %g not in (0, %g]",
          in->visibility_m, BIG);
    CHECK(in_range(in->decay_per_m, 0, BIG, 0), "decay_per_m: %g negative or not finite", in->decay_per_m);
    CHECK(in->coverage == SEL_COVERAGE_UNION || in->coverage == SEL_COVERAGE_SUM,
          "coverage: unknown value %d", (int)in->coverage);
    CHECK(in->objective == SEL_OBJECTIVE_PAPER || in->objective == SEL_OBJECTIVE_NEED,
          "objective: unknown value %d", (int)in->objective);
    CHECK(in_range(in->max_delay_ms, 0, BIG, 0), "max_delay_ms: %g negative or not finite", in->max_delay_ms);
    CHECK(in->camera.exposure_s > 0 && in->camera.exposure_s <= BIG, "camera.exposure_s: %g not positive", in->camera.exposure_s);
    CHECK(in->camera.focal_m > 0 && in->camera.focal_m <= BIG, "camera.focal_m: %g not positive", in->camera.focal_m);
    CHECK(in->camera.pixel_m > 0 && in->camera.pixel_m <= BIG, "camera.pixel_m: %g not positive", in->camera.pixel_m);
    CHECK(in->camera.depth_m > 0 && in->camera.depth_m <= BIG, "camera.depth_m: %g not positive", in->camera.depth_m);
    CHECK(in_range(in->weights.coverage, 0, BIG, 0), "weights.coverage: %g negative or not finite", in->weights.coverage);
    CHECK(in_range(in->weights.blur, 0, BIG, 0), "weights.blur: %g negative or not finite", in->weights.blur);
    CHECK(in_range(in->weights.throughput, 0, BIG, 0), "weights.throughput: %g negative or not finite", in->weights.throughput);
    CHECK(in_range(in->weights.energy, 0, BIG, 0), "weights.energy: %g negative or not finite", in->weights.energy);
    CHECK(in->blur_ref_speed_mps > 0 && in->blur_ref_speed_mps <= BIG, "blur_ref_speed_mps: %g not positive",
          in->blur_ref_speed_mps);
    CHECK(in_range(in->ego_speed_mps, 0, BIG, 0), "ego.speed_mps: %g negative or not finite", in->ego_speed_mps);
    CHECK(in->n_vehicles >= 0 && in->n_vehicles <= SEL_MAX_VEHICLES, "vehicles: %d vehicles, capacity is %d",
          in->n_vehicles, SEL_MAX_VEHICLES);
    CHECK(in->rb.slots >= 0 && in->rb.slots <= 1000000, "rb.slots: %d outside [0, 1000000]", (int)in->rb.slots);
    CHECK(in->rb.slot_bits > 0 && in->rb.slot_bits <= BIG, "rb.slot_bits: %g not positive", in->rb.slot_bits);
    CHECK(in->rb.slot_s > 0 && in->rb.slot_s <= BIG, "rb.slot_s: %g not positive", in->rb.slot_s);
    CHECK(in->rb.period_s > 0 && in->rb.period_s <= BIG, "rb.period_s: %g not positive", in->rb.period_s);
    for (int i = 0; i < in->n_vehicles; i++) {
        const sel_vehicle_t *v = &in->vehicles[i];
        CHECK(v->id >= 0, "vehicles[%d].id: %d negative", i, (int)v->id);
        for (int j = 0; j < i; j++)
            CHECK(in->vehicles[j].id != v->id, "vehicles[%d].id: duplicate id %d", i, (int)v->id);
        CHECK(in_range(v->x, -BIG, BIG, 0), "vehicles[%d].x: not finite", i);
        CHECK(in_range(v->y, -BIG, BIG, 0), "vehicles[%d].y: not finite", i);
        CHECK(in_range(v->speed_mps, 0, BIG, 0), "vehicles[%d].speed_mps: %g negative or not finite", i, v->speed_mps);
        CHECK(in_range(v->beta, 0, 1, 1), "vehicles[%d].beta: %g outside [0, 1)", i, v->beta);
        CHECK(in_range(v->mean_delay_ms, 0, BIG, 0), "vehicles[%d].mean_delay_ms: %g negative or not finite", i,
              v->mean_delay_ms);
        CHECK(in_range(v->tx_power_dbm, -100, 60, 0), "vehicles[%d].tx_power_dbm: %g outside [-100, 60]", i,
              v->tx_power_dbm);
        CHECK(in_range(v->demand_bits, 0, BIG, 0), "vehicles[%d].demand_bits: %g negative or not finite", i,
              v->demand_bits);
        if (v->has_visibility)
            CHECK(v->visibility_m > 0 && v->visibility_m <= BIG, "vehicles[%d].visibility_m: %g not in (0, %g]", i,
                  v->visibility_m, BIG);
    }
    return in->objective == SEL_OBJECTIVE_NEED ? sel_validate_need(in, err, errlen) : CP_OK;
}

/* The grid and prior of the need mode (select_need.h). */
int sel_validate_need(const sel_instance_t *in, char *err, size_t errlen)
{
    for (int i = 0; i < in->n_vehicles; i++) {
        const sel_vehicle_t *v = &in->vehicles[i];
        CHECK(in_range(v->heading_deg, -360, 360, 0), "vehicles[%d].heading_deg: %g outside [-360, 360]", i,
              v->heading_deg);
        CHECK(v->hfov_deg > 0 && v->hfov_deg < 180, "vehicles[%d].hfov_deg: %g outside (0, 180)", i, v->hfov_deg);
        CHECK(v->length_m > 0 && v->length_m <= 100, "vehicles[%d].length_m: %g outside (0, 100]", i, v->length_m);
        CHECK(v->width_m > 0 && v->width_m <= 100, "vehicles[%d].width_m: %g outside (0, 100]", i, v->width_m);
        CHECK(in_range(v->frame_delivery, 0, 1, 0), "vehicles[%d].frame_delivery: %g outside [0, 1]", i,
              v->frame_delivery);
        CHECK(v->frame_count >= 0, "vehicles[%d].frame_count: %d negative", i, (int)v->frame_count);
    }
    const sel_need_t *n = &in->need;
    CHECK(in_range(n->x_min_m, -BIG, BIG, 0) && in_range(n->x_max_m, -BIG, BIG, 0) && n->x_max_m > n->x_min_m,
          "need.x_max_m: %g not above x_min_m %g", n->x_max_m, n->x_min_m);
    CHECK(in_range(n->y_min_m, -BIG, BIG, 0) && in_range(n->y_max_m, -BIG, BIG, 0) && n->y_max_m > n->y_min_m,
          "need.y_max_m: %g not above y_min_m %g", n->y_max_m, n->y_min_m);
    CHECK(n->cell_x_m > 0 && n->cell_x_m <= BIG, "need.cell_x_m: %g not positive", n->cell_x_m);
    CHECK(n->cell_y_m > 0 && n->cell_y_m <= BIG, "need.cell_y_m: %g not positive", n->cell_y_m);
    const double nx = ceil((n->x_max_m - n->x_min_m) / n->cell_x_m - 1e-9);
    const double ny = ceil((n->y_max_m - n->y_min_m) / n->cell_y_m - 1e-9);
    CHECK(nx <= SEL_GRID_MAX_NX, "need.cell_x_m: %g cells along x, capacity is %d", nx, SEL_GRID_MAX_NX);
    CHECK(ny <= SEL_GRID_MAX_NY, "need.cell_y_m: %g cells across, capacity is %d", ny, SEL_GRID_MAX_NY);
    CHECK(nx * ny <= SEL_GRID_MAX_CELLS, "need: %g x %g cells, capacity is %d", nx, ny, SEL_GRID_MAX_CELLS);
    CHECK(n->urgency == SEL_URGENCY_TIME || n->urgency == SEL_URGENCY_DISTANCE, "need.urgency: unknown value %d",
          (int)n->urgency);
    CHECK(n->horizon_s > 0 && n->horizon_s <= BIG, "need.horizon_s: %g not positive", n->horizon_s);
    CHECK(n->ego_hfov_deg > 0 && n->ego_hfov_deg < 180, "need.ego_hfov_deg: %g outside (0, 180)", n->ego_hfov_deg);
    CHECK(n->ego_length_m > 0 && n->ego_length_m <= 100, "need.ego_length_m: %g outside (0, 100]", n->ego_length_m);
    CHECK(n->ego_width_m > 0 && n->ego_width_m <= 100, "need.ego_width_m: %g outside (0, 100]", n->ego_width_m);
    CHECK(in_range(n->mount_x_m, -100, 100, 0), "need.mount_x_m: %g outside [-100, 100]", n->mount_x_m);
    CHECK(n->ped_height_m > 0 && n->ped_height_m <= 10, "need.ped_height_m: %g outside (0, 10]", n->ped_height_m);
    CHECK(in_range(n->scene_speed_mps, -BIG, BIG, 0), "need.scene_speed_mps: not finite");
    CHECK(in_range(n->base_density_per_m2, 0, BIG, 0), "need.base_density_per_m2: %g negative or not finite",
          n->base_density_per_m2);
    CHECK(n->n_sidewalks >= 0 && n->n_sidewalks <= SEL_MAX_SIDEWALKS, "need.sidewalks: %d, capacity is %d",
          n->n_sidewalks, SEL_MAX_SIDEWALKS);
    CHECK(n->n_crossings >= 0 && n->n_crossings <= SEL_MAX_CROSSINGS, "need.crossings: %d, capacity is %d",
          n->n_crossings, SEL_MAX_CROSSINGS);
    CHECK(n->n_sightings >= 0 && n->n_sightings <= SEL_MAX_SIGHTINGS, "need.sightings: %d, capacity is %d",
          n->n_sightings, SEL_MAX_SIGHTINGS);
    for (int k = 0; k < n->n_sidewalks + n->n_crossings; k++) {
        const int sw = k < n->n_sidewalks;
        const sel_band_t *b = sw ? &n->sidewalks[k] : &n->crossings[k - n->n_sidewalks];
        const int j = sw ? k : k - n->n_sidewalks;
        const char *what = sw ? "sidewalks" : "crossings";
        CHECK(in_range(b->lo_m, -BIG, BIG, 0) && in_range(b->hi_m, -BIG, BIG, 0) && b->hi_m > b->lo_m,
              "need.%s[%d].hi_m: %g not above lo_m %g", what, j, b->hi_m, b->lo_m);
        CHECK(in_range(b->density_per_m2, 0, BIG, 0), "need.%s[%d].density_per_m2: %g negative or not finite", what,
              j, b->density_per_m2);
    }
    for (int k = 0; k < n->n_sightings; k++) {
        const sel_sighting_t *s = &n->sightings[k];
        CHECK(in_range(s->x_m, -BIG, BIG, 0) && in_range(s->y_m, -BIG, BIG, 0), "need.sightings[%d]: not finite", k);
        CHECK(in_range(s->age_s, 0, BIG, 0), "need.sightings[%d].age_s: %g negative or not finite", k, s->age_s);
        CHECK(in_range(s->weight, 0, BIG, 0), "need.sightings[%d].weight: %g negative or not finite", k, s->weight);
    }
    CHECK(n->sighting_sigma_m > 0 && n->sighting_sigma_m <= BIG, "need.sighting_sigma_m: %g not positive",
          n->sighting_sigma_m);
    CHECK(in_range(n->walk_speed_mps, 0, BIG, 0), "need.walk_speed_mps: %g negative or not finite",
          n->walk_speed_mps);
    CHECK(n->sighting_memory_s > 0 && n->sighting_memory_s <= BIG, "need.sighting_memory_s: %g not positive",
          n->sighting_memory_s);
    CHECK(n->delivery_prior_frames > 0 && n->delivery_prior_frames <= BIG,
          "need.delivery_prior_frames: %g not positive", n->delivery_prior_frames);
    return CP_OK;
}

int sel_interval(const sel_instance_t *in, int i, double *lo, double *hi)
{
    if (!in || i < 0 || i >= in->n_vehicles || in->n_vehicles > SEL_MAX_VEHICLES)
        return CP_ERR_RANGE;
    const sel_vehicle_t *v = &in->vehicles[i];
    double gap = INFINITY;
    if (v->lane == in->ego_lane && v->x < 0)
        gap = -v->x;                         /* the ego occludes, at x = 0 */
    for (int j = 0; j < in->n_vehicles; j++) {
        const sel_vehicle_t *o = &in->vehicles[j];
        if (o->lane == v->lane && o->x > v->x && o->x - v->x < gap)
            gap = o->x - v->x;
    }
    double T = v->has_visibility ? v->visibility_m : in->visibility_m;
    double L = T < gap ? T : gap;
    *lo = v->x > 0 ? v->x : 0.0;
    *hi = v->x + L > 0 ? v->x + L : 0.0;
    return CP_OK;
}

static const char *const algo_names[] = {"ga", "exact", "greedy", "random", "nearest", "farthest", "slowest",
                                         "enum"};
static const char *const alloc_names[] = {"exact", "ga", "uniform", "random"};
static const char *const objective_names[] = {"paper", "need"};
#define NELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))

const char *sel_algo_name(sel_algo_t a)
{
    return (int)a >= 0 && (int)a < NELEM(algo_names) ? algo_names[a] : "?";
}

const char *sel_alloc_name(sel_alloc_t a)
{
    return (int)a >= 0 && (int)a < NELEM(alloc_names) ? alloc_names[a] : "?";
}

const char *sel_objective_name(sel_objective_t o)
{
    return (int)o >= 0 && (int)o < NELEM(objective_names) ? objective_names[o] : "?";
}

int sel_objective_parse(const char *s, sel_objective_t *out)
{
    for (int i = 0; s && i < NELEM(objective_names); i++)
        if (strcmp(s, objective_names[i]) == 0) {
            *out = (sel_objective_t)i;
            return CP_OK;
        }
    return CP_ERR_UNKNOWN;
}

int sel_algo_parse(const char *s, sel_algo_t *out)
{
    for (int i = 0; s && i < NELEM(algo_names); i++)
        if (strcmp(s, algo_names[i]) == 0) {
            *out = (sel_algo_t)i;
            return CP_OK;
        }
    return CP_ERR_UNKNOWN;
}

int sel_alloc_parse(const char *s, sel_alloc_t *out)
{
    for (int i = 0; s && i < NELEM(alloc_names); i++)
        if (strcmp(s, alloc_names[i]) == 0) {
            *out = (sel_alloc_t)i;
            return CP_OK;
        }
    return CP_ERR_UNKNOWN;
}
