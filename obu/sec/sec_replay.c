#include "sec_replay.h"

#include <stddef.h>

void sec_replay_init(sec_replay_t *r, int64_t freshness_us)
{
    for (int i = 0; i < SEC_MAX_SENDERS; i++)
        r->e[i].id = -1;
    r->freshness_us = freshness_us > 0 ? freshness_us : 0;
    r->evictions = 0;
}

static const sec_replay_entry_t *find(const sec_replay_t *r, int32_t id)
{
    for (int i = 0; i < SEC_MAX_SENDERS; i++)
        if (r->e[i].id == id)
            return &r->e[i];
    return NULL;
}

/* |a - b| without signed overflow for any pair of int64 values. */
static uint64_t distance(int64_t a, int64_t b)
{
    return a >= b ? (uint64_t)a - (uint64_t)b : (uint64_t)b - (uint64_t)a;
}

/* An entry nothing can be replayed against any more (see the header). */
static int expired(const sec_replay_t *r, const sec_replay_entry_t *e, int64_t now_us)
{
    return e->id < 0 || (now_us > e->last_gen_us && distance(now_us, e->last_gen_us) > (uint64_t)r->freshness_us);
}

sec_replay_verdict_t sec_replay_check(const sec_replay_t *r, int32_t id, uint32_t epoch, uint32_t seq,
                                      int64_t gen_us, int64_t now_us)
{
    /* Both directions: a generation time in the future is as suspect as an
     * old one. */
    if (distance(gen_us, now_us) > (uint64_t)r->freshness_us)
        return SEC_STALE_MSG;
    const sec_replay_entry_t *e = find(r, id);
    if (!e || expired(r, e, now_us) || epoch > e->epoch)
        return SEC_FRESH;
    if (epoch < e->epoch)
        return SEC_REPLAYED_MSG;
    if (seq > e->top)
        return SEC_FRESH;
    uint32_t back = e->top - seq;
    if (back >= SEC_REPLAY_WINDOW || (e->seen >> back & 1u))
        return SEC_REPLAYED_MSG;
    return SEC_FRESH;
}

void sec_replay_commit(sec_replay_t *r, int32_t id, uint32_t epoch, uint32_t seq, int64_t gen_us,
                       int64_t now_us)
{
    sec_replay_entry_t *e = NULL, *victim = NULL;
    for (int i = 0; i < SEC_MAX_SENDERS && !e; i++) {
        sec_replay_entry_t *x = &r->e[i];
        if (x->id == id)
            e = x;
        else if (!victim || (victim->id >= 0 && (x->id < 0 || x->last_gen_us < victim->last_gen_us)))
            victim = x;
    }
    if (!e) {
        if (!expired(r, victim, now_us))
            r->evictions++;
        e = victim;
        e->id = id;
        e->epoch = epoch;
        e->top = seq;
        e->seen = 1;
        e->last_gen_us = gen_us;
        return;
    }
    if (expired(r, e, now_us) || epoch != e->epoch) {
        e->epoch = epoch;
        e->top = seq;
        e->seen = 1;
    } else if (seq > e->top) {
        uint32_t shift = seq - e->top;
        e->seen = shift >= SEC_REPLAY_WINDOW ? 1 : (e->seen << shift) | 1;
        e->top = seq;
    } else {
        e->seen |= UINT64_C(1) << (e->top - seq);
    }
    if (gen_us > e->last_gen_us)
        e->last_gen_us = gen_us;
}
