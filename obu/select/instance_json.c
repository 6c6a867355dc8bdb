/* Instance reader (libcjson) and result writer for cp-select
 * (docs/selection.md sections 2 and 10). Table-driven: each JSON
 * object is walked key by key against the table of its fields, so an
 * unknown, misspelt or repeated key is an error rather than a silent
 * default; arrays of objects (sidewalks, crossings, sightings) are checked
 * against their compiled capacity. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "instance_json.h"
#include "sel_priv.h"

typedef enum { F_NUM, F_INT, F_BOOL, F_COVERAGE, F_OBJ, F_ENUM, F_ARRAY } ftype_t;

typedef struct field {
    const char *key;
    ftype_t type;
    size_t off;                    /* into the struct being filled */
    const struct field *sub;       /* F_OBJ, F_ARRAY: fields of the (element) object */
    int required;
    int *flag;                     /* set to 1 when present (optional) */
    const char *const *names;      /* F_ENUM: value names, index = value, NULL-terminated */
    size_t elem, count_off;        /* F_ARRAY: element size, offset of the int count */
    int capacity;                  /* F_ARRAY: most elements */
} field_t;

/* A malformed input file: a one-line message naming the field. */
#define fail(err, errlen, ...) sel_fail(err, errlen, CP_ERR_PARSE, __VA_ARGS__)

#define OFF(T, f) offsetof(T, f)

static const field_t camera_fields[] = {
    {.key = "exposure_s", .type = F_NUM, .off = OFF(sel_camera_t, exposure_s)},
    {.key = "focal_m", .type = F_NUM, .off = OFF(sel_camera_t, focal_m)},
    {.key = "pixel_m", .type = F_NUM, .off = OFF(sel_camera_t, pixel_m)},
    {.key = "depth_m", .type = F_NUM, .off = OFF(sel_camera_t, depth_m)},
    {.key = NULL, .type = F_NUM}};
static const field_t weight_fields[] = {
    {.key = "coverage", .type = F_NUM, .off = OFF(sel_weights_t, coverage)},
    {.key = "blur", .type = F_NUM, .off = OFF(sel_weights_t, blur)},
    {.key = "throughput", .type = F_NUM, .off = OFF(sel_weights_t, throughput)},
    {.key = "energy", .type = F_NUM, .off = OFF(sel_weights_t, energy)},
    {.key = NULL, .type = F_NUM}};
static const field_t rb_fields[] = {
    {.key = "slots", .type = F_INT, .off = OFF(sel_rb_t, slots)},
    {.key = "slot_bits", .type = F_NUM, .off = OFF(sel_rb_t, slot_bits)},
    {.key = "slot_s", .type = F_NUM, .off = OFF(sel_rb_t, slot_s)},
    {.key = "period_s", .type = F_NUM, .off = OFF(sel_rb_t, period_s)},
    {.key = NULL, .type = F_NUM}};
/* "ego" fills two instance fields; offsets are into sel_instance_t. */
static const field_t ego_fields[] = {
    {.key = "lane", .type = F_INT, .off = OFF(sel_instance_t, ego_lane)},
    {.key = "speed_mps", .type = F_NUM, .off = OFF(sel_instance_t, ego_speed_mps)},
    {.key = NULL, .type = F_NUM}};
static const char *const objective_names[] = {"paper", "need", NULL};
static const char *const urgency_names[] = {"time", "distance", NULL};
_Static_assert(SEL_OBJECTIVE_PAPER == 0 && SEL_OBJECTIVE_NEED == 1, "objective_names order");
_Static_assert(SEL_URGENCY_TIME == 0 && SEL_URGENCY_DISTANCE == 1, "urgency_names order");

#define ARRAY(k, T, arr, n, fields, cap)                                                                    \
    {.key = k, .type = F_ARRAY, .off = OFF(sel_need_t, arr), .sub = fields, .elem = sizeof(T),              \
     .count_off = OFF(sel_need_t, n), .capacity = cap}
static const field_t band_fields[] = {
    {.key = "lo_m", .type = F_NUM, .off = OFF(sel_band_t, lo_m), .required = 1},
    {.key = "hi_m", .type = F_NUM, .off = OFF(sel_band_t, hi_m), .required = 1},
    {.key = "density_per_m2", .type = F_NUM, .off = OFF(sel_band_t, density_per_m2), .required = 1},
    {.key = NULL, .type = F_NUM}};
