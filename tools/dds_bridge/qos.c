/* Route QoS (qos.h). */
#include "qos.h"

dds_qos_t *cpb_qos_create(const cpb_route_t *r)
{
    dds_qos_t *q = dds_create_qos();
    if (!q)
        return NULL;
    if (r->reliable)
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(CPB_MAX_BLOCKING_MS));
    else
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, r->history);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    if (r->deadline_ms > 0)
        dds_qset_deadline(q, DDS_MSECS(r->deadline_ms));
    dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);
    return q;
}
