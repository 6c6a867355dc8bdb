#include "link_est.h"

#include <math.h>
#include <stddef.h>

void link_est_init(link_est_t *le, double prior_weight, double memory)
{
    le->forget = memory > 1.0 ? 1.0 - 1.0 / memory : 0.0;
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        le->e[i].id = -1;
    le->prior_weight = prior_weight;
    le->table_full = 0;
}

link_est_entry_t *link_est_find(link_est_t *le, int32_t id)
{
    for (int i = 0; i < OBU_MAX_NEIGHBOURS; i++)
        if (le->e[i].id == id)
            return &le->e[i];
    return NULL;
}

link_est_entry_t *link_est_observe(link_est_t *le, int32_t id, int64_t seq, int64_t now_ns)
{
    link_est_entry_t *e = link_est_find(le, id);
    if (!e) {
        for (int i = 0; i < OBU_MAX_NEIGHBOURS && !e; i++)
            if (le->e[i].id < 0)
                e = &le->e[i];
        if (!e) {
            le->table_full++;
            return NULL;
        }
        e->id = id;
        e->last_seq = seq;
        e->first_seq = seq;
        e->window = 1;
        e->received = 1;
        e->duplicates = 0;
        e->last_rx_ns = now_ns;
        e->expected_eff = 1.0;
        e->received_eff = 1.0;
        return e;
    }
    e->last_rx_ns = now_ns;
    if (seq > e->last_seq) {
        int64_t shift = seq - e->last_seq;
        e->window = shift >= OBU_SEQ_WINDOW ? 1u : (e->window << shift) | 1u;
        e->last_seq = seq;
        e->received++;
        /* shift new sequence numbers: shift - 1 lost (so far), one received */
        double f = pow(le->forget, (double)(shift > 100000 ? 100000 : shift));
        e->expected_eff = f * e->expected_eff + (double)shift;
        e->received_eff = f * e->received_eff + 1.0;
    } else {
        int64_t back = e->last_seq - seq;
        uint64_t bit = back < OBU_SEQ_WINDOW ? (uint64_t)1 << back : 0;
        if (bit && !(e->window & bit)) {   /* late, out of order: still a delivery */
            e->window |= bit;
            e->received++;
            e->received_eff += pow(le->forget, (double)back);
        } else {
            e->duplicates++;
        }
    }
    return e;
}

void link_est_counts(const link_est_entry_t *e, int *expected, int *received)
{
    int64_t span = e->last_seq - e->first_seq + 1;
    int exp_n = span < OBU_SEQ_WINDOW ? (int)span : OBU_SEQ_WINDOW;
    uint64_t w = exp_n == 64 ? e->window : e->window & (((uint64_t)1 << exp_n) - 1u);
    *expected = exp_n;
    *received = __builtin_popcountll(w);
}

double link_est_per(const link_est_t *le, const link_est_entry_t *e, double prior_per)
{
    double expected = e ? e->expected_eff : 0.0, received = e ? e->received_eff : 0.0;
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
