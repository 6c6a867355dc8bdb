/* dds_probe: LCM publisher/subscriber of deterministic test messages for the
 * two-namespace bridge test and the benchmark (not part of the bridge).
 *
 *   dds_probe pub TYPE CHANNEL COUNT RATE_HZ [options]   RATE_HZ 0 = flat out
 *   dds_probe sub TYPE CHANNEL COUNT TIMEOUT_S [options]
 *     --seed N      content seed (default 1); sub rebuilds each message from it
 *     --jpeg N      camera_frame JPEG bytes (default 100000)
 *     --stamp       utime carries the sender's CLOCK_MONOTONIC ns (the
 *                   namespaces share the kernel clock); sub reports latency
 *     --linger MS   sub: keep listening MS after the last expected message
 *                   to catch duplicates (default 300)
 *     --idle MS     sub: give up MS after the last message once one arrived
 *                   (throughput runs with losses end early; default off)
 *     --url URL     LCM URL (default $LCM_DEFAULT_URL / LCM's default)
 *
 * sub prints one line "probe CHANNEL type=... received=R expected=N
 * in_order=0|1 duplicates=D mismatched=M ..." and exits 0 only when every
 * message arrived once, in order, byte-identical (utime excepted with
 * --stamp). */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bridge_types.h"
#include "cp_lcm.h"
#include "cp_signal.h"
#include "cp_time.h"
#include "probe_msgs.h"

typedef struct {
    const cpb_type_t *t;
    uint64_t seed;
    int32_t jpeg_bytes;
    int stamp;
    long long count;
    /* sub state */
    long long received, duplicates, mismatched, out_of_order, foreign;
    long long next_seq;
    unsigned char *seen;
    double *lat_us;
    cp_mono_ns_t first_ns, last_ns;
    long long bytes;
    cpb_lcm_any_t msg;
    uint8_t *jpeg, *buf;
} probe_t;

static int64_t be64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; i++)
        v = (v << 8) | p[i];
    return (int64_t)v;
}

static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    probe_t *p = user;
    const uint8_t *d = rb->data;
    const int len = (int)rb->data_size;
    cp_mono_ns_t now = cp_mono_now();
    (void)ch;
    if (len < 24) {
        p->foreign++;
        return;
    }
    int64_t seq = be64(d + 16);
    if (seq < 0 || seq >= p->count) {
        p->foreign++;
        return;
    }
    if (p->seen[seq]) {
        p->duplicates++;
        return;
    }
    p->seen[seq] = 1;
    if (seq != p->next_seq)
        p->out_of_order++;
    p->next_seq = seq + 1;
    probe_fill(p->t, p->seed, seq, &p->msg, p->jpeg, p->jpeg_bytes);
    int n = probe_encode(p->t, &p->msg, p->buf, CPB_LCM_BUF_MAX);
    int same = n == len && memcmp(p->buf, d, 8) == 0 &&
               (p->stamp || memcmp(p->buf + 8, d + 8, 8) == 0) &&
               memcmp(p->buf + 16, d + 16, (size_t)(len - 16)) == 0;
    if (!same)
        p->mismatched++;
    if (p->stamp)
        p->lat_us[p->received] = (double)(now - be64(d + 8)) / 1e3;
    if (p->received == 0)
        p->first_ns = now;
    p->last_ns = now;
    p->bytes += len;
    p->received++;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double pct(const double *sorted, long long n, double q)
{
    if (n <= 0)
        return NAN;
    long long k = (long long)ceil(q * (double)n) - 1;
    if (k < 0)
        k = 0;
    return sorted[k];
}

static int usage(void)
{
    (void)fprintf(stderr, "usage: dds_probe pub|sub TYPE CHANNEL COUNT RATE_HZ|TIMEOUT_S "
                          "[--seed N] [--jpeg N] [--stamp] [--linger MS] [--idle MS] [--url URL]\n");
    return 2;
}

