/* JSON instances and results for cp-select (docs/selection.md sections 2
 * and 10), read with libcjson. Separate from cp_select so the library the ego
 * links has no I/O. */
#ifndef SEL_INSTANCE_JSON_H
#define SEL_INSTANCE_JSON_H

#include <stddef.h>
#include <stdint.h>

#include "select.h"

#define SEL_JSON_MAX_BYTES (1024 * 1024)   /* largest instance file accepted */

/* Parses an instance. Unknown or repeated keys, wrong types, non-integral
 * integers, values out of range (sel_validate) and more vehicles than
 * SEL_MAX_VEHICLES are errors. Returns 0 or a negative cp_err_t with a
 * one-line message naming the field in err. */
int sel_instance_from_json(const char *text, sel_instance_t *inst, char *err, size_t errlen);

/* Reads and parses a file (CP_ERR_IO if unreadable, empty or too large). */
int sel_instance_load(const char *path, sel_instance_t *inst, char *err, size_t errlen);

/* Writes the result object of section 6 (one line, no newline) into buf.
 * deadline_us < 0 prints null. Returns the length, or CP_ERR_FULL if cap is
 * too small. */
int sel_result_to_json(const sel_result_t *r, const sel_params_t *p, int64_t deadline_us, char *buf, size_t cap);

#endif /* SEL_INSTANCE_JSON_H */
