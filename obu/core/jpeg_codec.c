#include "jpeg_codec.h"

#include <string.h>
#include <turbojpeg.h>

#include "cp_err.h"

int jpeg_codec_init(jpeg_codec_t *c)
{
    memset(c, 0, sizeof *c);
    c->enc = tjInitCompress();
    c->dec = tjInitDecompress();
    c->scratch_cap = tjBufSize(OBU_MAX_FRAME_W, OBU_MAX_FRAME_H, TJSAMP_444);
    c->scratch = tjAlloc((int)c->scratch_cap);
    if (!c->enc || !c->dec || !c->scratch) {
        jpeg_codec_fini(c);
        return CP_ERR_FULL;
    }
    return CP_OK;
}

void jpeg_codec_fini(jpeg_codec_t *c)
{
    if (c->enc)
        (void)tjDestroy(c->enc);
    if (c->dec)
        (void)tjDestroy(c->dec);
    if (c->scratch)
        tjFree(c->scratch);
    memset(c, 0, sizeof *c);
}

int jpeg_decode(jpeg_codec_t *c, const uint8_t *jpeg, int len, int scale, uint8_t *rgb, int max_w,
                int max_h, int *w, int *h)
{
    int jw = 0, jh = 0, sub = 0, cs = 0;
    if (!jpeg || len <= 0 || (scale != 1 && scale != 2 && scale != 4 && scale != 8))
        return CP_ERR_ARG;
    if (tjDecompressHeader3(c->dec, jpeg, (unsigned long)len, &jw, &jh, &sub, &cs) != 0)
        return CP_ERR_DECODE;
    int ow = (jw + scale - 1) / scale, oh = (jh + scale - 1) / scale;
    if (ow > max_w || oh > max_h || ow <= 0 || oh <= 0)
        return CP_ERR_RANGE;
    if (tjDecompress2(c->dec, jpeg, (unsigned long)len, rgb, ow, ow * 3, oh, TJPF_RGB,
                      TJFLAG_FASTDCT) != 0) {
        /* A warning (e.g. a truncated but decodable image) still fills rgb. */
        if (tjGetErrorCode(c->dec) != TJERR_WARNING)
            return CP_ERR_DECODE;
    }
    *w = ow;
    *h = oh;
    return CP_OK;
}

int jpeg_encode(jpeg_codec_t *c, const uint8_t *rgb, int w, int pitch, int h, int quality,
                uint8_t *out, int cap)
{
    if (w <= 0 || h <= 0 || (long)w * h > JPEG_MAX_PIXELS)
        return CP_ERR_RANGE;
    unsigned char *buf = c->scratch;
    unsigned long size = c->scratch_cap;
    if (tjCompress2(c->enc, rgb, w, pitch, h, TJPF_RGB, &buf, &size, TJSAMP_420, quality,
                    TJFLAG_NOREALLOC | TJFLAG_FASTDCT) != 0)
        return CP_ERR_DECODE;
    if (size > (unsigned long)cap)
        return CP_ERR_FULL;
    memcpy(out, buf, size);
    return (int)size;
}

const char *jpeg_last_error(jpeg_codec_t *c)
{
    return tjGetErrorStr2(c->enc);
}
