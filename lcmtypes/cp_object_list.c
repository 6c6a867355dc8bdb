/* The object list message: air size, the checks, re-referencing
 * (cp_object_list.h). */
#include "cp_object_list.h"

#include <math.h>
#include <string.h>

#include "cp_limits.h"

/* Room for the whole fixed-size encoding (test_obu_cpm checks it holds). */
#define CP_OBJL_FULL_BYTES 2048

int objl_air_bytes(int n)
{
    /* The encoding has fixed sizes; computed on every call (no hidden state:
     * worker threads of the offline experiment call this concurrently). */
    cp_object_list_t l;
    memset(&l, 0, sizeof l);
    const int per = __cp_list_object_t_encoded_array_size(&l.objects[0], 1);
    const int head = cp_object_list_t_encoded_size(&l) - CP_MAX_LIST_OBJECTS * per;
    if (n < 0)
        n = 0;
    if (n > CP_MAX_LIST_OBJECTS)
        n = CP_MAX_LIST_OBJECTS;
    return head + n * per;
}

/* The whole fixed-size encoding (every list's, whatever its n). */
static int full_bytes(void) { return objl_air_bytes(CP_MAX_LIST_OBJECTS); }

int objl_encode_air(const cp_object_list_t *l, void *buf, int cap)
{
    if (l->n < 0 || l->n > CP_MAX_LIST_OBJECTS)
        return -1;
    const int len = objl_air_bytes(l->n);
    uint8_t full[CP_OBJL_FULL_BYTES];
    if (cap < len || cp_object_list_t_encode(full, 0, (int)sizeof full, l) != full_bytes())
        return -1;
    memcpy(buf, full, (size_t)len);
    return len;
}

int objl_decode_air(const void *buf, int len, cp_object_list_t *l)
{
    if (len < objl_air_bytes(0) || len > full_bytes())
        return -1;
    uint8_t full[CP_OBJL_FULL_BYTES];
    memset(full, 0, sizeof full);   /* the padding that was not sent */
    memcpy(full, buf, (size_t)len);
    cp_object_list_t d;
    if (cp_object_list_t_decode(full, 0, full_bytes(), &d) != full_bytes())
        return -1;
    if (d.n < 0 || d.n > CP_MAX_LIST_OBJECTS || objl_air_bytes(d.n) != len)
        return -1;
    *l = d;
    return len;
}

const char *objl_reason_name(objl_reason_t r)
{
    static const char *const names[] = {"ok", "count", "not finite", "reference", "sensor", "object"};
    return r >= OBJL_OK && r < OBJL_N_REASONS ? names[r] : "unknown";
}

