/* sel-experiment: the data behind the paper's Figs. 5-8 (section
 * "Simulation") and what the paper lacks, as CSV files in a results folder.
 * Instances come from sel_gen.h (N = 10, M = 3, Beta error rates,
 * exponential delays, uniform positions and speeds), fixed seeds; no clock
 * is used, so every number is reproducible.
 *
 *   fig56.csv     per instance and selection algorithm: visual range (m,
 *                 union of the coverage intervals), decay-weighted f1, blur f2, F1
 *                 (random: the mean of 100 seeded draws per instance)
 *   fig78.csv     per mean error rate and allocation: goodput, delivered
 *                 share of the demand, energy, F2 (selection: exact)
 *   gap_ga.csv    GA vs exact F1, N=10/M=3 and N=64/M=8; GA vs exact F2
 *   gap_joint.csv two-step (exact F1, then exact F2) vs the exact joint optimum
 *
 * usage: sel-experiment --out DIR [--instances R] [--gap-instances G] [--seed S] */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sel_gen.h"
#include "select.h"

static sel_instance_t inst, flat;
static sel_workspace_t ws;

static void die(const char *what, int rc)
{
    fprintf(stderr, "sel-experiment: %s: %s\n", what, cp_strerror(rc));
    exit(1);
}

static sel_result_t solve(const sel_instance_t *in, sel_algo_t algo, sel_alloc_t alloc, int joint, uint64_t seed,
                          const sel_params_t *base)
{
    sel_params_t p;
    if (base)
        p = *base;
    else
        sel_params_defaults(&p);
    p.algo = algo;
    p.alloc = alloc;
    p.joint = joint;
    p.seed = seed;
    sel_result_t r;
    const int rc = sel_solve(in, &p, &ws, &r);
    if (rc != 0)
        die("sel_solve", rc);
    return r;
}

/* Visual range in metres: f1 of the same selection with no decay. */
static double visual_range(const sel_result_t *r)
{
    flat = inst;
    flat.decay_per_m = 0.0;
    sel_result_t f;
    const int rc = sel_evaluate(&flat, r->selected, r->n_selected, r->slots, &ws, &f);
    if (rc != 0)
        die("sel_evaluate", rc);
    return f.f1;
}

static FILE *open_csv(const char *dir, const char *name, const char *header)
{
    char path[1024];
    (void)snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "sel-experiment: %s: %s\n", path, strerror(errno));
        exit(1);
    }
    fprintf(f, "%s\n", header);
    return f;
}

static void close_csv(FILE *f)
{
    if (fclose(f) != 0) {
        fprintf(stderr, "sel-experiment: write failed\n");
        exit(1);
    }
}

#define RANDOM_RUNS 100

static void fig56(const char *dir, int R, uint64_t seed)
{
    FILE *f = open_csv(dir, "fig56.csv", "instance,algo,visual_range_m,f1_m,blur_px,F1,n_selected");
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cp_rng_t rng;
    cp_rng_seed(&rng, seed);
    const sel_algo_t algos[] = {SEL_ALGO_GA, SEL_ALGO_EXACT, SEL_ALGO_NEAREST, SEL_ALGO_FARTHEST, SEL_ALGO_SLOWEST};
    for (int i = 0; i < R; i++) {
        sel_gen_instance(&cfg, &rng, &inst);
        for (int a = 0; a < 5; a++) {
            const sel_result_t r = solve(&inst, algos[a], SEL_ALLOC_EXACT, 0, seed + (uint64_t)i, NULL);
            fprintf(f, "%d,%s,%.6f,%.6f,%.6f,%.9f,%d\n", i, sel_algo_name(algos[a]), visual_range(&r), r.f1, r.f2,
                    r.F1, r.n_selected);
        }
        double vr = 0, f1 = 0, f2 = 0, F1 = 0, ns = 0;
        for (int k = 0; k < RANDOM_RUNS; k++) {
            const sel_result_t r = solve(&inst, SEL_ALGO_RANDOM, SEL_ALLOC_EXACT, 0, seed * 1000 + (uint64_t)k, NULL);
            vr += visual_range(&r);
            f1 += r.f1;
            f2 += r.f2;
            F1 += r.F1;
            ns += r.n_selected;
        }
        fprintf(f, "%d,random,%.6f,%.6f,%.6f,%.9f,%.2f\n", i, vr / RANDOM_RUNS, f1 / RANDOM_RUNS, f2 / RANDOM_RUNS,
                F1 / RANDOM_RUNS, ns / RANDOM_RUNS);
    }
    close_csv(f);
}

