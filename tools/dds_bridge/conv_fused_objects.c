/* cp_fused_objects_t <-> cpobu_msgs::msg::dds_::FusedObjects_. */
#include <string.h>

#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__FusedObjects_ dds_fused_t;
typedef cpobu_msgs_msg_dds__FusedObject_ dds_object_t;

_Static_assert(CP_FUSED_OBJECTS_T_MAX_OBJECTS == cpobu_msgs_msg_MAX_OBJECTS, "MAX_OBJECTS");
_Static_assert(CP_FUSED_OBJECT_T_MAX_SOURCES == cpobu_msgs_msg_MAX_SOURCES, "MAX_SOURCES");
_Static_assert(CP_FUSED_OBJECTS_T_MAX_INPUTS == cpobu_msgs_msg_MAX_INPUTS, "MAX_INPUTS");

/* The fields both directions copy alike (every name matches). */
#define FUSED_HEADER()                                                        \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(ego_id);                     \
        CPB_COPY(ego_frame_id); CPB_COPY(oldest_capture_utime);               \
        CPB_COPY(n_frames); CPB_COPY(n); CPB_COPY(output_utime);              \
        CPB_COPY(trigger_source_id); CPB_COPY(trigger_frame_id);              \
        CPB_COPY(n_inputs); CPB_COPY_ARRAY(input_ids);                        \
        CPB_COPY_ARRAY(input_capture_utime);                                  \
    } while (0)
#define FUSED_OBJECT()                                                        \
    do {                                                                      \
        CPB_COPY(object_id); CPB_COPY(x); CPB_COPY(y);                        \
        CPB_COPY(world_x); CPB_COPY(world_y); CPB_COPY(confidence);           \
        CPB_COPY(n_sources); CPB_COPY_ARRAY(source_ids); CPB_COPY_ARRAY(box); \
        CPB_COPY(capture_utime); CPB_COPY(age_ms); CPB_COPY(vx); CPB_COPY(vy); \
    } while (0)

static void object_to_dds(const cp_fused_object_t *in, dds_object_t *out)
{
    FUSED_OBJECT();
    out->in_ego_image = in->in_ego_image != 0;
}

static void object_to_lcm(const dds_object_t *in, cp_fused_object_t *out)
{
    FUSED_OBJECT();
    out->in_ego_image = in->in_ego_image ? 1 : 0;
}

/* Both directions: the same checks and copies over different struct types. */
#define FUSED_CONVERT(NAME, IN_T, OUT_T, OBJECT_FN)                                   \
    int NAME(const IN_T *in, OUT_T *out)                                              \
    {                                                                                 \
        if (cpb_check_count(in->n, cpobu_msgs_msg_MAX_OBJECTS) ||                     \
            cpb_check_count(in->n_inputs, cpobu_msgs_msg_MAX_INPUTS))                 \
            return CP_ERR_RANGE;                                                      \
        for (int i = 0; i < in->n; i++)                                               \
            if (cpb_check_count(in->objects[i].n_sources, cpobu_msgs_msg_MAX_SOURCES)) \
                return CP_ERR_RANGE;                                                  \
        FUSED_HEADER();                                                               \
        for (int i = 0; i < cpobu_msgs_msg_MAX_INPUTS; i++)                           \
            out->input_stale[i] = in->input_stale[i] ? 1 : 0;                         \
        for (int i = 0; i < cpobu_msgs_msg_MAX_OBJECTS; i++)                          \
            OBJECT_FN(&in->objects[i], &out->objects[i]);                             \
        return CP_OK;                                                                 \
    }

FUSED_CONVERT(cpb_fused_objects_to_dds, cp_fused_objects_t, dds_fused_t, object_to_dds)
FUSED_CONVERT(cpb_fused_objects_to_lcm, dds_fused_t, cp_fused_objects_t, object_to_lcm)
