/* cp_bridge_status_t <-> cpobu_msgs::msg::dds_::BridgeStatus_, so a ROS 2
 * monitor can watch the bridges too. */
#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__BridgeStatus_ dds_status_t;

#define BRIDGE_STATUS()                                                       \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(n_routes);                   \
        CPB_COPY(lcm_to_dds); CPB_COPY(dds_to_lcm); CPB_COPY(dropped);        \
        CPB_COPY(conversion_errors); CPB_COPY(deadline_missed);               \
        CPB_COPY(loops_suppressed);                                           \
    } while (0)

int cpb_bridge_status_to_dds(const cp_bridge_status_t *in, dds_status_t *out)
{
    BRIDGE_STATUS();
    return CP_OK;
}

int cpb_bridge_status_to_lcm(const dds_status_t *in, cp_bridge_status_t *out)
{
    BRIDGE_STATUS();
    return CP_OK;
}
