/* The one place that knows the signature scheme: ECDSA over NIST P-256 with
 * SHA-256 (FIPS 186-4), through OpenSSL 3's EVP interface. Everything above
 * it handles opaque keys, 32-byte digests and 64-byte r || s signatures, so
 * another scheme (or a hardware security module) replaces this file only.
 *
 * Allocation: creating a key allocates (once per certificate learnt, at
 * start for the own key); signing, verifying and hashing reuse contexts made
 * then, and what OpenSSL allocates inside one call it frees before returning
 * (tools/bench/sec.sh counts it). */
#ifndef SEC_CRYPTO_H
#define SEC_CRYPTO_H

#include <stddef.h>
#include <stdint.h>

#include "sec_limits.h"

typedef struct sec_key sec_key_t;     /* a public key, or a key pair */
typedef struct sec_hasher sec_hasher_t;

sec_hasher_t *sec_hasher_new(void);
void sec_hasher_free(sec_hasher_t *h);
/* SHA-256 of the concatenation of n parts. Returns 0 or CP_ERR_STATE. */
int sec_sha256(sec_hasher_t *h, const void *const parts[], const size_t lens[], int n,
               uint8_t out[SEC_DIGEST_BYTES]);

/* A verifying key from a compressed point; NULL if the point is not on the
 * curve. */
sec_key_t *sec_key_from_point(const uint8_t point[SEC_POINT_BYTES]);
/* A fresh key pair. */
sec_key_t *sec_key_generate(void);
/* A key pair from / to a PEM (PKCS#8) file; the file is written mode 0600. */
sec_key_t *sec_key_load_pem(const char *path);
int sec_key_save_pem(const sec_key_t *k, const char *path);
/* The compressed public point of a key. Returns 0 or CP_ERR_STATE. */
int sec_key_point(const sec_key_t *k, uint8_t point[SEC_POINT_BYTES]);
void sec_key_free(sec_key_t *k);

/* Signs a digest with a key pair. Returns 0 or CP_ERR_STATE. */
int sec_sign_digest(sec_key_t *k, const uint8_t digest[SEC_DIGEST_BYTES], uint8_t sig[SEC_SIG_BYTES]);
/* 1 if sig is a valid signature of digest under k, else 0. */
int sec_verify_digest(sec_key_t *k, const uint8_t digest[SEC_DIGEST_BYTES],
                      const uint8_t sig[SEC_SIG_BYTES]);

/* DER <-> r || s, exposed for the tests and the fuzz target. der_to_raw
 * returns 0 or CP_ERR_DECODE; raw_to_der returns the DER length (<= 72). */
int sec_sig_der_to_raw(const uint8_t *der, size_t len, uint8_t raw[SEC_SIG_BYTES]);
int sec_sig_raw_to_der(const uint8_t raw[SEC_SIG_BYTES], uint8_t der[72]);

#endif
