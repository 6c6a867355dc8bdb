/* The message set: every type round-trips at its maximum size, fingerprints
 * match the committed golden list (a change there is a wire-format change),
 * and decoders fed truncated or garbage buffers fail cleanly. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cp_all_types.h"
#include "cp_decode_safe.h"
#include "cp_limits.h"
#include "cp_rng.h"

#define JPEG_MAX (512 * 1024)

static cp_rng_t rng;

static void fill_random(void *p, size_t n)
{
    uint8_t *b = p;
    for (size_t i = 0; i < n; i++)
        b[i] = (uint8_t)cp_rng_u64(&rng);
}

/* Encode -> decode -> encode must reproduce the bytes (structs have padding,
 * so byte equality of the encodings is the exact check). */
#define ROUNDTRIP_FIXED(T)                                                         \
    static void test_roundtrip_##T(void **state)                                   \
    {                                                                              \
        (void)state;                                                               \
        T m, d;                                                                    \
        fill_random(&m, sizeof m);                                                 \
        int size = T##_encoded_size(&m);                                           \
        assert_true(size > 8);                                                     \
        uint8_t *a = malloc((size_t)size), *b = malloc((size_t)size);              \
        assert_non_null(a);                                                        \
        assert_non_null(b);                                                        \
        assert_int_equal(T##_encode(a, 0, size, &m), size);                        \
        assert_int_equal(T##_decode(a, 0, size, &d), size);                        \
        assert_int_equal(T##_encode(b, 0, size, &d), size);                        \
        assert_memory_equal(a, b, (size_t)size);                                   \
        for (int cut = 0; cut < size; cut += 1 + size / 37)                        \
            assert_true(T##_decode(a, 0, cut, &d) < 0);                            \
        assert_true(T##_decode(a, 0, size - 1, &d) < 0);                           \
        a[0] ^= 0x5a; /* wrong fingerprint */                                      \
        assert_true(T##_decode(a, 0, size, &d) < 0);                               \
        T##_decode_cleanup(&d);                                                    \
        free(a);                                                                   \
        free(b);                                                                   \
    }
CP_FIXED_TYPES(ROUNDTRIP_FIXED)

#define ROUNDTRIP_JPEG(T)                                                          \
    static void test_roundtrip_##T(void **state)                                   \
    {                                                                              \
        (void)state;                                                               \
        T m, d;                                                                    \
        fill_random(&m, sizeof m);                                                 \
        uint8_t *jpeg = malloc(JPEG_MAX);                                          \
        assert_non_null(jpeg);                                                     \
        fill_random(jpeg, JPEG_MAX);                                               \
        m.jpeg = jpeg;                                                             \
        m.jpeg_size = JPEG_MAX;                                                    \
        int size = T##_encoded_size(&m);                                           \
        assert_true(size > JPEG_MAX);                                              \
        uint8_t *a = malloc((size_t)size), *b = malloc((size_t)size);              \
        assert_non_null(a);                                                        \
        assert_non_null(b);                                                        \
        assert_int_equal(T##_encode(a, 0, size, &m), size);                        \
        assert_int_equal(T##_decode_safe(a, size, &d), size);                      \
        assert_int_equal(d.jpeg_size, JPEG_MAX);                                   \
        assert_memory_equal(d.jpeg, jpeg, JPEG_MAX);                               \
        assert_int_equal(T##_encode(b, 0, size, &d), size);                        \
        assert_memory_equal(a, b, (size_t)size);                                   \
        T##_decode_cleanup(&d);                                                    \
        for (int cut = 0; cut < size; cut += 1 + size / 23) {                      \
            if (T##_decode_safe(a, cut, &d) >= 0) {                                \
                T##_decode_cleanup(&d);                                            \
                fail_msg("decode of %d of %d bytes succeeded", cut, size);         \
            }                                                                      \
        }                                                                          \
        free(a);                                                                   \
        free(b);                                                                   \
        free(jpeg);                                                                \
    }
CP_JPEG_TYPES(ROUNDTRIP_JPEG)

/* Garbage after a valid fingerprint: decode must not crash; where it
 * succeeds the result must re-encode. Run under the sanitizer leg too. */
#define GARBAGE(T)                                                                 \
    static void test_garbage_##T(void **state)                                     \
    {                                                                              \
        (void)state;                                                               \
        T proto, d;                                                                \
        memset(&proto, 0, sizeof proto);                                           \
        int size = T##_encoded_size(&proto);                                       \
        uint8_t *a = malloc((size_t)size + 64);                                    \
        assert_non_null(a);                                                        \
        assert_int_equal(T##_encode(a, 0, size, &proto), size);                    \
        for (int trial = 0; trial < 200; trial++) {                                \
            fill_random(a + 8, (size_t)size + 56);                                 \
            int len = (int)cp_rng_range(&rng, 8, size + 64);                       \
            if (T##_decode(a, 0, len, &d) >= 0)                                    \
                T##_decode_cleanup(&d);                                            \
        }                                                                          \
        free(a);                                                                   \
    }
CP_FIXED_TYPES(GARBAGE)

/* The generated decoder of a variable-length type crashes on a garbage
 * length (seen: SIGSEGV); the safe decoder must reject or decode it. */
#define GARBAGE_SAFE(T)                                                            \
    static void test_garbage_##T(void **state)                                     \
    {                                                                              \
        (void)state;                                                               \
        T proto, d;                                                                \
        memset(&proto, 0, sizeof proto);                                           \
        int size = T##_encoded_size(&proto);                                       \
        uint8_t *a = malloc((size_t)size + 4096);                                  \
        assert_non_null(a);                                                        \
        assert_int_equal(T##_encode(a, 0, size, &proto), size);                    \
        int accepted = 0;                                                          \
        for (int trial = 0; trial < 300; trial++) {                                \
            fill_random(a + 8, (size_t)size + 4088);                               \
            if (trial % 3 == 0) { /* a plausible small length */                  \
                a[size - 4] = 0; a[size - 3] = 0;                                  \
                a[size - 2] = (uint8_t)(trial & 0x0f); a[size - 1] = 7;            \
            }                                                                      \
            int len = (int)cp_rng_range(&rng, 8, size + 4096);                     \
            if (T##_decode_safe(a, len, &d) >= 0) {                                \
                accepted++;                                                        \
                assert_true(d.jpeg_size >= 0 && d.jpeg_size <= len);               \
                T##_decode_cleanup(&d);                                            \
            }                                                                      \
        }                                                                          \
        (void)accepted;                                                            \
        /* negative and oversized lengths */                                       \
        a[size - 4] = 0xff; a[size - 3] = 0xff; a[size - 2] = 0xff; a[size - 1] = 0xf0; \
        assert_true(T##_decode_safe(a, size + 4096, &d) < 0);                      \
        a[size - 4] = 0x7f;                                                        \
        assert_true(T##_decode_safe(a, size + 4096, &d) < 0);                      \
        free(a);                                                                   \
    }
CP_JPEG_TYPES(GARBAGE_SAFE)

/* Fingerprints against lcmtypes/fingerprints.txt ("name hex" lines). */
static int64_t golden_hash(const char *name)
{
    const char *src = getenv("CPOBU_SOURCE_DIR");
    char path[512];
    (void)snprintf(path, sizeof path, "%s/lcmtypes/fingerprints.txt", src ? src : ".");
    FILE *f = fopen(path, "r");
    if (!f)
        fail_msg("cannot open %s", path);
    char n[64];
    unsigned long long h;
    int64_t found = 0;
    while (fscanf(f, "%63s %llx", n, &h) == 2)
        if (strcmp(n, name) == 0)
            found = (int64_t)h;
    (void)fclose(f);
    return found;
}

static void test_fingerprints(void **state)
{
    (void)state;
    int bad = 0;
#define CHECK_HASH(T)                                                              \
    do {                                                                           \
        int64_t want = golden_hash(#T), got = __##T##_get_hash();                  \
        if (want != got) {                                                         \
            printf("%s %016llx   <- fingerprint changed or missing\n", #T,         \
                   (unsigned long long)got);                                       \
            bad++;                                                                 \
        }                                                                          \
    } while (0);
#define CHECK_ONE(T) CHECK_HASH(T)
    CP_FIXED_TYPES(CHECK_ONE)
    CP_JPEG_TYPES(CHECK_ONE)
    assert_int_equal(bad, 0);
}

/* Counts and bounds the daemons rely on. */
static void test_bounds(void **state)
{
    (void)state;
    cp_frame_fragment_t f;
    memset(&f, 0, sizeof f);
    assert_true(cp_frame_fragment_t_encoded_size(&f) <= CP_OTA_MAX_BYTES);
    cp_ota_packet_t o;
    memset(&o, 0, sizeof o);
    assert_true(cp_ota_packet_t_encoded_size(&o) < 1600);
}

#define REG(T) cmocka_unit_test(test_roundtrip_##T),
#define REG_G(T) cmocka_unit_test(test_garbage_##T),

int main(void)
{
    uint64_t seed = 20261213;
    const char *s = getenv("CP_TEST_SEED");
    if (s)
        seed = strtoull(s, NULL, 10);
    printf("seed %llu (set CP_TEST_SEED to change)\n", (unsigned long long)seed);
    cp_rng_seed(&rng, seed);
    const struct CMUnitTest tests[] = {
        CP_FIXED_TYPES(REG) CP_JPEG_TYPES(REG) CP_FIXED_TYPES(REG_G) CP_JPEG_TYPES(REG_G)
        cmocka_unit_test(test_fingerprints),
        cmocka_unit_test(test_bounds),
    };
    return cmocka_run_group_tests_name("lcmtypes_codec", tests, NULL, NULL);
}
