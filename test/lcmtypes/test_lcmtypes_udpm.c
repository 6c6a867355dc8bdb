/* Real UDP multicast between two processes, run inside tools/netns.sh (a
 * private namespace with only loopback). A child subscribes, the parent
 * publishes 50 beacons; the child must see all of them, in order. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include <lcm/lcm.h>

#include "cp_beacon_t.h"
#include "cp_lcm.h"

#define URL "udpm://239.255.76.67:7811?ttl=0"
#define N 50

static int got, in_order = 1;
static int64_t next_seq;

static void on_beacon(const lcm_recv_buf_t *rb, const char *ch, const cp_beacon_t *m, void *u)
{
    (void)rb;
    (void)ch;
    (void)u;
    if (m->seq != next_seq)
        in_order = 0;
    next_seq = m->seq + 1;
    got++;
}

static int child(int ready_fd)
{
    lcm_t *lc = lcm_create(URL);
    if (!lc)
        return 10;
    cp_beacon_t_subscribe(lc, "BEACON_TEST", on_beacon, NULL);
    char c = 'r';
    if (write(ready_fd, &c, 1) != 1)
        return 11;
    cp_mono_ns_t end = cp_mono_now() + 5 * CP_NS_PER_S;
    while (got < N && cp_mono_now() < end)
        (void)cp_lcm_handle_once(lc, end);
    lcm_destroy(lc);
    return (got == N && in_order) ? 0 : 12;
}

static void test_udpm_two_processes(void **state)
{
    (void)state;
    int fds[2];
    assert_int_equal(pipe(fds), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fds[0]);
        _exit(child(fds[1]));
    }
    close(fds[1]);
    char c;
    assert_int_equal(read(fds[0], &c, 1), 1);
    lcm_t *lc = lcm_create(URL);
    assert_non_null(lc);
    cp_beacon_t b;
    memset(&b, 0, sizeof b);
    b.vehicle_id = 3;
    static uint8_t buf[512];
    for (int i = 0; i < N; i++) {
        b.seq = i;
        assert_int_equal(CP_PUBLISH(lc, "BEACON_TEST", cp_beacon_t, &b, buf, sizeof buf), 0);
        (void)cp_sleep_until(cp_mono_now() + 2 * CP_NS_PER_MS, NULL);
    }
    int status = 0;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    lcm_destroy(lc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_udpm_two_processes)};
    return cmocka_run_group_tests_name("lcmtypes_udpm", tests, NULL, NULL);
}
