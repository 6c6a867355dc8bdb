/* The neighbour table: what the OBU knows of every other vehicle it hears,
 * one entry per vehicle id: its newest beacon and the evidence about the
 * link from it (link_est.h). Fixed capacity OBU_MAX_NEIGHBOURS; one
 * eviction policy: a new vehicle takes a free entry, else the entry silent
 * longest (counted in `evictions`). */
#ifndef OBU_NEIGHBOURS_H
#define OBU_NEIGHBOURS_H

#include <stdint.h>

#include "cp_beacon_t.h"
#include "link_est.h"
#include "obu_limits.h"

typedef struct {
    int32_t id;             /* -1 = free */
    cp_beacon_t last;       /* newest beacon */
    int64_t last_rx_ns;
    link_est_link_t link;   /* beacons received and missed from this vehicle */
} nbr_entry_t;

typedef struct {
    nbr_entry_t e[OBU_MAX_NEIGHBOURS];
    link_est_t est;         /* link estimator parameters */
    int64_t evictions;      /* entries taken from a silent vehicle for a new one */
} nbr_table_t;

void nbr_init(nbr_table_t *t, double prior_weight, double link_memory);
/* Records a beacon of b->vehicle_id received at now_ns: its entry's newest
 * beacon and link evidence. Returns the entry. */
nbr_entry_t *nbr_observe(nbr_table_t *t, const cp_beacon_t *b, int64_t now_ns);
/* The entry of id if heard within silent_ns of now_ns, else NULL. */
const nbr_entry_t *nbr_live(const nbr_table_t *t, int32_t id, int64_t now_ns, int64_t silent_ns);

#endif
