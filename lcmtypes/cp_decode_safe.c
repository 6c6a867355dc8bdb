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

/* Decodes the head with the length field zeroed in a copy (so the generated
 * decoder allocates nothing), then restores the real length. */
#define VIEW_IMPL(T)                                                               \
    int T##_decode_view(const void *buf, int len, T *msg, const uint8_t **jpeg)    \
    {                                                                              \
        T empty;                                                                   \
        memset(&empty, 0, sizeof empty);                                           \
        int head = T##_encoded_size(&empty);                                       \
        if (!tail_ok(buf, len, head) || head > (int)sizeof(((view_scratch_t *)0)->b)) \
            return -1;                                                             \
        view_scratch_t s;                                                          \
        memcpy(s.b, buf, (size_t)head);                                            \
        const unsigned char *n = (const unsigned char *)buf + head - 4;            \
        int32_t size = (int32_t)(((uint32_t)n[0] << 24) | ((uint32_t)n[1] << 16) | \
                                 ((uint32_t)n[2] << 8) | (uint32_t)n[3]);          \
        memset(s.b + head - 4, 0, 4);                                              \
        if (T##_decode(s.b, 0, head, msg) != head)                                 \
            return -1;                                                             \
        msg->jpeg = NULL;                                                          \
        msg->jpeg_size = size;                                                     \
        *jpeg = (const uint8_t *)buf + head;                                       \
        return head + size;                                                        \
    }

typedef struct {
    unsigned char b[4096];
} view_scratch_t;

VIEW_IMPL(cp_camera_frame_t)
VIEW_IMPL(cp_helper_frame_t)
