/* Levelled logging that costs one compare when a level is off (chrony's
 * DEBUG_LOG habit), printf-format checked, with a stable event id per message
 * so tests and log readers can match events without parsing prose (cFE event
 * ids). Lines go to stderr as:
 *   <mono s> <LEVEL> <component>[<event id>] message
 */
#ifndef CP_LOG_H
#define CP_LOG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { CP_LOG_ERROR = 0, CP_LOG_WARN = 1, CP_LOG_INFO = 2, CP_LOG_DEBUG = 3 } cp_log_level_t;

extern int cp_log_level;             /* messages above it are skipped */
extern const char *cp_log_component; /* name printed on every line */

/* Counts of emitted messages per level (telemetry, tests). */
extern uint64_t cp_log_count[4];

/* Last event id emitted (tests). */
extern int cp_log_last_event;

/* A message longer than one line holds (CP_LOG_LINE_MAX - 1 characters)
 * is cut and ends in CP_LOG_TRUNCATED, so a reader never takes a cut line
 * for a whole one; counted here. */
#define CP_LOG_LINE_MAX 512
#define CP_LOG_TRUNCATED " [truncated]"
extern uint64_t cp_log_truncated;

void cp_log_init(const char *component, int level);
/* Parses "error|warn|info|debug" or a digit; returns the level or -1. */
int cp_log_parse_level(const char *s);

void cp_log_emit(int level, int event, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#define CP_LOG(level, event, ...)                                  \
    do {                                                           \
        if ((level) <= cp_log_level)                               \
            cp_log_emit((level), (event), __VA_ARGS__);            \
    } while (0)

#define CP_ERROR(ev, ...) CP_LOG(CP_LOG_ERROR, (ev), __VA_ARGS__)
#define CP_WARN(ev, ...)  CP_LOG(CP_LOG_WARN, (ev), __VA_ARGS__)
#define CP_INFO(ev, ...)  CP_LOG(CP_LOG_INFO, (ev), __VA_ARGS__)
#define CP_DEBUG(ev, ...) CP_LOG(CP_LOG_DEBUG, (ev), __VA_ARGS__)

#ifdef __cplusplus
}
#endif

#endif /* CP_LOG_H */
