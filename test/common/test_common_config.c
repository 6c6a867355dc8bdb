/* The config table: defaults, files, key=value pairs, and every kind of bad
 * input rejected with the key named. */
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

#include "cp_config.h"
#include "cp_err.h"

typedef struct {
    long long period_ms;
    double power_dbm;
    int verbose;
    char name[CP_CFG_STRING_MAX];
} cfg_t;

static const cp_cfg_entry_t table[] = {
    {"period_ms", CP_CFG_INT, offsetof(cfg_t, period_ms), 1, 1000, "100", "beacon period"},
    {"power_dbm", CP_CFG_DOUBLE, offsetof(cfg_t, power_dbm), -10, 30, "20.0", "tx power"},
    {"verbose", CP_CFG_BOOL, offsetof(cfg_t, verbose), 0, 0, "false", "chatty"},
    {"name", CP_CFG_STRING, offsetof(cfg_t, name), 0, 0, "obu", "label"},
};
#define N (sizeof table / sizeof table[0])

static void test_defaults_and_pairs(void **state)
{
    (void)state;
    cfg_t c;
    memset(&c, 0, sizeof c);
    assert_int_equal(cp_config_defaults(table, N, &c), 0);
    assert_int_equal(c.period_ms, 100);
    assert_true(c.power_dbm == 20.0);
    assert_int_equal(c.verbose, 0);
    assert_string_equal(c.name, "obu");
    char err[160];
    assert_int_equal(cp_config_set_pair(table, N, &c, "period_ms=50", err, sizeof err), 0);
    assert_int_equal(c.period_ms, 50);
    assert_int_equal(cp_config_set_pair(table, N, &c, "verbose=true", err, sizeof err), 0);
    assert_int_equal(c.verbose, 1);
}

static void test_bad_values_name_the_key(void **state)
{
    (void)state;
    cfg_t c;
    char err[160];
    assert_int_equal(cp_config_defaults(table, N, &c), 0);
    assert_int_equal(cp_config_set_pair(table, N, &c, "period_ms=0", err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, "period_ms"));
    assert_int_equal(cp_config_set_pair(table, N, &c, "period_ms=12x", err, sizeof err), CP_ERR_PARSE);
    assert_int_equal(cp_config_set_pair(table, N, &c, "power_dbm=nan", err, sizeof err), CP_ERR_PARSE);
    assert_non_null(strstr(err, "power_dbm"));
    assert_int_equal(cp_config_set_pair(table, N, &c, "verbose=maybe", err, sizeof err), CP_ERR_PARSE);
    assert_int_equal(cp_config_set_pair(table, N, &c, "colour=red", err, sizeof err), CP_ERR_UNKNOWN);
    assert_non_null(strstr(err, "colour"));
    assert_int_equal(cp_config_set_pair(table, N, &c, "novalue", err, sizeof err), CP_ERR_PARSE);
    assert_int_equal(cp_config_set_pair(table, N, &c, "=3", err, sizeof err), CP_ERR_PARSE);
    assert_int_equal(c.period_ms, 100); /* nothing half-applied */
}

static void test_file(void **state)
{
    (void)state;
    char path[] = "/tmp/cp_cfg_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("# comment\n\n period_ms = 25  # trailing\nname = ego one\n", f);
    fclose(f);
    cfg_t c;
    char err[200];
    assert_int_equal(cp_config_defaults(table, N, &c), 0);
    assert_int_equal(cp_config_load(table, N, &c, path, err, sizeof err), 0);
    assert_int_equal(c.period_ms, 25);
    assert_string_equal(c.name, "ego one");
    f = fopen(path, "w");
    fputs("period_ms = 25\npower_dbm = 99\n", f);
    fclose(f);
    assert_int_equal(cp_config_load(table, N, &c, path, err, sizeof err), CP_ERR_RANGE);
    assert_non_null(strstr(err, ":2: power_dbm"));
    f = fopen(path, "w");
    fputs("just words\n", f);
    fclose(f);
    assert_int_equal(cp_config_load(table, N, &c, path, err, sizeof err), CP_ERR_PARSE);
    unlink(path);
    assert_int_equal(cp_config_load(table, N, &c, "/no/such/file", err, sizeof err), CP_ERR_IO);
    assert_non_null(strstr(err, "/no/such/file"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_pairs),
        cmocka_unit_test(test_bad_values_name_the_key),
        cmocka_unit_test(test_file),
    };
    return cmocka_run_group_tests_name("common_config", tests, NULL, NULL);
}
