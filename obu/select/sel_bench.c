/* sel-bench: the selector benchmark. Decision latency (p50, p99, max) of
 * exact and GA at (N=10, M=3) and (N=64, M=8), for the paper's objective and
 * the need objective, over random instances with the paper's distributions
 * (sel_gen.h; need mode: sel_gen_need_instance), the GA's agreement with the
 * exact optimum, heap allocations per solve (malloc, calloc, realloc and
 * free are wrapped at link time and counted) and the workspace's static
 * size. Timings are whatever this machine gives in this run.
 *
 * usage: sel-bench [--instances N] [--seed S] [--csv FILE] [--pop P] [--generations G] [--stall S]
 *                  [--big-pop P] [--big-stall S]   (the second GA case at N=64, run to the deadline) */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_time.h"
#include "sel_gen.h"
#include "select.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);
static long heap_ops;
void *__wrap_malloc(size_t n) { heap_ops++; return __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t m) { heap_ops++; return __real_calloc(n, m); }
void *__wrap_realloc(void *p, size_t n) { heap_ops++; return __real_realloc(p, n); }
void __wrap_free(void *p) { heap_ops += p != NULL; __real_free(p); }

#define MAX_INSTANCES 100000
#define SEL_DEFAULT_POP_BENCH 32         /* the N=64 GA: pop 32, stall 100, to the deadline */

static sel_instance_t inst;
static sel_workspace_t ws;
static double lat_us[MAX_INSTANCES];
static double opt_F1[MAX_INSTANCES];

