#include "sec_cert.h"

#include <string.h>

#include "cp_err.h"
#include "sec_bytes.h"

enum { OFF_VERSION = 0, OFF_KIND = 1, OFF_SUBJECT = 2, OFF_FROM = 6, OFF_UNTIL = 10, OFF_ISSUER = 14,
       OFF_KEY = 22, OFF_SIG = 55 };
_Static_assert(OFF_SIG == SEC_CERT_TBS_BYTES, "signature follows the signed part");
_Static_assert(OFF_SIG + SEC_SIG_BYTES == SEC_CERT_BYTES, "layout covers the certificate");

int sec_cert_parse(const uint8_t *buf, size_t len, sec_cert_t *c)
{
    if (!buf || len < SEC_CERT_BYTES || buf[OFF_VERSION] != SEC_CERT_VERSION)
        return CP_ERR_DECODE;
    uint8_t kind = buf[OFF_KIND];
    int32_t subject = (int32_t)sec_get_be32(buf + OFF_SUBJECT);
    uint32_t from = sec_get_be32(buf + OFF_FROM), until = sec_get_be32(buf + OFF_UNTIL);
    uint8_t key0 = buf[OFF_KEY];
    if ((kind != SEC_CERT_ROOT && kind != SEC_CERT_VEHICLE) || until <= from ||
        (kind == SEC_CERT_ROOT && subject != -1) || (kind == SEC_CERT_VEHICLE && subject < 0) ||
        (key0 != 0x02 && key0 != 0x03))
        return CP_ERR_DECODE;
    c->kind = kind;
    c->subject_id = subject;
    c->valid_from_s = from;
    c->valid_until_s = until;
    memcpy(c->issuer, buf + OFF_ISSUER, SEC_HASHED_ID_BYTES);
    memcpy(c->public_key, buf + OFF_KEY, SEC_POINT_BYTES);
    memcpy(c->signature, buf + OFF_SIG, SEC_SIG_BYTES);
    return CP_OK;
}

int sec_cert_encode(const sec_cert_t *c, uint8_t *buf, size_t cap)
{
    if (!c || !buf || cap < SEC_CERT_BYTES)
        return CP_ERR_FULL;
    buf[OFF_VERSION] = SEC_CERT_VERSION;
    buf[OFF_KIND] = c->kind;
    sec_put_be32(buf + OFF_SUBJECT, (uint32_t)c->subject_id);
    sec_put_be32(buf + OFF_FROM, c->valid_from_s);
    sec_put_be32(buf + OFF_UNTIL, c->valid_until_s);
    memcpy(buf + OFF_ISSUER, c->issuer, SEC_HASHED_ID_BYTES);
    memcpy(buf + OFF_KEY, c->public_key, SEC_POINT_BYTES);
    memcpy(buf + OFF_SIG, c->signature, SEC_SIG_BYTES);
    return SEC_CERT_BYTES;
}

int sec_cert_valid_at(const sec_cert_t *c, int64_t now_s)
{
    return now_s >= (int64_t)c->valid_from_s && now_s < (int64_t)c->valid_until_s;
}
