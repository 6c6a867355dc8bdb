#include "cp_sec.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cp_err.h"
#include "sec_wire.h"

#define US_PER_S 1000000

static const char *const verdict_names[SEC_N_VERDICTS] = {
    "ok", "unsigned", "bad_signature", "unknown_signer", "stale", "replayed"};

const char *sec_verdict_name(sec_verdict_t v)
{
    return (v >= SEC_OK && v < SEC_N_VERDICTS) ? verdict_names[v] : "invalid";
}

int sec_trailer_bytes(int with_cert) { return with_cert ? SEC_TRAILER_CERT : SEC_TRAILER_DIGEST; }

int sec_cert_digest(sec_hasher_t *h, const uint8_t cert[SEC_CERT_BYTES], uint8_t out[SEC_HASHED_ID_BYTES])
{
    uint8_t d[SEC_DIGEST_BYTES];
    const void *parts[1] = {cert};
    size_t lens[1] = {SEC_CERT_BYTES};
    int rc = sec_sha256(h, parts, lens, 1, d);
    if (rc == CP_OK)
        memcpy(out, d + SEC_DIGEST_BYTES - SEC_HASHED_ID_BYTES, SEC_HASHED_ID_BYTES);
    return rc;
}

static int tbs_digest(sec_hasher_t *h, const uint8_t cert[SEC_CERT_BYTES], uint8_t d[SEC_DIGEST_BYTES])
{
    const void *parts[1] = {cert};
    size_t lens[1] = {SEC_CERT_TBS_BYTES};
    return sec_sha256(h, parts, lens, 1, d);
}

int sec_cert_check_signature(sec_hasher_t *h, sec_key_t *issuer, const uint8_t cert[SEC_CERT_BYTES])
{
    uint8_t d[SEC_DIGEST_BYTES];
    return tbs_digest(h, cert, d) == CP_OK &&
           sec_verify_digest(issuer, d, cert + SEC_CERT_TBS_BYTES) == 1;
}

int sec_cert_sign(sec_hasher_t *h, sec_key_t *issuer, uint8_t cert[SEC_CERT_BYTES])
{
    uint8_t d[SEC_DIGEST_BYTES];
    int rc = tbs_digest(h, cert, d);
    return rc == CP_OK ? sec_sign_digest(issuer, d, cert + SEC_CERT_TBS_BYTES) : rc;
}

int sec_cert_issue(sec_hasher_t *h, sec_key_t *issuer, const uint8_t *issuer_id, sec_key_t *subject_key,
                   uint8_t kind, int32_t subject, uint32_t valid_from_s, uint32_t valid_until_s,
                   uint8_t out[SEC_CERT_BYTES])
{
    sec_cert_t c;
    memset(&c, 0, sizeof c);
    c.kind = kind;
    c.subject_id = subject;
    c.valid_from_s = valid_from_s;
    c.valid_until_s = valid_until_s;
    if (issuer_id)
        memcpy(c.issuer, issuer_id, SEC_HASHED_ID_BYTES);
    if (sec_key_point(subject_key, c.public_key) != CP_OK || sec_cert_encode(&c, out, SEC_CERT_BYTES) < 0)
        return CP_ERR_STATE;
    return sec_cert_sign(h, issuer, out);
}

int sec_digest8(sec_ctx_t *s, const void *const parts[], const size_t lens[], int n,
                uint8_t out[SEC_HASHED_ID_BYTES])
{
    uint8_t d[SEC_DIGEST_BYTES];
    int rc = sec_sha256(s->hasher, parts, lens, n, d);
    if (rc == CP_OK)
        memcpy(out, d, SEC_HASHED_ID_BYTES);
    return rc;
}

/* ---- start-up ----------------------------------------------------------- */

__attribute__((format(printf, 3, 4))) static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        (void)vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return CP_ERR_PARSE;
}

int sec_cert_read_file(const char *path, uint8_t buf[SEC_CERT_BYTES], sec_cert_t *c)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return CP_ERR_IO;
    uint8_t tmp[SEC_CERT_BYTES + 1];
    size_t n = fread(tmp, 1, sizeof tmp, f);
    fclose(f);
    if (n != SEC_CERT_BYTES || sec_cert_parse(tmp, n, c) != CP_OK)
        return CP_ERR_DECODE;
    memcpy(buf, tmp, SEC_CERT_BYTES);
    return CP_OK;
}

