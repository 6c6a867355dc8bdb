/* cp-dds-bridge core: carries the routes of a route table between an LCM
 * instance and a DDS participant, in one thread, with no socket or clock of
 * its own beyond the two handles it is given (time comes in as arguments).
 *
 *   cpb_bridge_init   creates a topic per route, a writer for LCM -> DDS, a
 *                     reader for DDS -> LCM, and the LCM subscriptions
 *   cpb_bridge_step   waits for LCM or DDS traffic until a deadline and
 *                     forwards it
 *   cpb_bridge_tick   once per status period: collects DDS deadline / lost
 *                     sample counts, publishes cp_bridge_status_t
 *   cpb_bridge_fini   deletes everything init created
 *
 * All storage (scratch, samples, the LCM encode buffer) is inside the
 * struct, which the caller allocates once (it is about 600 kB: keep it
 * static or on the heap, not on a thread stack). */
#ifndef CPB_BRIDGE_H
#define CPB_BRIDGE_H

#include <lcm/lcm.h>
#include <signal.h>
#include <stdint.h>

#include "bridge_types.h"
#include "counters.h"
#include "cp_time.h"
#include "dds/dds.h"
#include "loopguard.h"
#include "routes.h"
#include "wake.h"

#define CPB_TAKE_BATCH 16      /* DDS samples taken per dds_take */
#define CPB_STATUS_BUF 256     /* encoded cp_bridge_status_t */

/* Stable log event ids (cp_log.h). */
enum {
    CPB_EV_START = 800,
    CPB_EV_ROUTE = 801,
    CPB_EV_MATCHED = 802,
    CPB_EV_CONVERT = 803,
    CPB_EV_WRITE = 804,
    CPB_EV_PUBLISH = 805,
    CPB_EV_DEADLINE = 806,
    CPB_EV_LOST = 807,
    CPB_EV_QOS = 808,
    CPB_EV_STATUS = 809,
    CPB_EV_STOP = 810,
    CPB_EV_LOOP = 811
};

struct cpb_bridge;

typedef struct {
    cpb_route_t cfg;
    struct cpb_bridge *b;
    dds_entity_t topic, writer, reader;    /* 0 when unused */
    lcm_subscription_t *sub;
    cpb_loopguard_t guard;
    int32_t matched;                       /* remote readers last seen */
    int64_t lost_seen, incompatible_seen;  /* totals already counted */
} cpb_route_state_t;

typedef struct cpb_bridge {
    lcm_t *lc;
    dds_entity_t participant;
    int n_routes;
    cpb_route_state_t routes[CPB_MAX_ROUTES];
    cpb_counters_t cnt;
    cpb_wake_t wake;
    dds_listener_t *listener;
    char status_channel[CP_CHANNEL_MAX];
    cp_mono_ns_t status_period, next_status;
    int64_t status_seq;
    cp_mono_ns_t now;                      /* time of the current step */
    cpb_scratch_t scratch;
    cpb_dds_any_t sample;
    uint8_t status_buf[CPB_STATUS_BUF];
    uint8_t buf[CPB_LCM_BUF_MAX];
} cpb_bridge_t;

/* status_channel "" disables the status report. Returns 0 or a negative
 * cp_err_t (logged); on failure everything created is deleted again. */
int cpb_bridge_init(cpb_bridge_t *b, const cpb_routes_t *rt, lcm_t *lc, dds_entity_t participant,
                    const char *status_channel, cp_mono_ns_t status_period, cp_mono_ns_t now);

/* Waits until deadline (or *stop) for LCM messages and DDS samples and
 * forwards what arrives; returns after the first batch of work or at the
 * deadline. now is the current monotonic time. Returns the number of
 * messages forwarded or suppressed, 0 on timeout, negative on error. */
int cpb_bridge_step(cpb_bridge_t *b, cp_mono_ns_t now, cp_mono_ns_t deadline,
                    const volatile sig_atomic_t *stop);

/* Takes every pending DDS sample of every reader and publishes it into LCM.
 * Returns the number taken. (cpb_bridge_step calls it; tests too.) */
int cpb_bridge_drain_dds(cpb_bridge_t *b, cp_mono_ns_t now);

/* When now has reached the next status time: updates the DDS-side counters
 * and publishes the status report; returns 1 then, else 0. */
int cpb_bridge_tick(cpb_bridge_t *b, cp_mono_ns_t now, cp_wall_us_t wall);

/* The next time cpb_bridge_tick has work (a deadline for cpb_bridge_step). */
cp_mono_ns_t cpb_bridge_next_tick(const cpb_bridge_t *b);

void cpb_bridge_fini(cpb_bridge_t *b);

#endif /* CPB_BRIDGE_H */
