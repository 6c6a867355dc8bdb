/* The OBU's transmit path, shared by both roles: every over-the-air message
 * is wrapped in an ota_packet_t carrying the OBU's semi-persistent
 * reservation request and published on OTA_TX.
 *
 * The reservation: one resource of S sub-channels per beacon period for
 * beacons and control, plus the granted stream slots rounded up to whole
 * resources while streaming. The skip rule: a control message (request,
 * Ack, grant) goes out at once and takes the place of the next periodic
 * beacon (at most two are skipped), so the OBU's packet rate, and with it
 * its reservation, stays that of its beacons. */
#ifndef OBU_TX_H
#define OBU_TX_H

#include <stdint.h>

#include "obu_ctx.h"

/* Starts the beacon timer at a random phase within one period (seeded from
 * c->rng) so OBUs started together do not transmit in lockstep. */
void obu_tx_init(obu_ctx_t *c);
/* Wraps an encoded inner message for dst and publishes it. Returns 0 or a
 * negative cp_err_t (counted in tx_errors). */
int obu_tx_send(obu_ctx_t *c, int32_t dst, const void *inner, int len, int air_bytes);
/* A broadcast control message (request, grant): sent now, in the place of
 * the next periodic beacon. */
int obu_tx_control(obu_ctx_t *c, const void *inner, int len);
/* The reservation asked of the sidelink. */
void obu_tx_reservation(const obu_ctx_t *c, int *rsv_slots, int *rri_ms);
/* The helper's stream grant: slots per period, 0 when it stops streaming. */
void obu_tx_set_stream_slots(obu_ctx_t *c, int slots);
/* A periodic beacon. */
int obu_tx_beacon(obu_ctx_t *c, int64_t demand_bits);
/* An Ack: a beacon answering request_id of ego_id (with the fraction of the
 * ego's beacons received), sent as a control message. */
int obu_tx_ack(obu_ctx_t *c, int64_t request_id, int32_t ego_id, int64_t demand_bits);
/* A beacon due more than tol_ns after now moves to now (one shorter
 * interval, then the period from there), unless one went within tol_ns: a
 * streaming helper's beacons go with its frames. */
void obu_tx_align_beacon(obu_ctx_t *c, int64_t tol_ns);
/* How far a beacon may sit from the frame it goes with (ns). */
#define OBU_BEACON_ALIGN_NS (3 * 1000000LL)
/* Runs the beacon timer at c->now: returns 1 when a periodic beacon is due
 * now, 0 when none is or a control message took its place. */
int obu_tx_beacon_due(obu_ctx_t *c);

#endif
