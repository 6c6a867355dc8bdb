/* Two time types (Cyclone's ddsrt_mtime_t / ddsrt_wctime_t habit): monotonic
 * nanoseconds for deadlines and periods, wall-clock microseconds only to
 * stamp messages for logs. Never feed a wall-clock value to a deadline. */
#ifndef CP_TIME_H
#define CP_TIME_H

#include <signal.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int64_t cp_mono_ns_t;   /* CLOCK_MONOTONIC, ns */
typedef int64_t cp_wall_us_t;   /* CLOCK_REALTIME, us since the epoch */

#define CP_NS_PER_US 1000LL
#define CP_NS_PER_MS 1000000LL
#define CP_NS_PER_S  1000000000LL

cp_mono_ns_t cp_mono_now(void);
cp_wall_us_t cp_wall_now(void);

/* Sleeps until the absolute monotonic time t (clock_nanosleep TIMER_ABSTIME,
 * restarted on EINTR unless *stop becomes non-zero). Returns 0 when t was
 * reached, 1 when stopped early. stop may be NULL. */
int cp_sleep_until(cp_mono_ns_t t, const volatile sig_atomic_t *stop);

/* A periodic schedule with no drift: next += period. */
typedef struct {
    cp_mono_ns_t next;      /* next release time */
    cp_mono_ns_t period;    /* ns */
    int64_t slips;          /* releases that were already past when waited for */
    int64_t max_late_ns;    /* high-water mark of release lateness */
} cp_period_t;

void cp_period_init(cp_period_t *p, cp_mono_ns_t start, cp_mono_ns_t period);
/* Waits for the next release. A release more than one period late counts a
 * slip and the schedule skips the missed releases instead of bursting. */
int cp_period_wait(cp_period_t *p, const volatile sig_atomic_t *stop);

#ifdef __cplusplus
}
#endif

#endif /* CP_TIME_H */
