/* Safe decoding of the two message types with a variable-length array.
 *
 * lcm-gen's C decoder trusts the length field: a negative or huge jpeg_size
 * in a malformed message makes it malloc garbage sizes and read out of
 * bounds (test_lcmtypes_codec shows the crash). Daemons therefore subscribe
 * with lcm_subscribe() and decode through these, which check the length
 * field against the buffer and CP_MAX_JPEG_BYTES first. The fixed-size types
 * are safe with the generated decoders. */
#ifndef CP_DECODE_SAFE_H
#define CP_DECODE_SAFE_H

#include "cp_camera_frame_t.h"
#include "cp_helper_frame_t.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Return the decoded length (> 0), or -1 for a malformed, truncated or
 * oversized buffer (msg untouched, nothing to clean up). On success the
 * caller owns msg->jpeg and calls the generated _decode_cleanup. */
int cp_camera_frame_t_decode_safe(const void *buf, int len, cp_camera_frame_t *msg);
int cp_helper_frame_t_decode_safe(const void *buf, int len, cp_helper_frame_t *msg);

/* Zero-copy, zero-heap views for steady-state loops: decode every field
 * but the JPEG into msg (msg->jpeg = NULL, msg->jpeg_size = its length) and
 * point *jpeg into buf. Same checks and return values as above; nothing to
 * clean up. buf must outlive the use of *jpeg. */
int cp_camera_frame_t_decode_view(const void *buf, int len, cp_camera_frame_t *msg,
                                  const uint8_t **jpeg);
int cp_helper_frame_t_decode_view(const void *buf, int len, cp_helper_frame_t *msg,
                                  const uint8_t **jpeg);

#ifdef __cplusplus
}
#endif

#endif
