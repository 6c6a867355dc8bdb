/* Authenticated over-the-air messages: the narrow interface the OBU uses.
 *
 * A sender appends a trailer (sec_wire.h) to the encoded message: its
 * certificate or the certificate's HashedId8, its boot epoch and sequence
 * number, the generation time and an ECDSA P-256 signature that also binds
 * the envelope's sender and receiver ids. A receiver accepts a message only
 * if the trailer parses, the generation time is within the freshness window,
 * the signer's certificate was issued by the project CA, is valid now and
 * names the envelope's sender, the signature verifies, and the (epoch,
 * sequence) pair was not seen before; otherwise it names one cause.
 *
 * Keys and certificates come from files (tools/sec_keys.sh makes them);
 * certificates of other vehicles are learnt from the air (a sender includes
 * its whole certificate every cert_period_us and in every control message)
 * and cached after their CA signature verified. All tables are fixed; after
 * sec_init only learning a new certificate allocates (its OpenSSL key). */
#ifndef CP_SEC_H
#define CP_SEC_H

#include <stddef.h>
#include <stdint.h>

#include "sec_cert.h"
#include "sec_crypto.h"
#include "sec_limits.h"
#include "sec_replay.h"

typedef enum {
    SEC_OK = 0,
    SEC_REJ_UNSIGNED,        /* no well-formed security trailer */
    SEC_REJ_BAD_SIGNATURE,   /* the signature does not verify: forged or tampered */
    SEC_REJ_UNKNOWN_SIGNER,  /* certificate unknown, not from the CA, expired, or not the sender's */
    SEC_REJ_STALE,           /* generation time outside the freshness window */
    SEC_REJ_REPLAYED,        /* (epoch, sequence) already seen or older */
    SEC_N_VERDICTS
} sec_verdict_t;

#define SEC_N_CAUSES (SEC_N_VERDICTS - 1)   /* rejection causes, SEC_REJ_UNSIGNED.. */

typedef struct {
    const char *dir;          /* ca.cert, <id>.key.pem, <id>.cert */
    int64_t freshness_us;     /* <= 200 ms */
    int64_t cert_period_us;   /* whole certificate at most this often, 0 = always */
} sec_config_t;

typedef struct {
    int64_t signed_msgs, accepted;
    int64_t rejected[SEC_N_VERDICTS];   /* by verdict; [SEC_OK] unused */
    int64_t certs_learnt, cert_evictions, certs_sent;
} sec_counters_t;

typedef struct {
    int used;
    uint8_t digest[SEC_HASHED_ID_BYTES];
    sec_cert_t cert;
    sec_key_t *key;
    int64_t last_used_us;
} sec_cert_slot_t;

typedef struct {
    int32_t self_id;
    int64_t freshness_us, cert_period_us;
    sec_hasher_t *hasher;
    sec_key_t *own_key;
    uint8_t own_cert[SEC_CERT_BYTES];
    uint8_t own_digest[SEC_HASHED_ID_BYTES];
    sec_cert_t ca;
    uint8_t ca_digest[SEC_HASHED_ID_BYTES];
    sec_key_t *ca_key;
    uint32_t epoch, seq;
    int64_t last_cert_us;
    sec_cert_slot_t certs[SEC_MAX_CERTS];
    sec_replay_t replay;
    sec_counters_t cnt;
} sec_ctx_t;

/* Loads the CA certificate and the own key and certificate from cfg->dir and
 * checks them (the certificate names self_id, is signed by the CA, is valid
 * now and holds the key's public point). The boot epoch is the wall clock in
 * ms. Returns 0 or a negative cp_err_t with a reason in err. */
int sec_init(sec_ctx_t *s, const sec_config_t *cfg, int32_t self_id, int64_t now_wall_us, char *err,
             size_t errlen);
void sec_fini(sec_ctx_t *s);

/* Appends the trailer to the len-byte message in buf (capacity cap) and
 * signs it for dst_id; with_cert forces the whole certificate in. Returns
 * the new length, or CP_ERR_FULL / CP_ERR_STATE. */
int sec_sign(sec_ctx_t *s, int32_t dst_id, uint8_t *buf, int len, int cap, int64_t now_wall_us,
             int with_cert);
/* Checks a message claimed by src_id for dst_id. On SEC_OK *payload_len is
 * the length of the message without its trailer. Counts every verdict. */
sec_verdict_t sec_verify(sec_ctx_t *s, int32_t src_id, int32_t dst_id, const uint8_t *buf, int len,
                         int64_t now_wall_us, int *payload_len);

/* Bytes sec_sign adds (with or without the whole certificate). */
int sec_trailer_bytes(int with_cert);
/* 8-byte truncated SHA-256 of the concatenated parts (fragment manifests). */
int sec_digest8(sec_ctx_t *s, const void *const parts[], const size_t lens[], int n,
                uint8_t out[SEC_HASHED_ID_BYTES]);
const char *sec_verdict_name(sec_verdict_t v);

/* Reads a certificate file (exactly SEC_CERT_BYTES bytes) and parses it.
 * Returns 0, CP_ERR_IO or CP_ERR_DECODE. */
int sec_cert_read_file(const char *path, uint8_t buf[SEC_CERT_BYTES], sec_cert_t *c);
/* The HashedId8 of an encoded certificate (low-order 8 bytes of its SHA-256). */
int sec_cert_digest(sec_hasher_t *h, const uint8_t cert[SEC_CERT_BYTES], uint8_t out[SEC_HASHED_ID_BYTES]);
/* Checks an issuer's signature on an encoded certificate. 1 valid, else 0. */
int sec_cert_check_signature(sec_hasher_t *h, sec_key_t *issuer, const uint8_t cert[SEC_CERT_BYTES]);
/* Signs the first SEC_CERT_TBS_BYTES of cert in place. */
int sec_cert_sign(sec_hasher_t *h, sec_key_t *issuer, uint8_t cert[SEC_CERT_BYTES]);
/* Issues a certificate for subject_key: a root (kind SEC_CERT_ROOT, subject
 * -1, issuer_id NULL, issuer == subject_key) or a vehicle's. Returns 0 or a
 * negative cp_err_t. */
int sec_cert_issue(sec_hasher_t *h, sec_key_t *issuer, const uint8_t *issuer_id, sec_key_t *subject_key,
                   uint8_t kind, int32_t subject, uint32_t valid_from_s, uint32_t valid_until_s,
                   uint8_t out[SEC_CERT_BYTES]);

#endif
