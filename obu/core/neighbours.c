#include "neighbours.h"

#include <stddef.h>

#include "cp_log.h"
#include "obu_events.h"

void nbr_init(nbr_table_t *t, double prior_weight, double link_memory)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        t->e[i].id = -1;
    link_est_init(&t->est, prior_weight, link_memory);
    t->evictions = 0;
}

/* The entry of id, or a fresh one (a free entry, else the one silent
 * longest); *fresh tells which. */
static nbr_entry_t *slot(nbr_table_t *t, int32_t id, int *fresh)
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
        t->evictions++;
        CP_WARN(OBU_EV_TABLE_FULL, "neighbour table full: %d replaces %d", id, free_e->id);
    }
    free_e->id = id;
    *fresh = 1;
    return free_e;
}

nbr_entry_t *nbr_observe(nbr_table_t *t, const cp_beacon_t *b, int64_t now_ns)
{
    int fresh;
    nbr_entry_t *n = slot(t, b->vehicle_id, &fresh);
    n->last = *b;
    n->last_rx_ns = now_ns;
    if (fresh)
        link_est_start(&n->link, b->seq, now_ns);
    else
        link_est_observe(&t->est, &n->link, b->seq, now_ns);
    return n;
}

const nbr_entry_t *nbr_live(const nbr_table_t *t, int32_t id, int64_t now_ns, int64_t silent_ns)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        if (t->e[i].id == id)
            return now_ns - t->e[i].last_rx_ns <= silent_ns ? &t->e[i] : NULL;
    return NULL;
}
