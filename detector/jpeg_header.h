/* Image size from a JPEG's frame header, read without decoding, so a frame
 * that claims more pixels than cp-detect will ever decode is refused before
 * the decoder allocates for it (a few hundred bytes can claim 12000 x 12000
 * pixels: 430 MB of output and seconds of CPU). Markers follow ITU-T T.81
 * Annex B: SOI, then length-prefixed segments until a start-of-frame
 * (SOF0..SOF15 except DHT, JPG and DAC) gives height and width. */
#ifndef CP_DETECT_JPEG_HEADER_H
#define CP_DETECT_JPEG_HEADER_H

#include <cstdint>

namespace cpd {

/* Largest image cp-detect decodes: the bus carries 640x480 frames; the
 * limit leaves room for any camera of the scenario files (4K). */
constexpr int kMaxImageSide = 4096;
constexpr long long kMaxImagePixels = 4096LL * 2304LL;

/* Width and height of the first frame header; 0, or a negative cp_err_t
 * (CP_ERR_DECODE: not a JPEG or no frame header within len bytes). */
int jpeg_header_size(const std::uint8_t *jpeg, int len, int &width, int &height);

/* True when the JPEG's header is readable and within the limits above. */
bool jpeg_size_acceptable(const std::uint8_t *jpeg, int len, int &width, int &height);

} // namespace cpd

#endif
