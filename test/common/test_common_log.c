/* cp_log's one-line rule at its edge: a message of CP_LOG_LINE_MAX - 1
 * characters is printed whole, one more is cut and marked, so a log reader
 * never takes a cut line (its counters at the end missing) for a whole one. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "cp_log.h"

/* Emits a message of n 'x' characters with stderr in a temporary file and
 * returns the message part of the line printed (after "] "), without its newline. */
static const char *emit(int n)
{
    static char msg[2 * CP_LOG_LINE_MAX], out[4 * CP_LOG_LINE_MAX];
    memset(msg, 'x', (size_t)n);
    msg[n] = '\0';
    FILE *f = tmpfile();
    assert_non_null(f);
    fflush(stderr);
    int saved = dup(2);
    assert_true(saved >= 0);
    assert_true(dup2(fileno(f), 2) >= 0);
    CP_INFO(7, "%s", msg);
    fflush(stderr);
    assert_true(dup2(saved, 2) >= 0);
    close(saved);
    rewind(f);
    size_t got = fread(out, 1, sizeof out - 1, f);
    fclose(f);
    out[got] = '\0';
    char *nl = strchr(out, '\n');
    assert_non_null(nl);
    assert_int_equal(nl[1], '\0');   /* one line */
    *nl = '\0';
    const char *m = strstr(out, "] ");
    assert_non_null(m);
    return m + 2;
}

static void test_long_lines_are_cut_and_marked(void **state)
{
    (void)state;
    cp_log_init("test", CP_LOG_INFO);
    const uint64_t before = cp_log_truncated;
    const char *m = emit(CP_LOG_LINE_MAX - 1);
    assert_int_equal(strlen(m), CP_LOG_LINE_MAX - 1);
    assert_null(strchr(m, '['));
    assert_int_equal(cp_log_truncated, before);

    m = emit(CP_LOG_LINE_MAX);
    assert_int_equal(strlen(m), CP_LOG_LINE_MAX - 1);
    size_t tail = strlen(CP_LOG_TRUNCATED);
    assert_string_equal(m + strlen(m) - tail, CP_LOG_TRUNCATED);
    assert_int_equal(m[strlen(m) - tail - 1], 'x');
    assert_int_equal(cp_log_truncated, before + 1);

    m = emit(3 * CP_LOG_LINE_MAX / 2);
    assert_int_equal(strlen(m), CP_LOG_LINE_MAX - 1);
    assert_int_equal(cp_log_truncated, before + 2);

    m = emit(10);
    assert_string_equal(m, "xxxxxxxxxx");
    assert_int_equal(cp_log_truncated, before + 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_long_lines_are_cut_and_marked),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