static const field_t sighting_fields[] = {
    {.key = "x", .type = F_NUM, .off = OFF(sel_sighting_t, x_m), .required = 1},
    {.key = "y", .type = F_NUM, .off = OFF(sel_sighting_t, y_m), .required = 1},
    {.key = "age_s", .type = F_NUM, .off = OFF(sel_sighting_t, age_s)},
    {.key = "weight", .type = F_NUM, .off = OFF(sel_sighting_t, weight)},
    {.key = NULL, .type = F_NUM}};
static const field_t need_fields[] = {
    {.key = "x_min_m", .type = F_NUM, .off = OFF(sel_need_t, x_min_m)},
    {.key = "x_max_m", .type = F_NUM, .off = OFF(sel_need_t, x_max_m)},
    {.key = "y_min_m", .type = F_NUM, .off = OFF(sel_need_t, y_min_m)},
    {.key = "y_max_m", .type = F_NUM, .off = OFF(sel_need_t, y_max_m)},
    {.key = "cell_x_m", .type = F_NUM, .off = OFF(sel_need_t, cell_x_m)},
    {.key = "cell_y_m", .type = F_NUM, .off = OFF(sel_need_t, cell_y_m)},
    {.key = "urgency", .type = F_ENUM, .off = OFF(sel_need_t, urgency), .names = urgency_names},
    {.key = "horizon_s", .type = F_NUM, .off = OFF(sel_need_t, horizon_s)},
    {.key = "ego_hfov_deg", .type = F_NUM, .off = OFF(sel_need_t, ego_hfov_deg)},
    {.key = "ego_length_m", .type = F_NUM, .off = OFF(sel_need_t, ego_length_m)},
    {.key = "ego_width_m", .type = F_NUM, .off = OFF(sel_need_t, ego_width_m)},
    {.key = "mount_x_m", .type = F_NUM, .off = OFF(sel_need_t, mount_x_m)},
    {.key = "ped_height_m", .type = F_NUM, .off = OFF(sel_need_t, ped_height_m)},
    {.key = "scene_speed_mps", .type = F_NUM, .off = OFF(sel_need_t, scene_speed_mps)},
    {.key = "base_density_per_m2", .type = F_NUM, .off = OFF(sel_need_t, base_density_per_m2)},
    ARRAY("sidewalks", sel_band_t, sidewalks, n_sidewalks, band_fields, SEL_MAX_SIDEWALKS),
    ARRAY("crossings", sel_band_t, crossings, n_crossings, band_fields, SEL_MAX_CROSSINGS),
    ARRAY("sightings", sel_sighting_t, sightings, n_sightings, sighting_fields, SEL_MAX_SIGHTINGS),
    {.key = "sighting_sigma_m", .type = F_NUM, .off = OFF(sel_need_t, sighting_sigma_m)},
    {.key = "walk_speed_mps", .type = F_NUM, .off = OFF(sel_need_t, walk_speed_mps)},
    {.key = "sighting_memory_s", .type = F_NUM, .off = OFF(sel_need_t, sighting_memory_s)},
    {.key = "delivery_prior_frames", .type = F_NUM, .off = OFF(sel_need_t, delivery_prior_frames)},
    {.key = NULL, .type = F_NUM}};
static const field_t vehicle_fields[] = {
    {.key = "id", .type = F_INT, .off = OFF(sel_vehicle_t, id), .required = 1},
    {.key = "x", .type = F_NUM, .off = OFF(sel_vehicle_t, x), .required = 1},
    {.key = "y", .type = F_NUM, .off = OFF(sel_vehicle_t, y)},
    {.key = "lane", .type = F_INT, .off = OFF(sel_vehicle_t, lane)},
    {.key = "speed_mps", .type = F_NUM, .off = OFF(sel_vehicle_t, speed_mps)},
    {.key = "beta", .type = F_NUM, .off = OFF(sel_vehicle_t, beta)},
    {.key = "mean_delay_ms", .type = F_NUM, .off = OFF(sel_vehicle_t, mean_delay_ms)},
    {.key = "tx_power_dbm", .type = F_NUM, .off = OFF(sel_vehicle_t, tx_power_dbm)},
    {.key = "demand_bits", .type = F_NUM, .off = OFF(sel_vehicle_t, demand_bits)},
    {.key = "candidate", .type = F_BOOL, .off = OFF(sel_vehicle_t, candidate)},
    {.key = "visibility_m", .type = F_NUM, .off = OFF(sel_vehicle_t, visibility_m)},
    {.key = "heading_deg", .type = F_NUM, .off = OFF(sel_vehicle_t, heading_deg)},
    {.key = "hfov_deg", .type = F_NUM, .off = OFF(sel_vehicle_t, hfov_deg)},
    {.key = "length_m", .type = F_NUM, .off = OFF(sel_vehicle_t, length_m)},
    {.key = "width_m", .type = F_NUM, .off = OFF(sel_vehicle_t, width_m)},
    {.key = "frame_delivery", .type = F_NUM, .off = OFF(sel_vehicle_t, frame_delivery)},
    {.key = "frame_count", .type = F_INT, .off = OFF(sel_vehicle_t, frame_count)},
    {.key = NULL, .type = F_NUM}};
