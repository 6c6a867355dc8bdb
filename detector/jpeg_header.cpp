#include "jpeg_header.h"

#include "cp_err.h"

namespace cpd {

namespace {

bool is_sof(std::uint8_t m)
{
    /* C0..CF are frame headers except C4 (DHT), C8 (JPG) and CC (DAC). */
    return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

int be16(const std::uint8_t *p) { return (p[0] << 8) | p[1]; }

} // namespace

int jpeg_header_size(const std::uint8_t *jpeg, int len, int &width, int &height)
{
    width = height = 0;
    if (!jpeg || len < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8)
        return CP_ERR_DECODE;
    int i = 2;
    while (i + 4 <= len) {
        if (jpeg[i] != 0xFF)
            return CP_ERR_DECODE;
        const std::uint8_t m = jpeg[i + 1];
        if (m == 0xFF) {            /* fill byte */
            ++i;
            continue;
        }
        if (m == 0xD8 || m == 0xD9 || m == 0xDA || (m >= 0xD0 && m <= 0xD7) || m == 0x01)
            return CP_ERR_DECODE;   /* scan data or end before any frame header */
        const int seg = be16(jpeg + i + 2);
        if (seg < 2 || i + 2 + seg > len)
            return CP_ERR_DECODE;
        if (is_sof(m)) {
            if (seg < 8)
                return CP_ERR_DECODE;
            height = be16(jpeg + i + 5);
            width = be16(jpeg + i + 7);
            return 0;
        }
        i += 2 + seg;
    }
    return CP_ERR_DECODE;
}

bool jpeg_size_acceptable(const std::uint8_t *jpeg, int len, int &width, int &height)
{
    if (jpeg_header_size(jpeg, len, width, height) < 0)
        return false;
    return width > 0 && height > 0 && width <= kMaxImageSide && height <= kMaxImageSide &&
           static_cast<long long>(width) * height <= kMaxImagePixels;
}

} // namespace cpd
