#include "plausibility.h"

#include <math.h>

static int finite_all(const cp_beacon_t *b)
{
    return isfinite(b->x) && isfinite(b->y) && isfinite(b->heading_rad) && isfinite(b->speed_mps) &&
           isfinite(b->visual_range_m) && isfinite(b->tx_power_dbm) && isfinite(b->cbr) && isfinite(b->rx_pdr) &&
           isfinite(b->mean_delay_ms) && isfinite(b->exposure_s);
}

static int ratio_ok(double v) { return v == -1.0 || (v >= 0.0 && v <= 1.0); }

plaus_reason_t plaus_beacon_fields(const cp_beacon_t *b)
{
    if (!finite_all(b))
        return PLAUS_NOT_FINITE;
    if (fabs(b->x) > PLAUS_MAX_POSITION_M || fabs(b->y) > PLAUS_MAX_POSITION_M)
        return PLAUS_POSITION;
    if (b->speed_mps < -PLAUS_SPEED_TOLERANCE || b->speed_mps > PLAUS_MAX_SPEED_MPS)
        return PLAUS_SPEED;
    if (b->lane < -PLAUS_MAX_LANE || b->lane > PLAUS_MAX_LANE)
        return PLAUS_LANE;
    if (b->tx_power_dbm < PLAUS_MIN_TX_DBM || b->tx_power_dbm > PLAUS_MAX_TX_DBM)
        return PLAUS_TX_POWER;
    if (b->mean_delay_ms > PLAUS_MAX_DELAY_MS)   /* negative: unknown */
        return PLAUS_DELAY;
    if (b->visual_range_m > PLAUS_MAX_VISUAL_M)  /* <= 0: unknown */
        return PLAUS_VISUAL_RANGE;
    if (b->demand_bits < 0 || b->demand_bits > PLAUS_MAX_DEMAND_BITS)
        return PLAUS_DEMAND;
    if (!ratio_ok(b->cbr) || !ratio_ok(b->rx_pdr) || b->exposure_s < 0.0 || b->exposure_s > 1.0)
        return PLAUS_RATIO;
    return PLAUS_OK;
}

double plaus_speed(double claimed_mps) { return claimed_mps > 0.0 ? claimed_mps : 0.0; }

int plaus_suspect(const plaus_track_t *t, int64_t now_ns) { return now_ns < t->suspect_until_ns; }

int plaus_rate_ok(plaus_track_t *t, int64_t now_ns)
{
    return token_bucket_take(&t->rate, PLAUS_MAX_BEACON_HZ, PLAUS_RATE_BURST, now_ns);
}

static plaus_reason_t track_reason(const plaus_track_t *t, const cp_beacon_t *b, int64_t now_ns,
                                   const double *ego_xy)
{
    if (ego_xy && hypot(b->x - ego_xy[0], b->y - ego_xy[1]) > PLAUS_MAX_RANGE_M)
        return PLAUS_RANGE;
    if (!t->have_prev)
        return PLAUS_OK;
    /* dt from the receiver's clock, since the claim last changed: a sender
     * whose own state updates late (a stalled simulator) repeats a position
     * and then moves the distance of the whole stall at once. A floor keeps
     * two beacons close in time from asking for impossible accelerations out
     * of noise. */
    double dt = (double)(now_ns - t->changed_ns) * 1e-9;
    if (dt < 0.1)
        dt = 0.1;
    double v = plaus_speed(b->speed_mps);
    if (fabs(v - t->speed) / dt > PLAUS_MAX_ACCEL_MPS2)
        return PLAUS_ACCELERATION;
    double vmax = v > t->speed ? v : t->speed;
    if (hypot(b->x - t->x, b->y - t->y) > 1.5 * vmax * dt + PLAUS_JUMP_SLACK_M)
        return PLAUS_JUMP;
    return PLAUS_OK;
}

plaus_reason_t plaus_beacon_track(plaus_track_t *t, const cp_beacon_t *b, int64_t now_ns, const double *ego_xy)
{
    plaus_reason_t r = track_reason(t, b, now_ns, ego_xy);
    if (r != PLAUS_OK)
        t->suspect_until_ns = now_ns + PLAUS_QUARANTINE_NS;
    /* The track follows the newest claim either way, so a sender that was
     * moved (a restart) is judged against where it is now. */
    if (!t->have_prev || b->x != t->x || b->y != t->y || plaus_speed(b->speed_mps) != t->speed)
        t->changed_ns = now_ns;
    t->have_prev = 1;
    t->x = b->x;
    t->y = b->y;
    t->speed = plaus_speed(b->speed_mps);
    t->prev_ns = now_ns;
    return r;
}

int plaus_own_state(double x, double y, double heading_rad, double speed_mps)
{
    return isfinite(x) && isfinite(y) && isfinite(heading_rad) && isfinite(speed_mps) &&
           fabs(x) <= PLAUS_MAX_POSITION_M && fabs(y) <= PLAUS_MAX_POSITION_M &&
           speed_mps >= -PLAUS_SPEED_TOLERANCE && speed_mps <= PLAUS_MAX_SPEED_MPS;
}

const char *plaus_reason_name(plaus_reason_t r)
{
    static const char *const names[PLAUS_N_REASONS] = {
        "ok",           "not finite", "position", "speed",        "lane", "tx power", "delay",
        "visual range", "demand",     "ratio",    "acceleration", "jump", "rate",     "range"};
    return (int)r >= 0 && r < PLAUS_N_REASONS ? names[r] : "?";
}