/* Top level; "vehicles" is handled apart. */
static const field_t top_fields[] = {
    {.key = "M", .type = F_INT, .off = OFF(sel_instance_t, M), .required = 1},
    {.key = "objective", .type = F_ENUM, .off = OFF(sel_instance_t, objective), .names = objective_names},
    {.key = "need", .type = F_OBJ, .off = OFF(sel_instance_t, need), .sub = need_fields},
    {.key = "visibility_m", .type = F_NUM, .off = OFF(sel_instance_t, visibility_m)},
    {.key = "decay_per_m", .type = F_NUM, .off = OFF(sel_instance_t, decay_per_m)},
    {.key = "coverage", .type = F_COVERAGE, .off = OFF(sel_instance_t, coverage)},
    {.key = "channel_aware", .type = F_BOOL, .off = OFF(sel_instance_t, channel_aware)},
    {.key = "max_delay_ms", .type = F_NUM, .off = OFF(sel_instance_t, max_delay_ms)},
    {.key = "camera", .type = F_OBJ, .off = OFF(sel_instance_t, camera), .sub = camera_fields},
    {.key = "weights", .type = F_OBJ, .off = OFF(sel_instance_t, weights), .sub = weight_fields},
    {.key = "blur_ref_speed_mps", .type = F_NUM, .off = OFF(sel_instance_t, blur_ref_speed_mps)},
    {.key = "ego", .type = F_OBJ, .sub = ego_fields},
    {.key = "rb", .type = F_OBJ, .off = OFF(sel_instance_t, rb), .sub = rb_fields},
    {.key = NULL, .type = F_NUM}};

