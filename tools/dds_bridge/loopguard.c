/* Loop prevention ring (loopguard.h). */
#include "loopguard.h"

#include <string.h>

void cpb_loop_init(cpb_loopguard_t *g)
{
    memset(g, 0, sizeof *g);
}

uint64_t cpb_loop_hash(const void *buf, size_t len)
{
    const unsigned char *p = buf;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < len; i++) {
        h ^= p[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

void cpb_loop_note(cpb_loopguard_t *g, const void *buf, int len, cp_mono_ns_t now)
{
    int i = g->head;
    if (g->len[i] != 0 && now - g->t[i] < CPB_LOOP_TTL_NS)
        g->overflows++;
    g->hash[i] = cpb_loop_hash(buf, (size_t)len);
    g->len[i] = len;
    g->t[i] = now;
    g->head = (i + 1) % CPB_LOOP_SLOTS;
}

int cpb_loop_is_echo(cpb_loopguard_t *g, const void *buf, int len, cp_mono_ns_t now)
{
    uint64_t h = 0;
    int hashed = 0;
    /* Oldest first: echoes come back in injection order. */
    for (int k = 0; k < CPB_LOOP_SLOTS; k++) {
        int i = (g->head + k) % CPB_LOOP_SLOTS;
        if (g->len[i] != len || now - g->t[i] >= CPB_LOOP_TTL_NS)
            continue;
        if (!hashed) {
            h = cpb_loop_hash(buf, (size_t)len);
            hashed = 1;
        }
        if (g->hash[i] == h) {
            g->len[i] = 0;
            return 1;
        }
    }
    return 0;
}
