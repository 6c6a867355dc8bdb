#include "sec_wire.h"

#include <string.h>

#include "cp_err.h"
#include "sec_bytes.h"

static const char domain_tag[] = "cpobu-ota-sig-v1";

static size_t signer_bytes(uint8_t kind)
{
    return kind == SEC_SIGNER_DIGEST ? SEC_HASHED_ID_BYTES : kind == SEC_SIGNER_CERT ? SEC_CERT_BYTES : 0;
}

int sec_wire_parse(const uint8_t *buf, size_t len, sec_wire_t *w)
{
    if (!buf || len < SEC_TRAILER_DIGEST || buf[len - 1] != SEC_WIRE_MAGIC)
        return CP_ERR_DECODE;
    size_t tl = (size_t)buf[len - 3] << 8 | buf[len - 2];
    if (tl > len || (tl != SEC_TRAILER_DIGEST && tl != SEC_TRAILER_CERT))
        return CP_ERR_DECODE;
    const uint8_t *t = buf + (len - tl);
    size_t n = signer_bytes(t[0]);
    if (n == 0 || SEC_WIRE_FIXED + n != tl)
        return CP_ERR_DECODE;
    w->signer_kind = t[0];
    w->signer = t + 1;
    w->boot_epoch = sec_get_be32(t + 1 + n);
    w->seq = sec_get_be32(t + 5 + n);
    w->gen_time_us = (int64_t)sec_get_be64(t + 9 + n);
    w->signature = t + 17 + n;
    w->payload_len = len - tl;
    w->signed_len = len - tl + 17 + n;
    return CP_OK;
}

int sec_wire_append(uint8_t *buf, size_t len, size_t cap, uint8_t signer_kind, const uint8_t *signer,
                    uint32_t boot_epoch, uint32_t seq, int64_t gen_time_us, size_t *sig_off)
{
    size_t n = signer_bytes(signer_kind);
    if (!buf || !signer || n == 0 || len > cap || cap - len < SEC_WIRE_FIXED + n)
        return CP_ERR_FULL;
    uint8_t *t = buf + len;
    size_t tl = SEC_WIRE_FIXED + n;
    t[0] = signer_kind;
    memcpy(t + 1, signer, n);
    sec_put_be32(t + 1 + n, boot_epoch);
    sec_put_be32(t + 5 + n, seq);
    sec_put_be64(t + 9 + n, (uint64_t)gen_time_us);
    memset(t + 17 + n, 0, SEC_SIG_BYTES);
    t[81 + n] = (uint8_t)(tl >> 8);
    t[82 + n] = (uint8_t)tl;
    t[83 + n] = SEC_WIRE_MAGIC;
    *sig_off = len + 17 + n;
    return (int)(len + tl);
}

int sec_wire_digest_parts(const uint8_t *buf, size_t signed_len, int32_t src_id, int32_t dst_id,
                          uint8_t binding[8], const void *parts[3], size_t lens[3])
{
    sec_put_be32(binding, (uint32_t)src_id);
    sec_put_be32(binding + 4, (uint32_t)dst_id);
    parts[0] = domain_tag;
    lens[0] = sizeof domain_tag - 1;
    parts[1] = binding;
    lens[1] = 8;
    parts[2] = buf;
    lens[2] = signed_len;
    return 3;
}
