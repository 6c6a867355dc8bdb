/* The need objective (docs/selection.md section 4; select_need.h):
 *  - the sensor model on hand-computed cases: wedge, heading, blind zone,
 *    occlusion by straight and turned footprints and by the ego, blur from
 *    the speed relative to the scene, the delivery weight;
 *  - cell weights on one-cell grids: urgency, bands, a sighting's spread;
 *  - G(S) against a brute-force reference written here (its own wedge test
 *    by angles, its own occlusion test by edge intersection, every cell and
 *    every subset), on random small instances;
 *  - branch and bound equal to enumeration; the GA at N=64, M=8 against the
 *    exact optimum with fixed seeds; no heap in any solve; the baselines'
 *    orders and the random baseline drawing afresh per cycle seed.
 * Seed: SEL_TEST_SEED or 20260611, printed. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sel_gen.h"
#include "select.h"

static sel_instance_t inst;
static sel_workspace_t ws;
static uint64_t seed = 20260611;

#define PI 3.14159265358979323846
#define CLEAR 1e6

#include "heap_count.h"                 /* heap_calls */

static void near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol * (1 + fabs(want))))
        fail_msg("got %.12g, want %.12g", got, want);
}

static sel_vehicle_t *add(int32_t id, double x, double y, double heading_deg)
{
    sel_vehicle_t *v = &inst.vehicles[inst.n_vehicles++];
    sel_vehicle_defaults(v, id, x);
    v->y = y;
    v->heading_deg = heading_deg;
    return v;
}

static int setup(void **state)
{
    (void)state;
    sel_instance_defaults(&inst);
    inst.objective = SEL_OBJECTIVE_NEED;
    inst.visibility_m = CLEAR;
    inst.ego_speed_mps = 0;
    return 0;
}

static double prob(int i, double x, double y)
{
    double p = -1;
    assert_int_equal(sel_detect_prob(&inst, i, x, y, &p), 0);
    return p;
}

/* ---- the calibrated curves (numbers from obu/select/calibration.c's sources) -- */

static void test_reach_curve(void **state)
{
    (void)state;
    near(sel_reach_prob(20.0, 1e9), 0.850, 1e-6);     /* clear, world sweep */
    near(sel_reach_prob(23.56, 100.0), 0.311, 1e-12); /* V 100, selection_calibrate */
    near(sel_reach_prob(15.7, 50.0), 0.767, 1e-12);
    near(sel_reach_prob(20.0, 30.0), 0.006, 1e-12);   /* V 30, world sweep */
    near(sel_reach_prob(17.85, 1e9), (0.911 + 0.850) / 2, 1e-6);       /* linear in d */
    /* V 40 lies 0.375 of the way from 1/50 to 1/30 */
    near(sel_reach_prob(15.7, 40.0), 0.625 * 0.767 + 0.375 * 0.411, 1e-12);
    near(sel_reach_prob(4.0, 1e9), 0.939 * (4.0 - 3.46) / (4.71 - 3.46), 1e-6);   /* feet leave the frame */
    near(sel_reach_prob(3.0, 1e9), 0.0, 0);
    near(sel_reach_prob(40.0, 1e9), 0.0, 0);
    near(sel_reach_prob(45.0, 1e9), 0.0, 0);
    near(sel_reach_prob(7.85, 15.0), 0.411, 1e-12);   /* thicker fog: 30 m row at 2 d */
    near(sel_reach_prob(12.0, 30.0), 1.0 + (12.0 - 10.47) / (15.7 - 10.47) * (0.411 - 1.0), 1e-12);
    near(sel_reach_prob(-1.0, 30.0), 0.0, 0);
    near(sel_reach_prob(10.0, 0.0), 0.0, 0);
    near(sel_blur_factor(0.0, 0.01, 1.7), 1.0, 0);
    near(sel_blur_factor(10.0, 0.01, 1.7), 1.0, 1e-12);
    near(sel_blur_factor(17.5, 0.01, 1.7), (0.9718 + 0.8641) / 2, 1e-12);
    near(sel_blur_factor(-17.5, 0.01, 1.7), (0.9718 + 0.8641) / 2, 1e-12);   /* either way */
    near(sel_blur_factor(35.0, 0.01, 1.7), 0.6225 - (0.7773 - 0.6225), 1e-12);
    near(sel_blur_factor(60.0, 0.01, 1.7), 0.0, 0);
    near(sel_blur_factor(20.0, 0.02, 3.4), 0.8641, 1e-12);                   /* v T / h */
}