static void fig78(const char *dir, int R, uint64_t seed)
{
    FILE *f = open_csv(dir, "fig78.csv", "beta_mean,instance,alloc,goodput_bps,delivered,energy_j,F2");
    const sel_alloc_t allocs[] = {SEL_ALLOC_EXACT, SEL_ALLOC_GA, SEL_ALLOC_UNIFORM};
    for (int b = 1; b <= 10; b++) {
        sel_gen_cfg_t cfg;
        sel_gen_defaults(&cfg);
        cfg.beta_mean = 0.05 * b;
        cp_rng_t rng;
        cp_rng_seed(&rng, seed + (uint64_t)b);
        for (int i = 0; i < R; i++) {
            sel_gen_instance(&cfg, &rng, &inst);
            double demand = 0;
            for (int a = 0; a < 3; a++) {
                const sel_result_t r = solve(&inst, SEL_ALGO_EXACT, allocs[a], 0, seed + (uint64_t)i, NULL);
                if (a == 0) {
                    for (int k = 0; k < r.n_selected; k++)
                        for (int v = 0; v < inst.n_vehicles; v++)
                            if (inst.vehicles[v].id == r.selected[k])
                                demand += inst.vehicles[v].demand_bits / inst.rb.period_s;
                }
                fprintf(f, "%.2f,%d,%s,%.3f,%.6f,%.9f,%.9f\n", cfg.beta_mean, i, sel_alloc_name(allocs[a]),
                        r.goodput_bps, demand > 0 ? r.goodput_bps / demand : 0.0, r.energy_j, r.F2);
            }
            double g = 0, e = 0, F2 = 0;
            for (int k = 0; k < RANDOM_RUNS; k++) {
                const sel_result_t r = solve(&inst, SEL_ALGO_EXACT, SEL_ALLOC_RANDOM, 0, seed * 1000 + (uint64_t)k,
                                             NULL);
                g += r.goodput_bps;
                e += r.energy_j;
                F2 += r.F2;
            }
            g /= RANDOM_RUNS;
            fprintf(f, "%.2f,%d,random,%.3f,%.6f,%.9f,%.9f\n", cfg.beta_mean, i, g, demand > 0 ? g / demand : 0.0,
                    e / RANDOM_RUNS, F2 / RANDOM_RUNS);
        }
    }
    close_csv(f);
}

static void gap_ga(const char *dir, int G, uint64_t seed)
{
    FILE *f = open_csv(dir, "gap_ga.csv", "case,instance,F1_exact,F1_ga,F2_exact,F2_ga,ga_evaluations");
    for (int big = 0; big < 2; big++) {
        sel_gen_cfg_t cfg;
        sel_gen_defaults(&cfg);
        sel_params_t ga;
        sel_params_defaults(&ga);
        if (big) {                            /* N=64: the benchmark's GA, by budget not clock */
            cfg.n = 64;
            cfg.M = 8;
            cfg.x_max = 400.0;
            ga.generations = 1000000;
            ga.stall_generations = 100;
        }
        cp_rng_t rng;
        cp_rng_seed(&rng, seed + 100 + (uint64_t)big);
        const int n = big ? (G / 10 > 1 ? G / 10 : 1) : G;
        for (int i = 0; i < n; i++) {
            sel_gen_instance(&cfg, &rng, &inst);
            const sel_result_t e = solve(&inst, SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 0, 1, NULL);
            const sel_result_t g = solve(&inst, SEL_ALGO_GA, SEL_ALLOC_EXACT, 0, seed + (uint64_t)i, &ga);
            const sel_result_t ga2 = solve(&inst, SEL_ALGO_EXACT, SEL_ALLOC_GA, 0, seed + (uint64_t)i, NULL);
            fprintf(f, "%s,%d,%.12f,%.12f,%.12f,%.12f,%lld\n", big ? "N64_M8" : "N10_M3", i, e.F1, g.F1, e.F2, ga2.F2,
                    (long long)g.evaluations);
        }
    }
    close_csv(f);
}

