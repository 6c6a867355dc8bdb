/* Sizes and capacities of the security layer (obu/sec). Wire sizes are fixed:
 * every field has one length, so parsing is a bounds check per field and no
 * length in a message can make the parser read past its buffer. */
#ifndef SEC_LIMITS_H
#define SEC_LIMITS_H

#define SEC_HASHED_ID_BYTES 8    /* certificate digest, as 1609.2's HashedId8 */
#define SEC_POINT_BYTES     33   /* compressed P-256 public key: 0x02|0x03, x */
#define SEC_SIG_BYTES       64   /* ECDSA P-256 signature: r || s, big-endian */
#define SEC_DIGEST_BYTES    32   /* SHA-256 */
#define SEC_CERT_BYTES      119  /* encoded certificate (sec_cert.h) */
#define SEC_MAX_CERTS       64   /* verified certificates cached per receiver */
#define SEC_MAX_SENDERS     128  /* replay windows kept per receiver */
#define SEC_REPLAY_WINDOW   64   /* sequence numbers tracked below the highest */

_Static_assert(SEC_REPLAY_WINDOW == 64, "the replay window is one uint64_t bitmap");
_Static_assert(SEC_CERT_BYTES == 1 + 1 + 4 + 4 + 4 + SEC_HASHED_ID_BYTES + SEC_POINT_BYTES + SEC_SIG_BYTES,
               "certificate layout (sec_cert.h)");

#endif