/* ---- the sensor model, by hand --------------------------------------------- */

/* Helper at (20, 0) looking along +x, hfov 60: its camera is at (21.2, 0).
 * (30, 5) is 29.6 deg off its axis (inside), (30, 5.5) 32.0 deg (outside). */
static void test_wedge(void **state)
{
    (void)state;
    add(1, 20.0, 0.0, 0.0);
    near(prob(0, 30.0, 5.0), sel_reach_prob(hypot(8.8, 5.0), CLEAR), 1e-12);
    assert_true(prob(0, 30.0, 5.0) > 0.5);
    near(prob(0, 30.0, 5.5), 0.0, 0);
    near(prob(0, 15.0, 0.0), 0.0, 0);                 /* behind the camera */
    near(prob(0, 23.2, 0.0), 0.0, 0);                 /* 2 m: feet below the frame */
    /* turned left by 90 deg: camera at (20, 1.2), looking along +y */
    inst.vehicles[0].heading_deg = 90.0;
    near(prob(0, 20.0, 11.2), sel_reach_prob(10.0, CLEAR), 1e-12);
    near(prob(0, 30.0, 0.0), 0.0, 0);
    /* a narrower camera: 20 deg hfov keeps (23, 11.2) (10.3 deg off) out */
    inst.vehicles[0].hfov_deg = 20.0;
    near(prob(0, 23.0, 11.2), 0.0, 0);
    near(prob(0, 21.0, 11.2), sel_reach_prob(hypot(1.0, 10.0), CLEAR), 1e-12);
}

/* Helper A at (10, 0) (camera (11.2, 0)), car B 4.5 x 1.8 m at (20, 0):
 * the segment to (30, 2) passes y = 0.697 at B's rear x = 17.75 (inside
 * |y| <= 0.9): hidden; to (30, 3) it passes y = 1.045 there and 1.763 at its
 * front: seen. Turned by 90 deg, B spans y -2.25..2.25 at x 19.1..20.9 and
 * the segment to (30, 3) crosses x = 19.1 at y = 1.26: hidden. */
static void test_occlusion(void **state)
{
    (void)state;
    add(1, 10.0, 0.0, 0.0);
    sel_vehicle_t *b = add(2, 20.0, 0.0, 0.0);
    b->candidate = 0;                                 /* non-candidates occlude too */
    assert_int_equal(sel_occluded(&inst, 0, 30.0, 0.0), 1);
    assert_int_equal(sel_occluded(&inst, 0, 30.0, 2.0), 1);
    assert_int_equal(sel_occluded(&inst, 0, 30.0, 3.0), 0);
    near(prob(0, 30.0, 2.0), 0.0, 0);
    near(prob(0, 30.0, 3.0), sel_reach_prob(hypot(18.8, 3.0), CLEAR), 1e-12);
    assert_int_equal(sel_occluded(&inst, 0, 16.0, 0.0), 0);   /* in front of B */
    b->heading_deg = 90.0;
    assert_int_equal(sel_occluded(&inst, 0, 30.0, 3.0), 1);
    assert_int_equal(sel_occluded(&inst, 0, 30.0, 6.0), 0);   /* y 2.52 at x 19.1: passes */
    /* the ego's own view: B (turned back) hides (30, 0) from the ego's camera */
    b->heading_deg = 0.0;
    inst.vehicles[0].x = -30.0;                       /* A out of the ego's way */
    assert_int_equal(sel_occluded(&inst, -1, 30.0, 0.0), 1);
    assert_int_equal(sel_occluded(&inst, -1, 30.0, 4.0), 0);
    /* the ego occludes a helper behind it: A at (-10, 0), camera (-8.8, 0) */
    inst.vehicles[0].x = -10.0;
    assert_int_equal(sel_occluded(&inst, 0, 10.0, 0.0), 1);
    assert_int_equal(sel_occluded(&inst, 0, 10.0, 4.0), 0);   /* y 1.39 at the ego's rear */
    near(prob(0, 10.0, 0.0), 0.0, 0);
    assert_int_equal(sel_occluded(&inst, 5, 0, 0), CP_ERR_RANGE);
}

