#define _POSIX_C_SOURCE 200809L
#include "cp_config.h"
#include "cp_err.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const cp_cfg_entry_t *find(const cp_cfg_entry_t *t, size_t n, const char *key)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(t[i].name, key) == 0)
            return &t[i];
    return NULL;
}

int cp_config_set(const cp_cfg_entry_t *table, size_t n, void *cfg, const char *key,
                  const char *value, char *err, size_t errlen)
{
    const cp_cfg_entry_t *e = find(table, n, key);
    if (!e) {
        (void)snprintf(err, errlen, "unknown key '%s'", key);
        return CP_ERR_UNKNOWN;
    }
    char *field = (char *)cfg + e->offset;
    char *end = NULL;
    errno = 0;
    switch (e->type) {
    case CP_CFG_INT: {
        long long v = strtoll(value, &end, 10);
        if (errno || end == value || *end != '\0') {
            (void)snprintf(err, errlen, "%s: '%s' is not an integer", key, value);
            return CP_ERR_PARSE;
        }
        if ((double)v < e->min || (double)v > e->max) {
            (void)snprintf(err, errlen, "%s: %lld outside [%g, %g]", key, v, e->min, e->max);
            return CP_ERR_RANGE;
        }
        *(long long *)field = v;
        return CP_OK;
    }
    case CP_CFG_DOUBLE: {
        double v = strtod(value, &end);
        if (errno || end == value || *end != '\0' || !isfinite(v)) {
            (void)snprintf(err, errlen, "%s: '%s' is not a number", key, value);
            return CP_ERR_PARSE;
        }
        if (v < e->min || v > e->max) {
            (void)snprintf(err, errlen, "%s: %g outside [%g, %g]", key, v, e->min, e->max);
            return CP_ERR_RANGE;
        }
        *(double *)field = v;
        return CP_OK;
    }
    case CP_CFG_BOOL:
        if (!strcmp(value, "true") || !strcmp(value, "1") || !strcmp(value, "yes")) {
            *(int *)field = 1;
            return CP_OK;
        }
        if (!strcmp(value, "false") || !strcmp(value, "0") || !strcmp(value, "no")) {
            *(int *)field = 0;
            return CP_OK;
        }
        (void)snprintf(err, errlen, "%s: '%s' is not a boolean (true/false)", key, value);
        return CP_ERR_PARSE;
    case CP_CFG_STRING:
        if (strlen(value) >= CP_CFG_STRING_MAX) {
            (void)snprintf(err, errlen, "%s: longer than %d characters", key, CP_CFG_STRING_MAX - 1);
            return CP_ERR_RANGE;
        }
        (void)snprintf(field, CP_CFG_STRING_MAX, "%s", value);
        return CP_OK;
    }
    (void)snprintf(err, errlen, "%s: bad table entry", key);
    return CP_ERR_ARG;
}

int cp_config_defaults(const cp_cfg_entry_t *table, size_t n, void *cfg)
{
    char err[160];
    for (size_t i = 0; i < n; i++) {
        int rc = cp_config_set(table, n, cfg, table[i].name, table[i].def, err, sizeof err);
        if (rc != CP_OK) {
            (void)fprintf(stderr, "config default invalid: %s\n", err);
            return rc;
        }
    }
    return CP_OK;
}

int cp_config_set_pair(const cp_cfg_entry_t *table, size_t n, void *cfg, const char *pair,
                       char *err, size_t errlen)
{
    const char *eq = strchr(pair, '=');
    if (!eq || eq == pair) {
        (void)snprintf(err, errlen, "'%s' is not key=value", pair);
        return CP_ERR_PARSE;
    }
    char key[64];
    size_t klen = (size_t)(eq - pair);
    if (klen >= sizeof key) {
        (void)snprintf(err, errlen, "key too long in '%s'", pair);
        return CP_ERR_PARSE;
    }
    memcpy(key, pair, klen);
    key[klen] = '\0';
    return cp_config_set(table, n, cfg, key, eq + 1, err, errlen);
}

char *cp_config_trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}

int cp_config_load(const cp_cfg_entry_t *table, size_t n, void *cfg, const char *path,
                   char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        (void)snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return CP_ERR_IO;
    }
    char line[512];
    int lineno = 0, rc = CP_OK;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            (void)snprintf(err, errlen, "%s:%d: line too long", path, lineno);
            rc = CP_ERR_PARSE;
            break;
        }
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *s = cp_config_trim(line);
        if (*s == '\0')
            continue;
        char *eq = strchr(s, '=');
        if (!eq) {
            (void)snprintf(err, errlen, "%s:%d: expected 'key = value'", path, lineno);
            rc = CP_ERR_PARSE;
            break;
        }
        *eq = '\0';
        char *key = cp_config_trim(s), *val = cp_config_trim(eq + 1);
        char why[200];
        rc = cp_config_set(table, n, cfg, key, val, why, sizeof why);
        if (rc != CP_OK) {
            (void)snprintf(err, errlen, "%s:%d: %s", path, lineno, why);
            break;
        }
    }
    (void)fclose(f);
    return rc;
}

static const char *type_name(cp_cfg_type_t t)
{
    switch (t) {
    case CP_CFG_INT: return "int";
    case CP_CFG_DOUBLE: return "double";
    case CP_CFG_BOOL: return "bool";
    case CP_CFG_STRING: return "string";
    }
    return "?";
}

void cp_config_print_help(const cp_cfg_entry_t *table, size_t n, FILE *out)
{
    (void)fprintf(out, "%-24s %-7s %-22s %-14s %s\n", "key", "type", "range", "default", "meaning");
    for (size_t i = 0; i < n; i++) {
        const cp_cfg_entry_t *e = &table[i];
        char range[32] = "-";
        if (e->type == CP_CFG_INT || e->type == CP_CFG_DOUBLE)
            (void)snprintf(range, sizeof range, "[%g, %g]", e->min, e->max);
        (void)fprintf(out, "%-24s %-7s %-22s %-14s %s\n", e->name, type_name(e->type), range,
                      e->def, e->help);
    }
}

void cp_config_print(const cp_cfg_entry_t *table, size_t n, const void *cfg, FILE *out)
{
    for (size_t i = 0; i < n; i++) {
        const char *field = (const char *)cfg + table[i].offset;
        switch (table[i].type) {
        case CP_CFG_INT: (void)fprintf(out, "%s = %lld\n", table[i].name, *(const long long *)field); break;
        case CP_CFG_DOUBLE: (void)fprintf(out, "%s = %g\n", table[i].name, *(const double *)field); break;
        case CP_CFG_BOOL: (void)fprintf(out, "%s = %s\n", table[i].name, *(const int *)field ? "true" : "false"); break;
        case CP_CFG_STRING: (void)fprintf(out, "%s = %s\n", table[i].name, field); break;
        }
    }
}
