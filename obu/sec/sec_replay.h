/* Replay protection per sender: a generation-time freshness window plus a
 * (boot epoch, sequence) pair with a sliding bitmap of the last
 * SEC_REPLAY_WINDOW sequence numbers, as IPsec's anti-replay window (RFC 4303
 * section 3.4.3) keeps.
 *
 * The rule:
 *   - |now - gen_time| > freshness: stale;
 *   - a newer epoch than the one held: a restart, the window starts again;
 *   - an older epoch, or a sequence at or below the window's floor, or one
 *     already seen: replayed;
 *   - one exception makes eviction safe: an entry whose newest accepted
 *     message is older than the freshness window cannot be replayed against
 *     (every replay of it would be stale), so such an entry is forgotten, and
 *     any epoch is then accepted (a restart with a clock that stepped back).
 * Check first (read-only), commit only after the signature verified, so a
 * forged message cannot move the window. Fixed capacity, no allocation. */
#ifndef SEC_REPLAY_H
#define SEC_REPLAY_H

#include <stdint.h>

#include "sec_limits.h"

typedef struct {
    int32_t id;            /* -1 = free */
    uint32_t epoch, top;   /* highest sequence accepted in this epoch */
    uint64_t seen;         /* bit k: top - k accepted */
    int64_t last_gen_us;   /* generation time of the newest accepted message */
} sec_replay_entry_t;

typedef struct {
    sec_replay_entry_t e[SEC_MAX_SENDERS];
    int64_t freshness_us;
    int64_t evictions;     /* live entries dropped for lack of room */
} sec_replay_t;

typedef enum { SEC_FRESH = 0, SEC_STALE_MSG, SEC_REPLAYED_MSG } sec_replay_verdict_t;

void sec_replay_init(sec_replay_t *r, int64_t freshness_us);
sec_replay_verdict_t sec_replay_check(const sec_replay_t *r, int32_t id, uint32_t epoch, uint32_t seq,
                                      int64_t gen_us, int64_t now_us);
/* Records an accepted message (call only after sec_replay_check said fresh
 * and the signature verified). */
void sec_replay_commit(sec_replay_t *r, int32_t id, uint32_t epoch, uint32_t seq, int64_t gen_us,
                       int64_t now_us);

#endif