/* Blur scales detection by the factor of the speed relative to the scene. */
static void test_blur_and_delivery(void **state)
{
    (void)state;
    sel_vehicle_t *v = add(1, 0.0, 3.5, 0.0);
    v->speed_mps = 20.0;
    const double still = sel_reach_prob(10.0, CLEAR);
    const double f20 = sel_blur_factor(20.0, 0.01, 1.7);
    near(f20, 0.8641, 1e-12);                         /* calibration.c's point at 20 m/s */
    near(prob(0, 1.2, 3.5), 0.0, 0);                  /* at the camera: no detection */
    near(prob(0, 11.2, 3.5), still * f20, 1e-12);     /* camera (1.2, 3.5), 10 m ahead */
    inst.need.scene_speed_mps = 20.0;                 /* the scene moves with it */
    near(prob(0, 11.2, 3.5), still, 1e-12);
    inst.need.scene_speed_mps = 0.0;
    v->heading_deg = 180.0;                           /* the other way: camera (-1.2, 3.5) */
    near(prob(0, -11.2, 3.5), still * f20, 1e-12);
    near(prob(0, 11.2, 3.5), 0.0, 0);
    /* q = (k (1 - beta) + n d) / (k + n): k 5, beta 0.2, 15 frames at 0.5 */
    v->beta = 0.2;
    near(sel_delivery_weight(&inst, 0), 0.8, 1e-12);  /* no frames: the beacon prior */
    v->frame_count = 15;
    v->frame_delivery = 0.5;
    near(sel_delivery_weight(&inst, 0), (5 * 0.8 + 15 * 0.5) / 20.0, 1e-12);
    near(sel_delivery_weight(&inst, 1), -1.0, 0);
}

/* ---- cell weights on one-cell grids ----------------------------------------- */

static double total(void)
{
    sel_result_t r;
    assert_int_equal(sel_evaluate(&inst, NULL, 0, NULL, &ws, &r), 0);
    return r.need_total;
}

static void one_cell(double x0, double y0, double cx, double cy)
{
    inst.need.x_min_m = x0;
    inst.need.x_max_m = x0 + cx;
    inst.need.y_min_m = y0;
    inst.need.y_max_m = y0 + cy;
    inst.need.cell_x_m = cx;
    inst.need.cell_y_m = cy;
}

static void test_cell_weight(void **state)
{
    (void)state;
    /* A cell 40..44 x -1..1 the ego cannot see (clear: 40 m is beyond its reach). */
    one_cell(40.0, -1.0, 4.0, 2.0);
    inst.need.base_density_per_m2 = 0.25;             /* 2 pedestrians in 8 m^2 */
    inst.ego_speed_mps = 10.0;
    near(total(), 2.0 * exp(-(42.0 / 10.0) / 4.0), 1e-12);
    inst.ego_speed_mps = 0.5;                         /* below 1 m/s counts as 1 m/s */
    near(total(), 2.0 * exp(-42.0 / 4.0), 1e-12);
    inst.need.urgency = SEL_URGENCY_DISTANCE;
    near(total(), 2.0 * exp(-0.02 * 42.0), 1e-12);
    /* bands: a sidewalk over y 0.5..3 adds 0.1/m^2 on 0.5 x 4 m, a crossing
     * over x 43..50 adds 0.3/m^2 on 1 x 2 m */
    inst.need.n_sidewalks = 1;
    inst.need.sidewalks[0] = (sel_band_t){0.5, 3.0, 0.1};
    inst.need.n_crossings = 1;
    inst.need.crossings[0] = (sel_band_t){43.0, 50.0, 0.3};
    near(total(), (2.0 + 0.2 + 0.6) * exp(-0.02 * 42.0), 1e-12);
    /* a sighting at the cell's corner (40, -1), age 2 s: sigma 1 + 1.5 * 2 = 4 m,
     * mass 0.8 exp(-2 / 5), a quarter-plane share of each axis */
    inst.need.n_crossings = inst.need.n_sidewalks = 0;
    inst.need.base_density_per_m2 = 0;
    inst.need.n_sightings = 1;
    inst.need.sightings[0] = (sel_sighting_t){40.0, -1.0, 2.0, 0.8};
    const double fx = 0.5 * erf(4.0 / (4.0 * sqrt(2.0))), fy = 0.5 * erf(2.0 / (4.0 * sqrt(2.0)));
    near(total(), 0.8 * exp(-2.0 / 5.0) * fx * fy * exp(-0.02 * 42.0), 1e-9);
    /* behind the ego: no urgency */
    inst.need.sightings[0].x_m = -10.0;
    one_cell(-12.0, -1.0, 4.0, 2.0);
    near(total(), 0.0, 0);
    /* what the ego sees itself: a cell centred 10 m ahead of its camera in clear air */
    inst.need.n_sightings = 0;
    inst.need.base_density_per_m2 = 1.0;
    one_cell(1.2 + 10.0 - 0.5, -0.5, 1.0, 1.0);
    near(total(), (1.0 - sel_reach_prob(10.0, CLEAR)) * exp(-0.02 * 11.2), 1e-12);
    inst.visibility_m = 20.0;                         /* its fog: it sees less, needs more */
    near(total(), (1.0 - sel_reach_prob(10.0, 20.0)) * exp(-0.02 * 11.2), 1e-12);
}

