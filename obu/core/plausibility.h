/* Plausibility of what a neighbour's beacon claims, per vehicle: a beacon
 * that fails is excluded and counted, and the cycle goes on without it (one
 * bad beacon must never make the whole selection instance invalid).
 *
 * Two layers, in the spirit of the misbehaviour detectors of ETSI TS 103 759
 * (local plausibility and consistency checks on received CAMs):
 *  - field checks on one beacon: every number finite and within the range a
 *    real vehicle and radio can have (speed, transmit power, delay, visual
 *    range, position magnitude, lane);
 *  - track checks against the same sender's previous beacon: maximum speed,
 *    maximum acceleration, position jumps the claimed speeds cannot explain,
 *    beacon rate, and range: a sidelink beacon decoded at all comes from
 *    within radio range of the receiver.
 * A track violation puts the sender in quarantine for PLAUS_QUARANTINE_NS:
 * it is not a candidate and not in the instance, but its beacons are still
 * followed, so a sender whose track becomes consistent again (a simulator
 * restart moves every vehicle back at once) returns on its own.
 *
 * A signature check (authenticity) belongs in front of these: plausibility
 * only catches senders that lie about physics, not ones that lie well. */
#ifndef OBU_PLAUSIBILITY_H
#define OBU_PLAUSIBILITY_H

#include <stdint.h>

#include "cp_beacon_t.h"
#include "token_bucket.h"

typedef enum {
    PLAUS_OK = 0,
    PLAUS_NOT_FINITE,       /* a number is NaN or infinite */
    PLAUS_POSITION,         /* |x| or |y| beyond the map */
    PLAUS_SPEED,            /* speed negative or above PLAUS_MAX_SPEED_MPS */
    PLAUS_LANE,
    PLAUS_TX_POWER,         /* outside what a sidelink UE transmits */
    PLAUS_DELAY,
    PLAUS_VISUAL_RANGE,
    PLAUS_DEMAND,
    PLAUS_RATIO,            /* cbr, rx_pdr outside [0, 1] (or -1 unknown) */
    PLAUS_ACCELERATION,     /* speed change beyond PLAUS_MAX_ACCEL_MPS2 */
    PLAUS_JUMP,             /* moved further than its speeds allow */
    PLAUS_RATE,             /* beacons faster than PLAUS_MAX_BEACON_HZ */
    PLAUS_RANGE,            /* claims a position beyond radio range */
    PLAUS_N_REASONS
} plaus_reason_t;

#define PLAUS_MAX_POSITION_M   1e6     /* world frame, metres from the origin */
#define PLAUS_MAX_SPEED_MPS    70.0    /* 252 km/h */
#define PLAUS_SPEED_TOLERANCE  0.5     /* a speed this far below 0 is noise, read as 0 */
#define PLAUS_MAX_ACCEL_MPS2   15.0    /* beyond any road vehicle's braking */
#define PLAUS_MAX_LANE         64
#define PLAUS_MIN_TX_DBM       (-30.0)
#define PLAUS_MAX_TX_DBM       33.0    /* 3GPP power class 2 is 26 dBm; margin for the emulator */
#define PLAUS_MAX_DELAY_MS     10000.0
#define PLAUS_MAX_VISUAL_M     10000.0
#define PLAUS_MAX_DEMAND_BITS  100000000
#define PLAUS_JUMP_SLACK_M     10.0    /* position noise allowed on top of speed * time */
#define PLAUS_MAX_RANGE_M      2000.0  /* no sidelink beacon is decoded further away */
#define PLAUS_MAX_BEACON_HZ    50      /* control messages replace beacons: 10 Hz nominal */
#define PLAUS_RATE_BURST       10
#define PLAUS_QUARANTINE_NS    (1000 * 1000000LL)

/* Per-sender state of the track checks, kept next to the neighbour entry. */
typedef struct {
    int have_prev;
    double x, y, speed;        /* previous accepted claim */
    int64_t prev_ns;           /* when it was received (monotonic) */
    int64_t changed_ns;        /* when its claimed position or speed last changed */
    int64_t suspect_until_ns;  /* quarantine end; 0 = none */
    token_bucket_t rate;       /* beacon rate */
} plaus_track_t;

/* Field checks on one beacon. */
plaus_reason_t plaus_beacon_fields(const cp_beacon_t *b);
/* Beacon rate: 0 when the sender exceeds PLAUS_MAX_BEACON_HZ (the beacon
 * is to be dropped unused, so a flood costs nothing downstream). */
int plaus_rate_ok(plaus_track_t *t, int64_t now_ns);
/* Track checks of b received at now_ns against t (then updated with b); a
 * violation starts a quarantine. ego_xy: the receiver's own position, or
 * NULL when it has none yet. */
plaus_reason_t plaus_beacon_track(plaus_track_t *t, const cp_beacon_t *b, int64_t now_ns, const double *ego_xy);
/* The receiver's own state: finite, and a speed that is at worst noise below 0. */
int plaus_own_state(double x, double y, double heading_rad, double speed_mps);
/* True while the sender is in quarantine. */
int plaus_suspect(const plaus_track_t *t, int64_t now_ns);
/* The speed a beacon claims, with the tolerated small negatives read as 0. */
double plaus_speed(double claimed_mps);
const char *plaus_reason_name(plaus_reason_t r);

#endif
