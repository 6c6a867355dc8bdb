/* Inputs of the need-aware objective (objective mode SEL_OBJECTIVE_NEED,
 * docs/selection.md section 4); included by select.h.
 *
 * The need objective asks "which M helpers deliver the most of what the ego
 * cannot see itself, where pedestrians are likely, weighted by how soon the
 * ego gets there". It is computed on a fixed-capacity grid of cells over the
 * road ahead:
 *
 *   w_c  = urgency(c) * (1 - p_ego(c)) * prior(c)         cell weight
 *   r_ic = q_i * p_i(c)                                    helper i delivers a detection in c
 *   G(S) = sum_c w_c * (1 - prod_{i in S} (1 - r_ic))      expected covered weight
 *   F1   = w_cov * G(S) / sum_c w_c                        (0 when the sum is 0)
 *
 * p_i(c) (and p_ego(c)) is the probability that vehicle i's detector finds a
 * pedestrian standing at the centre of cell c in i's frame:
 *   p_i(c) = [c inside i's camera wedge] * [no known vehicle between i's camera and c]
 *            * reach(distance from i's camera to c, i's fog visibility)
 *            * blur_factor(|speed_i - scene_speed| * exposure / pedestrian height)
 * reach() and blur_factor() are curves measured on cp-world frames with the
 * project's detector (sel_reach_prob, sel_blur_factor in select.h; the numbers
 * and their source are in obu/select/calibration.c).
 *
 * Coordinates: metres, the ego's frame: the ego vehicle's centre at (0, 0),
 * +x ahead along the road, +y to the left; headings in degrees from +x,
 * counter-clockwise (positive = turned left). Every capacity below is a
 * compile-time constant; inputs beyond it are a validation error (named).
 *
 * Who fills what (E = the ego daemon, X = the offline experiment):
 *   grid extents, cell size  E: obu_config (the road the ego cares about);
 *                            X: the episode's road (length ahead, lanes, shoulders).
 *   sidewalks, crossings     E: the map / scenario's static road description;
 *                            X: the episode generator's road layout.
 *   sightings                E: the last fused detections on the ground plane
 *                            (cp-detect FUSED objects, age = now - their capture time);
 *                            X: the previous decision cycles' fused detections.
 *   per-vehicle pose, camera E: helper Acks / beacons (position, heading, speed,
 *                            camera field of view, fog visibility at the helper);
 *                            X: the generated volunteers.
 *   frame_delivery, count    E: reassembly's measured share of each frame's
 *                            stripes that arrived, over the frames behind it;
 *                            X: the delivered share of the frames that helper sent
 *                            in the previous cycles (0 frames: the beacon prior). */
#ifndef SEL_SELECT_NEED_H
#define SEL_SELECT_NEED_H

#include <stdint.h>

/* ---- capacities --------------------------------------------------------- */
#define SEL_GRID_MAX_NX      256    /* cells along x */
#define SEL_GRID_MAX_NY      32     /* cells across the road */
#define SEL_GRID_MAX_CELLS   2048   /* nx * ny */
#define SEL_GRID_MAX_ENTRIES 16384  /* (helper, cell) pairs with r_ic > 0, all helpers */
#define SEL_MAX_SIDEWALKS    4
#define SEL_MAX_CROSSINGS    8
#define SEL_MAX_SIGHTINGS    64     /* = CP_MAX_FUSED */

_Static_assert(SEL_GRID_MAX_CELLS <= SEL_GRID_MAX_NX * SEL_GRID_MAX_NY, "cells fit the extents");
_Static_assert(SEL_GRID_MAX_CELLS <= 65535, "cell index is a uint16_t");

typedef enum {
    SEL_OBJECTIVE_PAPER = 0,  /* the paper's road coverage F1 (coverage - blur) */
    SEL_OBJECTIVE_NEED = 1    /* the need-aware expected covered weight above */
} sel_objective_t;

