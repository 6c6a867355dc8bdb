/* cp_grant_t <-> cpobu_msgs::msg::dds_::Grant_. */
#include <string.h>

#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__Grant_ dds_grant_t;

_Static_assert(CP_GRANT_T_MAX_HELPERS == cpobu_msgs_msg_MAX_HELPERS, "MAX_HELPERS");

#define GRANT()                                                               \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(ego_id);                     \
        CPB_COPY(request_id); CPB_COPY(n_helpers);                            \
        CPB_COPY_ARRAY(helper_ids); CPB_COPY_ARRAY(slots);                    \
        CPB_COPY(slot_bits); CPB_COPY(period_ms);                             \
        CPB_COPY(valid_from_utime); CPB_COPY(valid_until_utime);              \
    } while (0)

int cpb_grant_to_dds(const cp_grant_t *in, dds_grant_t *out)
{
    if (cpb_check_count(in->n_helpers, cpobu_msgs_msg_MAX_HELPERS))
        return CP_ERR_RANGE;
    GRANT();
    return CP_OK;
}

int cpb_grant_to_lcm(const dds_grant_t *in, cp_grant_t *out)
{
    if (cpb_check_count(in->n_helpers, cpobu_msgs_msg_MAX_HELPERS))
        return CP_ERR_RANGE;
    GRANT();
    return CP_OK;
}
