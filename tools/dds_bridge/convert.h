/* Per-type converters between the decoded LCM structs (lcmtypes/cp_*.lcm)
 * and the DDS samples (idl/cpobu_msgs.idl). Field for field, same units; a
 * count beyond its fixed capacity is refused (CP_ERR_RANGE) in both
 * directions, so a malformed message never reaches the other bus. Every
 * entry of a fixed array is copied, valid or not, so a round trip gives the
 * same encoded bytes. No allocation; the camera frame shares its JPEG
 * buffer instead of copying it (see conv_camera_frame.c). */
#ifndef CPB_CONVERT_H
#define CPB_CONVERT_H

#include "bridge_types.h"

int cpb_fused_objects_to_dds(const cp_fused_objects_t *in, cpobu_msgs_msg_dds__FusedObjects_ *out);
int cpb_fused_objects_to_lcm(const cpobu_msgs_msg_dds__FusedObjects_ *in, cp_fused_objects_t *out);

int cpb_detections_to_dds(const cp_detections_t *in, cpobu_msgs_msg_dds__Detections_ *out);
int cpb_detections_to_lcm(const cpobu_msgs_msg_dds__Detections_ *in, cp_detections_t *out);

int cpb_ego_cycle_to_dds(const cp_ego_cycle_t *in, cpobu_msgs_msg_dds__EgoCycle_ *out);
int cpb_ego_cycle_to_lcm(const cpobu_msgs_msg_dds__EgoCycle_ *in, cp_ego_cycle_t *out);

int cpb_link_stats_to_dds(const cp_link_stats_t *in, cpobu_msgs_msg_dds__LinkStats_ *out);
int cpb_link_stats_to_lcm(const cpobu_msgs_msg_dds__LinkStats_ *in, cp_link_stats_t *out);

int cpb_grant_to_dds(const cp_grant_t *in, cpobu_msgs_msg_dds__Grant_ *out);
int cpb_grant_to_lcm(const cpobu_msgs_msg_dds__Grant_ *in, cp_grant_t *out);

int cpb_vehicle_state_to_dds(const cp_vehicle_state_t *in, cpobu_msgs_msg_dds__VehicleState_ *out);
int cpb_vehicle_state_to_lcm(const cpobu_msgs_msg_dds__VehicleState_ *in, cp_vehicle_state_t *out);

/* The DDS sample's jpeg points into in->jpeg (not released by DDS); in must
 * outlive the write. The LCM struct's jpeg points into the sample. */
int cpb_camera_frame_to_dds(const cp_camera_frame_t *in, cpobu_msgs_msg_dds__CameraFrame_ *out);
int cpb_camera_frame_to_lcm(const cpobu_msgs_msg_dds__CameraFrame_ *in, cp_camera_frame_t *out);

int cpb_bridge_status_to_dds(const cp_bridge_status_t *in, cpobu_msgs_msg_dds__BridgeStatus_ *out);
int cpb_bridge_status_to_lcm(const cpobu_msgs_msg_dds__BridgeStatus_ *in, cp_bridge_status_t *out);

/* Helpers the converters share (conv_common.c). */
#define CPB_COPY(f) (out->f = in->f)
/* Copies an array of identical element types; both sides must agree in size. */
#define CPB_COPY_ARRAY(f)                                                     \
    do {                                                                      \
        _Static_assert(sizeof out->f == sizeof in->f, "array size: " #f);     \
        memcpy(out->f, in->f, sizeof out->f);                                 \
    } while (0)
/* 0 if 0 <= n <= cap, else CP_ERR_RANGE. */
int cpb_check_count(long n, long cap);

#endif /* CPB_CONVERT_H */
