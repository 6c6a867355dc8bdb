/* Gaps in one publisher's sequence numbers, as one subscriber sees them:
 * messages the bus (LCM over UDP: a full socket buffer, a stalled reader)
 * lost between the two. A number at or below the last one, or a jump too
 * large to be loss, is a restart of the numbering (a restarted daemon, or a
 * forged number), counted apart so it never inflates the loss. */
#ifndef CP_SEQ_H
#define CP_SEQ_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A jump of more than this many numbers is a restart, not loss: a second
 * of the busiest publisher (about 3,000 packets) is far below it. */
#define CP_SEQ_MAX_GAP 100000

typedef struct {
    int64_t last;      /* the last number noted                     */
    int have;          /* a number has been noted since the restart */
    int64_t seen;      /* numbers noted (count)                     */
    int64_t lost;      /* numbers skipped: messages lost (count)    */
    int64_t gaps;      /* places where numbers were skipped (count) */
    int64_t restarts;  /* numbering restarts and implausible jumps  */
} cp_seq_track_t;

/* All zero is a valid empty tracker, too. */
void cp_seq_init(cp_seq_track_t *t);

/* Notes seq (any int64) and returns how many numbers were skipped just
 * before it: 0 in order, after a restart and on the first number. */
int64_t cp_seq_note(cp_seq_track_t *t, int64_t seq);

#ifdef __cplusplus
}
#endif

#endif /* CP_SEQ_H */
