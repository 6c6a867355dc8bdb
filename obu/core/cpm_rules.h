/* When a helper in objects mode sends an object list, and which objects it
 * holds: the generation rules of the Collective Perception Message (ETSI
 * TS 103 324) for the objects cpobu perceives, pedestrians (Type-A
 * objects), as docs/object_lists.md states them:
 *
 *  - lists are at least CPM_T_GEN_MIN_NS apart (the check runs every grant
 *    period, which is CPM_T_GEN_MIN_NS by default);
 *  - all Type-A objects of the newest perception are included when one of
 *    them is new (never included before) or one has not been included for
 *    CPM_TYPE_A_RESEND_NS (half of CPM_T_GEN_MAX_NS);
 *  - any other object is included when it is new or was last included
 *    CPM_T_GEN_MAX_NS ago (the Type-B change rules are left out: the
 *    detector reports persons only);
 *  - with nothing to include, a list without objects (sensor information
 *    only) goes out CPM_T_GEN_MAX_NS after the previous list.
 *
 * Pure: time is an argument, the state a fixed table. */
#ifndef OBU_CPM_RULES_H
#define OBU_CPM_RULES_H

#include <stdint.h>

#include "cp_limits.h"
#include "cp_object_list_t.h"

#define CPM_T_GEN_MIN_NS     (100 * 1000000LL)   /* T_GenCpmMin: 100 ms */
#define CPM_T_GEN_MAX_NS     (1000 * 1000000LL)  /* T_GenCpmMax: 1 s */
#define CPM_TYPE_A_RESEND_NS (CPM_T_GEN_MAX_NS / 2)
#define CPM_MAX_TRACKED      (2 * CP_MAX_LIST_OBJECTS)  /* object ids remembered as sent */

/* COCO class 0 (person) is the only Type-A class cpobu perceives. */
static inline int cpm_type_a(int class_id) { return class_id == 0; }

typedef struct {
    int16_t id;
    int64_t last_ns;          /* last inclusion (monotonic) */
} cpm_sent_t;

typedef struct {
    cpm_sent_t sent[CPM_MAX_TRACKED];
    int n_sent;
    int any_sent;             /* a list went out since the last reset */
    int64_t last_list_ns;     /* when the last one did (monotonic) */
    int64_t evicted;          /* remembered ids pushed out by newer ones */
} cpm_rules_t;

void cpm_rules_init(cpm_rules_t *r);
/* Forgets every object (a new grant, a new ego: everything is new again). */
void cpm_rules_reset(cpm_rules_t *r);
/* Decides at now_ns for the perceived list p (NULL: nothing perceived):
 * include[k] = 1 for the objects to send. Returns the number included, 0
 * for a list without objects, or -1 when no list is due. */
int cpm_rules_decide(const cpm_rules_t *r, const cp_object_list_t *p, int64_t now_ns,
                     uint8_t include[CP_MAX_LIST_OBJECTS]);
/* Records that the list decided at now_ns went out. */
void cpm_rules_sent(cpm_rules_t *r, const cp_object_list_t *p, const uint8_t include[CP_MAX_LIST_OBJECTS],
                    int64_t now_ns);

#endif