/* ---- G(S) against a brute-force reference ---------------------------------- */

/* Segments p-q and a-b properly intersect or touch. */
static int seg_cross(double px, double py, double qx, double qy, double ax, double ay, double bx, double by)
{
    const double d1 = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
    const double d2 = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax);
    const double d3 = (qx - px) * (ay - py) - (qy - py) * (ax - px);
    const double d4 = (qx - px) * (by - py) - (qy - py) * (bx - px);
    return ((d1 <= 0 && d2 >= 0) || (d1 >= 0 && d2 <= 0)) && ((d3 <= 0 && d4 >= 0) || (d3 >= 0 && d4 <= 0));
}

/* Footprint j (-1: the ego) as its 4 corners. */
static void corners(int j, double *cx, double *cy)
{
    double x = 0, y = 0, h = 0, L = inst.need.ego_length_m, W = inst.need.ego_width_m;
    if (j >= 0) {
        x = inst.vehicles[j].x;
        y = inst.vehicles[j].y;
        h = inst.vehicles[j].heading_deg * PI / 180;
        L = inst.vehicles[j].length_m;
        W = inst.vehicles[j].width_m;
    }
    const double sl[4] = {1, 1, -1, -1}, sw[4] = {1, -1, -1, 1};
    for (int k = 0; k < 4; k++) {
        cx[k] = x + sl[k] * L / 2 * cos(h) - sw[k] * W / 2 * sin(h);
        cy[k] = y + sl[k] * L / 2 * sin(h) + sw[k] * W / 2 * cos(h);
    }
}

static int inside(int j, double px, double py)
{
    double cx[4], cy[4];
    corners(j, cx, cy);
    int pos = 0, neg = 0;
    for (int k = 0; k < 4; k++) {
        const double c = (cx[(k + 1) % 4] - cx[k]) * (py - cy[k]) - (cy[(k + 1) % 4] - cy[k]) * (px - cx[k]);
        pos += c > 0;
        neg += c < 0;
    }
    return !(pos && neg);
}

static long ref_hidden;        /* in a wedge, within reach, but occluded */

