/* The need mode (docs/selection.md section 4; inputs in select_need.h):
 * the sensor model of one camera (wedge, occlusion, reach, blur), the cell
 * weights of the road grid, the per-candidate coverage entries, and the
 * expected covered weight G(S) with its incremental marginal gains (greedy,
 * branch and bound).
 *
 * G(S) = sum_c w_c (1 - prod_{i in S} (1 - r_ic)) is evaluated member by
 * member: adding i to a set whose cells carry wm_c = w_c prod (1 - r) gains
 * sum_c wm_c r_ic and leaves wm_c (1 - r_ic). */
#include <math.h>
#include <string.h>

#include "sel_priv.h"

#define DEG (3.14159265358979323846 / 180.0)
#define SQRT2 1.41421356237309504880
#define R_MIN 1e-12           /* entries with r below this carry nothing */

/* ---- one camera ---------------------------------------------------------- */

void sel_feet(const sel_instance_t *in, sel_foot_t *feet)
{
    const sel_need_t *n = &in->need;
    feet[0] = (sel_foot_t){0.0, 0.0, 1.0, 0.0, n->ego_length_m / 2, n->ego_width_m / 2,
                           0.5 * hypot(n->ego_length_m, n->ego_width_m)};
    for (int j = 0; j < in->n_vehicles; j++) {
        const sel_vehicle_t *o = &in->vehicles[j];
        const double h = o->heading_deg * DEG;
        feet[j + 1] = (sel_foot_t){o->x, o->y, cos(h), sin(h), o->length_m / 2, o->width_m / 2,
                                   0.5 * hypot(o->length_m, o->width_m)};
    }
}

void sel_cam_init(const sel_instance_t *in, const sel_foot_t *feet, int i, sel_cam_t *cam)
{
    sel_cam_setup(in, feet, i, cam, 0);
}

void sel_cam_setup(const sel_instance_t *in, const sel_foot_t *feet, int i, sel_cam_t *cam, int every_occluder)
{
    const sel_need_t *n = &in->need;
    double speed = in->ego_speed_mps, hfov = n->ego_hfov_deg, vis = in->visibility_m;
    if (i >= 0) {
        const sel_vehicle_t *v = &in->vehicles[i];
        speed = v->speed_mps;
        hfov = v->hfov_deg;
        if (v->has_visibility)
            vis = v->visibility_m;
    }
    const sel_foot_t *me = &feet[i + 1];
    cam->self = i;
    cam->ux = me->c;
    cam->uy = me->s;
    cam->cx = me->x + n->mount_x_m * cam->ux;
    cam->cy = me->y + n->mount_x_m * cam->uy;
    cam->cos_half = cos(hfov * DEG / 2);
    sel_reach_row(vis, &cam->reach);
    const double rx = speed * cam->ux - n->scene_speed_mps, ry = speed * cam->uy;
    cam->blur = sel_blur_factor(sqrt(rx * rx + ry * ry), in->camera.exposure_s, n->ped_height_m);
    /* Occluders: every other vehicle (and the ego when a helper looks) whose
     * footprint comes within the camera's range. */
    cam->n_occ = 0;
    for (int j = -1; j < in->n_vehicles; j++) {
        if (j == i)
            continue;
        const sel_foot_t *f = &feet[j + 1];
        const double ox = f->x, oy = f->y;
        const double dx = ox - cam->cx, dy = oy - cam->cy, reach = cam->reach.range_m + f->rad;
        if (!every_occluder && dx * dx + dy * dy > reach * reach)
            continue;
        sel_occ_t *oc = &cam->occ[cam->n_occ];
        oc->x = ox;
        oc->y = oy;
        oc->c = f->c;
        oc->s = f->s;
        oc->hl = f->hl;
        oc->hw = f->hw;
        /* a camera inside a footprint (overlapping vehicles: implausible
         * input) is not blinded by it */
        const double lx = dx * oc->c + dy * oc->s, ly = -dx * oc->s + dy * oc->c;
        if (fabs(lx) <= oc->hl && fabs(ly) <= oc->hw)
            continue;
        /* Its shadow: the cone between its outermost corners as the camera
         * sees them (under 180 deg from outside), beyond its nearest point. */
        for (int k = 0; k < 4; k++) {
            const double a = (k & 1) ? oc->hl : -oc->hl, b = (k & 2) ? oc->hw : -oc->hw;
            const double vx = dx + a * oc->c - b * oc->s, vy = dy + a * oc->s + b * oc->c;
            /* within a cone under 180 deg, "v right of r" is cross(v, r) > 0 */
            if (k == 0 || vx * oc->ry - vy * oc->rx > 0) {
                oc->rx = vx;
                oc->ry = vy;
            }
            if (k == 0 || oc->lx * vy - oc->ly * vx > 0) {
                oc->lx = vx;
                oc->ly = vy;
            }
        }
        const double gx = fabs(lx) - oc->hl > 0 ? fabs(lx) - oc->hl : 0, gy = fabs(ly) - oc->hw > 0 ? fabs(ly) - oc->hw : 0;
        oc->near2 = gx * gx + gy * gy;
        /* wholly behind the camera's image plane, or beyond its range: no shadow in the wedge */
        const double ahead = (dx * cam->ux + dy * cam->uy) + f->rad;
        if (!every_occluder && (ahead < 0 || oc->near2 >= cam->reach.range_m * cam->reach.range_m))
            continue;
        cam->n_occ++;
    }
}