/* Fills base from object o by table t; path names the object in messages. */
static int fill(const cJSON *o, const field_t *t, char *base, const char *path, int *vis_flag, char *err,
                size_t errlen)
{
    char where[160];
    if (!cJSON_IsObject(o))
        return fail(err, errlen, "%s: not an object", *path ? path : "top level");
    for (const cJSON *it = o->child; it; it = it->next) {
        (void)snprintf(where, sizeof where, "%s%s%s", path, *path ? "." : "", it->string);
        for (const cJSON *prev = o->child; prev != it; prev = prev->next)
            if (strcmp(prev->string, it->string) == 0)
                return fail(err, errlen, "%s: repeated key", where);
        const field_t *f = t;
        while (f->key && strcmp(f->key, it->string) != 0)
            f++;
        if (!f->key) {
            if (!*path && strcmp(it->string, "vehicles") == 0)
                continue;
            return fail(err, errlen, "%s: unknown key", where);
        }
        char *dst = base + f->off;
        switch (f->type) {
        case F_NUM:
            if (!cJSON_IsNumber(it) || !isfinite(it->valuedouble))
                return fail(err, errlen, "%s: expected a number", where);
            memcpy(dst, &it->valuedouble, sizeof(double));
            if (vis_flag && strcmp(f->key, "visibility_m") == 0)
                *vis_flag = 1;
            break;
        case F_INT: {
            const double v = it->valuedouble;
            if (!cJSON_IsNumber(it) || v != floor(v) || v < -2147483648.0 || v > 2147483647.0)
                return fail(err, errlen, "%s: expected an integer", where);
            const int32_t iv = (int32_t)v;
            memcpy(dst, &iv, sizeof iv);
            break;
        }
        case F_BOOL: {
            if (!cJSON_IsBool(it))
                return fail(err, errlen, "%s: expected true or false", where);
            const int b = cJSON_IsTrue(it) ? 1 : 0;
            memcpy(dst, &b, sizeof b);
            break;
        }
        case F_COVERAGE: {
            sel_coverage_t cv;
            if (cJSON_IsString(it) && strcmp(it->valuestring, "union") == 0)
                cv = SEL_COVERAGE_UNION;
            else if (cJSON_IsString(it) && strcmp(it->valuestring, "sum") == 0)
                cv = SEL_COVERAGE_SUM;
            else
                return fail(err, errlen, "%s: expected \"union\" or \"sum\"", where);
            memcpy(dst, &cv, sizeof cv);
            break;
        }
        case F_OBJ: {
            const int rc = fill(it, f->sub, dst, where, NULL, err, errlen);
            if (rc != CP_OK)
                return rc;
            break;
        }
        case F_ENUM: {
            int v = -1;
            for (int k = 0; cJSON_IsString(it) && f->names[k]; k++)
                if (strcmp(it->valuestring, f->names[k]) == 0)
                    v = k;
            if (v < 0)
                return fail(err, errlen, "%s: expected \"%s\" or \"%s\"", where, f->names[0], f->names[1]);
            memcpy(dst, &v, sizeof v);
            break;
        }
        case F_ARRAY: {
            if (!cJSON_IsArray(it))
                return fail(err, errlen, "%s: not an array", where);
            if (cJSON_GetArraySize(it) > f->capacity)
                return fail(err, errlen, "%s: %d entries, capacity is %d", where, cJSON_GetArraySize(it), f->capacity);
            int k = 0;
            for (const cJSON *e = it->child; e; e = e->next, k++) {
                char ewhere[180];
                (void)snprintf(ewhere, sizeof ewhere, "%s[%d]", where, k);
                char *elem = dst + (size_t)k * f->elem;
                memset(elem, 0, f->elem);
                if (f->sub == sighting_fields)      /* a sighting counts one pedestrian, fresh */
                    ((sel_sighting_t *)(void *)elem)->weight = 1.0;
                const int rc = fill(e, f->sub, elem, ewhere, NULL, err, errlen);
                if (rc != CP_OK)
                    return rc;
            }
            memcpy(base + f->count_off, &k, sizeof k);
            break;
        }
        }
    }
    for (const field_t *f = t; f->key; f++)
        if (f->required && !cJSON_GetObjectItemCaseSensitive(o, f->key))
            return fail(err, errlen, "%s%s%s: missing", path, *path ? "." : "", f->key);
    return CP_OK;
}

_Static_assert(sizeof(int) == sizeof(int32_t), "F_INT and F_BOOL store 32-bit ints");
_Static_assert(sizeof(sel_objective_t) == sizeof(int) && sizeof(sel_urgency_t) == sizeof(int), "F_ENUM stores ints");

int sel_instance_from_json(const char *text, sel_instance_t *inst, char *err, size_t errlen)
{
    if (!text || !inst)
        return CP_ERR_ARG;
    sel_instance_defaults(inst);
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithOpts(text, &end, 1);
    if (!root) {
        int line = 1, col = 1;
        for (const char *s = text; end && s < end && *s; s++, col++)
            if (*s == '\n') {
                line++;
                col = 0;
            }
        return fail(err, errlen, "malformed JSON at line %d column %d", line, col);
    }
    int rc = fill(root, top_fields, (char *)inst, "", NULL, err, errlen);
    const cJSON *vs = cJSON_GetObjectItemCaseSensitive(root, "vehicles");
    if (rc == CP_OK && !vs)
        rc = fail(err, errlen, "vehicles: missing");
    else if (rc == CP_OK && !cJSON_IsArray(vs))
        rc = fail(err, errlen, "vehicles: not an array");
    else if (rc == CP_OK && cJSON_GetArraySize(vs) > SEL_MAX_VEHICLES)
        rc = fail(err, errlen, "vehicles: %d vehicles, capacity is %d", cJSON_GetArraySize(vs), SEL_MAX_VEHICLES);
    if (rc == CP_OK) {
        int i = 0;
        for (const cJSON *v = vs->child; v && rc == CP_OK; v = v->next, i++) {
            char path[32];
            (void)snprintf(path, sizeof path, "vehicles[%d]", i);
            sel_vehicle_t *veh = &inst->vehicles[i];
            sel_vehicle_defaults(veh, 0, 0.0);
            rc = fill(v, vehicle_fields, (char *)veh, path, &veh->has_visibility, err, errlen);
        }
        inst->n_vehicles = i;
    }
    cJSON_Delete(root);
    if (rc == CP_OK && sel_validate(inst, err, errlen) != CP_OK)
        rc = CP_ERR_RANGE;
    return rc;
}