/* Vehicle i's (-1: the ego's) probability at (px, py), independently. */
static double ref_prob(int i, double px, double py)
{
    double x = 0, y = 0, h = 0, speed = inst.ego_speed_mps, hfov = inst.need.ego_hfov_deg, vis = inst.visibility_m;
    if (i >= 0) {
        const sel_vehicle_t *v = &inst.vehicles[i];
        x = v->x;
        y = v->y;
        h = v->heading_deg * PI / 180;
        speed = v->speed_mps;
        hfov = v->hfov_deg;
        vis = v->has_visibility ? v->visibility_m : vis;
    }
    const double camx = x + inst.need.mount_x_m * cos(h), camy = y + inst.need.mount_x_m * sin(h);
    const double p_reach = sel_reach_prob(hypot(px - camx, py - camy), vis);
    double off = atan2(py - camy, px - camx) - h;     /* bearing off the axis */
    off = atan2(sin(off), cos(off));
    if (fabs(off) > hfov * PI / 360)
        return 0.0;
    for (int j = -1; j < inst.n_vehicles; j++) {
        if (j == i || inside(j, camx, camy))
            continue;
        double cx[4], cy[4];
        corners(j, cx, cy);
        int hit = inside(j, px, py);
        for (int k = 0; k < 4 && !hit; k++)
            hit = seg_cross(camx, camy, px, py, cx[k], cy[k], cx[(k + 1) % 4], cy[(k + 1) % 4]);
        if (hit) {
            ref_hidden += p_reach > 0;
            return 0.0;
        }
    }
    const double vx = speed * cos(h) - inst.need.scene_speed_mps, vy = speed * sin(h);
    return p_reach * sel_blur_factor(hypot(vx, vy), inst.camera.exposure_s, inst.need.ped_height_m);
}

#define REF_MAX_CELLS 400
static double ref_w[REF_MAX_CELLS], ref_r[SEL_MAX_VEHICLES][REF_MAX_CELLS];

static double ref_overlap(double a0, double a1, double b0, double b1)
{
    const double lo = fmax(a0, b0), hi = fmin(a1, b1);
    return hi > lo ? hi - lo : 0.0;
}

/* Cell weights and r of every vehicle, every cell; returns the cell count. */
static int ref_grid(void)
{
    const sel_need_t *n = &inst.need;
    const int nx = (int)lround((n->x_max_m - n->x_min_m) / n->cell_x_m);
    const int ny = (int)lround((n->y_max_m - n->y_min_m) / n->cell_y_m);
    assert_true(nx * ny <= REF_MAX_CELLS);
    int c = 0;
    for (int ix = 0; ix < nx; ix++)
        for (int iy = 0; iy < ny; iy++, c++) {
            const double x0 = n->x_min_m + ix * n->cell_x_m, x1 = x0 + n->cell_x_m;
            const double y0 = n->y_min_m + iy * n->cell_y_m, y1 = y0 + n->cell_y_m;
            const double xc = (x0 + x1) / 2, yc = (y0 + y1) / 2;
            double prior = n->base_density_per_m2 * n->cell_x_m * n->cell_y_m;
            for (int k = 0; k < n->n_sidewalks; k++)
                prior += n->sidewalks[k].density_per_m2 * n->cell_x_m *
                         ref_overlap(y0, y1, n->sidewalks[k].lo_m, n->sidewalks[k].hi_m);
            for (int k = 0; k < n->n_crossings; k++)
                prior += n->crossings[k].density_per_m2 * n->cell_y_m *
                         ref_overlap(x0, x1, n->crossings[k].lo_m, n->crossings[k].hi_m);
            for (int k = 0; k < n->n_sightings; k++) {
                const sel_sighting_t *s = &n->sightings[k];
                const double sg = n->sighting_sigma_m + n->walk_speed_mps * s->age_s;
                const double Fx = 0.5 * (erf((x1 - s->x_m) / (sg * sqrt(2))) - erf((x0 - s->x_m) / (sg * sqrt(2))));
                const double Fy = 0.5 * (erf((y1 - s->y_m) / (sg * sqrt(2))) - erf((y0 - s->y_m) / (sg * sqrt(2))));
                prior += s->weight * exp(-s->age_s / n->sighting_memory_s) * Fx * Fy;
            }
            const double tt = xc / fmax(inst.ego_speed_mps, 1.0);
            const double u = xc < 0 ? 0 : n->urgency == SEL_URGENCY_TIME ? exp(-tt / n->horizon_s)
                                                                          : exp(-inst.decay_per_m * xc);
            ref_w[c] = u * (1 - ref_prob(-1, xc, yc)) * prior;
            for (int i = 0; i < inst.n_vehicles; i++) {
                const sel_vehicle_t *v = &inst.vehicles[i];
                const double k = n->delivery_prior_frames;
                const double q = (k * (1 - v->beta) + v->frame_count * v->frame_delivery) / (k + v->frame_count);
                ref_r[i][c] = q * ref_prob(i, xc, yc);
            }
        }
    return c;
}

