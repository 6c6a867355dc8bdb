#include "token_bucket.h"

int token_bucket_take(token_bucket_t *b, double rate_per_s, double burst, int64_t now_ns)
{
    if (b->last_ns == 0) {
        b->tokens = burst;
    } else if (now_ns > b->last_ns) {
        b->tokens += (double)(now_ns - b->last_ns) * 1e-9 * rate_per_s;
        if (b->tokens > burst)
            b->tokens = burst;
    }
    if (now_ns > b->last_ns || b->last_ns == 0)
        b->last_ns = now_ns;
    if (b->tokens < 1.0)
        return 0;
    b->tokens -= 1.0;
    return 1;
}
