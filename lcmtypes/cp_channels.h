/* LCM channel names of cpobu, in one place. The table with publishers,
 * subscribers and rates is lcmtypes/README.md; keep the two in step.
 *
 * Per-vehicle channels are a prefix plus the decimal vehicle id
 * (VEH_STATE_3); cp_channel() builds them into a caller buffer. */
#ifndef CP_CHANNELS_H
#define CP_CHANNELS_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CP_CH_VEH_STATE     "VEH_STATE_"     /* + id: vehicle_state_t   */
#define CP_CH_CAM           "CAM_"           /* + id: camera_frame_t    */
#define CP_CH_GT            "GT_"            /* + id: ground_truth_t    */
#define CP_CH_OTA_TX        "OTA_TX"         /* ota_packet_t, all OBUs -> cp-chemu */
#define CP_CH_OTA_RX        "OTA_RX_"        /* + id: ota_packet_t, cp-chemu -> OBU */
#define CP_CH_HELPER_FRAME  "HELPER_FRAME_"  /* + ego id: helper_frame_t */
#define CP_CH_DETECTIONS    "DETECTIONS_"    /* + ego id: detections_t   */
#define CP_CH_OBJECTS       "OBJECTS_"       /* + id: object_list_t, a vehicle's own perception */
#define CP_CH_HELPER_OBJECTS "HELPER_OBJECTS_" /* + ego id: object_list_t taken from the air */
#define CP_CH_FUSED         "FUSED_"         /* + ego id: fused_objects_t */
#define CP_CH_EVAL          "EVAL_"          /* + ego id: eval_metrics_t */
#define CP_CH_EGO_CYCLE     "EGO_CYCLE_"     /* + ego id: ego_cycle_t    */
#define CP_CH_LINK_STATS    "LINK_STATS"     /* link_stats_t             */
#define CP_CH_BRIDGE_STATUS "BRIDGE_STATUS"  /* bridge_status_t          */

/* LCM allows 63 characters; every name here fits in 32 with any int id. */
#define CP_CHANNEL_MAX 32

/* Writes prefix + id into buf (CP_CHANNEL_MAX bytes); returns buf. */
static inline const char *cp_channel(char buf[CP_CHANNEL_MAX], const char *prefix, int id)
{
    (void)snprintf(buf, CP_CHANNEL_MAX, "%s%d", prefix, id);
    return buf;
}

#ifdef __cplusplus
}
#endif

#endif /* CP_CHANNELS_H */
