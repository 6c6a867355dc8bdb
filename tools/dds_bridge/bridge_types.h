/* The message types cp-dds-bridge carries: one table entry per type, naming
 * the LCM type, the DDS topic descriptor (idlc output of
 * idl/cpobu_msgs.idl) and the two converters over encoded LCM bytes.
 *
 * The converters work in caller-owned scratch storage (cpb_scratch_t, one
 * per bridge), so a fixed-size type is converted with no heap allocation.
 * The camera frame is the one variable-size type: its JPEG is decoded by
 * cp_camera_frame_t_decode_safe (one malloc, released by ->release) and
 * shared with the DDS sample without a copy. */
#ifndef CPB_BRIDGE_TYPES_H
#define CPB_BRIDGE_TYPES_H

#include <stddef.h>

#include "dds/dds.h"

#include "cp_camera_frame_t.h"
#include "cp_detections_t.h"
#include "cp_ego_cycle_t.h"
#include "cp_fused_objects_t.h"
#include "cp_grant_t.h"
#include "cp_limits.h"
#include "cp_link_stats_t.h"
#include "cp_vehicle_state_t.h"
#include "cp_bridge_status_t.h"
#include "cpobu_msgs.h"

/* Largest LCM encoding the bridge publishes: a camera frame with a full
 * JPEG plus its fixed header (well under 1 kB). */
#define CPB_LCM_BUF_MAX (CP_MAX_JPEG_BYTES + 1024)

/* Decoded LCM message of any bridged type. */
typedef union {
    cp_fused_objects_t fused_objects;
    cp_detections_t detections;
    cp_ego_cycle_t ego_cycle;
    cp_link_stats_t link_stats;
    cp_grant_t grant;
    cp_vehicle_state_t vehicle_state;
    cp_camera_frame_t camera_frame;
    cp_bridge_status_t bridge_status;
} cpb_lcm_any_t;

/* DDS sample of any bridged type. */
typedef union {
    cpobu_msgs_msg_dds__FusedObjects_ fused_objects;
    cpobu_msgs_msg_dds__Detections_ detections;
    cpobu_msgs_msg_dds__EgoCycle_ ego_cycle;
    cpobu_msgs_msg_dds__LinkStats_ link_stats;
    cpobu_msgs_msg_dds__Grant_ grant;
    cpobu_msgs_msg_dds__VehicleState_ vehicle_state;
    cpobu_msgs_msg_dds__CameraFrame_ camera_frame;
    cpobu_msgs_msg_dds__BridgeStatus_ bridge_status;
} cpb_dds_any_t;

typedef struct {
    cpb_lcm_any_t lcm;            /* decode / encode of one message */
    cp_camera_frame_t frame_in;   /* a decoded frame whose JPEG a DDS sample
                                     borrows until ->release */
} cpb_scratch_t;

typedef struct cpb_type {
    const char *name;                    /* routes file name: "fused_objects" */
    const char *lcm_type;                /* "cp_fused_objects_t" (docs, logs) */
    const dds_topic_descriptor_t *desc;  /* idlc descriptor */
    /* Decodes len LCM bytes into the DDS sample. 0, CP_ERR_DECODE for bytes
     * that are not this type, CP_ERR_RANGE for a count beyond capacity. */
    int (*lcm_to_dds)(const void *buf, int len, void *sample, cpb_scratch_t *s);
    /* Frees what lcm_to_dds attached to the sample (NULL: nothing). */
    void (*release)(void *sample, cpb_scratch_t *s);
    /* Encodes the DDS sample as LCM into out (cap bytes). Returns the length,
     * CP_ERR_RANGE for a bad count, CP_ERR_FULL if cap is too small. */
    int (*dds_to_lcm)(const void *sample, void *out, int cap, cpb_scratch_t *s);
} cpb_type_t;

/* The table: cpb_types[0 .. cpb_n_types-1]. */
extern const cpb_type_t cpb_types[];
extern const size_t cpb_n_types;

/* Looks a type up by its routes-file name; NULL if unknown. */
const cpb_type_t *cpb_type_find(const char *name);

#endif /* CPB_BRIDGE_TYPES_H */
