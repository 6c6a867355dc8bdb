#include "link_est.h"

#include <math.h>
#include <stddef.h>

void link_est_init(link_est_t *le, double prior_weight, double memory)
{
    le->forget = memory > 1.0 ? 1.0 - 1.0 / memory : 0.0;
    le->prior_weight = prior_weight;
    le->min_period_ns = LINK_EST_MIN_PERIOD_NS;
}

static int counted(link_est_air_t a)
{
    return a.seq > 0 && a.lost >= 0 && a.lost < a.seq;
}

void link_est_start(link_est_link_t *l, int64_t seq, int64_t now_ns, link_est_air_t air)
{
    l->last_seq = seq;
    l->first_seq = seq;
    l->window = 1;
    l->received = 1;
    l->duplicates = 0;
    l->last_rx_ns = now_ns;
    l->expected_eff = 1.0;
    l->received_eff = 1.0;
    l->resets = 0;
    l->air = counted(air) ? air : LINK_EST_UNCOUNTED;
    l->bus_lost = 0;
    l->unobserved = 0;
}

void link_est_restart(link_est_link_t *l, int64_t seq, int64_t now_ns, link_est_air_t air)
{
    int64_t resets = l->resets + 1, bus_lost = l->bus_lost, unobserved = l->unobserved;
    link_est_start(l, seq, now_ns, air);
    l->resets = resets;
    l->bus_lost = bus_lost;
    l->unobserved = unobserved;
}

static uint64_t at_most(uint64_t a, uint64_t b)
{
    return a < b ? a : b;
}

/* Splits `skipped` missed numbers by cp-chemu's numbers before and now:
 * *air_lost it did not deliver, *bus_lost it delivered; the rest never
 * reached it. Unsigned differences: defined for any int64 values. */
static void split_skipped(link_est_link_t *l, uint64_t skipped, link_est_air_t air, uint64_t *air_lost,
                          uint64_t *bus_lost)
{
    link_est_air_t before = l->air;
    l->air = counted(air) ? air : LINK_EST_UNCOUNTED;
    *air_lost = skipped;
    *bus_lost = 0;
    if (!counted(air) || !counted(before) || air.seq <= before.seq || air.lost < before.lost)
        return;
    uint64_t decided = (uint64_t)air.seq - (uint64_t)before.seq - 1u;
    uint64_t undelivered = (uint64_t)air.lost - (uint64_t)before.lost;
    if (undelivered > decided)
        return;
    *air_lost = at_most(undelivered, skipped);
    *bus_lost = at_most(decided - undelivered, skipped - *air_lost);
}

void link_est_observe(const link_est_t *le, link_est_link_t *l, int64_t seq, int64_t now_ns,
                      link_est_air_t air)
{
    int64_t elapsed = now_ns > l->last_rx_ns ? now_ns - l->last_rx_ns : 0;
    l->last_rx_ns = now_ns;
    /* Differences in unsigned arithmetic: defined for any two int64 values. */
    if (seq > l->last_seq) {
        uint64_t step = (uint64_t)seq - (uint64_t)l->last_seq;
        uint64_t plausible = (uint64_t)(elapsed / le->min_period_ns) + OBU_SEQ_WINDOW;
        if (step > plausible) {
            link_est_restart(l, seq, now_ns, air);
            return;
        }
        int shift = (int)step;   /* bounded by the elapsed time above */
        uint64_t air_lost, bus_lost;
        split_skipped(l, step - 1u, air, &air_lost, &bus_lost);
        l->bus_lost += (int64_t)bus_lost;
        l->unobserved += (int64_t)(step - 1u - air_lost - bus_lost);
        l->window = shift >= OBU_SEQ_WINDOW ? 1u : (l->window << shift) | 1u;
        l->last_seq = seq;
        l->received++;
        /* shift new sequence numbers: this one and the bus's received by
         * the radio, the air's lost (so far), the rest no evidence */
        double f = pow(le->forget, (double)shift);
        l->expected_eff = f * l->expected_eff + (double)(air_lost + bus_lost) + 1.0;
        l->received_eff = f * l->received_eff + (double)bus_lost + 1.0;
    } else {
        uint64_t back = (uint64_t)l->last_seq - (uint64_t)seq;
        if (back >= OBU_SEQ_WINDOW) {   /* further back than reordering reaches: a restart */
            link_est_restart(l, seq, now_ns, air);
            return;
        }
        uint64_t bit = (uint64_t)1 << back;
        if (!(l->window & bit)) {   /* late, out of order: still a delivery */
            l->window |= bit;
            l->received++;
            l->received_eff += pow(le->forget, (double)back);
            if (l->received_eff > l->expected_eff)
                l->received_eff = l->expected_eff;
        } else {
            l->duplicates++;
        }
    }
}

void link_est_counts(const link_est_link_t *l, int *expected, int *received)
{
    uint64_t span = (uint64_t)l->last_seq - (uint64_t)l->first_seq + 1u;   /* first <= last always */
    int exp_n = span >= 1 && span < OBU_SEQ_WINDOW ? (int)span : OBU_SEQ_WINDOW;
    uint64_t w = exp_n == 64 ? l->window : l->window & (((uint64_t)1 << exp_n) - 1u);
    *expected = exp_n;
    *received = __builtin_popcountll(w);
}

double link_est_per(const link_est_t *le, const link_est_link_t *l, double prior_per)
{
    if (!(prior_per >= 0.0))
        prior_per = 0.0;
    if (prior_per > 1.0)
        prior_per = 1.0;
    double expected = l ? l->expected_eff : 0.0, received = l ? l->received_eff : 0.0;
    if (!isfinite(expected) || !isfinite(received) || expected < 0.0)
        return prior_per;
    double lost = expected - received;
    if (lost < 0.0)
        lost = 0.0;
    if (le->prior_weight + expected <= 0.0)
        return prior_per;
    double per = (le->prior_weight * prior_per + lost) / (le->prior_weight + expected);
    if (!(per >= 0.0))
        per = 0.0;
    if (per > 0.999)
        per = 0.999;
    return per;
}
