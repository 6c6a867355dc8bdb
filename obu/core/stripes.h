/* The helper's frame cut into fragments: each an independently decodable
 * JPEG of a horizontal stripe, so a lost fragment leaves a hole of its rows
 * (the paper's packet-drop figure) and spoils nothing else. Stripes are kept
 * abbreviated (no tables, jpeg_abbrev.h). A stripe whose JPEG exceeds one
 * fragment's payload is halved (down to 8 rows), then re-encoded at lower
 * quality. */
#ifndef OBU_STRIPES_H
#define OBU_STRIPES_H

#include <stdint.h>

#include "jpeg_codec.h"
#include "obu_limits.h"

typedef struct {
    int n;                                       /* stripes in the set */
    int width, height;                           /* frame size (px) */
    int total_bytes;                             /* sum of len */
    int16_t y[CP_MAX_FRAGMENTS];                 /* first row */
    int16_t h[CP_MAX_FRAGMENTS];                 /* rows */
    int16_t len[CP_MAX_FRAGMENTS];               /* abbreviated JPEG bytes */
    int8_t quality[CP_MAX_FRAGMENTS];            /* quality each stripe was coded at */
    uint8_t scratch[OBU_MAX_FRAME_W * 64 * 3];   /* one stripe's full JPEG */
    uint8_t data[CP_MAX_FRAGMENTS][OBU_MAX_STRIPE_BYTES];
} stripe_set_t;

/* Cuts rgb (w x h, packed) into stripes of stripe_h rows at quality.
 * Returns 0, CP_ERR_FULL (more than CP_MAX_FRAGMENTS stripes), or the
 * encoder's error. */
int stripes_build(stripe_set_t *s, jpeg_codec_t *c, const uint8_t *rgb, int w, int h, int stripe_h,
                  int quality);

#endif
