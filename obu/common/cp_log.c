#define _POSIX_C_SOURCE 200809L
#include "cp_log.h"
#include "cp_time.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cp_log_level = CP_LOG_INFO;
const char *cp_log_component = "cp";
uint64_t cp_log_count[4];
int cp_log_last_event;
uint64_t cp_log_truncated;

static const char *const level_names[4] = {"ERROR", "WARN", "INFO", "DEBUG"};
/* syslog priorities (err, warning, info, debug) as journald's "<N>" prefix. */
static const char *const journal_prefix[4] = {"<3>", "<4>", "<6>", "<7>"};
static int to_journal;

void cp_log_init(const char *component, int level)
{
    cp_log_component = component;
    cp_log_level = level;
    /* systemd sets JOURNAL_STREAM when stderr is the journal: prefix each line
     * with its priority so journalctl -p filters by level. */
    const char *js = getenv("JOURNAL_STREAM");
    to_journal = js && *js;
}

int cp_log_parse_level(const char *s)
{
    static const char *const names[4] = {"error", "warn", "info", "debug"};
    for (int i = 0; i < 4; i++)
        if (strcmp(s, names[i]) == 0)
            return i;
    if (s[0] >= '0' && s[0] <= '3' && s[1] == '\0')
        return s[0] - '0';
    return -1;
}

void cp_log_emit(int level, int event, const char *fmt, ...)
{
    if (level < 0)
        level = 0;
    if (level > 3)
        level = 3;
    cp_log_count[level]++;
    cp_log_last_event = event;
    char line[CP_LOG_LINE_MAX];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n >= (int)sizeof line) {
        cp_log_truncated++;
        memcpy(line + sizeof line - sizeof CP_LOG_TRUNCATED, CP_LOG_TRUNCATED, sizeof CP_LOG_TRUNCATED);
    }
    double t = (double)cp_mono_now() / 1e9;
    (void)fprintf(stderr, "%s%.6f %s %s[%d] %s\n", to_journal ? journal_prefix[level] : "", t,
                  level_names[level], cp_log_component, event, line);
}
