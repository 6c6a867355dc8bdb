/* Self-pipe wake-up (wake.h). */
#define _POSIX_C_SOURCE 200809L
#include "wake.h"

#include <errno.h>
#include <fcntl.h>
#include <unistd.h>

#include "cp_err.h"

int cpb_wake_open(cpb_wake_t *w)
{
    w->fd[0] = w->fd[1] = -1;
    if (pipe(w->fd) != 0)
        return CP_ERR_IO;
    for (int i = 0; i < 2; i++) {
        int fl = fcntl(w->fd[i], F_GETFL);
        if (fl < 0 || fcntl(w->fd[i], F_SETFL, fl | O_NONBLOCK) < 0 ||
            fcntl(w->fd[i], F_SETFD, FD_CLOEXEC) < 0) {
            cpb_wake_close(w);
            return CP_ERR_IO;
        }
    }
    return CP_OK;
}

void cpb_wake_close(cpb_wake_t *w)
{
    for (int i = 0; i < 2; i++)
        if (w->fd[i] >= 0) {
            (void)close(w->fd[i]);
            w->fd[i] = -1;
        }
}

void cpb_wake_drain(cpb_wake_t *w)
{
    char junk[256];
    while (read(w->fd[0], junk, sizeof junk) > 0) {
    }
}

/* Runs on a Cyclone thread: one write, nothing else. A full pipe already
 * holds a pending wake-up, so EAGAIN is fine. */
static void poke(dds_entity_t e, void *arg)
{
    (void)e;
    const cpb_wake_t *w = arg;
    const char b = 1;
    int saved = errno;
    (void)!write(w->fd[1], &b, 1);
    errno = saved;
}

static void on_data(dds_entity_t rd, void *arg)
{
    poke(rd, arg);
}

static void on_matched(dds_entity_t wr, const dds_publication_matched_status_t st, void *arg)
{
    (void)st;
    poke(wr, arg);
}

dds_listener_t *cpb_wake_listener(cpb_wake_t *w)
{
    dds_listener_t *l = dds_create_listener(w);
    if (!l)
        return NULL;
    dds_lset_data_available(l, on_data);
    dds_lset_publication_matched(l, on_matched);
    return l;
}
