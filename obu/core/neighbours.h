/* The neighbour table: what the OBU knows of every other vehicle it hears,
 * one entry per vehicle id: its newest beacon and the evidence about the
 * link from it (link_est.h). Fixed capacity OBU_MAX_NEIGHBOURS; one
 * eviction policy: a new vehicle takes a free entry, else the entry silent
 * longest (counted in `evictions`) provided it has been silent longer than
 * evict_after_ns: a flood of new identities cannot push out vehicles that
 * are still heard (the newcomer is refused and counted in `refused`). A
 * sender whose sequence number goes back while its send time goes forward
 * restarted: its link evidence starts over. */
#ifndef OBU_NEIGHBOURS_H
#define OBU_NEIGHBOURS_H

#include <stdint.h>

#include "cp_beacon_t.h"
#include "link_est.h"
#include "obu_limits.h"
#include "plausibility.h"

typedef struct {
    int32_t id;             /* -1 = free */
    cp_beacon_t last;       /* newest beacon */
    int64_t last_rx_ns;
    link_est_link_t link;   /* beacons received and missed from this vehicle */
    plaus_track_t track;    /* its claims so far, for the track checks */
    int64_t beacons;        /* beacons recorded since the entry was taken */
} nbr_entry_t;

typedef struct {
    nbr_entry_t e[OBU_MAX_NEIGHBOURS];
    link_est_t est;         /* link estimator parameters */
    int64_t evict_after_ns; /* silence after which an entry may go to a new vehicle (0: at once) */
    int64_t evictions;      /* entries taken from a silent vehicle for a new one */
    int64_t refused;        /* new vehicles not tracked: every entry still live */
    int64_t restarts;       /* senders seen to restart (sequence back, send time forward) */
} nbr_table_t;

void nbr_init(nbr_table_t *t, double prior_weight, double link_memory);
void nbr_set_evict_after(nbr_table_t *t, int64_t evict_after_ns);
/* Records a beacon of b->vehicle_id received at now_ns: its entry's newest
 * beacon and link evidence (air: cp-chemu's numbers its envelope carried,
 * link_est.h, or LINK_EST_UNCOUNTED). Returns the entry, or NULL when the
 * vehicle is new and every entry is live. */
nbr_entry_t *nbr_observe(nbr_table_t *t, const cp_beacon_t *b, int64_t now_ns, link_est_air_t air);
/* The entry of id, live or not (NULL if none). */
nbr_entry_t *nbr_find(nbr_table_t *t, int32_t id);
/* The entry of id if heard within silent_ns of now_ns, else NULL. */
const nbr_entry_t *nbr_live(const nbr_table_t *t, int32_t id, int64_t now_ns, int64_t silent_ns);

#endif