int sec_init(sec_ctx_t *s, const sec_config_t *cfg, int32_t self_id, int64_t now_wall_us, char *err,
             size_t errlen)
{
    char path[512];
    uint8_t ca_bytes[SEC_CERT_BYTES], point[SEC_POINT_BYTES];
    sec_cert_t own;
    memset(s, 0, sizeof *s);
    s->self_id = self_id;
    if (!cfg || !cfg->dir || self_id < 0 || cfg->freshness_us <= 0 || cfg->cert_period_us < 0)
        return fail(err, errlen, "security: bad configuration");
    s->freshness_us = cfg->freshness_us;
    s->cert_period_us = cfg->cert_period_us;
    s->last_cert_us = INT64_MIN;
    s->epoch = (uint32_t)(now_wall_us / 1000);
    sec_replay_init(&s->replay, cfg->freshness_us);
    if (!(s->hasher = sec_hasher_new()))
        return fail(err, errlen, "security: no SHA-256 in OpenSSL");

    (void)snprintf(path, sizeof path, "%s/ca.cert", cfg->dir);
    if (sec_cert_read_file(path, ca_bytes, &s->ca) != CP_OK || s->ca.kind != SEC_CERT_ROOT)
        return fail(err, errlen, "security: %s is missing or not a CA certificate", path);
    if (!(s->ca_key = sec_key_from_point(s->ca.public_key)) ||
        sec_cert_digest(s->hasher, ca_bytes, s->ca_digest) != CP_OK ||
        !sec_cert_check_signature(s->hasher, s->ca_key, ca_bytes))
        return fail(err, errlen, "security: %s is not self-signed", path);

    (void)snprintf(path, sizeof path, "%s/%d.key.pem", cfg->dir, (int)self_id);
    if (!(s->own_key = sec_key_load_pem(path)))
        return fail(err, errlen, "security: %s is missing or not a P-256 key", path);
    (void)snprintf(path, sizeof path, "%s/%d.cert", cfg->dir, (int)self_id);
    if (sec_cert_read_file(path, s->own_cert, &own) != CP_OK)
        return fail(err, errlen, "security: %s is missing or malformed", path);
    if (own.kind != SEC_CERT_VEHICLE || own.subject_id != self_id)
        return fail(err, errlen, "security: %s does not name vehicle %d", path, (int)self_id);
    if (memcmp(own.issuer, s->ca_digest, SEC_HASHED_ID_BYTES) != 0 ||
        !sec_cert_check_signature(s->hasher, s->ca_key, s->own_cert))
        return fail(err, errlen, "security: %s is not issued by the CA", path);
    if (!sec_cert_valid_at(&own, now_wall_us / US_PER_S))
        return fail(err, errlen, "security: %s is not valid now", path);
    if (sec_key_point(s->own_key, point) != CP_OK || memcmp(point, own.public_key, sizeof point) != 0)
        return fail(err, errlen, "security: %s does not hold the public key of %d.key.pem", path,
                    (int)self_id);
    if (sec_cert_digest(s->hasher, s->own_cert, s->own_digest) != CP_OK)
        return fail(err, errlen, "security: hashing failed");
    return CP_OK;
}

void sec_fini(sec_ctx_t *s)
{
    for (int i = 0; i < SEC_MAX_CERTS; i++) {
        sec_key_free(s->certs[i].key);
        s->certs[i].key = NULL;
        s->certs[i].used = 0;
    }
    sec_key_free(s->own_key);
    sec_key_free(s->ca_key);
    sec_hasher_free(s->hasher);
    s->own_key = s->ca_key = NULL;
    s->hasher = NULL;
}

/* ---- signing ------------------------------------------------------------ */

static int message_digest(sec_ctx_t *s, const uint8_t *buf, size_t signed_len, int32_t src, int32_t dst,
                          uint8_t d[SEC_DIGEST_BYTES])
{
    uint8_t binding[8];
    const void *parts[3];
    size_t lens[3];
    int n = sec_wire_digest_parts(buf, signed_len, src, dst, binding, parts, lens);
    return sec_sha256(s->hasher, parts, lens, n, d);
}

int sec_sign(sec_ctx_t *s, int32_t dst_id, uint8_t *buf, int len, int cap, int64_t now_wall_us,
             int with_cert)
{
    if (!s->own_key || len < 0 || cap < len)
        return CP_ERR_STATE;
    if (!with_cert && (s->cert_period_us == 0 || s->last_cert_us == INT64_MIN ||
                       now_wall_us - s->last_cert_us >= s->cert_period_us))
        with_cert = 1;
    if (s->seq == UINT32_MAX) {       /* a new epoch before the counter wraps */
        s->epoch++;
        s->seq = 0;
    }
    size_t sig_off;
    int n = sec_wire_append(buf, (size_t)len, (size_t)cap, with_cert ? SEC_SIGNER_CERT : SEC_SIGNER_DIGEST,
                            with_cert ? s->own_cert : s->own_digest, s->epoch, s->seq, now_wall_us, &sig_off);
    if (n < 0)
        return n;
    uint8_t d[SEC_DIGEST_BYTES];
    int rc = message_digest(s, buf, sig_off, s->self_id, dst_id, d);
    if (rc == CP_OK)
        rc = sec_sign_digest(s->own_key, d, buf + sig_off);
    if (rc != CP_OK)
        return rc;
    s->seq++;
    s->cnt.signed_msgs++;
    if (with_cert) {
        s->last_cert_us = now_wall_us;
        s->cnt.certs_sent++;
    }
    return n;
}

