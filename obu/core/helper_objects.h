/* The helper's objects mode, behind helper.c (not for other callers): the
 * own perception taken from OBJECTS_<id>, the grant's demand for one list,
 * and the list that the generation rules (cpm_rules.h) let go within the
 * period's budget (docs/object_lists.md). */
#ifndef OBU_HELPER_OBJECTS_H
#define OBU_HELPER_OBJECTS_H

#include <stdint.h>

#include "helper.h"

/* A perception older than this is no longer what the vehicle sees. */
#define OBU_PERCEPT_MAX_AGE_NS (1000 * 1000000LL)
/* The demand covers a list of at least this many pedestrians, so a grant
 * sized while few are seen still carries one when more appear. */
#define OBU_LIST_DEMAND_OBJECTS 8

/* Decodes and checks one OBJECTS_<id> payload; keeps it as the newest
 * perception. Returns 1 when kept, 0 when refused (counted, logged). */
int helper_take_percept(helper_t *h, const void *buf, int len);
/* Bits per grant period one list needs (its slots, the signature included). */
int64_t helper_list_demand_bits(const helper_t *h);
/* Sends the list the rules make due now, if its cost fits h->budget_bits
 * (trimmed by lowest score when only part fits); takes its cost from the
 * budget. Every list is of the newest perception, with its reference time.
 * Objects go only when a perception arrives (at_percept), so none is sent
 * from a perception older than the next one about to come; between
 * perceptions (the grant period's tick) only a list without objects goes
 * (T_GenCpmMax after the last list), and only when the newest perception
 * saw nobody: a helper whose perception stalls while it saw someone goes
 * quiet rather than claim it sees nobody, and the ego flags its last list
 * stale. */
void helper_send_list(helper_t *h, int at_percept);
/* A new grant after none, or a new ego: every object is new again. */
void helper_lists_reset(helper_t *h);
void helper_lists_log(const helper_t *h);

#endif
