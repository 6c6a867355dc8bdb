/* The project's compact certificate, in the manner of IEEE 1609.2 / ETSI
 * TS 103 097 explicit certificates, with one fixed layout (all integers
 * big-endian), SEC_CERT_BYTES long:
 *
 *   off len field
 *     0   1 version        1
 *     1   1 kind           1 = root CA (self-signed), 2 = vehicle
 *     2   4 subject_id     vehicle id (int32), -1 for the CA
 *     6   4 valid_from     seconds since the Unix epoch (uint32)
 *    10   4 valid_until    seconds since the Unix epoch (uint32), > valid_from
 *    14   8 issuer         HashedId8 of the issuer's certificate, zero for the CA
 *    22  33 public_key     compressed P-256 point
 *    55  64 signature      issuer's ECDSA P-256 over SHA-256 of bytes 0..54
 *
 * The HashedId8 of a certificate is the low-order 8 bytes of the SHA-256 of
 * its encoding, as in 1609.2. Parsing is pure (no crypto, no allocation);
 * checking the issuer's signature is sec_crypto's job. */
#ifndef SEC_CERT_H
#define SEC_CERT_H

#include <stddef.h>
#include <stdint.h>

#include "sec_limits.h"

#define SEC_CERT_VERSION   1
#define SEC_CERT_ROOT      1
#define SEC_CERT_VEHICLE   2
#define SEC_CERT_TBS_BYTES (SEC_CERT_BYTES - SEC_SIG_BYTES) /* bytes the issuer signs */

typedef struct {
    uint8_t kind;
    int32_t subject_id;
    uint32_t valid_from_s, valid_until_s;
    uint8_t issuer[SEC_HASHED_ID_BYTES];
    uint8_t public_key[SEC_POINT_BYTES];
    uint8_t signature[SEC_SIG_BYTES];
} sec_cert_t;

/* Parses exactly SEC_CERT_BYTES from buf (len must be at least that).
 * Returns 0, or CP_ERR_DECODE for a short buffer, an unknown version or
 * kind, an empty validity, a CA whose subject is not -1 or a vehicle with a
 * negative id, or a public key that is not a compressed point. */
int sec_cert_parse(const uint8_t *buf, size_t len, sec_cert_t *c);
/* Writes SEC_CERT_BYTES into buf (cap at least that); returns the length or
 * CP_ERR_FULL. */
int sec_cert_encode(const sec_cert_t *c, uint8_t *buf, size_t cap);
/* Whether the certificate is valid at wall time now_s. */
int sec_cert_valid_at(const sec_cert_t *c, int64_t now_s);

#endif
