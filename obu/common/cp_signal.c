#define _POSIX_C_SOURCE 200809L
#include "cp_signal.h"

#include <string.h>

volatile sig_atomic_t cp_stop_signal = 0;

static void on_signal(int sig) { cp_stop_signal = sig; }

int cp_signal_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    (void)sigemptyset(&sa.sa_mask);
    if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0)
        return -1;
    sa.sa_handler = SIG_IGN;
    return sigaction(SIGPIPE, &sa, NULL);
}