/* Does the segment from the camera to (px, py) cross rectangle o? Liang-Barsky
 * clipping of the segment, in the rectangle's frame, against both slabs. */
static int crosses(const sel_cam_t *cam, const sel_occ_t *o, double px, double py)
{
    const double ax = cam->cx - o->x, ay = cam->cy - o->y, bx = px - o->x, by = py - o->y;
    const double a[2] = {ax * o->c + ay * o->s, -ax * o->s + ay * o->c};
    const double b[2] = {bx * o->c + by * o->s, -bx * o->s + by * o->c};
    const double half[2] = {o->hl, o->hw};
    double t0 = 0.0, t1 = 1.0;
    for (int k = 0; k < 2; k++) {
        const double d = b[k] - a[k];
        if (d == 0.0) {
            if (a[k] < -half[k] || a[k] > half[k])
                return 0;
            continue;
        }
        double ta = (-half[k] - a[k]) / d, tb = (half[k] - a[k]) / d;
        if (ta > tb) {
            const double t = ta;
            ta = tb;
            tb = t;
        }
        if (ta > t0)
            t0 = ta;
        if (tb < t1)
            t1 = tb;
        if (t0 > t1)
            return 0;
    }
    return 1;
}

static inline int hidden(const sel_cam_t *cam, double px, double py)
{
    const double vx = px - cam->cx, vy = py - cam->cy, d2 = vx * vx + vy * vy;
    for (int k = 0; k < cam->n_occ; k++) {
        const sel_occ_t *o = &cam->occ[k];
        /* outside its shadow cone, or nearer than it: not hidden by it */
        if (o->rx * vy - o->ry * vx < 0 || vx * o->ly - vy * o->lx < 0 || d2 < o->near2)
            continue;
        if (crosses(cam, o, px, py))
            return 1;
    }
    return 0;
}

int sel_cam_hidden(const sel_cam_t *cam, double px, double py)
{
    return hidden(cam, px, py);
}

static inline double cam_prob(const sel_cam_t *cam, double px, double py)
{
    const double dx = px - cam->cx, dy = py - cam->cy;
    const double d2 = dx * dx + dy * dy;
    if (!(d2 > 0) || d2 >= cam->reach.range_m * cam->reach.range_m)
        return 0.0;
    const double along = dx * cam->ux + dy * cam->uy;
    if (along < 0 || along * along < d2 * cam->cos_half * cam->cos_half)
        return 0.0;                           /* outside the wedge (hfov < 180 deg) */
    const double d = sqrt(d2);
    const double p = sel_reach_row_prob(&cam->reach, d);
    if (!(p > 0) || (cam->n_occ > 0 && hidden(cam, px, py)))
        return 0.0;
    return p * cam->blur;
}

double sel_cam_prob(const sel_cam_t *cam, double px, double py)
{
    return cam_prob(cam, px, py);
}

/* ---- public helpers ----------------------------------------------------- */

int sel_detect_prob(const sel_instance_t *in, int i, double x, double y, double *p)
{
    if (!in || !p || i < -1 || i >= in->n_vehicles || sel_validate(in, NULL, 0) != CP_OK)
        return CP_ERR_RANGE;
    sel_foot_t feet[SEL_MAX_VEHICLES + 1];
    sel_feet(in, feet);
    sel_cam_t cam;
    sel_cam_init(in, feet, i, &cam);
    *p = sel_cam_prob(&cam, x, y);
    return CP_OK;
}

