/* Service manager protocol over sd_notify (cp_service.h). */
#include "cp_service.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef CP_HAVE_SYSTEMD
#include <systemd/sd-daemon.h>
#endif

#include "cp_time.h"

int cp_service_available(void)
{
#ifdef CP_HAVE_SYSTEMD
    return 1;
#else
    return 0;
#endif
}

void cp_service_init(cp_service_t *s, int64_t now_ns)
{
    memset(s, 0, sizeof *s);
#ifdef CP_HAVE_SYSTEMD
    const char *sock = getenv("NOTIFY_SOCKET");
    s->enabled = sock && *sock;
    uint64_t usec = 0;
    /* 0 = unset; > 0 = enabled for this process (WATCHDOG_PID checked). */
    if (s->enabled && sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
        s->watchdog_ns = (int64_t)usec * CP_NS_PER_US;
#endif
    s->next_kick_ns = now_ns;
}

static int notify(const cp_service_t *s, const char *msg)
{
    if (!s->enabled)
        return 0;
#ifdef CP_HAVE_SYSTEMD
    return sd_notify(0, msg) < 0 ? -1 : 0;
#else
    (void)msg;
    return 0;
#endif
}

int cp_service_ready(cp_service_t *s, const char *status)
{
    char msg[256];
    if (status)
        (void)snprintf(msg, sizeof msg, "READY=1\nSTATUS=%s", status);
    else
        (void)snprintf(msg, sizeof msg, "READY=1");
    return notify(s, msg);
}

void cp_service_kick(cp_service_t *s, int64_t now_ns, int healthy)
{
    if (!s->enabled || s->watchdog_ns <= 0 || now_ns < s->next_kick_ns)
        return;
    if (!healthy) {
        s->withheld++;
        return;
    }
    if (notify(s, "WATCHDOG=1") == 0)
        s->kicks++;
    s->next_kick_ns = now_ns + s->watchdog_ns / 2;
}

void cp_service_stopping(cp_service_t *s)
{
    (void)notify(s, "STOPPING=1");
}

int64_t cp_service_max_wait_ns(const cp_service_t *s)
{
    return s->enabled && s->watchdog_ns > 0 ? s->watchdog_ns / 4 : 0;
}
