/* Routes file parser (routes.h). Each [route] block's keys go through a
 * cp_config table over a text form of the route, so range and type errors
 * are worded like the daemons' own config; the block is then checked as a
 * whole (required keys, enum values, names, duplicates). */
#define _POSIX_C_SOURCE 200809L
#include "routes.h"

#include <ctype.h>
#include <errno.h>
#include <stddef.h>
#include <string.h>

#include "cp_config.h"
#include "cp_err.h"

/* A block as read, before it is checked. */
typedef struct {
    char channel[CP_CFG_STRING_MAX];
    char topic[CP_CFG_STRING_MAX];
    char type[CP_CFG_STRING_MAX];
    char direction[CP_CFG_STRING_MAX];
    char reliability[CP_CFG_STRING_MAX];
    long long history;
    long long deadline_ms;
} raw_route_t;

#define S(field, def, help) { #field, CP_CFG_STRING, offsetof(raw_route_t, field), 0, 0, def, help }
static const cp_cfg_entry_t route_table[] = {
    S(channel, "", "LCM channel, plain name"),
    S(topic, "", "DDS topic, rt/ + ROS 2 name"),
    S(type, "", "message type (bridge_types.c)"),
    S(direction, "", "lcm_to_dds, dds_to_lcm or both"),
    S(reliability, "reliable", "reliable or best_effort"),
    { "history", CP_CFG_INT, offsetof(raw_route_t, history), 1, CPB_MAX_HISTORY, "10",
      "KEEP_LAST history depth" },
    { "deadline_ms", CP_CFG_INT, offsetof(raw_route_t, deadline_ms), 0, CPB_MAX_DEADLINE_MS, "0",
      "DDS deadline period, 0 = none" },
};
#undef S
#define N_KEYS (sizeof route_table / sizeof route_table[0])

int cpb_channel_valid(const char *c)
{
    size_t n = strlen(c);
    if (n == 0 || n >= CP_CHANNEL_MAX)
        return CP_ERR_PARSE;
    for (size_t i = 0; i < n; i++)
        if (!isalnum((unsigned char)c[i]) && c[i] != '_')
            return CP_ERR_PARSE;
    return CP_OK;
}

int cpb_topic_valid(const char *t)
{
    if (strncmp(t, "rt/", 3) != 0 || strlen(t) >= CPB_TOPIC_MAX)
        return CP_ERR_PARSE;
    const char *p = t + 3;
    if (*p == '\0' || strstr(p, "__"))
        return CP_ERR_PARSE;
    int token_start = 1;
    for (; *p; p++) {
        if (*p == '/') {
            if (token_start)
                return CP_ERR_PARSE; /* empty token */
            token_start = 1;
            continue;
        }
        if (!isalnum((unsigned char)*p) && *p != '_')
            return CP_ERR_PARSE;
        if (token_start && isdigit((unsigned char)*p))
            return CP_ERR_PARSE;
        token_start = 0;
    }
    return token_start ? CP_ERR_PARSE : CP_OK; /* trailing '/' */
}

const char *cpb_dir_name(cpb_dir_t d)
{
    switch (d) {
    case CPB_LCM_TO_DDS: return "lcm_to_dds";
    case CPB_DDS_TO_LCM: return "dds_to_lcm";
    case CPB_BOTH: return "both";
    }
    return "?";
}