static int finite_all(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static int in(double v, double lo, double hi) { return v >= lo && v <= hi; }

objl_reason_t objl_check(const cp_object_list_t *l)
{
    if (l->n < 0 || l->n > CP_MAX_LIST_OBJECTS)
        return OBJL_COUNT;
    double head[] = {l->ref_x, l->ref_y, l->heading_rad, l->speed_mps, l->sensor_dx, l->sensor_dy,
                     l->sensor_z, l->sensor_yaw_rad, l->sensor_pitch_rad, l->hfov_rad, l->range_m};
    if (!finite_all(head, (int)(sizeof head / sizeof head[0])))
        return OBJL_NOT_FINITE;
    if (fabs(l->ref_x) > OBJL_MAX_POSITION_M || fabs(l->ref_y) > OBJL_MAX_POSITION_M ||
        fabs(l->heading_rad) > 8.0 || !in((double)l->speed_mps, -0.5, OBJL_MAX_VEHICLE_MPS) ||
        l->reference_utime <= 0)
        return OBJL_REFERENCE;
    if (fabs(l->sensor_dx) > OBJL_MAX_SENSOR_M || fabs(l->sensor_dy) > OBJL_MAX_SENSOR_M ||
        !in(l->sensor_z, 0.0, OBJL_MAX_SENSOR_M) || fabs(l->sensor_yaw_rad) > 8.0 ||
        fabs(l->sensor_pitch_rad) > 1.6 || !in(l->hfov_rad, 0.01, 3.2) || !in(l->range_m, 1.0, OBJL_MAX_RANGE_M) ||
        l->image_w < 0 || l->image_h < 0)
        return OBJL_SENSOR;
    const double reach = (double)l->range_m + OBJL_MAX_SENSOR_M;
    for (int k = 0; k < l->n; k++) {
        const cp_list_object_t *o = &l->objects[k];
        const double score = o->score, x = o->x_m, y = o->y_m, sigma = o->sigma_m, vx = o->vx_mps, vy = o->vy_mps;
        double v[] = {score, x, y, sigma, vx, vy};
        if (!finite_all(v, (int)(sizeof v / sizeof v[0])))
            return OBJL_NOT_FINITE;
        if (!in(score, 0.0, 1.0) || fabs(x) > reach || fabs(y) > reach || !(sigma > 0.0 && sigma <= OBJL_MAX_SIGMA_M) ||
            hypot(vx, vy) > OBJL_MAX_SPEED_MPS || o->age_ms < 0 ||
            !in(o->meas_delta_ms, OBJL_MIN_DELTA_MS, 0) || o->box[2] < 0 || o->box[3] < 0)
            return OBJL_OBJECT;
    }
    return OBJL_OK;
}

/* (x, y) in the frame of heading h at (ox, oy) -> world. */
static void to_world(double ox, double oy, double h, double x, double y, double *wx, double *wy)
{
    double c = cos(h), s = sin(h);
    *wx = ox + c * x - s * y;
    *wy = oy + s * x + c * y;
}

/* World -> the frame of heading h at (ox, oy). */
static void from_world(double ox, double oy, double h, double wx, double wy, double *x, double *y)
{
    double c = cos(h), s = sin(h), dx = wx - ox, dy = wy - oy;
    *x = c * dx + s * dy;
    *y = -s * dx + c * dy;
}

void objl_world(const cp_object_list_t *l, int k, double *wx, double *wy)
{
    to_world(l->ref_x, l->ref_y, (double)l->heading_rad, (double)l->objects[k].x_m, (double)l->objects[k].y_m, wx, wy);
}

void objl_rereference(cp_object_list_t *l, double x, double y, double heading_rad)
{
    const double h0 = (double)l->heading_rad, dh = h0 - heading_rad;
    const double c = cos(dh), s = sin(dh);
    int n = l->n < 0 ? 0 : (l->n > CP_MAX_LIST_OBJECTS ? CP_MAX_LIST_OBJECTS : l->n);
    for (int k = 0; k < n; k++) {
        cp_list_object_t *o = &l->objects[k];
        double wx, wy, nx, ny;
        to_world(l->ref_x, l->ref_y, h0, (double)o->x_m, (double)o->y_m, &wx, &wy);
        from_world(x, y, heading_rad, wx, wy, &nx, &ny);
        o->x_m = (float)nx;
        o->y_m = (float)ny;
        const double vx = (double)o->vx_mps, vy = (double)o->vy_mps;   /* a velocity only turns */
        o->vx_mps = (float)(c * vx - s * vy);
        o->vy_mps = (float)(s * vx + c * vy);
    }
    double wx, wy, nx, ny;
    to_world(l->ref_x, l->ref_y, h0, (double)l->sensor_dx, (double)l->sensor_dy, &wx, &wy);
    from_world(x, y, heading_rad, wx, wy, &nx, &ny);
    l->sensor_dx = (float)nx;
    l->sensor_dy = (float)ny;
    l->sensor_yaw_rad = (float)((double)l->sensor_yaw_rad + dh);
    l->ref_x = x;
    l->ref_y = y;
    l->heading_rad = (float)heading_rad;
}
