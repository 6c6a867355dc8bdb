#include "helper_objects.h"

#include <math.h>
#include <string.h>

#include "cp_err.h"
#include "cp_log.h"
#include "cp_sec.h"
#include "obu_events.h"
#include "obu_tx.h"

static void refused(helper_t *h, const char *why)
{
    int64_t n = h->percepts_not_own + h->percepts_stale;
    for (int r = 0; r < OBJL_N_REASONS; r++)
        n += h->percepts_refused[r];
    if (n <= 3 || n % 100 == 0)
        CP_WARN(OBU_EV_LIST_BAD, "own perception on OBJECTS_%d refused: %s (%lld so far)", h->o->id, why,
                (long long)n);
}

int helper_take_percept(helper_t *h, const void *buf, int len)
{
    obu_ctx_t *o = h->o;
    cp_object_list_t *p = &h->tx_list;   /* decoded aside: a refused list leaves the kept one alone */
    h->percepts_rx++;
    if (cp_object_list_t_decode(buf, 0, len, p) < 0) {
        h->percepts_refused[OBJL_COUNT]++;
        refused(h, "does not decode");
        return 0;
    }
    if (p->src_id != o->id) {
        h->percepts_not_own++;
        refused(h, "another vehicle's");
        return 0;
    }
    objl_reason_t r = objl_check(p);
    if (r != OBJL_OK) {
        h->percepts_refused[r]++;
        refused(h, objl_reason_name(r));
        return 0;
    }
    if (h->have_percept && p->reference_utime <= h->percept.reference_utime) {
        h->percepts_stale++;
        refused(h, "not newer than the one kept");
        return 0;
    }
    int64_t gap = cp_seq_note(&h->percept_seq, p->seq);
    if (gap > 0 && h->percept_seq.gaps <= 3)
        CP_WARN(OBU_EV_BUS_LOSS, "%lld own perceptions lost on the bus before OBJECTS_%d seq %lld", (long long)gap,
                o->id, (long long)p->seq);
    h->percept = *p;
    h->have_percept = 1;
    h->percept_fresh = 1;
    h->percept_ns = o->now.mono_ns;
    return 1;
}

/* Air bytes with the signature a receiver may need whole (the certificate's). */
static int list_air_bytes(const helper_t *h, int n)
{
    return objl_air_bytes(n) + (h->o->sec.on ? sec_trailer_bytes(1) : 0);
}

int64_t helper_list_demand_bits(const helper_t *h)
{
    int n = h->have_percept && h->percept.n > OBU_LIST_DEMAND_OBJECTS ? h->percept.n : OBU_LIST_DEMAND_OBJECTS;
    return helper_slot_cost_bits(h->o->cfg.slot_bits, list_air_bytes(h, n));
}

void helper_lists_reset(helper_t *h) { cpm_rules_reset(&h->cpm); }

/* The vehicle's position at the list's reference time: its newest state
 * moved back along its heading by the time since the capture (the list's
 * reference is the vehicle where it was when the frame was taken). */
static void reference_pose(const obu_ctx_t *o, int64_t reference_utime, double *x, double *y, double *heading)
{
    double dt = (double)(o->self.utime - reference_utime) / 1e6;
    if (!(dt > 0.0))
        dt = 0.0;
    if (dt > 2.0)
        dt = 2.0;
    *heading = o->self.heading_rad;
    *x = o->self.x - cos(*heading) * o->self.speed_mps * dt;
    *y = o->self.y - sin(*heading) * o->self.speed_mps * dt;
}

void helper_send_list(helper_t *h, int at_percept)
{
    obu_ctx_t *o = h->o;
    if (!h->granted || !h->have_percept || !o->have_self)
        return;   /* a list without sensor information says nothing */
    if (!at_percept && h->percept.n > 0)
        return;   /* objects go with a perception, never from an older one between */
    int fresh = h->percept_fresh && o->now.mono_ns - h->percept_ns < OBU_PERCEPT_MAX_AGE_NS;
    const cp_object_list_t *p = fresh ? &h->percept : NULL;
    uint8_t include[CP_MAX_LIST_OBJECTS];
    int count = cpm_rules_decide(&h->cpm, p, o->now.mono_ns, include);
    if (count < 0)
        return;
    /* The objects that fit: the perception is best first, so the cut drops
     * the least sure. */
    int n_in = p ? p->n : 0, trimmed = 0;
    while (count > 0 && helper_slot_cost_bits(h->slot_bits, list_air_bytes(h, count)) > h->budget_bits) {
        for (int k = n_in - 1; k >= 0; k--)
            if (include[k]) {
                include[k] = 0;
                break;
            }
        count--;
        trimmed = 1;
    }
    int64_t cost = helper_slot_cost_bits(h->slot_bits, list_air_bytes(h, count));
    if (cost > h->budget_bits || (trimmed && count == 0)) {   /* "nobody seen" would be false */
        h->lists_no_budget++;
        return;
    }
    cp_object_list_t *l = &h->tx_list;
    *l = h->percept;   /* the header and sensor of the newest perception */
    l->n = 0;
    for (int k = 0; p && k < n_in; k++)
        if (include[k])
            l->objects[l->n++] = p->objects[k];
    memset(&l->objects[l->n], 0, sizeof l->objects - (size_t)l->n * sizeof l->objects[0]);
    double x, y, heading;
    reference_pose(o, l->reference_utime, &x, &y, &heading);
    objl_rereference(l, x, y, heading);
    l->utime = o->now.wall_us;
    l->seq = h->list_seq;
    l->src_id = o->id;
    l->dst_id = h->ego_id;
    l->grant_seq = h->grant_seq;
    l->speed_mps = (float)o->self.speed_mps;
    int len = objl_encode_air(l, h->list_air, (int)sizeof h->list_air);
    if (len < 0 || obu_tx_send(o, h->ego_id, h->list_air, len, len) != CP_OK)
        return;
    cpm_rules_sent(&h->cpm, p, include, o->now.mono_ns);
    h->budget_bits -= cost;
    h->list_seq++;
    h->lists_sent++;
    h->lists_empty += l->n == 0;
    h->lists_trimmed += trimmed;
    h->list_objects_sent += l->n;
    if (p)
        h->percept_fresh = 0;
}

void helper_lists_log(const helper_t *h)
{
    int64_t bad = 0;
    for (int r = 0; r < OBJL_N_REASONS; r++)
        bad += h->percepts_refused[r];
    CP_INFO(OBU_EV_STOP, "objects: %lld perceptions (%lld refused, %lld another vehicle's, %lld not newer, %lld lost "
            "on the bus), %lld lists sent (%lld without objects, %lld trimmed to the budget), %lld objects, %lld "
            "lists over the budget",
            (long long)h->percepts_rx, (long long)bad, (long long)h->percepts_not_own, (long long)h->percepts_stale,
            (long long)h->percept_seq.lost, (long long)h->lists_sent, (long long)h->lists_empty,
            (long long)h->lists_trimmed, (long long)h->list_objects_sent, (long long)h->lists_no_budget);
}
