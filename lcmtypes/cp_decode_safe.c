#include "cp_decode_safe.h"
#include "cp_limits.h"

#include <string.h>

/* In both types the JPEG is the last field and jpeg_size (int32, big-endian)
 * the one just before it, so the encoding of a message with an empty JPEG
 * ends exactly after jpeg_size. */
static int tail_ok(const void *buf, int len, int head)
{
    if (!buf || len < head || head < 4)
        return 0;
    const unsigned char *b = (const unsigned char *)buf + head - 4;
    int32_t n = (int32_t)(((uint32_t)b[0] << 24) | ((uint32_t)b[1] << 16) | ((uint32_t)b[2] << 8) |
                          (uint32_t)b[3]);
    return n >= 0 && n <= CP_MAX_JPEG_BYTES && n <= len - head;
}

int cp_camera_frame_t_decode_safe(const void *buf, int len, cp_camera_frame_t *msg)
{
    cp_camera_frame_t empty;
    memset(&empty, 0, sizeof empty);
    if (!tail_ok(buf, len, cp_camera_frame_t_encoded_size(&empty)))
        return -1;
    int rc = cp_camera_frame_t_decode(buf, 0, len, msg);
    return rc < 0 ? -1 : rc;
}

int cp_helper_frame_t_decode_safe(const void *buf, int len, cp_helper_frame_t *msg)
{
    cp_helper_frame_t empty;
    memset(&empty, 0, sizeof empty);
    if (!tail_ok(buf, len, cp_helper_frame_t_encoded_size(&empty)))
        return -1;
    int rc = cp_helper_frame_t_decode(buf, 0, len, msg);
    return rc < 0 ? -1 : rc;
}
