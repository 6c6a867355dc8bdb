/* cp-select: solve one selection instance (docs/selection.md) and print the
 * result JSON. Thin main over cp_select and cp_select_json: parse (the
 * runtime's one command line, cp_cli.h, over the table below), load, solve,
 * print. Bad input gets one line on stderr naming the field or flag, and
 * exit 2. */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_cli.h"
#include "cp_config.h"
#include "cp_err.h"
#include "cp_time.h"
#include "instance_json.h"
#include "select.h"

typedef struct {
    char instance[CP_CFG_STRING_MAX];
    char algo[CP_CFG_STRING_MAX];
    char alloc[CP_CFG_STRING_MAX];
    int joint;
    long long seed;
    long long cycle;             /* -1: the seed as given */
    long long deadline_us;       /* -1: no deadline */
    long long pop;               /* -1 for these three: the solver's default */
    long long generations;
    long long stall;
    char evaluate[CP_CFG_STRING_MAX];   /* "": solve */
} select_cfg_t;

#define F(x) offsetof(select_cfg_t, x)
static const cp_cfg_entry_t table[] = {
    {"instance", CP_CFG_STRING, F(instance), 0, 0, "", "the instance, JSON (docs/selection.md); required"},
    {"algo", CP_CFG_STRING, F(algo), 0, 0, "ga", "ga|exact|greedy|random|nearest|farthest|slowest|enum"},
    {"alloc", CP_CFG_STRING, F(alloc), 0, 0, "exact", "exact|ga|uniform|random"},
    {"joint", CP_CFG_BOOL, F(joint), 0, 0, "false", "select and allocate jointly"},
    /* Ranges are checked in check(), with the messages cp-select always gave. */
    {"seed", CP_CFG_INT, F(seed), -9.2e18, 9.2e18, "1", "PRNG seed, >= 0"},
    {"cycle", CP_CFG_INT, F(cycle), -9.2e18, 9.2e18, "-1",
     "solve as cp-obu's decision of this cycle does, seeded sel_cycle_seed(seed, cycle), >= 0 (-1: the seed itself)"},
    {"deadline_us", CP_CFG_INT, F(deadline_us), -9.2e18, 9.2e18, "-1", "solver deadline in [1, 60000000] us (-1: none)"},
    {"pop", CP_CFG_INT, F(pop), -9.2e18, 9.2e18, "-1", "GA population in [2, SEL_MAX_POP] (-1: the solver's default)"},
    {"generations", CP_CFG_INT, F(generations), -9.2e18, 9.2e18, "-1", "GA generations at most, [1, 1000000] (-1: default)"},
    {"stall", CP_CFG_INT, F(stall), -9.2e18, 9.2e18, "-1",
     "GA stops after this many generations without improvement, [0, 1000000], 0 = never (-1: default)"},
    {"evaluate", CP_CFG_STRING, F(evaluate), 0, 0, "",
     "comma-separated candidate ids: evaluate that set (exact allocation) instead of solving"},
};
#undef F

static const cp_cli_opt_t opts[] = {
    {"--instance", "instance", "FILE.json", "the instance (required)"},
    {"--algo", "algo", "NAME", "ga|exact|greedy|random|nearest|farthest|slowest|enum"},
    {"--alloc", "alloc", "NAME", "exact|ga|uniform|random"},
    {"--joint", "joint", NULL, "select and allocate jointly"},
    {"--seed", "seed", "S", "PRNG seed"},
    {"--cycle", "cycle", "N", "seed as cp-obu's decision of cycle N (sel_cycle_seed)"},
    {"--deadline-us", "deadline_us", "D", "solver deadline in microseconds"},
    {"--pop", "pop", "P", "GA population"},
    {"--generations", "generations", "G", "GA generations at most"},
    {"--stall", "stall", "S", "GA stops after S generations without improvement (0 = never)"},
    {"--evaluate", "evaluate", "ID,ID,...", "evaluate this set on the whole instance instead of solving"},
};

typedef struct {
    const select_cfg_t *cfg;
    int32_t eval_ids[SEL_MAX_SELECT];
    int n_eval;                  /* -1: solve */
    sel_params_t p;
} args_t;

static sel_instance_t inst;
static sel_workspace_t ws;

static int64_t mono_clock(void *ctx)
{
    (void)ctx;
    return cp_mono_now();
}

/* An integer setting in [lo, hi] (or its default, -1, when dflt_ok). */
static int in_range(const char *flag, long long v, long long lo, long long hi, int dflt_ok, char *err, size_t errlen)
{
    if ((dflt_ok && v == -1) || (v >= lo && v <= hi))
        return 1;
    (void)snprintf(err, errlen, "%s: '%lld' is not an integer in [%lld, %lld]", flag, v, lo, hi);
    return 0;
}

