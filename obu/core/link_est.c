#include "link_est.h"

#include <math.h>
#include <stddef.h>

void link_est_init(link_est_t *le, double prior_weight, double memory)
{
    le->forget = memory > 1.0 ? 1.0 - 1.0 / memory : 0.0;
    le->prior_weight = prior_weight;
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
}

void link_est_observe(const link_est_t *le, link_est_link_t *l, int64_t seq, int64_t now_ns)
{
    l->last_rx_ns = now_ns;
    if (seq > l->last_seq) {
        int64_t shift = seq - l->last_seq;
        l->window = shift >= OBU_SEQ_WINDOW ? 1u : (l->window << shift) | 1u;
        l->last_seq = seq;
        l->received++;
        /* shift new sequence numbers: shift - 1 lost (so far), one received */
        double f = pow(le->forget, (double)(shift > 100000 ? 100000 : shift));
        l->expected_eff = f * l->expected_eff + (double)shift;
        l->received_eff = f * l->received_eff + 1.0;
    } else {
        int64_t back = l->last_seq - seq;
        uint64_t bit = back < OBU_SEQ_WINDOW ? (uint64_t)1 << back : 0;
        if (bit && !(l->window & bit)) {   /* late, out of order: still a delivery */
            l->window |= bit;
            l->received++;
            l->received_eff += pow(le->forget, (double)back);
        } else {
            l->duplicates++;
        }
    }
}

void link_est_counts(const link_est_link_t *l, int *expected, int *received)
{
    int64_t span = l->last_seq - l->first_seq + 1;
    int exp_n = span < OBU_SEQ_WINDOW ? (int)span : OBU_SEQ_WINDOW;
    uint64_t w = exp_n == 64 ? l->window : l->window & (((uint64_t)1 << exp_n) - 1u);
    *expected = exp_n;
    *received = __builtin_popcountll(w);
}

double link_est_per(const link_est_t *le, const link_est_link_t *l, double prior_per)
{
    double expected = l ? l->expected_eff : 0.0, received = l ? l->received_eff : 0.0;
    double lost = expected - received;
    if (lost < 0.0)
        lost = 0.0;
    if (le->prior_weight + expected <= 0.0)
        return prior_per;
    double per = (le->prior_weight * prior_per + lost) / (le->prior_weight + expected);
    if (per < 0.0)
        per = 0.0;
    if (per > 0.999)
        per = 0.999;
    return per;
}