static int64_t mono(void *ctx)
{
    (void)ctx;
    return cp_mono_now();
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct {
    const char *name;
    double p50, p99, max, mean;
    long heap;
    int n;
    int deadline_hits;
    int over_deadline;        /* solves that took longer than the deadline */
    double mean_F1;
    int equal;                /* F1 equal to the exact optimum (-1: not compared) */
    double ratio;             /* mean of F1 / exact F1 */
} stats_t;

static void percentiles(stats_t *s, int n)
{
    qsort(lat_us, (size_t)n, sizeof lat_us[0], cmp_double);
    double sum = 0;
    for (int i = 0; i < n; i++)
        sum += lat_us[i];
    s->n = n;
    s->mean = sum / n;
    s->p50 = lat_us[(n - 1) / 2];
    s->p99 = lat_us[(int)ceil(0.99 * n) - 1];
    s->max = lat_us[n - 1];
}

/* Solves n instances of (N, M) with p; fills opt_F1 when record, otherwise
 * counts how often F1 equals opt_F1. Returns the stats. */
static int need_mode;                        /* run(): draw need-mode instances */

static stats_t run(const char *name, int N, int M, int channel_aware, const sel_params_t *p0, int64_t deadline_ns,
                   int n, uint64_t seed, int record, int *equal, double *ratio_sum)
{
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cfg.n = N;
    cfg.M = M;
    cfg.channel_aware = channel_aware;
    if (N > 10)
        cfg.x_max = 400.0;                   /* the same density of helpers along the road */
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    stats_t s = {.name = name};
    double F1_sum = 0;
    if (equal)
        *equal = 0;
    if (ratio_sum)
        *ratio_sum = 0;
    for (int i = 0; i < n; i++) {
        if (need_mode)
            sel_gen_need_instance(&cfg, &rng, &inst);
        else
            sel_gen_instance(&cfg, &rng, &inst);
        sel_params_t p = *p0;
        p.seed = seed + (uint64_t)i;
        sel_result_t r;
        const long h0 = heap_ops;
        const int64_t t0 = cp_mono_now();
        if (deadline_ns > 0) {
            p.now_ns = mono;
            p.deadline_ns = t0 + deadline_ns;
        }
        const int rc = sel_solve(&inst, &p, &ws, &r);
        const int64_t t1 = cp_mono_now();
        s.heap += heap_ops - h0;
        if (rc != 0) {
            fprintf(stderr, "sel-bench: %s instance %d: %s\n", name, i, cp_strerror(rc));
            exit(1);
        }
        lat_us[i] = (double)(t1 - t0) / 1e3;
        s.over_deadline += deadline_ns > 0 && t1 - t0 > deadline_ns;
        s.deadline_hits += r.deadline_hit;
        F1_sum += r.F1;
        if (record)
            opt_F1[i] = r.F1;
        else if (equal) {
            *equal += fabs(r.F1 - opt_F1[i]) <= 1e-9 * (1 + fabs(opt_F1[i]));
            *ratio_sum += opt_F1[i] > 0 ? r.F1 / opt_F1[i] : 1.0;
        }
    }
    s.mean_F1 = F1_sum / n;
    s.equal = equal ? *equal : -1;
    s.ratio = ratio_sum ? *ratio_sum / n : 0.0;
    percentiles(&s, n);
    return s;
}

static void print(FILE *csv, const stats_t *s)
{
    printf("%-38s n=%-6d p50 %8.2f us  p99 %8.2f us  max %9.2f us  mean %8.2f us  heap/solve %.3f  "
           "deadline hits %d, over it %d\n",
           s->name, s->n, s->p50, s->p99, s->max, s->mean, (double)s->heap / s->n, s->deadline_hits, s->over_deadline);
    if (csv)
        fprintf(csv, "\"%s\",%d,%.3f,%.3f,%.3f,%.3f,%.6f,%d,%d,%.9f,%d,%.9f\n", s->name, s->n, s->p50, s->p99, s->max,
                s->mean, (double)s->heap / s->n, s->deadline_hits, s->over_deadline, s->mean_F1, s->equal, s->ratio);
}

int main(int argc, char **argv)
{
    int n = 10000;
    uint64_t seed = 1;
    const char *csv_path = NULL;
    sel_params_t ga, ga_long;
    sel_params_defaults(&ga);
    sel_params_defaults(&ga_long);
    ga_long.pop = SEL_DEFAULT_POP_BENCH;
    ga_long.stall_generations = 100;
    ga_long.generations = 1000000;            /* runs until the 1 ms deadline */
    for (int i = 1; i < argc; i++) {
        char *end;
        int *knob = strcmp(argv[i], "--pop") == 0           ? &ga.pop
                    : strcmp(argv[i], "--generations") == 0 ? &ga.generations
                    : strcmp(argv[i], "--stall") == 0       ? &ga.stall_generations
                    : strcmp(argv[i], "--big-pop") == 0     ? &ga_long.pop
                    : strcmp(argv[i], "--big-stall") == 0   ? &ga_long.stall_generations
                                                            : NULL;
        if (knob && i + 1 < argc) {
            errno = 0;
            const long v = strtol(argv[++i], &end, 10);
            if (errno || *end || v < 0 || v > 1000000) {
                fprintf(stderr, "sel-bench: %s: '%s' is not an integer in [0, 1000000]\n", argv[i - 1], argv[i]);
                return 2;
            }
            *knob = (int)v;
            continue;
        }
        if (strcmp(argv[i], "--instances") == 0 && i + 1 < argc) {
            errno = 0;
            const long v = strtol(argv[++i], &end, 10);
            if (errno || *end || v < 1 || v > MAX_INSTANCES) {
                fprintf(stderr, "sel-bench: --instances: '%s' is not an integer in [1, %d]\n", argv[i], MAX_INSTANCES);
                return 2;
            }
            n = (int)v;
        } else if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
            errno = 0;
            seed = strtoull(argv[++i], &end, 10);
            if (errno || *end || argv[i][0] == '-') {
                fprintf(stderr, "sel-bench: --seed: '%s' is not a non-negative integer\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
            csv_path = argv[++i];
        } else {
            fprintf(stderr, "sel-bench: unknown flag '%s' (usage: sel-bench [--instances N] [--seed S] [--csv FILE] "
                            "[--pop P] [--generations G] [--stall S])\n",
                    argv[i]);
            return 2;
        }
    }
    FILE *csv = NULL;
    if (csv_path) {
        csv = fopen(csv_path, "w");
        if (!csv) {
            fprintf(stderr, "sel-bench: %s: %s\n", csv_path, strerror(errno));
            return 2;
        }
        fprintf(csv, "case,instances,p50_us,p99_us,max_us,mean_us,heap_per_solve,deadline_hits,over_deadline,mean_F1,"
                     "equal_to_exact,mean_F1_ratio\n");
    }
    printf("sel-bench: %d instances per case, seed %llu; sizeof(sel_workspace_t) = %zu bytes, "
           "sizeof(sel_instance_t) = %zu, sizeof(sel_result_t) = %zu\n",
           n, (unsigned long long)seed, sizeof(sel_workspace_t), sizeof(sel_instance_t), sizeof(sel_result_t));
    sel_params_t exact;
    sel_params_defaults(&exact);
    exact.algo = SEL_ALGO_EXACT;
    int eq;
    double ratio;
    stats_t s;
    /* warm the caches and the page tables once */
    (void)run("warm-up", 10, 3, 0, &ga, 0, n < 200 ? n : 200, seed, 1, NULL, NULL);

    s = run("exact N=10 M=3", 10, 3, 0, &exact, 0, n, seed, 1, NULL, NULL);
    print(csv, &s);
    char label[96];
    (void)snprintf(label, sizeof label, "ga N=10 M=3 (pop %d, gen %d, stall %d)", ga.pop, ga.generations,
                   ga.stall_generations);
    s = run(label, 10, 3, 0, &ga, 0, n, seed, 0, &eq, &ratio);
    print(csv, &s);
    printf("  GA == exact optimum on %d / %d = %.3f %%; mean F1 ratio %.6f\n", eq, n, 100.0 * eq / n, ratio / n);
    double mean_exact;
    s = run("exact N=64 M=8 (interval DP)", 64, 8, 0, &exact, 0, n, seed + 7, 1, NULL, NULL);
    mean_exact = s.mean_F1;
    print(csv, &s);
    (void)snprintf(label, sizeof label, "ga N=64 M=8 (same, 1 ms deadline)");
    s = run(label, 64, 8, 0, &ga, CP_NS_PER_MS, n, seed + 7, 0, &eq, &ratio);
    print(csv, &s);
    printf("  mean F1 GA / exact = %.6f (ratio of means %.6f); equal on %.2f %%\n", ratio / n, s.mean_F1 / mean_exact,
           100.0 * eq / n);
    (void)snprintf(label, sizeof label, "ga N=64 M=8 (pop %d, stall %d, 1 ms)", ga_long.pop,
                   ga_long.stall_generations);
    s = run(label, 64, 8, 0, &ga_long, CP_NS_PER_MS, n < 2000 ? n : 2000, seed + 7, 0,
            &eq, &ratio);
    print(csv, &s);
    printf("  mean F1 GA / exact = %.6f; equal on %.2f %%\n", ratio / s.n, 100.0 * eq / s.n);
    s = run("exact N=64 M=8 channel-aware (B&B)", 64, 8, 1, &exact, 0, n < 2000 ? n : 2000, seed + 9, 1, NULL, NULL);
    print(csv, &s);
    sel_params_t joint = exact;
    joint.joint = 1;
    s = run("exact joint N=10 M=3 (enumeration)", 10, 3, 0, &joint, 0, n, seed, 1, NULL, NULL);
    print(csv, &s);

    /* The need objective (select_need.h), same sizes; exact is branch and bound. */
    need_mode = 1;
    s = run("need exact N=10 M=3 (B&B)", 10, 3, 0, &exact, 0, n, seed + 11, 1, NULL, NULL);
    print(csv, &s);
    (void)snprintf(label, sizeof label, "need ga N=10 M=3 (defaults)");
    s = run(label, 10, 3, 0, &ga, 0, n, seed + 11, 0, &eq, &ratio);
    print(csv, &s);
    printf("  GA == exact optimum on %d / %d = %.3f %%; mean F1 ratio %.6f\n", eq, n, 100.0 * eq / n, ratio / n);
    const int nb = n < 1000 ? n : 1000;
    s = run("need exact N=64 M=8 (B&B)", 64, 8, 0, &exact, 0, nb, seed + 13, 1, NULL, NULL);
    print(csv, &s);
    s = run("need ga N=64 M=8 (defaults, 1 ms deadline)", 64, 8, 0, &ga, CP_NS_PER_MS, nb, seed + 13, 0, &eq, &ratio);
    print(csv, &s);
    printf("  mean F1 GA / exact = %.6f; equal on %.2f %%\n", ratio / s.n, 100.0 * eq / s.n);
    need_mode = 0;
    if (csv && fclose(csv) != 0) {
        fprintf(stderr, "sel-bench: %s: write failed\n", csv_path);
        return 1;
    }
    return 0;
}
