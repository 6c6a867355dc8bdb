/* Wakes the bridge's single-threaded loop from Cyclone's threads: the DDS
 * listeners (data available, publication matched) only write one byte to a
 * non-blocking self-pipe, like a signal handler sets a flag; the loop
 * select()s on the pipe beside the LCM socket and does all the work. */
#ifndef CPB_WAKE_H
#define CPB_WAKE_H

#include "dds/dds.h"

typedef struct {
    int fd[2];   /* [0] read end (select), [1] write end (listeners) */
} cpb_wake_t;

/* Opens the pipe. 0 or CP_ERR_IO. */
int cpb_wake_open(cpb_wake_t *w);
void cpb_wake_close(cpb_wake_t *w);
/* Empties the pipe (called before taking samples, so none are missed). */
void cpb_wake_drain(cpb_wake_t *w);
/* A listener that wakes w on data available and on publication matched.
 * Caller deletes it with dds_delete_listener. NULL when out of memory. */
dds_listener_t *cpb_wake_listener(cpb_wake_t *w);

#endif /* CPB_WAKE_H */
