/* Service manager protocol: tell systemd (Type=notify) that a daemon is
 * ready, and ping its watchdog (WatchdogSec) from the daemon's main loop
 * while the loop is healthy, so a stuck loop gets restarted.
 *
 * The daemon calls cp_service_ready once its init succeeded, then
 * cp_service_kick on every loop pass with the monotonic time and whether the
 * pass was healthy (the daemon's own rule: e.g. the ego decided within its
 * deadline). A kick is sent at most every half watchdog interval; an
 * unhealthy pass sends nothing, so persistent trouble lets the watchdog
 * fire. Outside systemd (no NOTIFY_SOCKET) every call is a cheap no-op.
 *
 * Built on sd_notify (libsystemd) when the build found it, else the calls
 * do nothing and cp_service_available() returns 0. */
#ifndef CP_SERVICE_H
#define CP_SERVICE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int enabled;              /* a service manager listens (NOTIFY_SOCKET set) */
    int64_t watchdog_ns;      /* WatchdogSec as the manager told us, 0 = none */
    int64_t next_kick_ns;     /* monotonic time the next kick is due */
    int64_t kicks;            /* watchdog pings sent */
    int64_t withheld;         /* due pings withheld because the loop was unhealthy */
} cp_service_t;

/* Reads the manager's environment (NOTIFY_SOCKET, WATCHDOG_USEC/PID). */
void cp_service_init(cp_service_t *s, int64_t now_ns);
/* READY=1 plus a STATUS line (may be NULL). Returns 0, or -1 if the manager
 * could not be told. */
int cp_service_ready(cp_service_t *s, const char *status);
/* Pings the watchdog when one is due and healthy is non-zero. */
void cp_service_kick(cp_service_t *s, int64_t now_ns, int healthy);
/* STOPPING=1 before the daemon cleans up. */
void cp_service_stopping(cp_service_t *s);
/* Longest the main loop may block between kicks (ns): a quarter of the
 * watchdog interval, or 0 when there is no watchdog. */
int64_t cp_service_max_wait_ns(const cp_service_t *s);
/* Non-zero when built with the service manager protocol. */
int cp_service_available(void);

#ifdef __cplusplus
}
#endif

#endif /* CP_SERVICE_H */