static void small_need_instance(cp_rng_t *rng)
{
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = (int)cp_rng_range(rng, 1, 7);
    cfg.n_other = (int)cp_rng_range(rng, 0, 2);
    cfg.M = (int)cp_rng_range(rng, 1, 3);
    cfg.x_min = -10.0;
    cfg.x_max = 50.0;
    sel_gen_need_instance(&cfg, rng, &inst);
    sel_need_t *n = &inst.need;
    n->x_min_m = -4.0;                                /* cells behind the ego too */
    n->x_max_m = 76.0;
    n->cell_x_m = 4.0;
    n->y_min_m = -4.0;
    n->y_max_m = 11.0;
    n->cell_y_m = 1.5;
    n->urgency = cp_rng_uniform(rng) < 0.5 ? SEL_URGENCY_TIME : SEL_URGENCY_DISTANCE;
    n->n_sightings = (int)cp_rng_range(rng, 0, 4);
    for (int k = 0; k < n->n_sightings; k++)
        n->sightings[k] = (sel_sighting_t){-5 + 70 * cp_rng_uniform(rng), -3 + 12 * cp_rng_uniform(rng),
                                           3 * cp_rng_uniform(rng), 0.2 + cp_rng_uniform(rng)};
    for (int i = 0; i < inst.n_vehicles; i++) {      /* turned cameras, crowded lanes */
        sel_vehicle_t *v = &inst.vehicles[i];
        v->heading_deg = -40 + 80 * cp_rng_uniform(rng);
        v->hfov_deg = 40 + 60 * cp_rng_uniform(rng);
        v->speed_mps = 30 * cp_rng_uniform(rng);
        v->mean_delay_ms = 0;
    }
}

static void test_bruteforce(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    int positive = 0;
    ref_hidden = 0;
    for (int it = 0; it < 60; it++) {
        small_need_instance(&rng);
        const int nc = ref_grid();
        double W = 0;
        for (int c = 0; c < nc; c++)
            W += ref_w[c];
        int32_t cand[SEL_MAX_VEHICLES];
        int idx[SEL_MAX_VEHICLES], n = 0;
        for (int i = 0; i < inst.n_vehicles; i++)
            if (inst.vehicles[i].candidate) {
                cand[n] = inst.vehicles[i].id;
                idx[n++] = i;
            }
        double best = 0;
        for (uint32_t mask = 0; mask < (1u << n); mask++) {
            if (__builtin_popcount(mask) > inst.M)
                continue;
            int32_t ids[SEL_MAX_SELECT];
            int m = 0;
            double G = 0;
            for (int c = 0; c < nc; c++) {
                double miss = 1;
                for (int k = 0; k < n; k++)
                    if (mask >> k & 1)
                        miss *= 1 - ref_r[idx[k]][c];
                G += ref_w[c] * (1 - miss);
            }
            for (int k = 0; k < n; k++)
                if (mask >> k & 1)
                    ids[m++] = cand[k];
            sel_result_t r;
            assert_int_equal(sel_evaluate(&inst, ids, m, NULL, &ws, &r), 0);
            near(r.need_total, W, 1e-9);
            near(r.need_covered, G, 1e-6);
            near(r.F1, W > 0 ? G / W : 0, 1e-6);
            positive += G > 1e-6;
            best = fmax(best, W > 0 ? G / W : 0);
        }
        sel_params_t p;
        sel_params_defaults(&p);
        p.algo = SEL_ALGO_EXACT;
        sel_result_t r;
        assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
        near(r.F1, best, 1e-6);
        assert_true(r.select_optimal);
    }
    assert_true(positive > 100);                      /* the cases are not all empty */
    assert_true(ref_hidden > 50);                     /* and occlusion is exercised */
}

/* ---- solvers --------------------------------------------------------------- */

static double solve(sel_algo_t algo, uint64_t s, sel_result_t *r)
{
    sel_params_t p;
    sel_params_defaults(&p);
    p.algo = algo;
    p.seed = s;
    assert_int_equal(sel_solve(&inst, &p, &ws, r), 0);
    return r->F1;
}

