/* The security trailer appended to a signed over-the-air message, in the
 * manner of the ETSI TS 103 097 secured packet (header fields, then the
 * signature in a trailer). The payload stays first and untouched, so a reader
 * that does not check signatures (lcm-echo, log tools) still decodes it.
 *
 *   payload (the encoded inner LCM message)
 *   off len field
 *     0   1 signer kind      1 = digest (HashedId8), 2 = whole certificate
 *     1   n signer           8 bytes, or SEC_CERT_BYTES
 *   1+n   4 boot_epoch       sender's epoch (uint32), new at every start
 *   5+n   4 seq              per-epoch message counter (uint32)
 *   9+n   8 gen_time_us      generation time, wall clock (int64, us)
 *  17+n  64 signature        ECDSA P-256, r || s
 *  81+n   2 trailer_len      bytes of the trailer, these 3 included (uint16)
 *  83+n   1 magic            0xC5
 *
 * The signature covers a domain tag, the envelope's sender and receiver ids,
 * the payload and the trailer up to the signature (sec_wire_digest_parts). */
#ifndef SEC_WIRE_H
#define SEC_WIRE_H

#include <stddef.h>
#include <stdint.h>

#include "sec_limits.h"

#define SEC_WIRE_MAGIC       0xC5
#define SEC_SIGNER_DIGEST    1
#define SEC_SIGNER_CERT      2
#define SEC_WIRE_FIXED       (1 + 4 + 4 + 8 + SEC_SIG_BYTES + 2 + 1)
#define SEC_TRAILER_DIGEST   (SEC_WIRE_FIXED + SEC_HASHED_ID_BYTES)
#define SEC_TRAILER_CERT     (SEC_WIRE_FIXED + SEC_CERT_BYTES)

typedef struct {
    uint8_t signer_kind;
    const uint8_t *signer;     /* into the buffer: 8 or SEC_CERT_BYTES bytes */
    uint32_t boot_epoch, seq;
    int64_t gen_time_us;
    const uint8_t *signature;  /* into the buffer */
    size_t payload_len;        /* bytes before the trailer */
    size_t signed_len;         /* payload + trailer up to the signature */
} sec_wire_t;

/* Finds and parses the trailer at the end of buf. Returns 0, or
 * CP_ERR_DECODE when there is no well-formed trailer. Pointers in w point
 * into buf. */
int sec_wire_parse(const uint8_t *buf, size_t len, sec_wire_t *w);

/* Appends a trailer with a zero signature after len payload bytes; returns
 * the new length (or CP_ERR_FULL), and where the signature goes in *sig_off.
 * signer is 8 digest bytes or a SEC_CERT_BYTES certificate. */
int sec_wire_append(uint8_t *buf, size_t len, size_t cap, uint8_t signer_kind, const uint8_t *signer,
                    uint32_t boot_epoch, uint32_t seq, int64_t gen_time_us, size_t *sig_off);

/* The bytes a signature covers, as parts for one SHA-256: the domain tag,
 * the 8-byte binding of sender and receiver ids (kept in binding), and
 * buf[0 .. signed_len). Returns the number of parts (3). */
int sec_wire_digest_parts(const uint8_t *buf, size_t signed_len, int32_t src_id, int32_t dst_id,
                          uint8_t binding[8], const void *parts[3], size_t lens[3]);

#endif
