/* The message set as one X-macro list, so tests can visit every type. */
#ifndef CP_ALL_TYPES_H
#define CP_ALL_TYPES_H

#include "cp_beacon_t.h"
#include "cp_bridge_status_t.h"
#include "cp_camera_frame_t.h"
#include "cp_camera_model_t.h"
#include "cp_detection_t.h"
#include "cp_detections_t.h"
#include "cp_ego_cycle_t.h"
#include "cp_eval_metrics_t.h"
#include "cp_frame_fragment_t.h"
#include "cp_frame_manifest_t.h"
#include "cp_fused_object_t.h"
#include "cp_fused_objects_t.h"
#include "cp_grant_t.h"
#include "cp_ground_truth_t.h"
#include "cp_gt_pedestrian_t.h"
#include "cp_help_request_t.h"
#include "cp_helper_frame_t.h"
#include "cp_link_stat_t.h"
#include "cp_link_stats_t.h"
#include "cp_list_object_t.h"
#include "cp_object_list_t.h"
#include "cp_ota_packet_t.h"
#include "cp_vehicle_state_t.h"

/* Types whose every array is fixed-size. */
#define CP_FIXED_TYPES(X)                                                                \
    X(cp_beacon_t) X(cp_bridge_status_t) X(cp_camera_model_t) X(cp_detection_t)          \
    X(cp_detections_t) X(cp_ego_cycle_t) X(cp_eval_metrics_t) X(cp_frame_fragment_t)     \
    X(cp_frame_manifest_t)                                                               \
    X(cp_fused_object_t) X(cp_fused_objects_t) X(cp_grant_t) X(cp_ground_truth_t)        \
    X(cp_gt_pedestrian_t) X(cp_help_request_t) X(cp_link_stat_t) X(cp_link_stats_t)      \
    X(cp_ota_packet_t) X(cp_vehicle_state_t) X(cp_list_object_t) X(cp_object_list_t)

/* Types with one variable-length JPEG array (field jpeg, count jpeg_size). */
#define CP_JPEG_TYPES(X) X(cp_camera_frame_t) X(cp_helper_frame_t)

#endif