typedef enum {
    SEL_URGENCY_TIME = 0,     /* exp(-(x_c / max(ego speed, 1 m/s)) / horizon_s) */
    SEL_URGENCY_DISTANCE = 1  /* exp(-decay_per_m * x_c) (the instance's decay_per_m) */
} sel_urgency_t;

/* A band of extra pedestrian density: a sidewalk or shoulder is a band in y
 * (lo_m..hi_m over every x of the grid), a crossing a band in x (over every y). */
typedef struct {
    double lo_m, hi_m;        /* lo_m < hi_m */
    double density_per_m2;    /* expected pedestrians per m^2 added inside, >= 0 */
} sel_band_t;

/* A pedestrian the ego's fusion reported recently. Its expected mass
 * weight * exp(-age_s / memory_s) is spread over the cells as an isotropic
 * Gaussian of sigma = sigma_m + walk_speed * age_s around (x_m, y_m): the
 * older the sighting, the wider and fainter, so the selector keeps looking
 * where that pedestrian may have walked and does not stare at one spot. */
typedef struct {
    double x_m, y_m;          /* ground position now, ego frame */
    double age_s;             /* now - capture time of the frame it came from, >= 0 */
    double weight;            /* expected pedestrians (e.g. fused confidence), >= 0 */
} sel_sighting_t;

typedef struct {
    /* Grid: cells of cell_x_m x cell_y_m covering [x_min_m, x_max_m) x
     * [y_min_m, y_max_m); nx = ceil(span / cell), nx*ny <= SEL_GRID_MAX_CELLS. */
    double x_min_m, x_max_m;      /* 0, 150: the road ahead of the ego */
    double y_min_m, y_max_m;      /* -7, 7: three 3.5 m lanes and shoulders */
    double cell_x_m, cell_y_m;    /* 2, 2 */
    /* Urgency of a cell at distance x_c ahead. */
    sel_urgency_t urgency;        /* time */
    double horizon_s;             /* > 0 (4): time-to-reach scale of SEL_URGENCY_TIME */
    /* The ego's own camera (its fog visibility is the instance's visibility_m,
     * its speed ego_speed_mps). */
    double ego_hfov_deg;          /* (0, 180) (60, cp-world's camera) */
    double ego_length_m, ego_width_m; /* footprint, occludes helpers behind it (4.5, 1.8) */
    /* Camera and scene, shared by all vehicles. */
    double mount_x_m;             /* camera ahead of the vehicle centre (1.2, cp-world) */
    double ped_height_m;          /* > 0 (1.7): blur is measured against it */
    double scene_speed_mps;       /* speed of the watched pedestrians along +x (0) */
    /* Pedestrian prior: base everywhere on the grid, plus bands, plus sightings. */
    double base_density_per_m2;   /* >= 0 (0.002) */
    int n_sidewalks;
    sel_band_t sidewalks[SEL_MAX_SIDEWALKS];
    int n_crossings;
    sel_band_t crossings[SEL_MAX_CROSSINGS];
    int n_sightings;
    sel_sighting_t sightings[SEL_MAX_SIGHTINGS];
    double sighting_sigma_m;      /* > 0 (1.0): position error of a fresh sighting */
    double walk_speed_mps;        /* >= 0 (1.5): how fast a sighting spreads */
    double sighting_memory_s;     /* > 0 (5.0): how fast a sighting fades */
    /* Delivery weight: q_i = (k (1 - beta_i) + n_i d_i) / (k + n_i), the beacon
     * estimate 1 - beta_i as a prior worth k frames, updated by the n_i
     * frames behind the measured frame delivery d_i. */
    double delivery_prior_frames; /* k > 0 (5) */
} sel_need_t;

/* Per-vehicle inputs of the need mode live in sel_vehicle_t (select.h):
 * heading_deg, hfov_deg, length_m, width_m, frame_delivery, frame_count,
 * and the existing x, y, speed_mps, beta, visibility_m (the fog visibility
 * at that vehicle in this mode). */

#endif /* SEL_SELECT_NEED_H */
