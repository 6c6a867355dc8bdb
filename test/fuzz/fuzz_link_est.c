/* The link estimator on arbitrary beacon sequences: ids, sequence numbers
 * (small steps, jumps and any int64) and arrival times. Its contract: the
 * estimate is a finite probability in [0, 1] for every input, and a link
 * never has more beacons received than expected (in the window and in the
 * forgetting-weighted evidence), whatever cp-chemu's numbers. Records:
 *   u8 id, u8 kind, then kind 0: u8 step (seq += step - 8), kind 1: i64 seq,
 *   kind bit 1: then i64 link_seq, i64 link_lost (else uncounted),
 *   u8 prior (per = prior / 255), u8 ms to advance. */
#include <math.h>
#include <stdint.h>

#include "fuzz_util.h"
#include "link_est.h"

static link_est_t le;
static link_est_link_t links[8];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader_t r = {data, size};
    double memory = 1.0 + fz_u8(&r);
    double weight = fz_u8(&r) / 8.0;
    link_est_init(&le, weight, memory);
    int64_t seq[8] = {0}, now = 0;
    int started[8] = {0};
    while (r.n > 0) {
        int32_t id = fz_u8(&r) % 8;
        uint8_t kind = fz_u8(&r);
        if (kind & 1)
            seq[id] = fz_i64(&r);
        else
            seq[id] = (int64_t)((uint64_t)seq[id] + (uint64_t)(int64_t)(fz_u8(&r) - 8));
        link_est_air_t air = LINK_EST_UNCOUNTED;
        if (kind & 2) {
            air.seq = fz_i64(&r);
            air.lost = fz_i64(&r);
        }
        double prior = fz_u8(&r) / 255.0;
        now += (int64_t)fz_u8(&r) * 1000000;
        link_est_link_t *e = &links[id];
        if (!started[id])
            link_est_start(e, seq[id], now, air);
        else
            link_est_observe(&le, e, seq[id], now, air);
        started[id] = 1;
        double per = link_est_per(&le, e, prior);
        FZ_CHECK(isfinite(per) && per >= 0.0 && per <= 1.0);
        int expected = -1, received = -1;
        link_est_counts(e, &expected, &received);
        FZ_CHECK(received >= 0 && expected >= received);
        FZ_CHECK(e->unobserved >= 0 && e->expected_eff >= 0.0 && e->received_eff <= e->expected_eff + 1e-9);
    }
    return 0;
}
