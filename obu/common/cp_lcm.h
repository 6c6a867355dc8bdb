/* LCM helpers shared by the daemons: publish from a caller-owned encode
 * buffer (the generated _publish mallocs on every call), and wait for
 * traffic until an absolute monotonic deadline. */
#ifndef CP_LCM_H
#define CP_LCM_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "cp_time.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Encodes msg of type T into buf (cap bytes) and publishes it on ch.
 * Evaluates to 0 on success, a negative cp_err_t otherwise. */
#define CP_PUBLISH(lc, ch, T, msg, buf, cap) \
    cp_lcm_publish_encoded((lc), (ch), (buf), T##_encode((buf), 0, (int)(cap), (msg)))

/* Publishes len encoded bytes (len < 0: the encode failed, nothing sent). */
int cp_lcm_publish_encoded(lcm_t *lc, const char *channel, const void *buf, int len);

/* Handles LCM messages until the monotonic deadline passes or *stop is set.
 * Returns the number of messages handled, or a negative cp_err_t. */
int cp_lcm_handle_until(lcm_t *lc, cp_mono_ns_t deadline, const volatile sig_atomic_t *stop);

/* Handles at most one message, waiting no longer than until deadline.
 * Returns 1 when one was handled, 0 on timeout, negative on error. */
int cp_lcm_handle_once(lcm_t *lc, cp_mono_ns_t deadline);

#ifdef __cplusplus
}
#endif

#endif /* CP_LCM_H */
