/* Signal handling: the handler only sets a flag (gpsd's onsig habit); the
 * daemon's loop owns the cleanup. */
#ifndef CP_SIGNAL_H
#define CP_SIGNAL_H

#include <signal.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Non-zero once SIGINT or SIGTERM arrived; holds the signal number. */
extern volatile sig_atomic_t cp_stop_signal;

/* Installs the flag handler for SIGINT and SIGTERM (no SA_RESTART, so a
 * blocking wait returns EINTR) and ignores SIGPIPE. Returns 0 or -1. */
int cp_signal_install(void);

#ifdef __cplusplus
}
#endif

#endif /* CP_SIGNAL_H */
