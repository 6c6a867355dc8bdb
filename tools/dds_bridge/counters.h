/* The bridge's counters and their report, cp_bridge_status_t on
 * BRIDGE_STATUS once a second (cumulative since start). */
#ifndef CPB_COUNTERS_H
#define CPB_COUNTERS_H

#include <stdint.h>

#include "cp_bridge_status_t.h"
#include "cp_time.h"

typedef struct {
    int64_t lcm_to_dds;        /* samples written to DDS */
    int64_t dds_to_lcm;        /* messages published into LCM */
    int64_t dropped;           /* write/publish failures, DDS samples lost */
    int64_t conversion_errors; /* undecodable or out-of-range messages */
    int64_t deadline_missed;   /* requested + offered deadline misses */
    int64_t loops_suppressed;  /* own injections not sent back */
} cpb_counters_t;

/* Fills a status report from the counters. */
void cpb_counters_report(const cpb_counters_t *c, int n_routes, int64_t seq, cp_wall_us_t utime,
                         cp_bridge_status_t *out);

#endif /* CPB_COUNTERS_H */
