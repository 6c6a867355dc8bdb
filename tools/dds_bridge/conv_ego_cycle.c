/* cp_ego_cycle_t <-> cpobu_msgs::msg::dds_::EgoCycle_. */
#include <string.h>

#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__EgoCycle_ dds_cycle_t;

_Static_assert(CP_EGO_CYCLE_T_MAX_CANDIDATES == cpobu_msgs_msg_MAX_CANDIDATES, "MAX_CANDIDATES");
_Static_assert(CP_EGO_CYCLE_T_MAX_HELPERS == cpobu_msgs_msg_MAX_HELPERS, "MAX_HELPERS");
_Static_assert(CP_EGO_CYCLE_T_SEC_CAUSES == cpobu_msgs_msg_SEC_CAUSES, "SEC_CAUSES");

#define EGO_CYCLE()                                                           \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(ego_id);                     \
        CPB_COPY(request_id); CPB_COPY(deadline_us); CPB_COPY(collect_us);    \
        CPB_COPY(estimate_us); CPB_COPY(solve_us); CPB_COPY(grant_us);        \
        CPB_COPY(total_us); CPB_COPY(misses); CPB_COPY(slips);                \
        CPB_COPY(max_total_us); CPB_COPY(evaluations); CPB_COPY(F1);          \
        CPB_COPY(F2); CPB_COPY(n_candidates); CPB_COPY_ARRAY(candidate_ids);  \
        CPB_COPY_ARRAY(per_est); CPB_COPY(n_selected);                        \
        CPB_COPY_ARRAY(selected_ids); CPB_COPY_ARRAY(slots);                  \
        CPB_COPY(sec_accepted); CPB_COPY_ARRAY(sec_rejected);                 \
    } while (0)

static int check(long n_candidates, long n_selected)
{
    if (cpb_check_count(n_candidates, cpobu_msgs_msg_MAX_CANDIDATES) ||
        cpb_check_count(n_selected, cpobu_msgs_msg_MAX_HELPERS))
        return CP_ERR_RANGE;
    return CP_OK;
}

int cpb_ego_cycle_to_dds(const cp_ego_cycle_t *in, dds_cycle_t *out)
{
    if (check(in->n_candidates, in->n_selected))
        return CP_ERR_RANGE;
    EGO_CYCLE();
    out->deadline_hit = in->deadline_hit != 0;
    out->needed_help = in->needed_help != 0;
    out->missed = in->missed != 0;
    out->sec_on = in->sec_on != 0;
    return CP_OK;
}

int cpb_ego_cycle_to_lcm(const dds_cycle_t *in, cp_ego_cycle_t *out)
{
    if (check(in->n_candidates, in->n_selected))
        return CP_ERR_RANGE;
    EGO_CYCLE();
    out->deadline_hit = in->deadline_hit ? 1 : 0;
    out->needed_help = in->needed_help ? 1 : 0;
    out->missed = in->missed ? 1 : 0;
    out->sec_on = in->sec_on ? 1 : 0;
    return CP_OK;
}