int sel_occluded(const sel_instance_t *in, int i, double x, double y)
{
    if (!in || i < -1 || i >= in->n_vehicles || sel_validate(in, NULL, 0) != CP_OK)
        return CP_ERR_RANGE;
    sel_foot_t feet[SEL_MAX_VEHICLES + 1];
    sel_feet(in, feet);
    sel_cam_t cam;
    sel_cam_setup(in, feet, i, &cam, 1);
    return sel_cam_hidden(&cam, x, y);
}

double sel_delivery_weight(const sel_instance_t *in, int i)
{
    if (!in || i < 0 || i >= in->n_vehicles)
        return -1.0;
    const sel_vehicle_t *v = &in->vehicles[i];
    const double k = in->need.delivery_prior_frames, n = v->frame_count > 0 ? (double)v->frame_count : 0.0;
    return (k * (1.0 - v->beta) + n * v->frame_delivery) / (k + n);
}

/* ---- the grid ------------------------------------------------------------ */

static double urgency(const sel_instance_t *in, double x)
{
    if (x < 0)
        return 0.0;                           /* behind the ego */
    if (in->need.urgency == SEL_URGENCY_DISTANCE)
        return exp(-in->decay_per_m * x);
    const double v = in->ego_speed_mps > 1.0 ? in->ego_speed_mps : 1.0;
    return exp(-(x / v) / in->need.horizon_s);
}

static double overlap(double a0, double a1, double b0, double b1)
{
    const double lo = a0 > b0 ? a0 : b0, hi = a1 < b1 ? a1 : b1;
    return hi > lo ? hi - lo : 0.0;
}

/* Share of a normal N(mu, sigma^2) in [a, b). */
static double mass(double a, double b, double mu, double sigma)
{
    return 0.5 * (erf((b - mu) / (SQRT2 * sigma)) - erf((a - mu) / (SQRT2 * sigma)));
}

/* Expected pedestrians per cell: base, bands, sightings (into ws->g_w). */
static void prior(const sel_instance_t *in, sel_workspace_t *ws)
{
    const sel_need_t *n = &in->need;
    const int nx = ws->g_nx, ny = ws->g_ny;
    const double cx = n->cell_x_m, cy = n->cell_y_m;
    for (int ix = 0; ix < nx; ix++) {
        const double x0 = n->x_min_m + ix * cx;
        double along = 0;                     /* crossings: density x length inside */
        for (int k = 0; k < n->n_crossings; k++)
            along += n->crossings[k].density_per_m2 * overlap(x0, x0 + cx, n->crossings[k].lo_m, n->crossings[k].hi_m);
        for (int iy = 0; iy < ny; iy++) {
            const double y0 = n->y_min_m + iy * cy;
            double across = 0;
            for (int k = 0; k < n->n_sidewalks; k++)
                across += n->sidewalks[k].density_per_m2 *
                          overlap(y0, y0 + cy, n->sidewalks[k].lo_m, n->sidewalks[k].hi_m);
            ws->g_w[ix * ny + iy] = n->base_density_per_m2 * cx * cy + along * cy + across * cx;
        }
    }
    double fx[SEL_GRID_MAX_NX], fy[SEL_GRID_MAX_NY];
    for (int k = 0; k < n->n_sightings; k++) {
        const sel_sighting_t *s = &n->sightings[k];
        const double m = s->weight * exp(-s->age_s / n->sighting_memory_s);
        const double sigma = n->sighting_sigma_m + n->walk_speed_mps * s->age_s;
        if (!(m > 0))
            continue;
        /* only the cells within 8 sigma: the rest holds < 1e-15 of the mass */
        int ix0 = (int)floor((s->x_m - 8 * sigma - n->x_min_m) / cx), ix1 = (int)ceil((s->x_m + 8 * sigma - n->x_min_m) / cx);
        int iy0 = (int)floor((s->y_m - 8 * sigma - n->y_min_m) / cy), iy1 = (int)ceil((s->y_m + 8 * sigma - n->y_min_m) / cy);
        ix0 = ix0 < 0 ? 0 : ix0;
        iy0 = iy0 < 0 ? 0 : iy0;
        ix1 = ix1 > nx ? nx : ix1;
        iy1 = iy1 > ny ? ny : iy1;
        for (int ix = ix0; ix < ix1; ix++)
            fx[ix] = mass(n->x_min_m + ix * cx, n->x_min_m + (ix + 1) * cx, s->x_m, sigma);
        for (int iy = iy0; iy < iy1; iy++)
            fy[iy] = mass(n->y_min_m + iy * cy, n->y_min_m + (iy + 1) * cy, s->y_m, sigma);
        for (int ix = ix0; ix < ix1; ix++)
            for (int iy = iy0; iy < iy1; iy++)
                ws->g_w[ix * ny + iy] += m * fx[ix] * fy[iy];
    }
}

