/* cp-select: solve one selection instance (docs/selection.md) and print the
 * result JSON. Thin main over cp_select and cp_select_json: parse (the
 * runtime's one command line, cp_cli.h, over the table below), load, solve,
 * print. Bad input gets one line on stderr naming the field or flag, and
 * exit 2. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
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
    long long deadline_us;       /* -1: no deadline */
    long long pop;               /* -1 for these three: the solver's default */
    long long generations;
    long long stall;
} select_cfg_t;

#define F(x) offsetof(select_cfg_t, x)
static const cp_cfg_entry_t table[] = {
    {"instance", CP_CFG_STRING, F(instance), 0, 0, "", "the instance, JSON (docs/selection.md); required"},
    {"algo", CP_CFG_STRING, F(algo), 0, 0, "ga", "ga|exact|greedy|random|nearest|farthest|slowest|enum"},
    {"alloc", CP_CFG_STRING, F(alloc), 0, 0, "exact", "exact|ga|uniform|random"},
    {"joint", CP_CFG_BOOL, F(joint), 0, 0, "false", "select and allocate jointly"},
    /* Ranges are checked in check(), with the messages cp-select always gave. */
    {"seed", CP_CFG_INT, F(seed), -9.2e18, 9.2e18, "1", "PRNG seed, >= 0"},
    {"deadline_us", CP_CFG_INT, F(deadline_us), -9.2e18, 9.2e18, "-1", "solver deadline in [1, 60000000] us (-1: none)"},
    {"pop", CP_CFG_INT, F(pop), -9.2e18, 9.2e18, "-1", "GA population in [2, SEL_MAX_POP] (-1: the solver's default)"},
    {"generations", CP_CFG_INT, F(generations), -9.2e18, 9.2e18, "-1", "GA generations at most, [1, 1000000] (-1: default)"},
    {"stall", CP_CFG_INT, F(stall), -9.2e18, 9.2e18, "-1",
     "GA stops after this many generations without improvement, [0, 1000000], 0 = never (-1: default)"},
};
#undef F

static const cp_cli_opt_t opts[] = {
    {"--instance", "instance", "FILE.json", "the instance (required)"},
    {"--algo", "algo", "NAME", "ga|exact|greedy|random|nearest|farthest|slowest|enum"},
    {"--alloc", "alloc", "NAME", "exact|ga|uniform|random"},
    {"--joint", "joint", NULL, "select and allocate jointly"},
    {"--seed", "seed", "S", "PRNG seed"},
    {"--deadline-us", "deadline_us", "D", "solver deadline in microseconds"},
    {"--pop", "pop", "P", "GA population"},
    {"--generations", "generations", "G", "GA generations at most"},
    {"--stall", "stall", "S", "GA stops after S generations without improvement (0 = never)"},
};

typedef struct {
    const select_cfg_t *cfg;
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
    if (!in_range("--deadline-us", c->deadline_us, 1, 60000000, 1, err, errlen) ||
        !in_range("--pop", c->pop, 2, SEL_MAX_POP, 1, err, errlen) ||
        !in_range("--generations", c->generations, 1, 1000000, 1, err, errlen) ||
        !in_range("--stall", c->stall, 0, 1000000, 1, err, errlen))
        return -1;
    a->p.joint = c->joint;
    a->p.seed = (uint64_t)c->seed;
    if (c->pop >= 0)
        a->p.pop = (int)c->pop;
    if (c->generations >= 0)
        a->p.generations = (int)c->generations;
    if (c->stall >= 0)
        a->p.stall_generations = (int)c->stall;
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
    rc = sel_solve(&inst, &a.p, &ws, &res);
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