/* ---- verifying ---------------------------------------------------------- */

static sec_cert_slot_t *cached(sec_ctx_t *s, const uint8_t digest[SEC_HASHED_ID_BYTES])
{
    for (int i = 0; i < SEC_MAX_CERTS; i++)
        if (s->certs[i].used && memcmp(s->certs[i].digest, digest, SEC_HASHED_ID_BYTES) == 0)
            return &s->certs[i];
    return NULL;
}

/* A certificate from the air: kept once the CA's signature on it verified. */
static sec_cert_slot_t *learn(sec_ctx_t *s, const uint8_t *cert, const uint8_t digest[SEC_HASHED_ID_BYTES],
                              int64_t now_us)
{
    sec_cert_t c;
    if (sec_cert_parse(cert, SEC_CERT_BYTES, &c) != CP_OK || c.kind != SEC_CERT_VEHICLE ||
        memcmp(c.issuer, s->ca_digest, SEC_HASHED_ID_BYTES) != 0 ||
        !sec_cert_valid_at(&c, now_us / US_PER_S) || !sec_cert_check_signature(s->hasher, s->ca_key, cert))
        return NULL;
    sec_key_t *key = sec_key_from_point(c.public_key);
    if (!key)
        return NULL;
    sec_cert_slot_t *slot = NULL;
    for (int i = 0; i < SEC_MAX_CERTS; i++) {
        sec_cert_slot_t *x = &s->certs[i];
        if (!x->used) {
            slot = x;
            break;
        }
        if (!slot || x->last_used_us < slot->last_used_us)
            slot = x;
    }
    if (slot->used) {
        s->cnt.cert_evictions++;
        sec_key_free(slot->key);
    }
    slot->used = 1;
    memcpy(slot->digest, digest, SEC_HASHED_ID_BYTES);
    slot->cert = c;
    slot->key = key;
    slot->last_used_us = now_us;
    s->cnt.certs_learnt++;
    return slot;
}

static sec_verdict_t judge(sec_ctx_t *s, int32_t src_id, int32_t dst_id, const uint8_t *buf, int len,
                           int64_t now_us, int *payload_len)
{
    sec_wire_t w;
    if (!buf || len <= 0 || sec_wire_parse(buf, (size_t)len, &w) != CP_OK)
        return SEC_REJ_UNSIGNED;
    sec_replay_verdict_t r = sec_replay_check(&s->replay, src_id, w.boot_epoch, w.seq, w.gen_time_us, now_us);
    if (r == SEC_STALE_MSG)
        return SEC_REJ_STALE;
    uint8_t digest[SEC_HASHED_ID_BYTES];
    if (w.signer_kind == SEC_SIGNER_CERT) {
        if (sec_cert_digest(s->hasher, w.signer, digest) != CP_OK)
            return SEC_REJ_UNKNOWN_SIGNER;
    } else {
        memcpy(digest, w.signer, SEC_HASHED_ID_BYTES);
    }
    sec_cert_slot_t *slot = cached(s, digest);
    if (!slot && w.signer_kind == SEC_SIGNER_CERT)
        slot = learn(s, w.signer, digest, now_us);
    if (!slot || slot->cert.subject_id != src_id || !sec_cert_valid_at(&slot->cert, now_us / US_PER_S))
        return SEC_REJ_UNKNOWN_SIGNER;
    slot->last_used_us = now_us;
    /* The signature before the window: a forgery that reuses a counter is a
     * bad signature, and "replayed" means a genuine message seen before. */
    uint8_t d[SEC_DIGEST_BYTES];
    if (message_digest(s, buf, w.signed_len, src_id, dst_id, d) != CP_OK ||
        sec_verify_digest(slot->key, d, w.signature) != 1)
        return SEC_REJ_BAD_SIGNATURE;
    if (r == SEC_REPLAYED_MSG)
        return SEC_REJ_REPLAYED;
    sec_replay_commit(&s->replay, src_id, w.boot_epoch, w.seq, w.gen_time_us, now_us);
    *payload_len = (int)w.payload_len;
    return SEC_OK;
}

sec_verdict_t sec_verify(sec_ctx_t *s, int32_t src_id, int32_t dst_id, const uint8_t *buf, int len,
                         int64_t now_wall_us, int *payload_len)
{
    int pl = 0;
    sec_verdict_t v = judge(s, src_id, dst_id, buf, len, now_wall_us, &pl);
    if (v == SEC_OK) {
        s->cnt.accepted++;
        if (payload_len)
            *payload_len = pl;
    } else {
        s->cnt.rejected[v]++;
    }
    return v;
}
