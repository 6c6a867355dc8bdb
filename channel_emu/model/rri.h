/* The resource reservation intervals a sidelink packet may announce: the
 * values of restrictResourceReservationPeriod, 20 ms, 50 ms and 100 to
 * 1000 ms in steps of 100 (docs/sidelink.md, "Grid and constants"). One
 * rule for the emulator, which rejects other intervals on the air, and
 * the OBU, which checks its configured periods against it. */
#ifndef SL_RRI_H
#define SL_RRI_H

#ifdef __cplusplus
extern "C" {
#endif

/* 1 if rri_ms is an allowed reservation interval, else 0. */
static inline int sl_rri_allowed(long long rri_ms)
{
    return rri_ms == 20 || rri_ms == 50 || (rri_ms >= 100 && rri_ms <= 1000 && rri_ms % 100 == 0);
}

#ifdef __cplusplus
}
#endif

#endif /* SL_RRI_H */
