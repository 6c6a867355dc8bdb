/* DDS QoS of one route, from its config: reliability (reliable or best
 * effort), KEEP_LAST history of the configured depth, an optional deadline,
 * volatile durability (ROS 2's default "sensor"/"default" profiles differ
 * only in reliability and depth), and IGNORELOCAL_PARTICIPANT so a bridge's
 * reader never sees its own writer's samples. */
#ifndef CPB_QOS_H
#define CPB_QOS_H

#include "dds/dds.h"
#include "routes.h"

/* Blocking bound of a reliable write when the history is full. */
#define CPB_MAX_BLOCKING_MS 100

/* Returns a new QoS for r (caller deletes it with dds_delete_qos), or NULL
 * when out of memory (init time only). */
dds_qos_t *cpb_qos_create(const cpb_route_t *r);

#endif /* CPB_QOS_H */