static void test_bnb_equals_enumeration(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, seed + 1);
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    for (int it = 0; it < 150; it++) {
        cfg.n = it < 100 ? 10 : 14;
        cfg.M = it < 100 ? 3 : 4;
        cfg.n_other = it % 3;
        sel_gen_need_instance(&cfg, &rng, &inst);
        sel_result_t a, b, g;
        const double fa = solve(SEL_ALGO_EXACT, 1, &a), fb = solve(SEL_ALGO_ENUM, 1, &b);
        near(fa, fb, 1e-9);
        assert_true(a.select_optimal && b.select_optimal);
        assert_true(solve(SEL_ALGO_GREEDY, 1, &g) <= fa + 1e-12);
        assert_true(solve(SEL_ALGO_GA, 1, &g) <= fa + 1e-12);
        assert_true(solve(SEL_ALGO_RANDOM, (uint64_t)it, &g) <= fa + 1e-12);
    }
}

/* N=64, M=8: the GA with its defaults (no flags, no deadline) against branch
 * and bound, 12 instances with fixed seeds: mean ratio >= 99.5 %. */
static void test_ga_n64(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, 64);
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = 64;
    cfg.M = 8;
    cfg.x_max = 400.0;
    double sum = 0, worst = 1;
    const int runs = 12;
    for (int it = 0; it < runs; it++) {
        sel_gen_need_instance(&cfg, &rng, &inst);
        sel_result_t e, g;
        const double opt = solve(SEL_ALGO_EXACT, 1, &e);
        assert_true(e.select_optimal);
        const double got = solve(SEL_ALGO_GA, (uint64_t)it + 1, &g);
        assert_true(got <= opt + 1e-12);
        sum += opt > 0 ? got / opt : 1;
        worst = fmin(worst, opt > 0 ? got / opt : 1);
    }
    printf("need GA / exact at N=64, M=8: mean %.6f, worst %.6f over %d\n", sum / runs, worst, runs);
    assert_true(sum / runs >= 0.995);
}

static void test_no_heap(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, 5);
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = 20;
    cfg.M = 4;
    sel_gen_need_instance(&cfg, &rng, &inst);
    for (sel_algo_t a = SEL_ALGO_GA; a <= SEL_ALGO_ENUM; a++)
        for (int joint = 0; joint < 2; joint++) {
            if (joint && a == SEL_ALGO_EXACT)
                continue;                             /* = enumeration */
            sel_params_t p;
            sel_params_defaults(&p);
            p.algo = a;
            p.joint = joint;
            p.alloc = joint ? SEL_ALLOC_GA : SEL_ALLOC_EXACT;
            sel_result_t r;
            const long before = heap_calls;
            assert_int_equal(sel_solve(&inst, &p, &ws, &r), 0);
            assert_int_equal(heap_calls, before);
        }
}

/* ---- baselines ------------------------------------------------------------- */

static void test_baseline_orders(void **state)
{
    (void)state;
    const double xs[] = {50, -5, 12, 80, 30, 3};
    const double vs[] = {9, 2, 25, 4, 7, 1};
    for (int i = 0; i < 6; i++)
        add(10 + i, xs[i], 3.5 * (i % 3), 0)->speed_mps = vs[i];
    inst.M = 3;
    sel_result_t r;
    (void)solve(SEL_ALGO_NEAREST, 1, &r);             /* x >= 0, nearest first: 3, 12, 30 */
    assert_int_equal(r.n_selected, 3);
    assert_int_equal(r.selected[0], 12);
    assert_int_equal(r.selected[1], 14);
    assert_int_equal(r.selected[2], 15);
    (void)solve(SEL_ALGO_FARTHEST, 1, &r);            /* 80, 50, 30 */
    assert_int_equal(r.selected[0], 10);
    assert_int_equal(r.selected[1], 13);
    assert_int_equal(r.selected[2], 14);
    (void)solve(SEL_ALGO_SLOWEST, 1, &r);             /* 1, 2, 4 m/s */
    assert_int_equal(r.selected[0], 11);
    assert_int_equal(r.selected[1], 13);
    assert_int_equal(r.selected[2], 15);
    inst.M = 1;
    (void)solve(SEL_ALGO_NEAREST, 1, &r);
    assert_int_equal(r.selected[0], 15);
}

