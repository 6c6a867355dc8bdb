/* Fragments covered by a signed per-frame manifest (docs/security.md).
 *
 * A helper signs one frame_manifest_t per frame (with the OTA security
 * trailer, cp_sec.h) listing the digest of every fragment it will send; the
 * fragments themselves carry no signature. The ego keeps the latest verified
 * manifest of each helper and accepts a fragment only when its digest is
 * listed: a fragment without a manifest counts as unsigned, one whose
 * digest differs (tampered or injected) as a bad signature.
 *
 * The digest of a fragment: the first CP_FRAME_MANIFEST_T_HASH_BYTES bytes
 * of the SHA-256 of its LCM encoding with utime and grant_seq zeroed (the
 * two fields that change between the manifest and the send). Fixed tables,
 * no allocation. */
#ifndef SEC_MANIFEST_H
#define SEC_MANIFEST_H

#include <stdint.h>

#include "cp_frame_fragment_t.h"
#include "cp_frame_manifest_t.h"
#include "cp_limits.h"
#include "cp_sec.h"

#define SEC_MANIFEST_HELPERS CP_MAX_HELPERS   /* helpers whose latest manifest the ego keeps */
#define SEC_MANIFEST_DIGEST  CP_FRAME_MANIFEST_T_HASH_BYTES

_Static_assert(CP_FRAME_MANIFEST_T_MAX_HASHES * CP_FRAME_MANIFEST_T_HASH_BYTES ==
                   (int)sizeof(((cp_frame_manifest_t *)0)->hashes),
               "manifest digest array");
_Static_assert(SEC_MANIFEST_DIGEST <= SEC_DIGEST_BYTES, "a manifest digest is a truncated SHA-256");

/* Encoding scratch for digests (a fragment and its encoding). */
typedef struct {
    cp_frame_fragment_t frag;
    uint8_t enc[CP_OTA_MAX_BYTES];
} manifest_scratch_t;

typedef struct {
    int32_t src_id;                 /* -1 = free */
    int64_t frame_id;
    int frag_count;
    int64_t last_ns;
    uint8_t have[CP_MAX_FRAGMENTS];
    uint8_t digest[CP_MAX_FRAGMENTS][SEC_MANIFEST_DIGEST];
} manifest_entry_t;

typedef struct {
    manifest_entry_t e[SEC_MANIFEST_HELPERS];
    int64_t parts_kept, parts_invalid;
} manifest_book_t;

/* The digest of fragment f. Returns 0 or a negative cp_err_t. */
int manifest_digest(sec_ctx_t *s, manifest_scratch_t *x, const cp_frame_fragment_t *f,
                    uint8_t out[SEC_MANIFEST_DIGEST]);
/* Starts part `part` of a manifest for the frame of f (f's src, dst, frame
 * and count); its digests are then set with manifest_put. */
void manifest_start(cp_frame_manifest_t *m, const cp_frame_fragment_t *f, int part, int64_t now_wall_us);
/* Puts fragment index k's digest into its part; returns 0, or
 * CP_ERR_RANGE when k is not in this part. */
int manifest_put(cp_frame_manifest_t *m, int k, const uint8_t d[SEC_MANIFEST_DIGEST]);
/* Parts a frame of n fragments needs. */
int manifest_parts(int n);

void manifest_book_init(manifest_book_t *b);
/* Keeps a verified manifest part (a newer frame of its helper replaces the
 * older one; the helper silent longest makes room). Returns 0, or
 * CP_ERR_DECODE for a part with impossible counts. */
int manifest_book_add(manifest_book_t *b, const cp_frame_manifest_t *m, int64_t now_ns);
/* SEC_OK when f's digest is in its helper's manifest; SEC_REJ_UNSIGNED when
 * no manifest covers it; SEC_REJ_BAD_SIGNATURE when the digest or the count
 * differs. */
sec_verdict_t manifest_book_check(const manifest_book_t *b, sec_ctx_t *s, manifest_scratch_t *x,
                                  const cp_frame_fragment_t *f);

#endif
