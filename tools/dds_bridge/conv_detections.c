/* cp_detections_t <-> cpobu_msgs::msg::dds_::Detections_. */
#include <string.h>

#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__Detections_ dds_dets_t;

_Static_assert(CP_DETECTIONS_T_MAX_DETECTIONS == cpobu_msgs_msg_MAX_DETECTIONS, "MAX_DETECTIONS");

#define DETECTIONS()                                                          \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(ego_id);                     \
        CPB_COPY(source_id); CPB_COPY(frame_id); CPB_COPY(capture_utime);     \
        CPB_COPY(missing_fraction); CPB_COPY(pre_ms); CPB_COPY(forward_ms);   \
        CPB_COPY(post_ms); CPB_COPY(n);                                       \
        for (int i = 0; i < cpobu_msgs_msg_MAX_DETECTIONS; i++) {             \
            out->dets[i].x = in->dets[i].x;                                   \
            out->dets[i].y = in->dets[i].y;                                   \
            out->dets[i].w = in->dets[i].w;                                   \
            out->dets[i].h = in->dets[i].h;                                   \
            out->dets[i].score = in->dets[i].score;                           \
            out->dets[i].class_id = in->dets[i].class_id;                     \
        }                                                                     \
    } while (0)

int cpb_detections_to_dds(const cp_detections_t *in, dds_dets_t *out)
{
    if (cpb_check_count(in->n, cpobu_msgs_msg_MAX_DETECTIONS))
        return CP_ERR_RANGE;
    DETECTIONS();
    return CP_OK;
}

int cpb_detections_to_lcm(const dds_dets_t *in, cp_detections_t *out)
{
    if (cpb_check_count(in->n, cpobu_msgs_msg_MAX_DETECTIONS))
        return CP_ERR_RANGE;
    DETECTIONS();
    return CP_OK;
}