static void gap_joint(const char *dir, int G, uint64_t seed)
{
    FILE *f = open_csv(dir, "gap_joint.csv",
                       "instance,slots,F_two_step,F_joint,F1_two_step,F1_joint,same_set,n_two_step,n_joint");
    sel_gen_cfg_t cfg;
    sel_gen_defaults(&cfg);
    cp_rng_t rng;
    cp_rng_seed(&rng, seed + 200);
    for (int i = 0; i < G; i++) {
        cfg.slots = 50 + (int)cp_rng_range(&rng, 0, 350);   /* from scarce to ample */
        sel_gen_instance(&cfg, &rng, &inst);
        const sel_result_t t = solve(&inst, SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 0, 1, NULL);
        const sel_result_t j = solve(&inst, SEL_ALGO_EXACT, SEL_ALLOC_EXACT, 1, 1, NULL);
        const int same = t.n_selected == j.n_selected &&
                         memcmp(t.selected, j.selected, sizeof t.selected[0] * (size_t)t.n_selected) == 0;
        fprintf(f, "%d,%d,%.12f,%.12f,%.12f,%.12f,%d,%d,%d\n", i, cfg.slots, t.F, j.F, t.F1, j.F1, same, t.n_selected,
                j.n_selected);
    }
    close_csv(f);
}

static long arg_long(const char *flag, const char *v, long lo, long hi)
{
    char *end;
    errno = 0;
    const long x = strtol(v, &end, 10);
    if (errno || *end || x < lo || x > hi) {
        fprintf(stderr, "sel-experiment: %s: '%s' is not an integer in [%ld, %ld]\n", flag, v, lo, hi);
        exit(2);
    }
    return x;
}

int main(int argc, char **argv)
{
    const char *dir = NULL;
    int R = 200, G = 10000;
    uint64_t seed = 1;
    for (int i = 1; i < argc; i++) {
        if (i + 1 >= argc) {
            fprintf(stderr, "sel-experiment: '%s' needs a value or is unknown\n", argv[i]);
            return 2;
        }
        if (strcmp(argv[i], "--out") == 0)
            dir = argv[++i];
        else if (strcmp(argv[i], "--instances") == 0)
            R = (int)arg_long("--instances", argv[++i], 1, 100000);
        else if (strcmp(argv[i], "--gap-instances") == 0)
            G = (int)arg_long("--gap-instances", argv[++i], 1, 1000000);
        else if (strcmp(argv[i], "--seed") == 0)
            seed = (uint64_t)arg_long("--seed", argv[++i], 0, 1L << 40);
        else {
            fprintf(stderr, "sel-experiment: unknown flag '%s'\n", argv[i]);
            return 2;
        }
    }
    if (!dir) {
        fprintf(stderr, "usage: sel-experiment --out DIR [--instances R] [--gap-instances G] [--seed S]\n");
        return 2;
    }
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        fprintf(stderr, "sel-experiment: --out: '%s' is not a directory\n", dir);
        return 2;
    }
    fig56(dir, R, seed);
    fig78(dir, R, seed);
    gap_ga(dir, G, seed);
    gap_joint(dir, G / 5 > 1 ? G / 5 : 1, seed);
    printf("sel-experiment: seed %llu, %d instances per figure point, %d for the GA gap; CSVs in %s\n",
           (unsigned long long)seed, R, G, dir);
    return 0;
}
