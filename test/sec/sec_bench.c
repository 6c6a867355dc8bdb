/* sec-bench: the security layer's costs on this machine (tools/bench/sec.sh):
 * sign and verify latency p50/p99 (digest and whole-certificate trailers, and
 * a first message that makes the receiver learn the certificate), the
 * fragment-manifest hash of a full fragment, the bytes added per packet, and
 * what OpenSSL allocates inside one sign and one verify (counted through
 * CRYPTO_set_mem_functions; every block is freed before the call returns).
 *   sec-bench [--n N] [--csv FILE] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <openssl/crypto.h>

#include "cp_err.h"
#include "cp_sec.h"
#include "sec_testpki.h"

#define NOW_US INT64_C(1700000000000000)

static long allocs, frees, alloc_bytes, live;

static void *count_malloc(size_t n, const char *f, int l)
{
    (void)f;
    (void)l;
    allocs++;
    alloc_bytes += (long)n;
    live++;
    return malloc(n);
}

static void *count_realloc(void *p, size_t n, const char *f, int l)
{
    (void)f;
    (void)l;
    if (!p) {
        allocs++;
        live++;
    }
    alloc_bytes += (long)n;
    return realloc(p, n);
}

static void count_free(void *p, const char *f, int l)
{
    (void)f;
    (void)l;
    if (p) {
        frees++;
        live--;
    }
    free(p);
}

static int64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

static double pct(int64_t *v, int n, double p)
{
    qsort(v, (size_t)n, sizeof v[0], cmp);
    int k = (int)(p * (n - 1) + 0.5);
    return (double)v[k] / 1000.0;
}

static FILE *csv;

static void report(const char *what, int64_t *v, int n)
{
    double p50 = pct(v, n, 0.50), p99 = pct(v, n, 0.99), max = (double)v[n - 1] / 1000.0;
    printf("%-34s n %6d  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n", what, n, p50, p99, max);
    if (csv)
        fprintf(csv, "%s,%d,%.2f,%.2f,%.2f\n", what, n, p50, p99, max);
}

int main(int argc, char **argv)
{
    int n = 2000;
    const char *csv_path = NULL;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--n") == 0)
            n = atoi(argv[i + 1]);
        else if (strcmp(argv[i], "--csv") == 0)
            csv_path = argv[i + 1];
    }
    if (n < 10 || n > 1000000) {
        fprintf(stderr, "usage: sec-bench [--n N >= 10] [--csv FILE]\n");
        return 2;
    }
    if (!CRYPTO_set_mem_functions(count_malloc, count_realloc, count_free)) {
        fprintf(stderr, "sec-bench: cannot count OpenSSL allocations\n");
        return 1;
    }
    if (csv_path && !(csv = fopen(csv_path, "w")))
        return 1;
    if (csv)
        fprintf(csv, "what,n,p50_us,p99_us,max_us\n");
    sec_testpki_t pki;
    int32_t ids[] = {1, 2};
    char err[256];
    if (sec_testpki_make(&pki, ids, 2, (uint32_t)(NOW_US / 1000000) - 10, (uint32_t)(NOW_US / 1000000) + 100000) != 0)
        return 1;
    sec_config_t cfg = {.dir = pki.dir, .freshness_us = 200000, .cert_period_us = 1000000};
    static sec_ctx_t tx, rx;
    if (sec_init(&tx, &cfg, 1, NOW_US, err, sizeof err) != 0 || sec_init(&rx, &cfg, 2, NOW_US, err, sizeof err) != 0) {
        fprintf(stderr, "sec-bench: %s\n", err);
        return 1;
    }
    int64_t *t_sign = calloc((size_t)n, sizeof(int64_t)), *t_verify = calloc((size_t)n, sizeof(int64_t));
    int64_t *t_sign_cert = calloc((size_t)n, sizeof(int64_t)), *t_learn = calloc((size_t)n, sizeof(int64_t));
    int64_t *t_hash = calloc((size_t)n, sizeof(int64_t));
    static uint8_t msg[1500], frag[1300];
    memset(msg, 0x5a, 160);        /* about a beacon's encoding */
    memset(frag, 0xa5, sizeof frag);
    int64_t now = NOW_US;
    long sign_allocs = 0, verify_allocs = 0, sign_bytes = 0, verify_bytes = 0, leaked = 0;
    int pl, bad = 0;
    for (int i = 0; i < n; i++) {
        now += 100;
        long a0 = allocs, b0 = alloc_bytes, l0 = live;
        int64_t t0 = now_ns();
        int len = sec_sign(&tx, 2, msg, 160, (int)sizeof msg, now, 0);
        int64_t t1 = now_ns();
        sign_allocs += allocs - a0;
        sign_bytes += alloc_bytes - b0;
        a0 = allocs;
        b0 = alloc_bytes;
        sec_verdict_t v = sec_verify(&rx, 1, 2, msg, len, now, &pl);
        int64_t t2 = now_ns();
        if (i > 0) {     /* the first one learns the certificate */
            verify_allocs += allocs - a0;
            verify_bytes += alloc_bytes - b0;
            leaked += live - l0;
        }
        bad += v != SEC_OK;
        t_sign[i] = t1 - t0;
        t_verify[i] = t2 - t1;
        /* A whole-certificate trailer, to a receiver that has to learn it. */
        for (int k = 0; k < SEC_MAX_CERTS; k++) {
            sec_key_free(rx.certs[k].key);
            rx.certs[k].key = NULL;
            rx.certs[k].used = 0;
        }
        now += 100;
        int64_t t3 = now_ns();
        len = sec_sign(&tx, 2, msg, 160, (int)sizeof msg, now, 1);
        int64_t t4 = now_ns();
        v = sec_verify(&rx, 1, 2, msg, len, now, &pl);
        int64_t t5 = now_ns();
        bad += v != SEC_OK;
        t_sign_cert[i] = t4 - t3;
        t_learn[i] = t5 - t4;
        uint8_t h8[SEC_HASHED_ID_BYTES];
        const void *parts[1] = {frag};
        size_t lens[1] = {sizeof frag};
        int64_t t6 = now_ns();
        (void)sec_digest8(&rx, parts, lens, 1, h8);
        t_hash[i] = now_ns() - t6;
    }
    printf("# %d messages; %d rejected (must be 0)\n", 2 * n, bad);
    report("sign (digest trailer)", t_sign, n);
    report("verify (known certificate)", t_verify, n);
    report("sign (certificate trailer)", t_sign_cert, n);
    report("verify + learn the certificate", t_learn, n);
    report("manifest hash of a 1300-byte fragment", t_hash, n);
    printf("bytes added: %d per packet (digest trailer), %d with the certificate; "
           "a 10 Hz sender with the certificate every 1 s adds %.1f on average\n",
           sec_trailer_bytes(0), sec_trailer_bytes(1), (9.0 * sec_trailer_bytes(0) + sec_trailer_bytes(1)) / 10.0);
    printf("OpenSSL heap per sign: %.1f allocations, %.0f bytes; per verify: %.1f allocations, %.0f bytes; "
           "blocks left over after %d verifies: %ld\n",
           (double)sign_allocs / n, (double)sign_bytes / n, (double)verify_allocs / (n - 1),
           (double)verify_bytes / (n - 1), n - 1, leaked);
    if (csv) {
        fprintf(csv, "trailer_bytes_digest,%d,,,\ntrailer_bytes_cert,%d,,,\n", sec_trailer_bytes(0), sec_trailer_bytes(1));
        fprintf(csv, "openssl_allocs_per_verify,%.1f,,,\nopenssl_allocs_per_sign,%.1f,,,\n",
                (double)verify_allocs / (n - 1), (double)sign_allocs / n);
        fclose(csv);
    }
    sec_fini(&tx);
    sec_fini(&rx);
    sec_testpki_remove(&pki);
    free(t_sign);
    free(t_verify);
    free(t_sign_cert);
    free(t_learn);
    free(t_hash);
    return bad ? 1 : 0;
}
