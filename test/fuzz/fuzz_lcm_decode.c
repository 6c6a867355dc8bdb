/* Every LCM type's decoder on arbitrary bytes: the generated decoders of the
 * fixed-size types and the checked decoders of the two JPEG types
 * (lcmtypes/cp_decode_safe.h). The first byte picks the type. A message that
 * decodes must encode again to the same length, and decoding that encoding
 * must give the same encoding back. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "cp_all_types.h"
#include "cp_decode_safe.h"
#include "cp_limits.h"
#include "fuzz_util.h"

static uint8_t enc1[CP_MAX_JPEG_BYTES + 65536], enc2[CP_MAX_JPEG_BYTES + 65536];

#define ROUND_TRIP(T)                                                                           \
    static void round_trip_##T(const uint8_t *d, int n)                                         \
    {                                                                                           \
        static T m, m2;                                                                         \
        int r = T##_decode(d, 0, n, &m);                                                        \
        if (r < 0)                                                                              \
            return;                                                                             \
        FZ_CHECK(r <= n);                                                                       \
        int e = T##_encode(enc1, 0, (int)sizeof enc1, &m);                                      \
        FZ_CHECK(e == r && T##_encoded_size(&m) == e);                                          \
        FZ_CHECK(T##_decode(enc1, 0, e, &m2) == e);                                             \
        FZ_CHECK(T##_encode(enc2, 0, (int)sizeof enc2, &m2) == e && memcmp(enc1, enc2, (size_t)e) == 0); \
        T##_decode_cleanup(&m);                                                                 \
        T##_decode_cleanup(&m2);                                                                \
    }
CP_FIXED_TYPES(ROUND_TRIP)

#define ENTRY(T) round_trip_##T,
static void (*const fixed[])(const uint8_t *, int) = {CP_FIXED_TYPES(ENTRY)};
#define N_FIXED ((int)(sizeof fixed / sizeof fixed[0]))

static void camera_frame(const uint8_t *d, int n)
{
    static cp_camera_frame_t m, v;
    const uint8_t *jpeg = NULL;
    int r = cp_camera_frame_t_decode_safe(d, n, &m);
    int rv = cp_camera_frame_t_decode_view(d, n, &v, &jpeg);
    FZ_CHECK(r == rv);
    if (r < 0)
        return;
    FZ_CHECK(m.jpeg_size == v.jpeg_size && m.jpeg_size >= 0 && m.jpeg_size <= CP_MAX_JPEG_BYTES);
    FZ_CHECK(jpeg >= d && jpeg + v.jpeg_size <= d + n);
    FZ_CHECK(m.jpeg_size == 0 || memcmp(m.jpeg, jpeg, (size_t)m.jpeg_size) == 0);
    int e = cp_camera_frame_t_encode(enc1, 0, (int)sizeof enc1, &m);
    FZ_CHECK(e == r);
    cp_camera_frame_t_decode_cleanup(&m);
}

static void helper_frame(const uint8_t *d, int n)
{
    static cp_helper_frame_t m, v;
    const uint8_t *jpeg = NULL;
    int r = cp_helper_frame_t_decode_safe(d, n, &m);
    int rv = cp_helper_frame_t_decode_view(d, n, &v, &jpeg);
    FZ_CHECK(r == rv);
    if (r < 0)
        return;
    FZ_CHECK(m.jpeg_size == v.jpeg_size && m.jpeg_size >= 0 && m.jpeg_size <= CP_MAX_JPEG_BYTES);
    FZ_CHECK(jpeg >= d && jpeg + v.jpeg_size <= d + n);
    int e = cp_helper_frame_t_encode(enc1, 0, (int)sizeof enc1, &m);
    FZ_CHECK(e == r);
    cp_helper_frame_t_decode_cleanup(&m);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1 || size > (size_t)CP_MAX_JPEG_BYTES)
        return 0;
    int which = data[0] % (N_FIXED + 2);
    const uint8_t *d = data + 1;
    int n = (int)size - 1;
    if (which < N_FIXED)
        fixed[which](d, n);
    else if (which == N_FIXED)
        camera_frame(d, n);
    else
        helper_frame(d, n);
    return 0;
}
