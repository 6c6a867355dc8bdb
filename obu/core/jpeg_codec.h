/* JPEG encode/decode for the OBU on TurboJPEG, into caller-owned buffers:
 * the handles are created once at init, and no call allocates afterwards
 * (TJFLAG_NOREALLOC with a scratch buffer sized for the largest stripe). */
#ifndef OBU_JPEG_CODEC_H
#define OBU_JPEG_CODEC_H

#include <stdint.h>

#include "obu_limits.h"

/* Largest image one encode call takes: a full frame (reassembled frames are
 * re-encoded whole for cp-detect). */
#define JPEG_MAX_PIXELS (OBU_MAX_FRAME_W * OBU_MAX_FRAME_H)

typedef struct {
    void *enc;          /* tjhandle */
    void *dec;          /* tjhandle */
    uint8_t *scratch;   /* tjBufSize of a full frame, allocated once at init */
    unsigned long scratch_cap;
} jpeg_codec_t;

int jpeg_codec_init(jpeg_codec_t *c);
void jpeg_codec_fini(jpeg_codec_t *c);

/* Decodes jpeg (len bytes) scaled by 1/scale (1, 2, 4 or 8) into rgb, a
 * buffer of at least max_w * max_h * 3 bytes, packed RGB. Returns 0 and the
 * decoded size, or CP_ERR_DECODE (corrupt), CP_ERR_RANGE (too large). */
int jpeg_decode(jpeg_codec_t *c, const uint8_t *jpeg, int len, int scale, uint8_t *rgb, int max_w,
                int max_h, int *w, int *h);

/* Encodes an RGB image (rows pitch bytes apart). The JPEG goes to out when
 * it fits in cap bytes. Returns its length, CP_ERR_FULL if it does not fit,
 * or CP_ERR_DECODE on an encoder failure. */
int jpeg_encode(jpeg_codec_t *c, const uint8_t *rgb, int w, int pitch, int h, int quality,
                uint8_t *out, int cap);

/* Last TurboJPEG error text (for logs). */
const char *jpeg_last_error(jpeg_codec_t *c);

#endif
