#include "link_est.h"

#include <math.h>
#include <stddef.h>

void link_est_init(link_est_t *le, double prior_weight, double memory)
{
    le->forget = memory > 1.0 ? 1.0 - 1.0 / memory : 0.0;
    le->prior_weight = prior_weight;
    le->min_period_ns = LINK_EST_MIN_PERIOD_NS;
}

void link_est_start(link_est_link_t *l, int64_t seq, int64_t now_ns)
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
}

static void restart(link_est_link_t *l, int64_t seq, int64_t now_ns)
{
    int64_t resets = l->resets + 1;
    link_est_start(l, seq, now_ns);
    l->resets = resets;
}

void link_est_observe(const link_est_t *le, link_est_link_t *l, int64_t seq, int64_t now_ns)
{
    int64_t elapsed = now_ns > l->last_rx_ns ? now_ns - l->last_rx_ns : 0;
    l->last_rx_ns = now_ns;
    /* Differences in unsigned arithmetic: defined for any two int64 values. */
    if (seq > l->last_seq) {
        uint64_t step = (uint64_t)seq - (uint64_t)l->last_seq;
        uint64_t plausible = (uint64_t)(elapsed / le->min_period_ns) + OBU_SEQ_WINDOW;
        if (step > plausible) {
            restart(l, seq, now_ns);
            return;
        }
        int shift = (int)step;   /* bounded by the elapsed time above */
        l->window = shift >= OBU_SEQ_WINDOW ? 1u : (l->window << shift) | 1u;
        l->last_seq = seq;
        l->received++;
        /* shift new sequence numbers: shift - 1 lost (so far), one received */
        double f = pow(le->forget, (double)shift);
        l->expected_eff = f * l->expected_eff + (double)shift;
        l->received_eff = f * l->received_eff + 1.0;
    } else {
        uint64_t back = (uint64_t)l->last_seq - (uint64_t)seq;
        if (back >= OBU_SEQ_WINDOW) {   /* further back than reordering reaches: a restart */
            restart(l, seq, now_ns);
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
