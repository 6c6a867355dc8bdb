/* Per-link packet error rate estimate at the ego.
 *
 * Prior: the analytical Mode 4 model (channel_emu/sl_analytical.h) at the
 * link's distance, worth prior_weight beacons. Evidence: the beacons the ego
 * did or did not receive, told apart by sequence number, with exponential
 * forgetting (memory of about `memory` beacons) so the estimate follows a
 * link that changes. Posterior mean of a Beta-Binomial:
 *   per = (prior_weight * prior + lost) / (prior_weight + expected).
 * A bitmap of the last OBU_SEQ_WINDOW sequence numbers tells late
 * (reordered) beacons from duplicates.
 *
 * A missed beacon is a loss of the link only when the radio lost it.
 * Behind cp-chemu, each delivery carries its number among the sender's
 * beacons that cp-chemu decided for this receiver and how many of those
 * before it were not delivered (ota link_seq, link_lost). Of the numbers
 * missed between two beacons, those cp-chemu did not deliver are losses;
 * those it delivered and the local bus lost (a full socket buffer) were
 * received by the radio and count so (`bus_lost`); those it never decided
 * for this receiver (lost on the bus before it, or sent before it knew
 * both vehicles) say nothing about the link and are left out (`unobserved`).
 * Without the numbers (LINK_EST_UNCOUNTED) every missed number is a loss.
 *
 * One link_est_link_t per neighbour lives in that neighbour's entry of the
 * neighbour table (neighbours.h), so a link's evidence goes when the
 * neighbour does. */
#ifndef OBU_LINK_EST_H
#define OBU_LINK_EST_H

#include <stdint.h>

#include "obu_limits.h"

/* What cp-chemu says of one delivery (ota link_seq, link_lost). */
typedef struct {
    int64_t seq;    /* its number among the sender's beacons decided for us, 1 first; 0 uncounted */
    int64_t lost;   /* of those before it, the ones not delivered */
} link_est_air_t;

/* A beacon without cp-chemu's numbers (not behind cp-chemu). */
#define LINK_EST_UNCOUNTED ((link_est_air_t){0, 0})

/* The evidence about one link. */
typedef struct {
    int64_t last_seq;      /* highest sequence number seen */
    uint64_t window;       /* bit k set: last_seq - k was received */
    int64_t first_seq;     /* first sequence number ever seen */
    int64_t received;      /* total beacons received */
    int64_t duplicates;    /* repeated or too-old sequence numbers */
    int64_t last_rx_ns;    /* monotonic time of the last beacon */
    double expected_eff;   /* forgetting-weighted sequence numbers spanned */
    double received_eff;   /* forgetting-weighted beacons received */
    int64_t resets;        /* times the evidence started over (restart, implausible jump) */
    link_est_air_t air;    /* cp-chemu's numbers with last_seq (seq 0: uncounted) */
    int64_t bus_lost;      /* missed numbers the radio received: counted as received */
    int64_t unobserved;    /* missed numbers cp-chemu never decided for us: left out */
} link_est_link_t;

/* The shortest beacon period cp-obu allows: no sender uses sequence numbers
 * faster than one per this. */
#define LINK_EST_MIN_PERIOD_NS (20 * 1000000LL)

/* The estimator's parameters, shared by every link. */
typedef struct {
    double prior_weight;   /* pseudo-observations behind the prior */
    double forget;         /* per-sequence-number forgetting factor, 1 - 1/memory */
    int64_t min_period_ns; /* a bigger jump than elapsed / min_period is a reset, not losses */
} link_est_t;

void link_est_init(link_est_t *le, double prior_weight, double memory);
/* Starts a link's evidence at its first beacon (or over, after a reset);
 * air: cp-chemu's numbers that came with it, or LINK_EST_UNCOUNTED. */
void link_est_start(link_est_link_t *l, int64_t seq, int64_t now_ns, link_est_air_t air);
/* Starts the evidence over at seq (a sequence reset: a restart, a forged
 * number), counting the reset and keeping the bus counters. */
void link_est_restart(link_est_link_t *l, int64_t seq, int64_t now_ns, link_est_air_t air);
/* Records a further received beacon of a started link. Any int64 sequence
 * number is handled without overflow: a jump forward by more than the
 * sender can have used since the link was last heard, or back past the
 * reordering window, is a sequence reset (a restart, or a forged number)
 * and starts the evidence over instead of counting phantom losses. The
 * numbers skipped since the last beacon are split by cp-chemu's numbers
 * (above); an uncounted beacon, or numbers that went back or do not add up
 * (cp-chemu restarted, a forged envelope), make them all losses. */
void link_est_observe(const link_est_t *le, link_est_link_t *l, int64_t seq, int64_t now_ns,
                      link_est_air_t air);
/* Beacons expected and received within the bitmap window (expected >= received). */
void link_est_counts(const link_est_link_t *l, int *expected, int *received);
/* Posterior packet error rate given the model's prior at this distance
 * (l NULL: no evidence, the prior): finite and in [0, 0.999] for every
 * link state and prior. */
double link_est_per(const link_est_t *le, const link_est_link_t *l, double prior_per);

#endif
