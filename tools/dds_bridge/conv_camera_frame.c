/* cp_camera_frame_t <-> cpobu_msgs::msg::dds_::CameraFrame_, the one
 * variable-size type. The JPEG is never copied: towards DDS the sample's
 * sequence borrows the decoded LCM buffer (_release = false, so Cyclone does
 * not free it); towards LCM the struct borrows the DDS sample's buffer for
 * the encode. */
#include "convert.h"
#include "cp_err.h"

typedef cpobu_msgs_msg_dds__CameraFrame_ dds_frame_t;

_Static_assert(CP_MAX_JPEG_BYTES == cpobu_msgs_msg_MAX_JPEG_BYTES, "MAX_JPEG_BYTES");

#define CAMERA_MODEL()                                                        \
    do {                                                                      \
        CPB_COPY(camera.width); CPB_COPY(camera.height); CPB_COPY(camera.fx); \
        CPB_COPY(camera.fy); CPB_COPY(camera.cx); CPB_COPY(camera.cy);        \
        CPB_COPY_ARRAY(camera.position); CPB_COPY_ARRAY(camera.rotation);     \
        CPB_COPY(camera.exposure_s); CPB_COPY(camera.pixel_m);                \
    } while (0)
#define CAMERA_FRAME()                                                        \
    do {                                                                      \
        CPB_COPY(utime); CPB_COPY(seq); CPB_COPY(vehicle_id);                 \
        CPB_COPY(frame_id); CPB_COPY(capture_utime); CPB_COPY(sim_time_s);    \
        CPB_COPY(speed_mps); CAMERA_MODEL(); CPB_COPY(jpeg_size);             \
    } while (0)

int cpb_camera_frame_to_dds(const cp_camera_frame_t *in, dds_frame_t *out)
{
    if (cpb_check_count(in->jpeg_size, CP_MAX_JPEG_BYTES) || (in->jpeg_size > 0 && !in->jpeg))
        return CP_ERR_RANGE;
    CAMERA_FRAME();
    out->jpeg._length = (uint32_t)in->jpeg_size;
    out->jpeg._maximum = (uint32_t)in->jpeg_size;
    out->jpeg._buffer = in->jpeg;
    out->jpeg._release = false;
    return CP_OK;
}

int cpb_camera_frame_to_lcm(const dds_frame_t *in, cp_camera_frame_t *out)
{
    if (cpb_check_count(in->jpeg_size, CP_MAX_JPEG_BYTES) ||
        in->jpeg._length != (uint32_t)in->jpeg_size || (in->jpeg_size > 0 && !in->jpeg._buffer))
        return CP_ERR_RANGE;
    static uint8_t empty[1]; /* lcm-gen's encoder memcpy()s even 0 bytes */
    CAMERA_FRAME();
    out->jpeg = in->jpeg_size > 0 ? in->jpeg._buffer : empty;
    return CP_OK;
}
