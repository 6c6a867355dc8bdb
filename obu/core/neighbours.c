#include "neighbours.h"

#include <stddef.h>
#include <string.h>

#include "cp_log.h"
#include "obu_events.h"

void nbr_init(nbr_table_t *t, double prior_weight, double link_memory)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        t->e[i].id = -1;
    link_est_init(&t->est, prior_weight, link_memory);
    t->evict_after_ns = 0;
    t->evictions = t->refused = t->restarts = 0;
}

void nbr_set_evict_after(nbr_table_t *t, int64_t evict_after_ns) { t->evict_after_ns = evict_after_ns; }

nbr_entry_t *nbr_find(nbr_table_t *t, int32_t id)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        if (t->e[i].id == id)
            return &t->e[i];
    return NULL;
}

/* The entry of id, or a fresh one (a free entry, else the one silent
 * longest if silent long enough); *fresh tells which. NULL: none free. */
static nbr_entry_t *slot(nbr_table_t *t, int32_t id, int64_t now_ns, int *fresh)
{
    nbr_entry_t *free_e = NULL;
    *fresh = 0;
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++) {
        if (t->e[i].id == id)
            return &t->e[i];
        if (!free_e && t->e[i].id < 0)
            free_e = &t->e[i];
    }
    if (!free_e) {
        for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
            if (!free_e || t->e[i].last_rx_ns < free_e->last_rx_ns)
                free_e = &t->e[i];
        if (now_ns - free_e->last_rx_ns <= t->evict_after_ns) {
            if (t->refused++ == 0)
                CP_WARN(OBU_EV_TABLE_FULL, "neighbour table full of live vehicles: %d not tracked", id);
            return NULL;
        }
        t->evictions++;
        CP_WARN(OBU_EV_TABLE_FULL, "neighbour table full: %d replaces %d", id, free_e->id);
    }
    free_e->id = id;
    *fresh = 1;
    return free_e;
}

nbr_entry_t *nbr_observe(nbr_table_t *t, const cp_beacon_t *b, int64_t now_ns, link_est_air_t air)
{
    int fresh;
    nbr_entry_t *n = slot(t, b->vehicle_id, now_ns, &fresh);
    if (!n)
        return NULL;
    if (fresh) {
        link_est_start(&n->link, b->seq, now_ns, air);
        memset(&n->track, 0, sizeof n->track);
        n->beacons = 0;
    } else if (b->seq < n->last.seq && b->utime > n->last.utime) {
        t->restarts++;                       /* numbered from the start again, sent later */
        link_est_restart(&n->link, b->seq, now_ns, air);
    } else {
        link_est_observe(&t->est, &n->link, b->seq, now_ns, air);
    }
    n->last = *b;
    n->last_rx_ns = now_ns;
    n->beacons++;
    return n;
}

const nbr_entry_t *nbr_live(const nbr_table_t *t, int32_t id, int64_t now_ns, int64_t silent_ns)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        if (t->e[i].id == id)
            return now_ns - t->e[i].last_rx_ns <= silent_ns ? &t->e[i] : NULL;
    return NULL;
}
