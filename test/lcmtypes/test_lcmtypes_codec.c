/* The message set: every type round-trips at its maximum size, fingerprints
 * match the committed golden list (a change there is a wire-format change),
 * and decoders fed truncated or garbage buffers return exactly what the
 * bytes allow, never read past the buffer (a guard page follows it) and
 * never write past the struct. */
#define _DEFAULT_SOURCE   /* mmap's MAP_ANONYMOUS */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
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

/* Garbage input sits at the very end of a readable mapping, right before a
 * page that cannot be read (PROT_NONE): a decoder that reads one byte past
 * the length it was given faults. The decoded struct is followed by a
 * canary that must survive. */
typedef struct {
    uint8_t *map;
    size_t map_len, data_len;
} guarded_t;

static void guarded_init(guarded_t *g, size_t cap)
{
    const size_t page = (size_t)sysconf(_SC_PAGESIZE);
    g->data_len = (cap + page - 1) / page * page;
    g->map_len = g->data_len + page;
    g->map = mmap(NULL, g->map_len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    assert_true(g->map != MAP_FAILED);
    assert_int_equal(mprotect(g->map + g->data_len, page, PROT_NONE), 0);
}

/* Copies len bytes of src so that they end at the guard page. */
static const uint8_t *guarded_place(guarded_t *g, const uint8_t *src, int len)
{
    assert_true(len >= 0 && (size_t)len <= g->data_len);
    uint8_t *p = g->map + g->data_len - (size_t)len;
    memcpy(p, src, (size_t)len);
    return p;
}

static void guarded_fini(guarded_t *g) { assert_int_equal(munmap(g->map, g->map_len), 0); }

#define CANARY 0xC7
static int canary_intact(const uint8_t *c, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (c[i] != CANARY)
            return 0;
    return 1;
}

/* Garbage after a valid fingerprint. Every array of these types is fixed,
 * so the decoder must take exactly the encoded size: it returns that size
 * when given at least that many bytes, and an error when given fewer; the
 * result re-encodes to the same bytes. */
#define GARBAGE(T)                                                                 \
    static void test_garbage_##T(void **state)                                     \
    {                                                                              \
        (void)state;                                                               \
        static struct {                                                            \
            T d;                                                                   \
            uint8_t canary[64];                                                    \
        } out;                                                                     \
        T proto;                                                                   \
        memset(&proto, 0, sizeof proto);                                           \
        int size = T##_encoded_size(&proto);                                       \
        uint8_t *a = malloc((size_t)size + 64), *b = malloc((size_t)size + 64);    \
        assert_non_null(a);                                                        \
        assert_non_null(b);                                                        \
        guarded_t g;                                                               \
        guarded_init(&g, (size_t)size + 64);                                       \
        assert_int_equal(T##_encode(a, 0, size, &proto), size);                    \
        int accepted = 0;                                                          \
        for (int trial = 0; trial < 200; trial++) {                                \
            fill_random(a + 8, (size_t)size + 56);                                 \
            /* half short of the size, half at or past it, whatever the size */ \
            int len = trial % 2 ? (int)cp_rng_range(&rng, size, size + 64)         \
                                : (int)cp_rng_range(&rng, 8, size - 1);            \
            const uint8_t *in = guarded_place(&g, a, len);                         \
            memset(out.canary, CANARY, sizeof out.canary);                         \
            int rc = T##_decode(in, 0, len, &out.d);                               \
            if (!canary_intact(out.canary, sizeof out.canary))                     \
                fail_msg(#T ": decode wrote past the struct");                     \
            if (len < size) {                                                      \
                if (rc >= 0)                                                       \
                    fail_msg(#T ": %d of %d bytes decoded as %d", len, size, rc);  \
                continue;                                                          \
            }                                                                      \
            if (rc != size)                                                        \
                fail_msg(#T ": %d bytes (%d needed) decoded as %d", len, size, rc); \
            accepted++;                                                            \
            assert_int_equal(T##_encode(b, 0, size, &out.d), size);                \
            assert_memory_equal(a, b, (size_t)size);                               \
            T##_decode_cleanup(&out.d);                                            \
        }                                                                          \
        assert_int_equal(accepted, 100);   /* every full-length garbage decodes */  \
        guarded_fini(&g);                                                          \
        free(a);                                                                   \
        free(b);                                                                   \
    }
CP_FIXED_TYPES(GARBAGE)

/* The generated decoder of a variable-length type crashes on a garbage
 * length (seen: SIGSEGV); the safe decoder must reject it or decode it,
 * exactly as the length field says: the fixed part (the encoded size with
 * no JPEG, whose last 4 bytes are jpeg_size, big-endian) plus jpeg_size
 * bytes, accepted if and only if 0 <= jpeg_size <= CP_MAX_JPEG_BYTES and
 * all of it lies within the buffer. A refused message leaves the struct
 * untouched. */
#define GARBAGE_SAFE(T)                                                            \
    static void test_garbage_##T(void **state)                                     \
    {                                                                              \
        (void)state;                                                               \
        static struct {                                                            \
            T d;                                                                   \
            uint8_t canary[64];                                                    \
        } out, before;                                                             \
        T proto;                                                                   \
        memset(&proto, 0, sizeof proto);                                           \
        int size = T##_encoded_size(&proto);                                       \
        uint8_t *a = malloc((size_t)size + 4096);                                  \
        assert_non_null(a);                                                        \
        guarded_t g;                                                               \
        guarded_init(&g, (size_t)size + 4096);                                     \
        assert_int_equal(T##_encode(a, 0, size, &proto), size);                    \
        int accepted = 0, refused = 0;                                             \
        for (int trial = 0; trial < 300; trial++) {                                \
            fill_random(a + 8, (size_t)size + 4088);                               \
            if (trial % 3 == 0) { /* a plausible small length */                  \
                a[size - 4] = 0; a[size - 3] = 0;                                  \
                a[size - 2] = (uint8_t)(trial & 0x0f); a[size - 1] = 7;            \
            }                                                                      \
            int len = (int)cp_rng_range(&rng, 8, size + 4096);                     \
            const int32_t jlen = (int32_t)((uint32_t)a[size - 4] << 24 | (uint32_t)a[size - 3] << 16 | \
                                           (uint32_t)a[size - 2] << 8 | a[size - 1]); \
            const int want = len >= size && jlen >= 0 && jlen <= CP_MAX_JPEG_BYTES && \
                                     (long)size + jlen <= len                      \
                                 ? size + jlen                                     \
                                 : -1;                                             \
            const uint8_t *in = guarded_place(&g, a, len);                         \
            memset(&out, 0x3c, sizeof out);                                        \
            memset(out.canary, CANARY, sizeof out.canary);                         \
            before = out;                                                          \
            int rc = T##_decode_safe(in, len, &out.d);                             \
            if (!canary_intact(out.canary, sizeof out.canary))                     \
                fail_msg(#T ": decode wrote past the struct");                     \
            if (want < 0) {                                                        \
                if (rc >= 0)                                                       \
                    fail_msg(#T ": jpeg_size %d in %d bytes decoded as %d", jlen, len, rc); \
                if (memcmp(&out, &before, sizeof out) != 0)                        \
                    fail_msg(#T ": a refused message changed the struct");         \
                refused++;                                                         \
                continue;                                                          \
            }                                                                      \
            if (rc != want)                                                        \
                fail_msg(#T ": jpeg_size %d in %d bytes decoded as %d, want %d", jlen, len, rc, want); \
            assert_int_equal(out.d.jpeg_size, jlen);                               \
            assert_memory_equal(out.d.jpeg, a + size, (size_t)jlen);               \
            accepted++;                                                            \
            T##_decode_cleanup(&out.d);                                            \
        }                                                                          \
        assert_true(accepted > 0 && refused > 0);                                  \
        /* negative and oversized lengths */                                       \
        a[size - 4] = 0xff; a[size - 3] = 0xff; a[size - 2] = 0xff; a[size - 1] = 0xf0; \
        assert_true(T##_decode_safe(guarded_place(&g, a, size + 4096), size + 4096, &out.d) < 0); \
        a[size - 4] = 0x7f;                                                        \
        assert_true(T##_decode_safe(guarded_place(&g, a, size + 4096), size + 4096, &out.d) < 0); \
        guarded_fini(&g);                                                          \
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
