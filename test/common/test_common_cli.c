/* The one command line (cp_cli.h): files first whatever their position,
 * --set and named options in order, switches, the daemon's own options in
 * order, --lcm-url to the table key or the caller's buffer, --print-config
 * after the check, and every misuse exit code 2 with the setting untouched
 * by later options. */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "cp_cli.h"

typedef struct {
    long long seed;
    int perfect;
    char name[CP_CFG_STRING_MAX];
    char lcm_url[CP_CFG_STRING_MAX];
} cfg_t;

static const cp_cfg_entry_t table[] = {
    {"seed", CP_CFG_INT, offsetof(cfg_t, seed), 0, 1000, "1", "seed"},
    {"perfect", CP_CFG_BOOL, offsetof(cfg_t, perfect), 0, 0, "false", "no losses"},
    {"name", CP_CFG_STRING, offsetof(cfg_t, name), 0, 0, "x", "label"},
    {"lcm_url", CP_CFG_STRING, offsetof(cfg_t, lcm_url), 0, 0, "", "LCM URL"},
};

static const cp_cli_opt_t opts[] = {
    {"--seed", "seed", "N", "same as --set seed=N"},
    {"--perfect", "perfect", NULL, "same as --set perfect=true"},
    {"--id", NULL, "N", "vehicle id"},
    {"--loud", NULL, NULL, "a switch of the daemon"},
};

typedef struct {
    char seen[128];       /* the daemon's options in the order they came */
    int check_calls;
    int refuse;
    int printed_more;     /* print_more calls */
} ctx_t;

static int on_option(void *c, const char *flag, const char *value, char *err, size_t errlen)
{
    ctx_t *x = c;
    if (value && !strcmp(value, "bad")) {
        (void)snprintf(err, errlen, "'%s' is not an id", value);
        return -1;
    }
    size_t n = strlen(x->seen);
    (void)snprintf(x->seen + n, sizeof x->seen - n, "%s=%s;", flag, value ? value : "-");
    return 0;
}

static int check(void *c, char *err, size_t errlen)
{
    ctx_t *x = c;
    x->check_calls++;
    if (x->refuse) {
        (void)snprintf(err, errlen, "--id is required");
        return -1;
    }
    return 0;
}

static void print_more(void *c, FILE *out)
{
    (void)out;
    ((ctx_t *)c)->printed_more++;
}

static cfg_t cfg;
static ctx_t ctx;
static char url_buf[64];

static int parse(int use_table_url, int argc, char **argv)
{
    cp_config_defaults(table, use_table_url ? 4 : 3, &cfg);
    cp_cli_t cli = {.prog = "t", .synopsis = "[options]", .table = table, .n_table = use_table_url ? 4 : 3,
                    .cfg = &cfg, .opts = opts, .n_opts = 4, .on_option = on_option, .check = check,
                    .print_more = print_more, .ctx = &ctx, .lcm_url = use_table_url ? NULL : url_buf, .lcm_url_size = sizeof url_buf};
    return cp_cli_parse(&cli, argc, argv);
}

static char path[64];

static int setup(void **state)
{
    (void)state;
    (void)snprintf(path, sizeof path, "/tmp/test_common_cli_%d.conf", (int)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    (void)fputs("seed = 40\nname = fromfile\n", f);
    (void)fclose(f);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    (void)unlink(path);
    return 0;
}

static void reset(void)
{
    memset(&ctx, 0, sizeof ctx);
    memset(url_buf, 0, sizeof url_buf);
}

/* argv from a space-separated line (mutable, as main's is). */
static int parse_line(int use_table_url, const char *line)
{
    static char buf[512];
    static char *argv[32];
    (void)snprintf(buf, sizeof buf, "t %s", line);
    int argc = 0;
    for (char *tok = strtok(buf, " "); tok && argc < 31; tok = strtok(NULL, " "))
        argv[argc++] = tok;
    argv[argc] = NULL;
    return parse(use_table_url, argc, argv);
}

static void test_order(void **state)
{
    (void)state;
    char line[256];
    reset();
    /* --set before --config still wins; named options and --set in order */
    (void)snprintf(line, sizeof line,
                   "--set name=cli --seed 5 --config %s --set seed=6 --id 3 --loud --perfect", path);
    assert_int_equal(parse_line(1, line), CP_CLI_RUN);
    assert_string_equal(cfg.name, "cli");
    assert_int_equal(cfg.seed, 6);
    assert_int_equal(cfg.perfect, 1);
    assert_string_equal(ctx.seen, "--id=3;--loud=-;");
    assert_int_equal(ctx.check_calls, 1);
    reset();
    assert_int_equal(parse_line(1, "--seed 7 --set seed=8 --seed 9"), CP_CLI_RUN);
    assert_int_equal(cfg.seed, 9);
    reset();
    (void)snprintf(line, sizeof line, "--config %s", path);    /* the file alone */
    assert_int_equal(parse_line(1, line), CP_CLI_RUN);
    assert_int_equal(cfg.seed, 40);
    assert_string_equal(cfg.name, "fromfile");
}

static void test_lcm_url(void **state)
{
    (void)state;
    reset();
    assert_int_equal(parse_line(1, "--lcm-url memq://"), CP_CLI_RUN);   /* the table's key */
    assert_string_equal(cfg.lcm_url, "memq://");
    assert_string_equal(url_buf, "");
    reset();
    assert_int_equal(parse_line(0, "--lcm-url memq://"), CP_CLI_RUN);   /* the caller's buffer */
    assert_string_equal(url_buf, "memq://");
}

static void test_misuse(void **state)
{
    (void)state;
    reset();
    assert_int_equal(parse_line(1, "--bogus"), 2);
    assert_int_equal(parse_line(1, "--seed"), 2);                /* no value */
    assert_int_equal(parse_line(1, "--seed 5000"), 2);           /* out of range */
    assert_int_equal(parse_line(1, "--set nokey=1"), 2);
    assert_int_equal(parse_line(1, "--config /nonexistent/x.conf"), 2);
    assert_int_equal(parse_line(1, "--id bad --seed 3"), 2);
    assert_int_equal(cfg.seed, 1);                               /* stopped at the error */
    reset();
    ctx.refuse = 1;
    assert_int_equal(parse_line(1, ""), 2);
    assert_int_equal(ctx.check_calls, 1);
}

static void test_help_and_print(void **state)
{
    (void)state;
    reset();
    assert_int_equal(parse_line(1, "--bogus --help"), 0);       /* --help wins */
    assert_int_equal(ctx.check_calls, 0);
    assert_int_equal(parse_line(1, "--print-config --seed 12"), 0);
    assert_int_equal(cfg.seed, 12);
    assert_int_equal(ctx.check_calls, 1);
    assert_int_equal(ctx.printed_more, 1);     /* the daemon's own lines after the settings */
    reset();
    ctx.refuse = 1;                                              /* checked before printing */
    assert_int_equal(parse_line(1, "--print-config --seed 12"), 2);
    assert_int_equal(ctx.printed_more, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order),
        cmocka_unit_test(test_lcm_url),
        cmocka_unit_test(test_misuse),
        cmocka_unit_test(test_help_and_print),
    };
    return cmocka_run_group_tests_name("common_cli", tests, setup, teardown);
}
