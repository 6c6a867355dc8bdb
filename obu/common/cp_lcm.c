#define _POSIX_C_SOURCE 200809L
#include "cp_lcm.h"
#include "cp_err.h"

#include <errno.h>
#include <poll.h>

int cp_lcm_publish_encoded(lcm_t *lc, const char *channel, const void *buf, int len)
{
    if (len < 0)
        return CP_ERR_FULL;
    return lcm_publish(lc, channel, buf, (unsigned int)len) == 0 ? CP_OK : CP_ERR_IO;
}

int cp_lcm_handle_once(lcm_t *lc, cp_mono_ns_t deadline)
{
    cp_mono_ns_t now = cp_mono_now();
    int timeout_ms = 0;
    if (deadline > now)
        timeout_ms = (int)((deadline - now + CP_NS_PER_MS - 1) / CP_NS_PER_MS);
    struct pollfd pfd = {.fd = lcm_get_fileno(lc), .events = POLLIN, .revents = 0};
    int rc = poll(&pfd, 1, timeout_ms);
    if (rc < 0)
        return errno == EINTR ? 0 : CP_ERR_IO;
    if (rc == 0)
        return 0;
    return lcm_handle(lc) == 0 ? 1 : CP_ERR_IO;
}

int cp_lcm_handle_until(lcm_t *lc, cp_mono_ns_t deadline, const volatile sig_atomic_t *stop)
{
    int handled = 0;
    while (!(stop && *stop)) {
        if (cp_mono_now() >= deadline)
            break;
        int rc = cp_lcm_handle_once(lc, deadline);
        if (rc < 0)
            return rc;
        handled += rc;
    }
    return handled;
}
