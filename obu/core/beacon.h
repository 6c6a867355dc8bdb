/* The beacon an OBU sends every beacon period, and as its Ack to a help
 * request: built from the vehicle's own state and what the OBU reports
 * about itself. Pure: no clock, no bus, no OBU state. */
#ifndef OBU_BEACON_H
#define OBU_BEACON_H

#include <stdint.h>

#include "cp_beacon_t.h"
#include "cp_vehicle_state_t.h"

typedef struct {
    int32_t vehicle_id;
    int64_t utime;              /* wall clock stamp */
    int64_t seq;                /* beacon sequence number */
    int64_t request_id;         /* the request this Ack answers; -1 for a periodic beacon */
    int32_t ack_ego_id;         /* the ego that request came from; -1 for a periodic beacon */
    int volunteer;              /* offers to help */
    double visual_range_m;
    double tx_power_dbm;
    double mean_delay_ms;       /* delay the OBU expects for its stream */
    int64_t demand_bits;        /* bits per grant period its stream needs */
    int link_expected;          /* beacons of the requesting ego expected and received */
    int link_received;          /* within the sequence window (expected 0: unknown) */
} beacon_info_t;

void beacon_build(cp_beacon_t *b, const cp_vehicle_state_t *self, const beacon_info_t *info);

#endif
