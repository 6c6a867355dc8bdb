#include "cp_seq.h"

#include <string.h>

void cp_seq_init(cp_seq_track_t *t) { memset(t, 0, sizeof *t); }

int64_t cp_seq_note(cp_seq_track_t *t, int64_t seq)
{
    t->seen++;
    if (t->have && seq > t->last) {
        /* seq > last, so the difference fits an unsigned 64-bit value */
        uint64_t skipped = (uint64_t)seq - (uint64_t)t->last - 1u;
        t->last = seq;
        if (skipped <= CP_SEQ_MAX_GAP) {
            t->lost += (int64_t)skipped;
            t->gaps += skipped > 0;
            return (int64_t)skipped;
        }
        t->restarts++;
        return 0;
    }
    if (t->have)
        t->restarts++;   /* a repeat or a number going back */
    t->have = 1;
    t->last = seq;
    return 0;
}
