#define _POSIX_C_SOURCE 200809L
#include "cp_time.h"

#include <errno.h>
#include <time.h>

cp_mono_ns_t cp_mono_now(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (cp_mono_ns_t)ts.tv_sec * CP_NS_PER_S + ts.tv_nsec;
}

cp_wall_us_t cp_wall_now(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_REALTIME, &ts);
    return (cp_wall_us_t)ts.tv_sec * 1000000LL + ts.tv_nsec / 1000;
}

int cp_sleep_until(cp_mono_ns_t t, const volatile sig_atomic_t *stop)
{
    struct timespec ts;
    ts.tv_sec = (time_t)(t / CP_NS_PER_S);
    ts.tv_nsec = (long)(t % CP_NS_PER_S);
    for (;;) {
        int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
        if (rc == 0)
            return 0;
        if (rc != EINTR)
            return 0;       /* EINVAL cannot happen for a normalised time */
        if (stop && *stop)
            return 1;
    }
}

void cp_period_init(cp_period_t *p, cp_mono_ns_t start, cp_mono_ns_t period)
{
    p->next = start;
    p->period = period;
    p->slips = 0;
    p->max_late_ns = 0;
}

int cp_period_wait(cp_period_t *p, const volatile sig_atomic_t *stop)
{
    p->next += p->period;
    cp_mono_ns_t now = cp_mono_now();
    if (now > p->next) {
        cp_mono_ns_t late = now - p->next;
        if (late > p->max_late_ns)
            p->max_late_ns = late;
        if (late >= p->period) {
            p->slips++;
            p->next += (late / p->period) * p->period;
        }
        return 0;
    }
    return cp_sleep_until(p->next, stop);
}
