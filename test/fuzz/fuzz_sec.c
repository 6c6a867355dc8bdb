/* The security layer's parsers and checks: the trailer parser and the whole
 * verification on arbitrary bytes, the certificate parser, the signature DER
 * codec, and signed messages the fuzzer then tampers with. Properties: a
 * parsed certificate encodes back to the same bytes; DER that parses
 * re-encodes to a DER that parses to the same r || s; a signed message with
 * any byte changed, or delivered a second time, is never accepted. The PKI is
 * made at start in a scratch folder (test/sec/sec_testpki.h). First byte:
 *   0 raw bytes to sec_verify     1 certificate     2 DER signature
 *   3 u8 signer, u8 flags, i16 ms offset, u8 n, n x (u16 pos, u8 xor), payload */
#include <stdint.h>
#include <string.h>

#include "cp_err.h"
#include "cp_sec.h"
#include "fuzz_util.h"
#include "sec_testpki.h"
#include "sec_wire.h"

#define NOW0 INT64_C(1700000000000000)

static sec_testpki_t pki;
static sec_ctx_t veh[3], rx;
static int ready;
static int64_t now_us = NOW0;
static uint8_t buf[1200 + SEC_TRAILER_CERT];

static void setup(void)
{
    int32_t ids[] = {1, 2, 3, 0};
    char err[256];
    if (sec_testpki_make(&pki, ids, 4, (uint32_t)(NOW0 / 1000000) - 10, (uint32_t)(NOW0 / 1000000) + 1000000) != 0)
        abort();
    sec_config_t c = {.dir = pki.dir, .freshness_us = 200000, .cert_period_us = 1000000};
    for (int i = 0; i < 3; i++)
        if (sec_init(&veh[i], &c, ids[i], NOW0, err, sizeof err) != 0)
            abort();
    if (sec_init(&rx, &c, 0, NOW0, err, sizeof err) != 0)
        abort();
    ready = 1;
}

static void raw_verify(const uint8_t *d, size_t n)
{
    sec_wire_t w;
    if (sec_wire_parse(d, n, &w) == CP_OK)
        FZ_CHECK(w.payload_len < n && w.signed_len < n && w.signer > d && w.signature + SEC_SIG_BYTES <= d + n);
    int pl = -1;
    sec_verdict_t v = sec_verify(&rx, (int32_t)(n % 5), 0, d, (int)n, now_us, &pl);
    FZ_CHECK(v >= SEC_OK && v < SEC_N_VERDICTS);
}

static void cert(const uint8_t *d, size_t n)
{
    sec_cert_t c;
    uint8_t e[SEC_CERT_BYTES];
    if (sec_cert_parse(d, n, &c) != CP_OK)
        return;
    FZ_CHECK(sec_cert_encode(&c, e, sizeof e) == SEC_CERT_BYTES && memcmp(e, d, sizeof e) == 0);
}

static void der(const uint8_t *d, size_t n)
{
    uint8_t raw[SEC_SIG_BYTES], raw2[SEC_SIG_BYTES], out[72];
    if (sec_sig_der_to_raw(d, n, raw) != CP_OK)
        return;
    int m = sec_sig_raw_to_der(raw, out);
    FZ_CHECK(m > 0 && m <= 72 && sec_sig_der_to_raw(out, (size_t)m, raw2) == CP_OK);
    FZ_CHECK(memcmp(raw, raw2, sizeof raw) == 0);
}

static void tamper(const uint8_t *d, size_t n)
{
    fz_reader_t r = {d, n};
    sec_ctx_t *s = &veh[fz_u8(&r) % 3];
    uint8_t flags = fz_u8(&r);
    int64_t offset_us = (int16_t)fz_u16(&r) * INT64_C(1000);
    int nmut = fz_u8(&r) % 8;
    uint16_t pos[8];
    uint8_t x[8];
    for (int i = 0; i < nmut; i++) {
        pos[i] = fz_u16(&r);
        x[i] = fz_u8(&r);
    }
    size_t plen = r.n > 1200 ? 1200 : r.n;
    memcpy(buf, r.p, plen);
    int len = sec_sign(s, 0, buf, (int)plen, (int)sizeof buf, now_us, flags & 1);
    FZ_CHECK(len > (int)plen);
    int changed = 0;
    for (int i = 0; i < nmut; i++) {
        if (x[i] == 0)
            continue;
        buf[pos[i] % (unsigned)len] ^= x[i];
        changed = 1;
    }
    /* Changes can cancel out: compare with a clean copy to know. */
    static uint8_t clean[sizeof buf];
    if (changed) {
        memcpy(clean, buf, (size_t)len);
        for (int i = nmut - 1; i >= 0; i--)
            if (x[i])
                clean[pos[i] % (unsigned)len] ^= x[i];
        changed = memcmp(clean, buf, (size_t)len) != 0;
    }
    int cut = (flags & 2) ? (int)(flags >> 2) : 0;   /* truncation */
    int pl = -1;
    sec_verdict_t v = sec_verify(&rx, s->self_id, 0, buf, len - cut, now_us + offset_us, &pl);
    if (changed || cut)
        FZ_CHECK(v != SEC_OK);
    if (v == SEC_OK) {
        FZ_CHECK(pl == (int)plen && offset_us <= 200000 && offset_us >= -200000);
        FZ_CHECK(sec_verify(&rx, s->self_id, 0, buf, len, now_us + offset_us, &pl) == SEC_REJ_REPLAYED);
    }
}

FZ_SETUP_ONCE(setup)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!ready)
        setup();
    if (size < 1 || size > 4096)
        return 0;
    now_us += 1000;
    switch (data[0] % 4) {
    case 0: raw_verify(data + 1, size - 1); break;
    case 1: cert(data + 1, size - 1); break;
    case 2: der(data + 1, size - 1); break;
    default: tamper(data + 1, size - 1); break;
    }
    return 0;
}