int main(int argc, char **argv)
{
    static probe_t p;
    if (argc < 6)
        return usage();
    const char *mode = argv[1], *channel = argv[3], *url = NULL;
    p.t = cpb_type_find(argv[2]);
    if (!p.t) {
        (void)fprintf(stderr, "dds_probe: unknown type '%s'\n", argv[2]);
        return 2;
    }
    char *end;
    p.count = strtoll(argv[4], &end, 10);
    if (*end || p.count <= 0 || p.count > 10000000) {
        (void)fprintf(stderr, "dds_probe: COUNT '%s' is not 1..10000000\n", argv[4]);
        return 2;
    }
    double arg5 = strtod(argv[5], &end);
    if (*end || !(arg5 >= 0)) {
        (void)fprintf(stderr, "dds_probe: '%s' is not a non-negative number\n", argv[5]);
        return 2;
    }
    p.seed = 1;
    p.jpeg_bytes = 100000;
    long long linger_ms = 300, idle_ms = 0;
    for (int i = 6; i < argc; i++) {
        if (!strcmp(argv[i], "--stamp"))
            p.stamp = 1;
        else if (i + 1 < argc && !strcmp(argv[i], "--seed"))
            p.seed = strtoull(argv[++i], NULL, 0);
        else if (i + 1 < argc && !strcmp(argv[i], "--jpeg"))
            p.jpeg_bytes = (int32_t)atol(argv[++i]);
        else if (i + 1 < argc && !strcmp(argv[i], "--linger"))
            linger_ms = atoll(argv[++i]);
        else if (i + 1 < argc && !strcmp(argv[i], "--idle"))
            idle_ms = atoll(argv[++i]);
        else if (i + 1 < argc && !strcmp(argv[i], "--url"))
            url = argv[++i];
        else {
            (void)fprintf(stderr, "dds_probe: bad option '%s'\n", argv[i]);
            return 2;
        }
    }
    if (p.jpeg_bytes < 0 || p.jpeg_bytes > CP_MAX_JPEG_BYTES) {
        (void)fprintf(stderr, "dds_probe: --jpeg outside 0..%d\n", CP_MAX_JPEG_BYTES);
        return 2;
    }
    p.jpeg = malloc((size_t)p.jpeg_bytes + 8);
    p.buf = malloc(CPB_LCM_BUF_MAX);
    if (!p.jpeg || !p.buf)
        return 1;
    (void)cp_signal_install();
    lcm_t *lc = lcm_create(url);
    if (!lc) {
        (void)fprintf(stderr, "dds_probe: lcm_create failed\n");
        return 1;
    }
    int rc = 0;
    if (!strcmp(mode, "pub")) {
        cp_period_t per;
        cp_mono_ns_t period = arg5 > 0 ? (cp_mono_ns_t)(1e9 / arg5) : 0;
        const cp_mono_ns_t t0 = cp_mono_now();
        cp_period_init(&per, t0, period > 0 ? period : 1);
        for (long long s = 0; s < p.count && !cp_stop_signal; s++) {
            if (period > 0)
                (void)cp_period_wait(&per, &cp_stop_signal);
            probe_fill(p.t, p.seed, s, &p.msg, p.jpeg, p.jpeg_bytes);
            if (p.stamp)
                p.msg.fused_objects.utime = cp_mono_now(); /* utime leads every type */
            int n = probe_encode(p.t, &p.msg, p.buf, CPB_LCM_BUF_MAX);
            if (n < 0 || lcm_publish(lc, channel, p.buf, (unsigned)n) != 0) {
                (void)fprintf(stderr, "dds_probe: publish %lld failed\n", s);
                rc = 1;
                break;
            }
        }
        double span = (double)(cp_mono_now() - t0) / 1e9;
        (void)printf("probe-pub %s type=%s sent=%lld span_s=%.3f rate_hz=%.1f slips=%lld\n", channel,
                     p.t->name, p.count, span, span > 0 ? (double)p.count / span : 0.0,
                     (long long)per.slips);
    } else if (!strcmp(mode, "sub")) {
        p.seen = calloc((size_t)p.count, 1);
        p.lat_us = calloc((size_t)p.count, sizeof(double));
        if (!p.seen || !p.lat_us)
            return 1;
        if (!lcm_subscribe(lc, channel, on_msg, &p))
            return 1;
        cp_mono_ns_t deadline = cp_mono_now() + (cp_mono_ns_t)(arg5 * 1e9);
        for (;;) {
            cp_mono_ns_t until = deadline;
            if (idle_ms > 0 && p.received > 0 && p.last_ns + idle_ms * CP_NS_PER_MS < until)
                until = p.last_ns + idle_ms * CP_NS_PER_MS;
            if (cp_stop_signal || p.received >= p.count || cp_mono_now() >= until)
                break;
            if (cp_lcm_handle_once(lc, until) < 0)
                break;
        }
        cp_mono_ns_t linger = cp_mono_now() + linger_ms * CP_NS_PER_MS;
        while (!cp_stop_signal && cp_mono_now() < linger)
            if (cp_lcm_handle_once(lc, linger) < 0)
                break;
        qsort(p.lat_us, (size_t)p.received, sizeof(double), cmp_double);
        double span = (double)(p.last_ns - p.first_ns) / 1e9;
        double rate = p.received > 1 && span > 0 ? (double)(p.received - 1) / span : 0;
        double mbps = p.received > 1 && span > 0 ? (double)p.bytes * 8 / span / 1e6 : 0;
        int ok = p.received == p.count && p.duplicates == 0 && p.mismatched == 0 && p.out_of_order == 0;
        (void)printf("probe %s type=%s received=%lld expected=%lld in_order=%d duplicates=%lld "
                     "mismatched=%lld foreign=%lld",
                     channel, p.t->name, p.received, p.count, p.out_of_order == 0, p.duplicates,
                     p.mismatched, p.foreign);
        if (p.stamp && p.received > 0)
            (void)printf(" lat_p50_us=%.1f lat_p99_us=%.1f lat_max_us=%.1f",
                         pct(p.lat_us, p.received, 0.50), pct(p.lat_us, p.received, 0.99),
                         p.lat_us[p.received - 1]);
        (void)printf(" span_s=%.3f rate_hz=%.1f mbit_s=%.1f %s\n", span, rate, mbps, ok ? "OK" : "FAIL");
        rc = ok ? 0 : 1;
        free(p.seen);
        free(p.lat_us);
    } else {
        rc = usage();
    }
    (void)fflush(stdout);
    lcm_destroy(lc);
    free(p.jpeg);
    free(p.buf);
    return rc;
}
