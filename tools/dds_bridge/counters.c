/* Counter report (counters.h). */
#include "counters.h"

void cpb_counters_report(const cpb_counters_t *c, int n_routes, int64_t seq, cp_wall_us_t utime,
                         cp_bridge_status_t *out)
{
    out->utime = utime;
    out->seq = seq;
    out->n_routes = n_routes;
    out->lcm_to_dds = c->lcm_to_dds;
    out->dds_to_lcm = c->dds_to_lcm;
    out->dropped = c->dropped;
    out->conversion_errors = c->conversion_errors;
    out->deadline_missed = c->deadline_missed;
    out->loops_suppressed = c->loops_suppressed;
}
