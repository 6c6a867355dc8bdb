/* Helpers of the live sidelink tests and benchmark: an OBU-like publisher
 * (vehicle states and OTA packets) and the cp-chemu child process. Header
 * only, static functions: each test is one executable. */
#ifndef SL_LIVE_UTIL_H
#define SL_LIVE_UTIL_H

#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cp_ota_packet_t.h"
#include "cp_vehicle_state_t.h"

static inline int64_t live_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static inline void live_sleep_ms(int ms)
{
    struct timespec ts = {.tv_sec = ms / 1000, .tv_nsec = (long)(ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

static inline void live_state(lcm_t *lc, int id, int role, double x, double y, int64_t seq)
{
    static uint8_t buf[512];
    cp_vehicle_state_t s;
    memset(&s, 0, sizeof s);
    s.utime = live_now_us();
    s.seq = seq;
    s.vehicle_id = id;
    s.role = (int8_t)role;
    s.x = x;
    s.y = y;
    char ch[32];
    snprintf(ch, sizeof ch, "VEH_STATE_%d", id);
    int n = cp_vehicle_state_t_encode(buf, 0, (int)sizeof buf, &s);
    lcm_publish(lc, ch, buf, (unsigned)n);
}

static inline void live_ota(lcm_t *lc, int src, int dst, int64_t seq, int prio, int air_bytes,
                            int rsv_slots, int len)
{
    static cp_ota_packet_t p;
    static uint8_t buf[2048];
    memset(&p, 0, sizeof p);
    p.utime = live_now_us();
    p.src_id = src;
    p.dst_id = dst;
    p.seq = seq;
    p.priority = (int8_t)prio;
    p.air_bytes = (int16_t)air_bytes;
    p.rsv_slots = (int16_t)rsv_slots;
    p.rri_ms = 100;
    p.len = (int16_t)len;
    int n = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    lcm_publish(lc, "OTA_TX", buf, (unsigned)n);
}

/* Starts $CPOBU_BUILD_DIR/bin/cp-chemu with "--set key=value" for each
 * entry of sets (NULL-terminated). */
static inline pid_t live_start_chemu(const char *const *sets)
{
    const char *bd = getenv("CPOBU_BUILD_DIR");
    static char path[1024], args[40][160];
    static char *argv[42];
    snprintf(path, sizeof path, "%s/bin/cp-chemu", bd ? bd : "build");
    int n = 0;
    argv[n++] = path;
    for (int i = 0; sets[i] && n < 38; i++) {
        snprintf(args[n++], sizeof args[0], "--set");
        snprintf(args[n++], sizeof args[0], "%s", sets[i]);
    }
    for (int i = 1; i < n; i++)
        argv[i] = args[i];
    argv[n] = NULL;
    pid_t pid = fork();
    if (pid == 0) {
        execv(path, argv);
        _exit(127);
    }
    return pid;
}

/* SIGTERM, then the exit status (128 + signal if killed, -1 if it hung). */
static inline int live_stop_chemu(pid_t pid)
{
    kill(pid, SIGTERM);
    int st = 0;
    for (int i = 0; i < 50; i++) {
        if (waitpid(pid, &st, WNOHANG) == pid)
            return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        live_sleep_ms(100);
    }
    kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
    return -1;
}

#endif /* SL_LIVE_UTIL_H */
