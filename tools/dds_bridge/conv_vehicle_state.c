/* cp_vehicle_state_t <-> cpobu_msgs::msg::dds_::VehicleState_. */
#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__VehicleState_ dds_state_t;

#define VEHICLE_STATE()                                                       \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(vehicle_id); CPB_COPY(role); \
        CPB_COPY(sim_time_s); CPB_COPY(x); CPB_COPY(y);                       \
        CPB_COPY(heading_rad); CPB_COPY(speed_mps); CPB_COPY(lane);           \
        CPB_COPY(length_m); CPB_COPY(width_m);                                \
    } while (0)

int cpb_vehicle_state_to_dds(const cp_vehicle_state_t *in, dds_state_t *out)
{
    VEHICLE_STATE();
    return CP_OK;
}

int cpb_vehicle_state_to_lcm(const dds_state_t *in, cp_vehicle_state_t *out)
{
    VEHICLE_STATE();
    return CP_OK;
}