/* --evaluate's list: up to SEL_MAX_SELECT comma-separated non-negative ids. */
static int parse_ids(const char *s, int32_t *ids, int *n, char *err, size_t errlen)
{
    *n = 0;
    while (*s) {
        char *end;
        errno = 0;
        long v = strtol(s, &end, 10);
        if (end == s || errno || v < 0 || v > INT32_MAX || (*end && (*end != ',' || !end[1])) || *n == SEL_MAX_SELECT) {
            (void)snprintf(err, errlen, "--evaluate: '%s' is not a list of at most %d ids", s, SEL_MAX_SELECT);
            return -1;
        }
        ids[(*n)++] = (int32_t)v;
        s = *end ? end + 1 : end;
    }
    return 0;
}

/* The settings as solver parameters. */
static int check(void *ctx, char *err, size_t errlen)
{
    args_t *a = ctx;
    const select_cfg_t *c = a->cfg;
    if (!c->instance[0]) {
        (void)snprintf(err, errlen, "--instance: missing (see --help)");
        return -1;
    }
    if (sel_algo_parse(c->algo, &a->p.algo) != CP_OK) {
        (void)snprintf(err, errlen, "--algo: unknown algorithm '%s'", c->algo);
        return -1;
    }
    if (sel_alloc_parse(c->alloc, &a->p.alloc) != CP_OK) {
        (void)snprintf(err, errlen, "--alloc: unknown allocation '%s'", c->alloc);
        return -1;
    }
    if (c->seed < 0) {
        (void)snprintf(err, errlen, "--seed: '%lld' is not a non-negative integer", c->seed);
        return -1;
    }
    if (!in_range("--cycle", c->cycle, 0, 1000000000000LL, 1, err, errlen) ||
        !in_range("--deadline-us", c->deadline_us, 1, 60000000, 1, err, errlen) ||
        !in_range("--pop", c->pop, 2, SEL_MAX_POP, 1, err, errlen) ||
        !in_range("--generations", c->generations, 1, 1000000, 1, err, errlen) ||
        !in_range("--stall", c->stall, 0, 1000000, 1, err, errlen))
        return -1;
    a->p.joint = c->joint;
    a->p.seed = c->cycle >= 0 ? sel_cycle_seed((uint64_t)c->seed, (uint64_t)c->cycle) : (uint64_t)c->seed;
    if (c->pop >= 0)
        a->p.pop = (int)c->pop;
    if (c->generations >= 0)
        a->p.generations = (int)c->generations;
    if (c->stall >= 0)
        a->p.stall_generations = (int)c->stall;
    a->n_eval = -1;
    if (c->evaluate[0] && parse_ids(c->evaluate, a->eval_ids, &a->n_eval, err, errlen) != 0)
        return -1;
    a->p.now_ns = mono_clock;
    a->p.deadline_ns = INT64_MAX;   /* elapsed only, unless a deadline is set when solving starts */
    return 0;
}

static int bad(const char *path, const char *why)
{
    (void)fprintf(stderr, "cp-select: %s: %s\n", path, why);
    return 2;
}

int main(int argc, char **argv)
{
    static select_cfg_t cfg;
    static args_t a;
    a.cfg = &cfg;
    sel_params_defaults(&a.p);
    if (cp_config_defaults(table, sizeof table / sizeof table[0], &cfg) != CP_OK)
        return 1;
    cp_cli_t cli = {.prog = "cp-select", .synopsis = "--instance FILE.json [options]",
                    .about = "Solves one selection instance and prints the result as one JSON object.",
                    .table = table, .n_table = sizeof table / sizeof table[0], .cfg = &cfg, .opts = opts,
                    .n_opts = sizeof opts / sizeof opts[0], .check = check, .ctx = &a};
    int rc = cp_cli_parse(&cli, argc, argv);
    if (rc != CP_CLI_RUN)
        return rc;
    char err[256];
    if (sel_instance_load(cfg.instance, &inst, err, sizeof err) != CP_OK)
        return bad(cfg.instance, err);
    if (cfg.deadline_us >= 0)
        a.p.deadline_ns = cp_mono_now() + cfg.deadline_us * CP_NS_PER_US;
    sel_result_t res;
    rc = a.n_eval >= 0 ? sel_evaluate(&inst, a.eval_ids, a.n_eval, NULL, &ws, &res) : sel_solve(&inst, &a.p, &ws, &res);
    if (rc == CP_ERR_RANGE && a.n_eval >= 0)
        return bad(cfg.instance, "--evaluate: an id is not a candidate, repeated, or more than M");
    if (rc != CP_OK)
        return bad(cfg.instance, rc == CP_ERR_RANGE && (a.p.algo == SEL_ALGO_ENUM || a.p.joint)
                                     ? "too many subsets to enumerate (exact --joint and enum are for small N)"
                                     : cp_strerror(rc));
    char out[4096];
    if (sel_result_to_json(&res, &a.p, cfg.deadline_us, out, sizeof out) < 0) {
        (void)fprintf(stderr, "cp-select: result too long\n");
        return 1;
    }
    puts(out);
    return 0;
}
