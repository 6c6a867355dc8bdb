#include "jpeg_abbrev.h"

#include <string.h>

#include "cp_err.h"

/* Marker codes (ITU T.81 table B.1). */
#define M_SOI 0xD8
#define M_SOS 0xDA
#define M_DQT 0xDB
#define M_DHT 0xC4
#define M_APP0 0xE0

/* Walks the segments before SOS. keep(marker) decides which are copied to
 * out (if out); the SOS segment and everything after it is always copied.
 * tables_only: copy only the dropped segments instead. */
static int walk(const uint8_t *j, int len, uint8_t *out, int cap, int tables_only)
{
    if (len < 4 || j[0] != 0xFF || j[1] != M_SOI)
        return CP_ERR_DECODE;
    int o = 0, i = 2;
    if (!tables_only) {
        if (cap < 2)
            return CP_ERR_FULL;
        out[o++] = 0xFF;
        out[o++] = M_SOI;
    }
    while (i + 4 <= len) {
        if (j[i] != 0xFF)
            return CP_ERR_DECODE;
        int m = j[i + 1];
        if (m == M_SOS) {
            if (tables_only)
                return o;
            int rest = len - i;
            if (o + rest > cap)
                return CP_ERR_FULL;
            memcpy(out + o, j + i, (size_t)rest);
            return o + rest;
        }
        int seg = (j[i + 2] << 8 | j[i + 3]) + 2;
        if (seg < 4 || i + seg > len)
            return CP_ERR_DECODE;
        int table = m == M_DQT || m == M_DHT || m == M_APP0;
        if (table == tables_only) {
            if (o + seg > cap)
                return CP_ERR_FULL;
            memcpy(out + o, j + i, (size_t)seg);
            o += seg;
        }
        i += seg;
    }
    return CP_ERR_DECODE;
}

int jpeg_abbreviate(const uint8_t *jpeg, int len, uint8_t *out, int cap)
{
    return walk(jpeg, len, out, cap, 0);
}

int jpeg_restore(jpeg_tables_t *t, jpeg_codec_t *c, int quality, const uint8_t *abbrev, int len,
                 uint8_t *out, int cap)
{
    if (quality < 1 || quality > 100 || len < 4 || abbrev[0] != 0xFF || abbrev[1] != M_SOI)
        return CP_ERR_DECODE;
    if (t->len[quality] == 0) {
        static const uint8_t grey[16 * 16 * 3] = {0};
        uint8_t tiny[2048];
        int n = jpeg_encode(c, grey, 16, 16 * 3, 16, quality, tiny, (int)sizeof tiny);
        if (n < 0)
            return n;
        int k = walk(tiny, n, t->bytes[quality], JPEG_TABLES_MAX, 1);
        if (k <= 0)
            return CP_ERR_DECODE;
        t->len[quality] = k;
    }
    int tl = t->len[quality];
    if (2 + tl + len - 2 > cap)
        return CP_ERR_FULL;
    out[0] = 0xFF;
    out[1] = M_SOI;
    memcpy(out + 2, t->bytes[quality], (size_t)tl);
    memcpy(out + 2 + tl, abbrev + 2, (size_t)(len - 2));
    return tl + len;
}