/* The cells [ix0, ix1) x [iy0, iy1) that hold the camera's wedge out to
 * its range: the box of the apex, the two far corners, and the arc's
 * extreme points in the axis directions the wedge contains. */
typedef struct {
    int ix0, ix1, iy0, iy1;
} cell_box_t;

static cell_box_t wedge_box(const sel_need_t *n, const sel_workspace_t *ws, const sel_cam_t *cam)
{
    const double R = cam->reach.range_m;
    double x0 = cam->cx, x1 = cam->cx, y0 = cam->cy, y1 = cam->cy;
    const double half = acos(cam->cos_half);
    const double h = atan2(cam->uy, cam->ux);
    for (int k = 0; k < 6; k++) {
        double a;
        if (k < 2)
            a = h + (k ? half : -half);
        else {
            a = (k - 2) * (3.14159265358979323846 / 2);   /* +x, +y, -x, -y */
            if (cos(a) * cam->ux + sin(a) * cam->uy < cam->cos_half)
                continue;
        }
        const double px = cam->cx + R * cos(a), py = cam->cy + R * sin(a);
        x0 = px < x0 ? px : x0;
        x1 = px > x1 ? px : x1;
        y0 = py < y0 ? py : y0;
        y1 = py > y1 ? py : y1;
    }
    /* cells whose centre may lie in [x0, x1] x [y0, y1] */
    cell_box_t b = {(int)floor((x0 - n->x_min_m) / n->cell_x_m - 0.5), (int)ceil((x1 - n->x_min_m) / n->cell_x_m + 0.5),
                    (int)floor((y0 - n->y_min_m) / n->cell_y_m - 0.5), (int)ceil((y1 - n->y_min_m) / n->cell_y_m + 0.5)};
    b.ix0 = b.ix0 < 0 ? 0 : b.ix0;
    b.iy0 = b.iy0 < 0 ? 0 : b.iy0;
    b.ix1 = b.ix1 > ws->g_nx ? ws->g_nx : b.ix1;
    b.iy1 = b.iy1 > ws->g_ny ? ws->g_ny : b.iy1;
    if (!(R > 0))
        b.ix1 = b.ix0;                        /* sees nothing */
    return b;
}

void sel_need_prepare(const sel_instance_t *in, sel_workspace_t *ws)
{
    const sel_need_t *n = &in->need;
    const double cx = n->cell_x_m, cy = n->cell_y_m;
    const int nx = (int)ceil((n->x_max_m - n->x_min_m) / cx - 1e-9);
    const int ny = (int)ceil((n->y_max_m - n->y_min_m) / cy - 1e-9);
    ws->g_nx = nx;
    ws->g_ny = ny;
    prior(in, ws);
    for (int ix = 0; ix < nx; ix++) {
        const double u = urgency(in, n->x_min_m + (ix + 0.5) * cx);
        for (int iy = 0; iy < ny; iy++)
            ws->g_w[ix * ny + iy] *= u;
    }
    /* what the ego sees itself is not needed */
    sel_foot_t feet[SEL_MAX_VEHICLES + 1];
    sel_feet(in, feet);
    sel_cam_t cam;
    sel_cam_init(in, feet, -1, &cam);
    cell_box_t b = wedge_box(n, ws, &cam);
    for (int ix = b.ix0; ix < b.ix1; ix++)
        for (int iy = b.iy0; iy < b.iy1; iy++) {
            double *w = &ws->g_w[ix * ny + iy];
            if (*w > 0)
                *w *= 1.0 - cam_prob(&cam, n->x_min_m + (ix + 0.5) * cx, n->y_min_m + (iy + 0.5) * cy);
        }
    ws->g_total = 0;
    ws->g_cells = 0;
    for (int c = 0; c < nx * ny; c++) {
        ws->g_wm[c] = ws->g_w[c];
        ws->g_total += ws->g_w[c];
        ws->g_cells += ws->g_w[c] > 0;
    }
    /* Entries of each candidate: the cells with w > 0 its camera may see. */
    int32_t used = 0;
    ws->g_dropped = 0;
    for (int k = 0; k < ws->n_cand; k++) {
        ws->g_first[k] = used;
        const int i = ws->vidx[k];
        sel_cam_init(in, feet, i, &cam);
        const double q = sel_delivery_weight(in, i);
        b = wedge_box(n, ws, &cam);
        for (int ix = b.ix0; ix < b.ix1 && q > 0; ix++) {
            const double x = n->x_min_m + (ix + 0.5) * cx;
            for (int iy = b.iy0; iy < b.iy1; iy++) {
                const int c = ix * ny + iy;
                if (!(ws->g_w[c] > 0))
                    continue;
                const double r = q * cam_prob(&cam, x, n->y_min_m + (iy + 0.5) * cy);
                if (!(r >= R_MIN))
                    continue;
                if (used >= SEL_GRID_MAX_ENTRIES) {
                    ws->g_dropped++;
                    continue;
                }
                ws->g_cell[used] = (uint16_t)c;
                ws->g_r[used] = r;
                used++;
            }
        }
    }
    ws->g_first[ws->n_cand] = used;
}

