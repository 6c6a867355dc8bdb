/* The need-aware selector's slot in the experiment: fills the grid
 * objective's inputs (obu/select) from what the ego knows at a decision
 * and returns its choice. Until the grid mode is in this build it reports
 * CP_ERR_STATE, and the experiment writes `need` as not available. */
#ifndef T2_NEED_SELECT_H
#define T2_NEED_SELECT_H

#include <cstdint>
#include <string>

#include "c_deps.h"

namespace t2 {

struct Decision;

/* True when this build has the need objective. */
bool need_available();

/* Chooses at most M helper ids for the decision; paper is the paper's
 * instance of the same decision (positions, links, demands). flat_urgency:
 * every cell's urgency 1 (distance urgency with no decay) instead of the
 * selector's default (time to reach). */
int need_choose(const Decision &d, const sel_instance_t &paper, uint64_t seed, bool flat_urgency, sel_workspace_t *ws,
                int32_t *ids, int *n, std::string &err);

} // namespace t2

#endif
