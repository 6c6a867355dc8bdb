/* The route table of cp-dds-bridge: which LCM channel maps to which DDS
 * topic, with which type, in which direction and with which QoS.
 *
 * Routes file (one block per route, "key = value" lines, '#' comments):
 *
 *   [route]
 *   channel     = FUSED_1                        # LCM channel, plain name
 *   topic       = rt/cpobu/veh1/fused_objects    # ROS 2 style: "rt/" + ROS name
 *   type        = fused_objects                  # bridge_types.h table name
 *   direction   = lcm_to_dds | dds_to_lcm | both
 *   reliability = reliable | best_effort         # default reliable
 *   history     = 10                             # KEEP_LAST depth, 1..1000
 *   deadline_ms = 0                              # 0 = none, else 1..3600000
 *
 * Every error names the file, the line and the key. */
#ifndef CPB_ROUTES_H
#define CPB_ROUTES_H

#include <stddef.h>
#include <stdio.h>

#include "bridge_types.h"
#include "cp_channels.h"

#define CPB_MAX_ROUTES 32   /* routes in one bridge */
#define CPB_TOPIC_MAX 96    /* DDS topic name incl. NUL */
#define CPB_MAX_HISTORY 1000
#define CPB_MAX_DEADLINE_MS 3600000

typedef enum {
    CPB_LCM_TO_DDS = 1,
    CPB_DDS_TO_LCM = 2,
    CPB_BOTH = 3
} cpb_dir_t;

typedef struct {
    char channel[CP_CHANNEL_MAX];
    char topic[CPB_TOPIC_MAX];
    const cpb_type_t *type;
    cpb_dir_t dir;
    int reliable;          /* 1 reliable, 0 best effort */
    int history;           /* KEEP_LAST depth */
    long long deadline_ms; /* 0: no deadline */
} cpb_route_t;

typedef struct {
    int n;
    cpb_route_t r[CPB_MAX_ROUTES];
} cpb_routes_t;

/* Parses a routes file from f (name is used in messages). 0, or a negative
 * cp_err_t with "NAME:LINE: key: reason" in err. */
int cpb_routes_parse(cpb_routes_t *rt, FILE *f, const char *name, char *err, size_t errlen);

/* Opens and parses path. */
int cpb_routes_load(cpb_routes_t *rt, const char *path, char *err, size_t errlen);

/* Checks a topic name: "rt/" followed by a ROS 2 name (tokens of
 * [A-Za-z0-9_] not starting with a digit, separated by single '/', no
 * trailing '/', no "__"). Returns 0 or CP_ERR_PARSE. */
int cpb_topic_valid(const char *topic);

/* Checks an LCM channel: 1..CP_CHANNEL_MAX-1 characters of [A-Za-z0-9_]
 * (LCM subscribes by regex, so no metacharacters). 0 or CP_ERR_PARSE. */
int cpb_channel_valid(const char *channel);

const char *cpb_dir_name(cpb_dir_t d);

#endif /* CPB_ROUTES_H */