double sel_need_gain(const sel_workspace_t *ws, int k)
{
    double g = 0;
    for (int32_t e = ws->g_first[k]; e < ws->g_first[k + 1]; e++)
        g += ws->g_wm[ws->g_cell[e]] * ws->g_r[e];
    return g;
}

void sel_need_add(sel_workspace_t *ws, int k, double *save)
{
    for (int32_t e = ws->g_first[k]; e < ws->g_first[k + 1]; e++) {
        double *wm = &ws->g_wm[ws->g_cell[e]];
        if (save)
            save[e - ws->g_first[k]] = *wm;
        *wm -= *wm * ws->g_r[e];
    }
}

void sel_need_undo(sel_workspace_t *ws, int k, const double *save)
{
    for (int32_t e = ws->g_first[k]; e < ws->g_first[k + 1]; e++)
        ws->g_wm[ws->g_cell[e]] = save[e - ws->g_first[k]];
}

void sel_need_reset(sel_workspace_t *ws, int k)
{
    for (int32_t e = ws->g_first[k]; e < ws->g_first[k + 1]; e++)
        ws->g_wm[ws->g_cell[e]] = ws->g_w[ws->g_cell[e]];
}

/* G(S): members added one by one on g_wm, which is restored afterwards. */
double sel_need_cover(const sel_ctx_t *c, uint64_t bits)
{
    sel_workspace_t *ws = c->ws;
    if (!bits)
        return 0.0;
    const int last = 63 - __builtin_clzll(bits);
    const uint64_t rest = bits & ~((uint64_t)1 << last);
    double g = 0;
    for (uint64_t b = rest; b; b &= b - 1) {
        const int k = __builtin_ctzll(b);
        for (int32_t e = ws->g_first[k]; e < ws->g_first[k + 1]; e++) {
            double *wm = &ws->g_wm[ws->g_cell[e]];
            const double got = *wm * ws->g_r[e];
            g += got;
            *wm -= got;
        }
    }
    g += sel_need_gain(ws, last);             /* the last member needs no update */
    for (uint64_t b = rest; b; b &= b - 1)
        sel_need_reset(ws, __builtin_ctzll(b));
    return g;
}

/* Greedy on the marginal gains, incrementally on g_wm (restored after). */
uint64_t sel_need_greedy(sel_ctx_t *c)
{
    sel_workspace_t *ws = c->ws;
    const int n = ws->n_cand;
    uint64_t bits = 0;
    for (int s = 0; s < c->inst->M && !sel_out_of_time(c); s++) {
        int best_k = -1;
        double best_g = 0.0;
        for (int k = 0; k < n; k++) {
            if (bits >> k & 1)
                continue;
            const double g = sel_need_gain(ws, k);
            if (g > best_g) {
                best_g = g;
                best_k = k;
            }
        }
        ws->evals += n - s;
        if (best_k < 0)
            break;
        bits |= (uint64_t)1 << best_k;
        sel_need_add(ws, best_k, NULL);
    }
    for (uint64_t b = bits; b; b &= b - 1)
        sel_need_reset(ws, __builtin_ctzll(b));
    return bits;
}