int sel_instance_load(const char *path, sel_instance_t *inst, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        (void)fail(err, errlen, "cannot open: %s", strerror(errno));
        return CP_ERR_IO;
    }
    char *buf = malloc(SEL_JSON_MAX_BYTES + 1);
    if (!buf) {
        (void)fclose(f);
        (void)fail(err, errlen, "out of memory");
        return CP_ERR_IO;
    }
    const size_t n = fread(buf, 1, SEL_JSON_MAX_BYTES + 1, f);
    const int bad = ferror(f);
    (void)fclose(f);
    int rc = CP_ERR_IO;
    if (bad)
        (void)fail(err, errlen, "read error");
    else if (n == 0)
        (void)fail(err, errlen, "empty file");
    else if (n > SEL_JSON_MAX_BYTES)
        (void)fail(err, errlen, "larger than %d bytes", SEL_JSON_MAX_BYTES);
    else if (memchr(buf, '\0', n))
        (void)fail(err, errlen, "contains a NUL byte");
    else {
        buf[n] = '\0';
        rc = sel_instance_from_json(buf, inst, err, errlen);
    }
    free(buf);
    return rc;
}

/* Appends to buf at *len; sets *len past cap on overflow. */
static void put(char *buf, size_t cap, size_t *len, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static void put(char *buf, size_t cap, size_t *len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(*len < cap ? buf + *len : NULL, *len < cap ? cap - *len : 0, fmt, ap);
    va_end(ap);
    *len += n > 0 ? (size_t)n : 0;
}

int sel_result_to_json(const sel_result_t *r, const sel_params_t *p, int64_t deadline_us, char *buf, size_t cap)
{
    size_t len = 0;
    put(buf, cap, &len, "{\"algo\": \"%s\", \"alloc\": \"%s\", \"joint\": %s, \"selected\": [", sel_algo_name(p->algo),
        sel_alloc_name(p->alloc), p->joint ? "true" : "false");
    for (int i = 0; i < r->n_selected; i++)
        put(buf, cap, &len, "%s%d", i ? ", " : "", (int)r->selected[i]);
    put(buf, cap, &len, "], \"F1\": %.10g, \"f1\": %.10g, \"f2\": %.10g, \"grants\": [", r->F1, r->f1, r->f2);
    for (int i = 0; i < r->n_selected; i++)
        put(buf, cap, &len, "%s{\"id\": %d, \"slots\": %d}", i ? ", " : "", (int)r->selected[i], (int)r->slots[i]);
    put(buf, cap, &len, "], \"F2\": %.10g, \"F\": %.10g, \"goodput_bps\": %.10g, \"energy_j\": %.10g", r->F2, r->F,
        r->goodput_bps, r->energy_j);
    put(buf, cap, &len, ", \"objective\": \"%s\"", sel_objective_name(r->objective));
    if (r->objective == SEL_OBJECTIVE_NEED)
        put(buf, cap, &len, ", \"need_covered\": %.10g, \"need_total\": %.10g, \"grid_cells\": %d, \"grid_dropped\": %d",
            r->need_covered, r->need_total, r->grid_cells, r->grid_dropped);
    put(buf, cap, &len, ", \"evaluations\": %lld", (long long)r->evaluations);
    if (r->elapsed_ns >= 0)
        put(buf, cap, &len, ", \"elapsed_us\": %.3f", (double)r->elapsed_ns / 1e3);
    else
        put(buf, cap, &len, ", \"elapsed_us\": null");
    if (deadline_us >= 0)
        put(buf, cap, &len, ", \"deadline_us\": %lld", (long long)deadline_us);
    else
        put(buf, cap, &len, ", \"deadline_us\": null");
    put(buf, cap, &len, ", \"deadline_hit\": %s, \"select_optimal\": %s, \"alloc_optimal\": %s, \"seed\": %llu}",
        r->deadline_hit ? "true" : "false", r->select_optimal ? "true" : "false",
        r->alloc_optimal ? "true" : "false", (unsigned long long)p->seed);
    return len < cap ? (int)len : CP_ERR_FULL;
}
