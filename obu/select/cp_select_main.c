/* cp-select: solve one selection instance (docs/selection.md) and print the
 * result JSON of section 6. Thin main over cp_select and cp_select_json; bad
 * input gets one line on stderr naming the field or flag, and exit 2. */
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cp_time.h"
#include "instance_json.h"
#include "select.h"

static const char usage[] =
    "usage: cp-select --instance FILE.json [--algo ga|exact|greedy|random|nearest|farthest|slowest|enum]\n"
    "                 [--alloc exact|ga|uniform|random] [--joint] [--seed S] [--deadline-us D]\n"
    "                 [--pop P] [--generations G] [--stall S]\n"
    "  --pop P, --stall S: GA population, and generations without improvement before it stops\n"
    "                     (0 = never); by default both scale with the number of candidates\n"
    "  the objective (paper or need) is the instance's \"objective\" key\n";

static sel_instance_t inst;
static sel_workspace_t ws;

static int64_t mono_clock(void *ctx)
{
    (void)ctx;
    return cp_mono_now();
}

static int bad(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int bad(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("cp-select: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return 2;
}

/* Whole-string unsigned integer in [lo, hi]. */
static int parse_u64(const char *s, uint64_t lo, uint64_t hi, uint64_t *out)
{
    if (!s || !*s || *s == '-' || *s == '+')
        return -1;
    char *end;
    errno = 0;
    const unsigned long long v = strtoull(s, &end, 10);
    if (errno || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

int main(int argc, char **argv)
{
    sel_params_t p;
    sel_params_defaults(&p);
    const char *path = NULL;
    int64_t deadline_us = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage, stdout);
            return 0;
        }
        if (strcmp(a, "--joint") == 0) {
            p.joint = 1;
            continue;
        }
        static const char *const valued[] = {"--instance", "--algo", "--alloc", "--seed", "--deadline-us", "--pop",
                                             "--generations", "--stall"};
        int which = -1;
        for (int k = 0; k < (int)(sizeof valued / sizeof valued[0]); k++)
            if (strcmp(a, valued[k]) == 0)
                which = k;
        if (which < 0)
            return bad("unknown flag '%s' (see --help)", a);
        if (i + 1 >= argc)
            return bad("%s: missing value", a);
        const char *v = argv[++i];
        uint64_t u = 0;
        switch (which) {
        case 0: path = v; break;
        case 1:
            if (sel_algo_parse(v, &p.algo) != CP_OK)
                return bad("--algo: unknown algorithm '%s'", v);
            break;
        case 2:
            if (sel_alloc_parse(v, &p.alloc) != CP_OK)
                return bad("--alloc: unknown allocation '%s'", v);
            break;
        case 3:
            if (parse_u64(v, 0, UINT64_MAX, &u))
                return bad("--seed: '%s' is not a non-negative integer", v);
            p.seed = u;
            break;
        case 4:
            if (parse_u64(v, 1, 60000000, &u))
                return bad("--deadline-us: '%s' is not an integer in [1, 60000000]", v);
            deadline_us = (int64_t)u;
            break;
        case 5:
            if (parse_u64(v, 2, SEL_MAX_POP, &u))
                return bad("--pop: '%s' is not an integer in [2, %d]", v, SEL_MAX_POP);
            p.pop = (int)u;
            break;
        case 6:
            if (parse_u64(v, 1, 1000000, &u))
                return bad("--generations: '%s' is not an integer in [1, 1000000]", v);
            p.generations = (int)u;
            break;
        default:
            if (parse_u64(v, 0, 1000000, &u))
                return bad("--stall: '%s' is not an integer in [0, 1000000]", v);
            p.stall_generations = (int)u;
            break;
        }
    }
    if (!path)
        return bad("--instance: missing (see --help)");
    char err[256];
    if (sel_instance_load(path, &inst, err, sizeof err) != CP_OK)
        return bad("%s: %s", path, err);
    if (deadline_us >= 0) {
        p.now_ns = mono_clock;
        p.deadline_ns = cp_mono_now() + deadline_us * CP_NS_PER_US;
    } else {
        p.now_ns = mono_clock;                /* elapsed only: no deadline */
        p.deadline_ns = INT64_MAX;
    }
    sel_result_t res;
    const int rc = sel_solve(&inst, &p, &ws, &res);
    if (rc != CP_OK)
        return bad("%s: %s", path,
                   rc == CP_ERR_RANGE && (p.algo == SEL_ALGO_ENUM || p.joint)
                       ? "too many subsets to enumerate (exact --joint and enum are for small N)"
                       : cp_strerror(rc));
    char out[4096];
    if (sel_result_to_json(&res, &p, deadline_us, out, sizeof out) < 0) {
        fprintf(stderr, "cp-select: result too long\n");
        return 1;
    }
    puts(out);
    return 0;
}
