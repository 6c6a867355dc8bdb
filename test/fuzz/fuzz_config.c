/* The configuration reader (obu/common/cp_config.h) over cp-obu's table, on
 * arbitrary files, then the enum resolution; and the same text as
 * "--set key=value" pairs, one per line. Accepted numbers must lie in their
 * table ranges. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_util.h"
#include "obu_config.h"

static obu_config_t cfg;
static char line[4096];

static void check_ranges(void)
{
    for (size_t i = 0; i < obu_config_table_len; i++) {
        const cp_cfg_entry_t *e = &obu_config_table[i];
        const char *p = (const char *)&cfg + e->offset;
        if (e->type == CP_CFG_INT) {
            long long v;
            memcpy(&v, p, sizeof v);
            FZ_CHECK((double)v >= e->min && (double)v <= e->max);
        } else if (e->type == CP_CFG_DOUBLE) {
            double v;
            memcpy(&v, p, sizeof v);
            FZ_CHECK(isfinite(v) && v >= e->min && v <= e->max);
        } else if (e->type == CP_CFG_STRING) {
            FZ_CHECK(memchr(p, '\0', CP_CFG_STRING_MAX) != NULL);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    obu_resolved_t rs;
    if (cp_config_defaults(obu_config_table, obu_config_table_len, &cfg) != 0)
        abort();
    const char *path = fz_scratch_file(data, size, ".conf");
    if (path && cp_config_load(obu_config_table, obu_config_table_len, &cfg, path, err, sizeof err) == 0) {
        check_ranges();
        (void)obu_config_resolve(&cfg, &rs, err, sizeof err);
    }
    (void)cp_config_defaults(obu_config_table, obu_config_table_len, &cfg);
    size_t start = 0;
    for (size_t i = 0; i <= size; i++) {
        if (i == size || data[i] == '\n') {
            size_t n = i - start;
            if (n >= sizeof line)
                n = sizeof line - 1;
            memcpy(line, data + start, n);
            line[n] = '\0';
            (void)cp_config_set_pair(obu_config_table, obu_config_table_len, &cfg, line, err, sizeof err);
            start = i + 1;
        }
    }
    check_ranges();
    return 0;
}
