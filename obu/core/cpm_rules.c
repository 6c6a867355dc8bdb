#include "cpm_rules.h"

#include <string.h>

void cpm_rules_init(cpm_rules_t *r) { memset(r, 0, sizeof *r); }

void cpm_rules_reset(cpm_rules_t *r)
{
    int64_t evicted = r->evicted;
    cpm_rules_init(r);
    r->evicted = evicted;
}

static const cpm_sent_t *find(const cpm_rules_t *r, int16_t id)
{
    for (int i = 0; i < r->n_sent; i++)
        if (r->sent[i].id == id)
            return &r->sent[i];
    return NULL;
}

/* Not included for at least `after` (or never): due. */
static int due(const cpm_rules_t *r, int16_t id, int64_t now_ns, int64_t after)
{
    const cpm_sent_t *s = find(r, id);
    return !s || now_ns - s->last_ns >= after;
}

int cpm_rules_decide(const cpm_rules_t *r, const cp_object_list_t *p, int64_t now_ns,
                     uint8_t include[CP_MAX_LIST_OBJECTS])
{
    memset(include, 0, CP_MAX_LIST_OBJECTS);
    if (r->any_sent && now_ns - r->last_list_ns < CPM_T_GEN_MIN_NS)
        return -1;
    int n = p ? p->n : 0;
    if (n < 0 || n > CP_MAX_LIST_OBJECTS)
        n = 0;
    /* Type-A: one due object brings all of them. */
    int type_a_due = 0;
    for (int k = 0; k < n; k++)
        if (cpm_type_a(p->objects[k].class_id) && due(r, p->objects[k].object_id, now_ns, CPM_TYPE_A_RESEND_NS))
            type_a_due = 1;
    int count = 0;
    for (int k = 0; k < n; k++) {
        const cp_list_object_t *o = &p->objects[k];
        int in = cpm_type_a(o->class_id) ? type_a_due : due(r, o->object_id, now_ns, CPM_T_GEN_MAX_NS);
        include[k] = (uint8_t)in;
        count += in;
    }
    if (count > 0)
        return count;
    /* Nothing to include: the sensor information alone, once per T_GenCpmMax. */
    return !r->any_sent || now_ns - r->last_list_ns >= CPM_T_GEN_MAX_NS ? 0 : -1;
}

/* The slot for id: its own, a free one, or the one included longest ago. */
static cpm_sent_t *slot_for(cpm_rules_t *r, int16_t id)
{
    for (int i = 0; i < r->n_sent; i++)
        if (r->sent[i].id == id)
            return &r->sent[i];
    if (r->n_sent < CPM_MAX_TRACKED)
        return &r->sent[r->n_sent++];
    cpm_sent_t *old = &r->sent[0];
    for (int i = 1; i < CPM_MAX_TRACKED; i++)
        if (r->sent[i].last_ns < old->last_ns)
            old = &r->sent[i];
    r->evicted++;
    return old;
}

void cpm_rules_sent(cpm_rules_t *r, const cp_object_list_t *p, const uint8_t include[CP_MAX_LIST_OBJECTS],
                    int64_t now_ns)
{
    r->any_sent = 1;
    r->last_list_ns = now_ns;
    int n = p ? p->n : 0;
    if (n < 0 || n > CP_MAX_LIST_OBJECTS)
        n = 0;
    for (int k = 0; k < n; k++) {
        if (!include[k])
            continue;
        cpm_sent_t *s = slot_for(r, p->objects[k].object_id);
        s->id = p->objects[k].object_id;
        s->last_ns = now_ns;
    }
}