/* The random baseline: the same seed gives the same set; per-cycle seeds
 * draw afresh, and over 600 cycles every one of 10 candidates is picked
 * close to M / N = 0.3 of the time (binomial sd 0.019: within 0.09). */
static void test_random_fresh(void **state)
{
    (void)state;
    for (int i = 0; i < 10; i++)
        add(i, 10.0 * i, 0, 0);
    inst.M = 3;
    sel_result_t a, b;
    (void)solve(SEL_ALGO_RANDOM, 77, &a);
    (void)solve(SEL_ALGO_RANDOM, 77, &b);
    assert_memory_equal(a.selected, b.selected, sizeof a.selected[0] * 3);
    int count[10] = {0}, changed = 0;
    int32_t prev[3] = {-1, -1, -1};
    for (uint64_t cyc = 0; cyc < 600; cyc++) {
        (void)solve(SEL_ALGO_RANDOM, sel_cycle_seed(99, cyc), &a);
        assert_int_equal(a.n_selected, 3);
        for (int k = 0; k < 3; k++)
            count[a.selected[k]]++;
        changed += memcmp(prev, a.selected, sizeof prev) != 0;
        memcpy(prev, a.selected, sizeof prev);
    }
    for (int i = 0; i < 10; i++)
        assert_true(fabs(count[i] / 600.0 - 0.3) < 0.09);
    assert_true(changed > 500);
    assert_true(sel_cycle_seed(99, 0) != sel_cycle_seed(99, 1));
    assert_true(sel_cycle_seed(99, 0) != sel_cycle_seed(98, 0));
}

static void test_validate_need(void **state)
{
    (void)state;
    char err[160];
    add(1, 10, 0, 0);
    assert_int_equal(sel_validate(&inst, err, sizeof err), 0);
    inst.need.cell_x_m = 0.1;                         /* 1500 cells along x */
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "need.cell_x_m"));
    inst.need.cell_x_m = 2.0;
    inst.vehicles[0].hfov_deg = 180.0;
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "vehicles[0].hfov_deg"));
    inst.vehicles[0].hfov_deg = 60.0;
    inst.vehicles[0].frame_delivery = 1.5;
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "frame_delivery"));
    inst.vehicles[0].frame_delivery = 0.5;
    inst.need.n_sightings = SEL_MAX_SIGHTINGS + 1;
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "need.sightings"));
    inst.need.n_sightings = 1;
    inst.need.sightings[0].age_s = -1;
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "need.sightings[0].age_s"));
    inst.need.n_sightings = 0;
    inst.need.n_sidewalks = 1;
    inst.need.sidewalks[0] = (sel_band_t){2.0, 1.0, 0.1};
    assert_int_equal(sel_validate(&inst, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "need.sidewalks[0].hi_m"));
    /* in paper mode the need inputs are not looked at */
    inst.objective = SEL_OBJECTIVE_PAPER;
    assert_int_equal(sel_validate(&inst, err, sizeof err), 0);
}

int main(void)
{
    const char *env = getenv("SEL_TEST_SEED");
    if (env)
        seed = strtoull(env, NULL, 10);
    printf("test_select_need: seed %llu\n", (unsigned long long)seed);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_reach_curve, setup),
        cmocka_unit_test_setup(test_wedge, setup),
        cmocka_unit_test_setup(test_occlusion, setup),
        cmocka_unit_test_setup(test_blur_and_delivery, setup),
        cmocka_unit_test_setup(test_cell_weight, setup),
        cmocka_unit_test_setup(test_bruteforce, setup),
        cmocka_unit_test_setup(test_bnb_equals_enumeration, setup),
        cmocka_unit_test_setup(test_ga_n64, setup),
        cmocka_unit_test_setup(test_no_heap, setup),
        cmocka_unit_test_setup(test_baseline_orders, setup),
        cmocka_unit_test_setup(test_random_fresh, setup),
        cmocka_unit_test_setup(test_validate_need, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
