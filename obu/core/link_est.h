/* Per-link packet error rate estimate at the ego.
 *
 * Prior: the analytical Mode 4 model (channel_emu/sl_analytical.h) at the
 * link's distance, worth prior_weight beacons. Evidence: the beacons the ego
 * did or did not receive, told apart by sequence number, with exponential
 * forgetting (memory of about `memory` beacons) so the estimate follows a
 * link that changes. Posterior mean of a Beta-Binomial:
 *   per = (prior_weight * prior + lost) / (prior_weight + expected).
 * A bitmap of the last OBU_SEQ_WINDOW sequence numbers tells late
 * (reordered) beacons from duplicates. */
#ifndef OBU_LINK_EST_H
#define OBU_LINK_EST_H

#include <stdint.h>

#include "obu_limits.h"

typedef struct {
    int32_t id;            /* neighbour vehicle id, -1 = free */
    int64_t last_seq;      /* highest sequence number seen */
    uint64_t window;       /* bit k set: last_seq - k was received */
    int64_t first_seq;     /* first sequence number ever seen */
    int64_t received;      /* total beacons received */
    int64_t duplicates;    /* repeated or too-old sequence numbers */
    int64_t last_rx_ns;    /* monotonic time of the last beacon */
    double expected_eff;   /* forgetting-weighted sequence numbers spanned */
    double received_eff;   /* forgetting-weighted beacons received */
} link_est_entry_t;

typedef struct {
    link_est_entry_t e[OBU_MAX_NEIGHBOURS];
    double prior_weight;   /* pseudo-observations behind the prior */
    double forget;         /* per-sequence-number forgetting factor, 1 - 1/memory */
    int64_t table_full;    /* beacons dropped because the table was full */
} link_est_t;

void link_est_init(link_est_t *le, double prior_weight, double memory);
/* Records a received beacon. Returns the entry, or NULL if the table is full. */
link_est_entry_t *link_est_observe(link_est_t *le, int32_t id, int64_t seq, int64_t now_ns);
link_est_entry_t *link_est_find(link_est_t *le, int32_t id);
/* Beacons expected and received within the bitmap window (expected >= received). */
void link_est_counts(const link_est_entry_t *e, int *expected, int *received);
/* Posterior packet error rate given the model's prior at this distance. */
double link_est_per(const link_est_t *le, const link_est_entry_t *e, double prior_per);

#endif
