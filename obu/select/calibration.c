/* The need mode's detector curves, measured on cp-world frames with the
 * project's detector (yolov3-tiny 416 with the corrected second-head mask, as
 * tools/setup.d installs it; IoU 0.5, score 0.25; 640x480, 60 deg hfov, camera
 * 1.5 m high, 1.2 m ahead of the vehicle centre; 5 pedestrians per frame at
 * bearings -20..20 deg; 12 frames x 3 replicas = 180 pedestrians per point).
 *
 * reach(d, V): recall vs ground distance d from the camera, one row per fog
 * visibility V (clear, 100, 50, 30 m). Each entry is marked in the table:
 *   W  the world sweep of tools/world/README.md (tools/world/doc/results_mask123.json:
 *      the clear distance series, and the fog series at 10.47 m and 20 m);
 *   C  tools/experiments/selection_calibrate.sh, the fog points that sweep lacks
 *      (obu/select/doc/reach.json and reach.md, 838 s on this machine);
 *   =  not measured: the clear value. At 10.47 m every fog row measured 1.000
 *      (clear 0.983), and nearer pedestrians are larger with more transmission;
 *   0  not measured: 0, beyond a distance already measured at 0.000 or 0.006.
 * Between entries: linear in d, and linear in 1/V (Koschmieder: the extinction
 * coefficient is 3.912 / V). Beyond 40 m: 0 (clear 0.000 at 40 m). Below the
 * nearest point the pedestrian's feet leave the frame (the ground enters the
 * 46.8 deg vertical field of view 1.5 / tan(23.4 deg) = 3.46 m ahead): recall
 * falls linearly to 0 there (no measurement below 4.71 m). Fog thicker than
 * 30 m: the 30 m row at the distance with the same transmission,
 * p(d, V) = p(d * 30 / V, 30), which is pessimistic (smaller pixels).
 *
 * blur_factor: recall at speed v over recall at rest, from the world sweep's
 * speed series at 10.47 m and 20 m (results_mask123.json "speed"), averaged
 * over the two distances, ratios above 1 (noise) capped at 1. cp-world smears
 * by v T f / z pixels, i.e. by the fixed fraction v T / h of a pedestrian of
 * height h at any distance, so the factor is tabulated against v T / h.
 * Beyond the last point it continues the last segment's slope to 0. */
#include <math.h>
#include <string.h>

#include "sel_priv.h"

#define BLIND_M SEL_REACH_BLIND_M
#define CLEAR_INV_V 0.0

const double sel_reach_d[SEL_REACH_POINTS] = {4.71, 5.0, 7.25, 10.47, 15.7, 20.0, 23.56, 30.0, 40.0};
#define reach_d sel_reach_d
#define N_D SEL_REACH_POINTS
static const double reach_inv_v[] = {CLEAR_INV_V, 1.0 / 100, 1.0 / 50, 1.0 / 30};
#define N_V ((int)(sizeof reach_inv_v / sizeof reach_inv_v[0]))
static const double reach_p[N_V][N_D] = {
    /*          4.71 W  5 W    7.25 W  10.47 W  15.7 W  20 W    23.56 W  30 W   40 W */
    /* clear */ {0.939, 1.000, 1.000, 0.983, 0.911, 0.850, 0.644, 0.133, 0.000},
    /*          =       =      =       W        C       W       C        C      0 */
    /* 100 m */ {0.939, 1.000, 1.000, 1.000, 0.694, 0.544, 0.311, 0.067, 0.000},
    /* 50 m  */ {0.939, 1.000, 1.000, 1.000, 0.767, 0.494, 0.072, 0.000, 0.000},
    /*          =       =      =       W        C       W       0        0      0    */
    /* 30 m  */ {0.939, 1.000, 1.000, 1.000, 0.411, 0.006, 0.000, 0.000, 0.000},
};

/* Blur: v T / h and the factor (speeds 0..30 m/s, T = 10 ms, h = 1.7 m). */
static const double blur_x[] = {0.0, 0.05 / 1.7, 0.10 / 1.7, 0.15 / 1.7, 0.20 / 1.7, 0.25 / 1.7, 0.30 / 1.7};
static const double blur_f[] = {1.0, 1.0, 1.0, 0.9718, 0.8641, 0.7773, 0.6225};
#define N_B ((int)(sizeof blur_x / sizeof blur_x[0]))

_Static_assert(sizeof blur_x == sizeof blur_f, "one factor per point");

void sel_reach_row(double visibility_m, sel_reach_row_t *row)
{
    _Static_assert(N_D == SEL_REACH_POINTS, "the row holds one value per measured distance");
    const double inv = visibility_m > 0 ? 1.0 / visibility_m : (double)INFINITY;
    row->dscale = 1.0;
    if (inv >= reach_inv_v[N_V - 1]) {        /* thicker than the last row: same transmission */
        row->dscale = inv / reach_inv_v[N_V - 1];
        memcpy(row->p, reach_p[N_V - 1], sizeof row->p);
    } else {
        int r = 1;
        while (reach_inv_v[r] < inv)
            r++;
        const double t = (inv - reach_inv_v[r - 1]) / (reach_inv_v[r] - reach_inv_v[r - 1]);
        for (int j = 0; j < N_D; j++)
            row->p[j] = (1 - t) * reach_p[r - 1][j] + t * reach_p[r][j];
    }
    int last = -1;                            /* beyond reach_d[last + 1] the row is 0 */
    for (int j = 0; j < N_D; j++)
        if (row->p[j] > 0)
            last = j;
    const double far = last < 0 ? 0.0 : reach_d[last + 1 < N_D ? last + 1 : N_D - 1];
    row->range_m = isfinite(row->dscale) ? far / row->dscale : 0.0;
    /* seg[b]: the last measured distance at or below the bucket's start */
    _Static_assert(SEL_REACH_BUCKETS > 40 * SEL_REACH_BUCKETS_PER_M, "buckets cover the last distance");
    int j = 0;
    for (int b = 0; b < SEL_REACH_BUCKETS; b++) {
        while (j + 2 < N_D && reach_d[j + 1] <= (double)b / SEL_REACH_BUCKETS_PER_M)
            j++;
        row->seg[b] = (uint8_t)j;
    }
}

double sel_reach_prob(double d_m, double visibility_m)
{
    if (!(d_m >= 0) || !(visibility_m > 0))
        return 0.0;
    sel_reach_row_t row;
    sel_reach_row(visibility_m, &row);
    return sel_reach_row_prob(&row, d_m);
}

double sel_blur_factor(double rel_speed_mps, double exposure_s, double ped_height_m)
{
    if (!(ped_height_m > 0) || !(exposure_s >= 0))
        return 0.0;
    const double x = fabs(rel_speed_mps) * exposure_s / ped_height_m;
    if (!(x > 0))
        return blur_f[0];
    int j = 1;
    while (j < N_B - 1 && blur_x[j] < x)
        j++;
    const double f = blur_f[j - 1] + (x - blur_x[j - 1]) * (blur_f[j] - blur_f[j - 1]) / (blur_x[j] - blur_x[j - 1]);
    return f < 0 ? 0.0 : (f > 1 ? 1.0 : f);
}
