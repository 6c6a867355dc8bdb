/* A token bucket: at most `rate` events per second sustained and `burst`
 * at once. Used to bound what one sender can make the OBU do (beacons,
 * Acks, new frames), so a flood is refused cheaply. Time is passed in. */
#ifndef OBU_TOKEN_BUCKET_H
#define OBU_TOKEN_BUCKET_H

#include <stdint.h>

typedef struct {
    double tokens;
    int64_t last_ns;   /* 0: not started (full on first use) */
} token_bucket_t;

/* Takes one token at now_ns; 0 when none is left (the event is refused). */
int token_bucket_take(token_bucket_t *b, double rate_per_s, double burst, int64_t now_ns);

#endif
