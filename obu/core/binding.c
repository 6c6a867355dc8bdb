#include "binding.h"

#include <string.h>

void bind_init(bind_t *b, int64_t memory_ns, int32_t pool_slots)
{
    memset(b, 0, sizeof *b);
    for (int i = 0; i < BIND_MAX_EGOS; i++)
        b->ego[i].ego_id = -1;
    b->memory_ns = memory_ns;
    b->pool_slots = pool_slots;
}

static void clear_requests(bind_ego_t *e)
{
    for (int k = 0; k < BIND_REQUESTS; k++) {
        e->req[k].request_id = -1;
        e->req[k].acked_ns = 0;
        e->req[k].last_grant_seq = INT64_MIN;
    }
    e->next = 0;
}

static bind_ego_t *find_ego(bind_t *b, int32_t id)
{
    for (int i = 0; i < BIND_MAX_EGOS; i++)
        if (b->ego[i].ego_id == id)
            return &b->ego[i];
    return NULL;
}

/* A new ego takes a free entry or the one heard from longest ago. */
static bind_ego_t *add_ego(bind_t *b, int32_t id, int64_t now_ns)
{
    bind_ego_t *e = NULL;
    for (int i = 0; i < BIND_MAX_EGOS; i++) {
        if (b->ego[i].ego_id < 0) {
            e = &b->ego[i];
            break;
        }
        if (!e || b->ego[i].last_ns < e->last_ns)
            e = &b->ego[i];
    }
    e->ego_id = id;
    e->last_ns = now_ns;
    e->acks.last_ns = 0;
    clear_requests(e);
    return e;
}

bind_request_verdict_t bind_on_request(bind_t *b, const cp_help_request_t *req, int32_t serving_ego,
                                       int64_t now_ns)
{
    bind_request_verdict_t v = BIND_ACK;
    bind_ego_t *e = find_ego(b, req->ego_id);
    if (serving_ego >= 0 && serving_ego != req->ego_id) {
        v = BIND_BUSY;             /* one ego at a time */
    } else {
        if (!e)
            e = add_ego(b, req->ego_id, now_ns);
        for (int k = 0; k < BIND_REQUESTS && v == BIND_ACK; k++)
            if (e->req[k].request_id == req->request_id && now_ns - e->req[k].acked_ns <= b->memory_ns)
                v = BIND_DUPLICATE;
        if (v == BIND_ACK && !token_bucket_take(&e->acks, BIND_ACKS_PER_S, BIND_ACK_BURST, now_ns))
            v = BIND_RATE;
    }
    if (v != BIND_ACK) {
        b->requests_refused[v]++;
        return v;
    }
    e->last_ns = now_ns;
    bind_request_t *r = &e->req[e->next];
    e->next = (e->next + 1) % BIND_REQUESTS;
    r->request_id = req->request_id;
    r->acked_ns = now_ns;
    r->last_grant_seq = INT64_MIN;
    return BIND_ACK;
}

static bind_grant_verdict_t judge(bind_t *b, const cp_grant_t *g, int k, int32_t serving_ego, int64_t now_ns,
                                  bind_request_t **out)
{
    if (g->n_helpers < 0 || g->n_helpers > CP_GRANT_T_MAX_HELPERS || g->slot_bits <= 0 || g->period_ms <= 0 ||
        g->period_ms > 10000)
        return BIND_MALFORMED;
    if (serving_ego >= 0 && g->ego_id != serving_ego)
        return BIND_OTHER_EGO;
    bind_ego_t *e = find_ego(b, g->ego_id);
    bind_request_t *r = NULL;
    for (int i = 0; e && i < BIND_REQUESTS && !r; i++)
        if (e->req[i].request_id == g->request_id && e->req[i].request_id >= 0 &&
            now_ns - e->req[i].acked_ns <= b->memory_ns)
            r = &e->req[i];
    if (!r)
        return BIND_NOT_ACKED;
    if (g->seq <= r->last_grant_seq)
        return BIND_OLD_SEQ;
    if (k >= 0) {
        int64_t total = 0;
        for (int i = 0; i < g->n_helpers; i++) {
            if (g->slots[i] < 0 || g->slots[i] > b->pool_slots)
                return BIND_OVER_POOL;
            total += g->slots[i];
        }
        if (g->slots[k] <= 0 || total > b->pool_slots)
            return BIND_OVER_POOL;
    }
    *out = r;
    return BIND_OBEY;
}

bind_grant_verdict_t bind_on_grant(bind_t *b, const cp_grant_t *g, int k, int32_t serving_ego, int64_t now_ns)
{
    bind_request_t *r = NULL;
    bind_grant_verdict_t v = judge(b, g, k, serving_ego, now_ns, &r);
    if (v != BIND_OBEY) {
        b->grants_refused[v]++;
        return v;
    }
    r->last_grant_seq = g->seq;
    return BIND_OBEY;
}

const char *bind_request_verdict_name(bind_request_verdict_t v)
{
    static const char *const n[] = {"Ack", "duplicate", "busy with another ego", "over the Ack rate"};
    return (int)v >= 0 && (int)v < (int)(sizeof n / sizeof n[0]) ? n[v] : "?";
}

const char *bind_grant_verdict_name(bind_grant_verdict_t v)
{
    static const char *const n[] = {"obey", "not Acked", "old sequence", "over the pool", "other ego", "malformed"};
    return (int)v >= 0 && (int)v < (int)(sizeof n / sizeof n[0]) ? n[v] : "?";
}
