/* Fragment reassembly at the ego with JPEG restore (the abbreviated stripes'
 * tables rebuilt from the quality) and decode into the frame buffer. Each
 * fuzz input is a sequence of fragment records:
 *   u8 helper, u8 frame, u8 index, u8 count, u16 width, u16 height,
 *   u16 stripe_y, u8 stripe_h, u8 quality, u8 ms to advance, u16 payload_len,
 *   payload_len bytes of abbreviated JPEG
 * Closed frames must report a missing fraction in [0, 1] and no more
 * fragments than their count (a frame opened by a corrupt stripe closes
 * with none). The seeds are real stripes (fuzz_seeds.c). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_util.h"
#include "reassembly.h"

static reasm_t reasm;
static jpeg_codec_t codec;
static cp_frame_fragment_t frag;
static int ready;
static int64_t now_ns = 1000000000;

static void done(void *ctx, const reasm_frame_t *f, int64_t t)
{
    (void)ctx;
    (void)t;
    double miss = reasm_missing_fraction(f);
    FZ_CHECK(isfinite(miss) && miss >= 0.0 && miss <= 1.0);
    FZ_CHECK(f->n_received >= 0 && f->n_received <= f->frag_count && f->frag_count <= CP_MAX_FRAGMENTS);
    FZ_CHECK(f->width > 0 && f->width <= OBU_MAX_FRAME_W && f->height > 0 && f->height <= OBU_MAX_FRAME_H);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!ready) {
        if (jpeg_codec_init(&codec) != 0)
            abort();
        reasm_init(&reasm, &codec, 500 * 1000000LL, 60 * 1000000LL, done, NULL);
        ready = 1;
    }
    fz_reader_t r = {data, size};
    for (int k = 0; k < 64 && r.n > 0; k++) {
        memset(&frag, 0, offsetof(cp_frame_fragment_t, payload));
        frag.src_id = fz_u8(&r);
        frag.dst_id = 0;
        frag.frame_id = fz_u8(&r);
        frag.frag_index = (int16_t)fz_u8(&r);
        frag.frag_count = (int16_t)fz_u8(&r);
        frag.width = (int16_t)fz_u16(&r);
        frag.height = (int16_t)fz_u16(&r);
        frag.stripe_y = (int16_t)fz_u16(&r);
        frag.stripe_h = (int16_t)fz_u8(&r);
        frag.jpeg_quality = (int8_t)fz_u8(&r);
        int dt_ms = fz_u8(&r);
        size_t len = fz_u16(&r);
        if (len > r.n)
            len = r.n;
        size_t copy = len > CP_FRAG_MAX_PAYLOAD ? CP_FRAG_MAX_PAYLOAD : len;
        frag.payload_len = (int16_t)len;     /* may lie: the reassembler checks it */
        if (len > CP_FRAG_MAX_PAYLOAD)
            frag.payload_len = (int16_t)(CP_FRAG_MAX_PAYLOAD + (len & 1));
        memcpy(frag.payload, r.p, copy);
        r.p += len;
        r.n -= len;
        frag.camera.width = frag.width;
        frag.camera.height = frag.height;
        reasm_status_t st = reasm_fragment(&reasm, &frag, now_ns);
        FZ_CHECK(st >= REASM_ACCEPTED && st <= REASM_RATE);   /* REASM_RATE is the last status */
        now_ns += (int64_t)dt_ms * 1000000;
        reasm_poll(&reasm, now_ns);
    }
    return 0;
}
