/* Writes the instance an ego cycle solved in cp-select's JSON format
 * (docs/selection.md), plus the decision taken, so any cycle can
 * be re-solved offline and compared: <dir>/cycle_<n>.json and
 * <dir>/cycle_<n>.decision.json. Called after the deadline-bound work. */
#ifndef OBU_INSTANCE_DUMP_H
#define OBU_INSTANCE_DUMP_H

#include <stdint.h>

#include "select.h"

/* solver: what sel_solve chose; taken: the decision (differs when the ego
 * kept last cycle's helpers, kept != 0). */
int instance_dump(const char *dir, int64_t cycle, const sel_instance_t *in, const sel_params_t *p,
                  const sel_result_t *solver, const sel_result_t *taken, int kept);

#endif
