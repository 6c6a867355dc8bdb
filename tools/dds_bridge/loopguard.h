/* Loop prevention. A message the bridge publishes into LCM (from DDS) comes
 * back to its own LCM subscription, since udpm and memq deliver to the
 * publishing process too; on a route with direction "both" it would then be
 * written to DDS again and ping-pong between hosts. The bridge notes the
 * hash and length of every message it injects, per route, and drops the
 * first LCM arrival that matches a noted injection younger than
 * CPB_LOOP_TTL_NS (consuming the note). A bounded ring, no allocation; when
 * it is full the oldest note is overwritten (counted as an overflow). The
 * DDS side needs no ring: readers ignore the bridge's own writers
 * (IGNORELOCAL_PARTICIPANT, qos.c). */
#ifndef CPB_LOOPGUARD_H
#define CPB_LOOPGUARD_H

#include <stddef.h>
#include <stdint.h>

#include "cp_time.h"

#define CPB_LOOP_SLOTS 64                  /* injections in flight per route */
#define CPB_LOOP_TTL_NS (2 * CP_NS_PER_S)  /* an echo arrives within ms */

typedef struct {
    uint64_t hash[CPB_LOOP_SLOTS];
    int32_t len[CPB_LOOP_SLOTS];
    cp_mono_ns_t t[CPB_LOOP_SLOTS];
    int head;            /* next slot to write */
    int64_t overflows;   /* notes overwritten before their echo came */
} cpb_loopguard_t;

void cpb_loop_init(cpb_loopguard_t *g);

/* 64-bit FNV-1a of len bytes. */
uint64_t cpb_loop_hash(const void *buf, size_t len);

/* Notes one injection of len encoded bytes at time now. */
void cpb_loop_note(cpb_loopguard_t *g, const void *buf, int len, cp_mono_ns_t now);

/* 1 if buf is the echo of a noted injection (the note is consumed), else 0. */
int cpb_loop_is_echo(cpb_loopguard_t *g, const void *buf, int len, cp_mono_ns_t now);

#endif /* CPB_LOOPGUARD_H */
