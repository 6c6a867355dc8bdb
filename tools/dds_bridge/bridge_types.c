/* The type table: binds each LCM type's generated codec to its converter
 * pair and idlc descriptor (bridge_types.h). Fixed-size types decode into
 * the caller's scratch with the generated _decode, which allocates nothing
 * for them and checks the fingerprint and the length. */
#include <string.h>

#include "bridge_types.h"
#include "convert.h"
#include "cp_decode_safe.h"
#include "cp_err.h"

/* One pair of wrappers per fixed-size type: LCM bytes -> struct -> sample,
 * and sample -> struct -> LCM bytes. */
#define CPB_FIXED_TYPE(NAME, DDS_T)                                                      \
    static int NAME##_l2d(const void *buf, int len, void *sample, cpb_scratch_t *s)       \
    {                                                                                     \
        cp_##NAME##_t *m = &s->lcm.NAME;                                                  \
        if (cp_##NAME##_t_decode(buf, 0, len, m) != len)                                  \
            return CP_ERR_DECODE;                                                         \
        return cpb_##NAME##_to_dds(m, (DDS_T *)sample);                                   \
    }                                                                                     \
    static int NAME##_d2l(const void *sample, void *out, int cap, cpb_scratch_t *s)       \
    {                                                                                     \
        cp_##NAME##_t *m = &s->lcm.NAME;                                                  \
        int rc = cpb_##NAME##_to_lcm((const DDS_T *)sample, m);                           \
        if (rc != CP_OK)                                                                  \
            return rc;                                                                    \
        int n = cp_##NAME##_t_encode(out, 0, cap, m);                                     \
        return n < 0 ? CP_ERR_FULL : n;                                                   \
    }

CPB_FIXED_TYPE(fused_objects, cpobu_msgs_msg_dds__FusedObjects_)
CPB_FIXED_TYPE(detections, cpobu_msgs_msg_dds__Detections_)
CPB_FIXED_TYPE(ego_cycle, cpobu_msgs_msg_dds__EgoCycle_)
CPB_FIXED_TYPE(link_stats, cpobu_msgs_msg_dds__LinkStats_)
CPB_FIXED_TYPE(grant, cpobu_msgs_msg_dds__Grant_)
CPB_FIXED_TYPE(vehicle_state, cpobu_msgs_msg_dds__VehicleState_)
CPB_FIXED_TYPE(bridge_status, cpobu_msgs_msg_dds__BridgeStatus_)

/* The camera frame: the safe decoder (lcmtypes/cp_decode_safe.h) checks the
 * JPEG length against the buffer and CP_MAX_JPEG_BYTES before allocating. */
static int camera_frame_l2d(const void *buf, int len, void *sample, cpb_scratch_t *s)
{
    cp_camera_frame_t *m = &s->frame_in;
    if (cp_camera_frame_t_decode_safe(buf, len, m) != len) {
        memset(m, 0, sizeof *m);
        return CP_ERR_DECODE;
    }
    int rc = cpb_camera_frame_to_dds(m, sample);
    if (rc != CP_OK) {
        (void)cp_camera_frame_t_decode_cleanup(m);
        memset(m, 0, sizeof *m);
    }
    return rc;
}

static void camera_frame_release(void *sample, cpb_scratch_t *s)
{
    cpobu_msgs_msg_dds__CameraFrame_ *d = sample;
    d->jpeg._buffer = NULL;
    d->jpeg._length = d->jpeg._maximum = 0;
    (void)cp_camera_frame_t_decode_cleanup(&s->frame_in);
    memset(&s->frame_in, 0, sizeof s->frame_in);
}

static int camera_frame_d2l(const void *sample, void *out, int cap, cpb_scratch_t *s)
{
    cp_camera_frame_t *m = &s->lcm.camera_frame;
    int rc = cpb_camera_frame_to_lcm(sample, m);
    if (rc != CP_OK)
        return rc;
    int n = cp_camera_frame_t_encode(out, 0, cap, m);
    m->jpeg = NULL; /* borrowed from the DDS sample */
    return n < 0 ? CP_ERR_FULL : n;
}

#define ENTRY(NAME, DESC, REL) \
    { #NAME, "cp_" #NAME "_t", &DESC, NAME##_l2d, REL, NAME##_d2l }

const cpb_type_t cpb_types[] = {
    ENTRY(fused_objects, cpobu_msgs_msg_dds__FusedObjects__desc, NULL),
    ENTRY(detections, cpobu_msgs_msg_dds__Detections__desc, NULL),
    ENTRY(ego_cycle, cpobu_msgs_msg_dds__EgoCycle__desc, NULL),
    ENTRY(link_stats, cpobu_msgs_msg_dds__LinkStats__desc, NULL),
    ENTRY(grant, cpobu_msgs_msg_dds__Grant__desc, NULL),
    ENTRY(vehicle_state, cpobu_msgs_msg_dds__VehicleState__desc, NULL),
    ENTRY(camera_frame, cpobu_msgs_msg_dds__CameraFrame__desc, camera_frame_release),
    ENTRY(bridge_status, cpobu_msgs_msg_dds__BridgeStatus__desc, NULL),
};
const size_t cpb_n_types = sizeof cpb_types / sizeof cpb_types[0];

const cpb_type_t *cpb_type_find(const char *name)
{
    for (size_t i = 0; i < cpb_n_types; i++)
        if (strcmp(cpb_types[i].name, name) == 0)
            return &cpb_types[i];
    return NULL;
}
