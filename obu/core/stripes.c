#include "stripes.h"

#include "cp_err.h"
#include "jpeg_abbrev.h"

#define MIN_STRIPE_ROWS 8
#define MIN_QUALITY 10

/* Encodes rows [y, y+rows) as one or more stripes (halving when too big). */
static int encode_rows(stripe_set_t *s, jpeg_codec_t *c, const uint8_t *rgb, int w, int y,
                       int rows, int quality)
{
    if (s->n >= CP_MAX_FRAGMENTS)
        return CP_ERR_FULL;
    const uint8_t *src = rgb + (long)y * w * 3;
    for (int q = quality;; q -= 15) {
        if (q < MIN_QUALITY)
            q = MIN_QUALITY;
        int len = jpeg_encode(c, src, w, w * 3, rows, q, s->scratch, (int)sizeof s->scratch);
        if (len >= 0)
            len = jpeg_abbreviate(s->scratch, len, s->data[s->n], OBU_MAX_STRIPE_BYTES);
        if (len >= 0) {
            s->quality[s->n] = (int8_t)q;
            s->y[s->n] = (int16_t)y;
            s->h[s->n] = (int16_t)rows;
            s->len[s->n] = (int16_t)len;
            s->total_bytes += len;
            s->n++;
            return CP_OK;
        }
        if (len != CP_ERR_FULL)
            return len;
        if (rows > MIN_STRIPE_ROWS) {          /* too big: split, keep the quality */
            int top = (rows / 2 + 7) / 8 * 8;
            int rc = encode_rows(s, c, rgb, w, y, top, quality);
            return rc != CP_OK ? rc : encode_rows(s, c, rgb, w, y + top, rows - top, quality);
        }
        if (q == MIN_QUALITY)
            return CP_ERR_FULL;
    }
}

int stripes_build(stripe_set_t *s, jpeg_codec_t *c, const uint8_t *rgb, int w, int h, int stripe_h,
                  int quality)
{
    s->n = 0;
    s->width = w;
    s->height = h;
    s->total_bytes = 0;
    if (stripe_h < MIN_STRIPE_ROWS)
        stripe_h = MIN_STRIPE_ROWS;
    for (int y = 0; y < h; y += stripe_h) {
        int rows = y + stripe_h <= h ? stripe_h : h - y;
        int rc = encode_rows(s, c, rgb, w, y, rows, quality);
        if (rc != CP_OK)
            return rc;
    }
    return CP_OK;
}
