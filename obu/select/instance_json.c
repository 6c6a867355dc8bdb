/* Instance reader (libcjson) and result writer for cp-select,
 * specs/selection.md sections 1 and 6. Table-driven: each JSON object is
 * walked key by key against the table of its fields, so an unknown,
 * misspelt or repeated key is an error rather than a silent default. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "instance_json.h"
#include "sel_priv.h"

typedef enum { F_NUM, F_INT, F_BOOL, F_COVERAGE, F_OBJ } ftype_t;

typedef struct field {
    const char *key;
    ftype_t type;
    size_t off;                    /* into the struct being filled */
    const struct field *sub;       /* F_OBJ: fields of the nested object */
    int required;
    int *flag;                     /* set to 1 when present (optional) */
} field_t;

/* A malformed input file: a one-line message naming the field. */
#define fail(err, errlen, ...) sel_fail(err, errlen, CP_ERR_PARSE, __VA_ARGS__)

#define OFF(T, f) offsetof(T, f)

static const field_t camera_fields[] = {
    {"exposure_s", F_NUM, OFF(sel_camera_t, exposure_s), NULL, 0, NULL},
    {"focal_m", F_NUM, OFF(sel_camera_t, focal_m), NULL, 0, NULL},
    {"pixel_m", F_NUM, OFF(sel_camera_t, pixel_m), NULL, 0, NULL},
    {"depth_m", F_NUM, OFF(sel_camera_t, depth_m), NULL, 0, NULL},
    {NULL, F_NUM, 0, NULL, 0, NULL}};
static const field_t weight_fields[] = {
    {"coverage", F_NUM, OFF(sel_weights_t, coverage), NULL, 0, NULL},
    {"blur", F_NUM, OFF(sel_weights_t, blur), NULL, 0, NULL},
    {"throughput", F_NUM, OFF(sel_weights_t, throughput), NULL, 0, NULL},
    {"energy", F_NUM, OFF(sel_weights_t, energy), NULL, 0, NULL},
    {NULL, F_NUM, 0, NULL, 0, NULL}};
static const field_t rb_fields[] = {
    {"slots", F_INT, OFF(sel_rb_t, slots), NULL, 0, NULL},
    {"slot_bits", F_NUM, OFF(sel_rb_t, slot_bits), NULL, 0, NULL},
    {"slot_s", F_NUM, OFF(sel_rb_t, slot_s), NULL, 0, NULL},
    {"period_s", F_NUM, OFF(sel_rb_t, period_s), NULL, 0, NULL},
    {NULL, F_NUM, 0, NULL, 0, NULL}};
/* "ego" fills two instance fields; offsets are into sel_instance_t. */
static const field_t ego_fields[] = {
    {"lane", F_INT, OFF(sel_instance_t, ego_lane), NULL, 0, NULL},
    {"speed_mps", F_NUM, OFF(sel_instance_t, ego_speed_mps), NULL, 0, NULL},
    {NULL, F_NUM, 0, NULL, 0, NULL}};
static const field_t vehicle_fields[] = {
    {"id", F_INT, OFF(sel_vehicle_t, id), NULL, 1, NULL},
    {"x", F_NUM, OFF(sel_vehicle_t, x), NULL, 1, NULL},
    {"y", F_NUM, OFF(sel_vehicle_t, y), NULL, 0, NULL},
    {"lane", F_INT, OFF(sel_vehicle_t, lane), NULL, 0, NULL},
    {"speed_mps", F_NUM, OFF(sel_vehicle_t, speed_mps), NULL, 0, NULL},
    {"beta", F_NUM, OFF(sel_vehicle_t, beta), NULL, 0, NULL},
    {"mean_delay_ms", F_NUM, OFF(sel_vehicle_t, mean_delay_ms), NULL, 0, NULL},
    {"tx_power_dbm", F_NUM, OFF(sel_vehicle_t, tx_power_dbm), NULL, 0, NULL},
    {"demand_bits", F_NUM, OFF(sel_vehicle_t, demand_bits), NULL, 0, NULL},
    {"candidate", F_BOOL, OFF(sel_vehicle_t, candidate), NULL, 0, NULL},
    {"visibility_m", F_NUM, OFF(sel_vehicle_t, visibility_m), NULL, 0, NULL},
    {NULL, F_NUM, 0, NULL, 0, NULL}};
/* Top level; "vehicles" is handled apart. */
static const field_t top_fields[] = {
    {"M", F_INT, OFF(sel_instance_t, M), NULL, 1, NULL},
    {"visibility_m", F_NUM, OFF(sel_instance_t, visibility_m), NULL, 0, NULL},
    {"decay_per_m", F_NUM, OFF(sel_instance_t, decay_per_m), NULL, 0, NULL},
    {"coverage", F_COVERAGE, OFF(sel_instance_t, coverage), NULL, 0, NULL},
    {"channel_aware", F_BOOL, OFF(sel_instance_t, channel_aware), NULL, 0, NULL},
    {"max_delay_ms", F_NUM, OFF(sel_instance_t, max_delay_ms), NULL, 0, NULL},
    {"camera", F_OBJ, OFF(sel_instance_t, camera), camera_fields, 0, NULL},
    {"weights", F_OBJ, OFF(sel_instance_t, weights), weight_fields, 0, NULL},
    {"blur_ref_speed_mps", F_NUM, OFF(sel_instance_t, blur_ref_speed_mps), NULL, 0, NULL},
    {"ego", F_OBJ, 0, ego_fields, 0, NULL},
    {"rb", F_OBJ, OFF(sel_instance_t, rb), rb_fields, 0, NULL},
    {NULL, F_NUM, 0, NULL, 0, NULL}};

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
        }
    }
    for (const field_t *f = t; f->key; f++)
        if (f->required && !cJSON_GetObjectItemCaseSensitive(o, f->key))
            return fail(err, errlen, "%s%s%s: missing", path, *path ? "." : "", f->key);
    return CP_OK;
}

_Static_assert(sizeof(int) == sizeof(int32_t), "F_INT and F_BOOL store 32-bit ints");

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