/* Validates the block that started at line `line` and appends it. */
static int finish(cpb_routes_t *rt, const raw_route_t *raw, const char *name, int line, char *err,
                  size_t errlen)
{
    static const char *const required[] = { "channel", "topic", "type", "direction" };
    const char *vals[] = { raw->channel, raw->topic, raw->type, raw->direction };
    for (size_t i = 0; i < 4; i++)
        if (vals[i][0] == '\0') {
            (void)snprintf(err, errlen, "%s:%d: %s: missing in this [route]", name, line, required[i]);
            return CP_ERR_PARSE;
        }
    if (rt->n >= CPB_MAX_ROUTES) {
        (void)snprintf(err, errlen, "%s:%d: [route]: more than %d routes", name, line, CPB_MAX_ROUTES);
        return CP_ERR_FULL;
    }
    cpb_route_t *r = &rt->r[rt->n];
    memset(r, 0, sizeof *r);
    if (cpb_channel_valid(raw->channel)) {
        (void)snprintf(err, errlen, "%s:%d: channel: '%s' is not a plain LCM channel name "
                       "(1..%d of A-Z a-z 0-9 _)", name, line, raw->channel, CP_CHANNEL_MAX - 1);
        return CP_ERR_PARSE;
    }
    if (cpb_topic_valid(raw->topic)) {
        (void)snprintf(err, errlen, "%s:%d: topic: '%s' is not rt/ followed by a ROS 2 name",
                       name, line, raw->topic);
        return CP_ERR_PARSE;
    }
    r->type = cpb_type_find(raw->type);
    if (!r->type) {
        int off = snprintf(err, errlen, "%s:%d: type: unknown '%s' (known:", name, line, raw->type);
        for (size_t i = 0; i < cpb_n_types && off > 0 && (size_t)off < errlen; i++)
            off += snprintf(err + off, errlen - (size_t)off, " %s", cpb_types[i].name);
        if (off > 0 && (size_t)off < errlen)
            (void)snprintf(err + off, errlen - (size_t)off, ")");
        return CP_ERR_UNKNOWN;
    }
    if (!strcmp(raw->direction, "lcm_to_dds"))
        r->dir = CPB_LCM_TO_DDS;
    else if (!strcmp(raw->direction, "dds_to_lcm"))
        r->dir = CPB_DDS_TO_LCM;
    else if (!strcmp(raw->direction, "both"))
        r->dir = CPB_BOTH;
    else {
        (void)snprintf(err, errlen, "%s:%d: direction: '%s' is not lcm_to_dds, dds_to_lcm or both",
                       name, line, raw->direction);
        return CP_ERR_PARSE;
    }
    if (!strcmp(raw->reliability, "reliable"))
        r->reliable = 1;
    else if (!strcmp(raw->reliability, "best_effort"))
        r->reliable = 0;
    else {
        (void)snprintf(err, errlen, "%s:%d: reliability: '%s' is not reliable or best_effort",
                       name, line, raw->reliability);
        return CP_ERR_PARSE;
    }
    for (int i = 0; i < rt->n; i++) {
        if (!strcmp(rt->r[i].channel, raw->channel)) {
            (void)snprintf(err, errlen, "%s:%d: channel: '%s' already has a route", name, line,
                           raw->channel);
            return CP_ERR_PARSE;
        }
        if (!strcmp(rt->r[i].topic, raw->topic)) {
            (void)snprintf(err, errlen, "%s:%d: topic: '%s' already has a route", name, line,
                           raw->topic);
            return CP_ERR_PARSE;
        }
    }
    /* Lengths were checked by cpb_channel_valid / cpb_topic_valid. */
    memcpy(r->channel, raw->channel, strlen(raw->channel) + 1);
    memcpy(r->topic, raw->topic, strlen(raw->topic) + 1);
    r->history = (int)raw->history;
    r->deadline_ms = raw->deadline_ms;
    rt->n++;
    return CP_OK;
}

int cpb_routes_parse(cpb_routes_t *rt, FILE *f, const char *name, char *err, size_t errlen)
{
    raw_route_t raw;
    int in_block = 0, block_line = 0, lineno = 0, rc;
    char line[512], why[200];
    rt->n = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            (void)snprintf(err, errlen, "%s:%d: line too long", name, lineno);
            return CP_ERR_PARSE;
        }
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *s = cp_config_trim(line);
        if (*s == '\0')
            continue;
        if (*s == '[') {
            if (strcmp(s, "[route]") != 0) {
                (void)snprintf(err, errlen, "%s:%d: unknown section '%s' (only [route])", name, lineno, s);
                return CP_ERR_PARSE;
            }
            if (in_block && (rc = finish(rt, &raw, name, block_line, err, errlen)) != CP_OK)
                return rc;
            memset(&raw, 0, sizeof raw);
            if ((rc = cp_config_defaults(route_table, N_KEYS, &raw)) != CP_OK) {
                (void)snprintf(err, errlen, "%s: bad route defaults", name);
                return rc;
            }
            in_block = 1;
            block_line = lineno;
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) {
            (void)snprintf(err, errlen, "%s:%d: expected 'key = value' or [route]", name, lineno);
            return CP_ERR_PARSE;
        }
        *eq = '\0';
        char *key = cp_config_trim(s), *val = cp_config_trim(eq + 1);
        if (!in_block) {
            (void)snprintf(err, errlen, "%s:%d: %s: outside a [route] block", name, lineno, key);
            return CP_ERR_PARSE;
        }
        if ((rc = cp_config_set(route_table, N_KEYS, &raw, key, val, why, sizeof why)) != CP_OK) {
            (void)snprintf(err, errlen, "%s:%d: %s", name, lineno, why);
            return rc;
        }
    }
    if (ferror(f)) {
        (void)snprintf(err, errlen, "%s: read error", name);
        return CP_ERR_IO;
    }
    if (in_block && (rc = finish(rt, &raw, name, block_line, err, errlen)) != CP_OK)
        return rc;
    if (rt->n == 0) {
        (void)snprintf(err, errlen, "%s: no [route] blocks", name);
        return CP_ERR_PARSE;
    }
    return CP_OK;
}

int cpb_routes_load(cpb_routes_t *rt, const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        (void)snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return CP_ERR_IO;
    }
    int rc = cpb_routes_parse(rt, f, path, err, errlen);
    (void)fclose(f);
    return rc;
}
