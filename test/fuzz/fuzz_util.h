/* Small helpers the fuzz targets share: a reader that takes typed values off
 * the front of the input (0 once it runs dry, so every input is valid), and
 * a per-process scratch file for readers that take a path. */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const uint8_t *p;
    size_t n;
} fz_reader_t;

static inline uint64_t fz_take(fz_reader_t *r, int bytes)
{
    uint64_t v = 0;
    for (int i = 0; i < bytes; i++) {
        v <<= 8;
        if (r->n > 0) {
            v |= *r->p++;
            r->n--;
        }
    }
    return v;
}

static inline uint8_t fz_u8(fz_reader_t *r) { return (uint8_t)fz_take(r, 1); }
static inline uint16_t fz_u16(fz_reader_t *r) { return (uint16_t)fz_take(r, 2); }
static inline int64_t fz_i64(fz_reader_t *r) { return (int64_t)fz_take(r, 8); }

/* Writes data to a scratch file of this process (in /dev/shm when it
 * exists) and returns its path; NULL on failure. */
static inline const char *fz_scratch_file(const uint8_t *data, size_t n, const char *suffix)
{
    static char path[256];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(path, sizeof path, "%s/cpobu-fuzz-%d%s", dir, (int)getpid(), suffix);
    FILE *f = fopen(path, "wb");
    if (!f)
        return NULL;
    size_t w = fwrite(data, 1, n, f);
    if (fclose(f) != 0 || w != n)
        return NULL;
    return path;
}

/* A contract the code under test promises broke: crash so libFuzzer keeps
 * the input. */
#define FZ_CHECK(cond)                                                        \
    do {                                                                      \
        if (!(cond)) {                                                        \
            fprintf(stderr, "fuzz check failed: %s (%s:%d)\n", #cond, __FILE__, __LINE__); \
            abort();                                                          \
        }                                                                     \
    } while (0)

/* Runs fn once before the first input, outside libFuzzer's per-input
 * timeout (libFuzzer calls LLVMFuzzerInitialize at start). */
#define FZ_SETUP_ONCE(fn)                                       \
    int LLVMFuzzerInitialize(int *argc, char ***argv);          \
    int LLVMFuzzerInitialize(int *argc, char ***argv)           \
    {                                                           \
        (void)argc;                                             \
        (void)argv;                                             \
        fn();                                                   \
        return 0;                                               \
    }

#ifdef __cplusplus
}
#endif

#endif
