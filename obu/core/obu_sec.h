/* The OBU's use of the over-the-air security layer (obu/sec, docs/security.md):
 * every beacon, Ack, request, grant and frame manifest leaves signed; every
 * received one is verified before it is decoded; fragments are accepted
 * only when the helper's signed manifest of their frame lists their digest.
 * A fragment that arrives before its manifest waits in a small fixed queue
 * (OBU_SEC_PENDING) for up to OBU_SEC_PENDING_NS. Rejections are dropped,
 * counted by cause (sec_ctx_t.cnt, reported in ego_cycle_t) and logged.
 * Off (sec_enable = false) everything passes through unchanged, so the
 * cost of security can be measured against the same code. */
#ifndef OBU_SEC_H
#define OBU_SEC_H

#include <stddef.h>
#include <stdint.h>

#include "cp_frame_fragment_t.h"
#include "cp_frame_manifest_t.h"
#include "cp_limits.h"
#include "cp_ota_packet_t.h"
#include "cp_sec.h"
#include "sec_manifest.h"

#define OBU_SEC_PENDING     64                    /* fragments waiting for their manifest */
#define OBU_SEC_PENDING_NS  (250 * 1000000LL)     /* longer than one grant period and a repeat */

typedef struct {
    int used;
    int64_t rx_ns;
    cp_frame_fragment_t f;
} obu_sec_pending_t;

typedef struct {
    int on;
    sec_ctx_t ctx;
    manifest_book_t book;                         /* ego: verified manifests per helper */
    manifest_scratch_t scratch;
    obu_sec_pending_t pending[OBU_SEC_PENDING];
    cp_frame_manifest_t manifest;                 /* encode / decode scratch */
    uint8_t buf[CP_OTA_MAX_BYTES];                /* a signed message being sent */
    int64_t pending_expired, pending_released, manifests_sent;
} obu_sec_t;

struct obu_ctx;

/* Reads the keys from cfg sec_dir when sec_enable is set. Returns 0 or a
 * negative cp_err_t with the reason logged. */
int obu_sec_init(struct obu_ctx *c);
void obu_sec_fini(struct obu_ctx *c);
/* The bytes to put on the air for an encoded inner message: signed into
 * s->buf (with the whole certificate when with_cert) unless security is off
 * or the message is a fragment; *out and *out_len say what to send.
 * Returns 0 or a negative cp_err_t. */
int obu_sec_seal(struct obu_ctx *c, int32_t dst, const uint8_t *inner, int len, int with_cert,
                 const uint8_t **out, int *out_len);
/* When a packet was heard, for its freshness: LCM's receive stamp (the
 * kernel's, SO_TIMESTAMP, wall clock, out of any sender's reach) when it lies
 * within OBU_SEC_RX_LAG_US before the loop's clock, so a receiver that is
 * busy does not turn honest messages stale; else the loop's clock (memq and
 * tests, whose clock is not the kernel's). */
#define OBU_SEC_RX_LAG_US (1000 * 1000LL)
int64_t obu_sec_heard_at(const struct obu_ctx *c, int64_t recv_utime);
/* Checks a received envelope's inner message heard at rx_wall_us
 * (fragments pass: they are checked against manifests after decoding). 1
 * and the inner length without its trailer in *len when it may be decoded;
 * 0 when it was rejected. */
int obu_sec_open(struct obu_ctx *c, const cp_ota_packet_t *p, int64_t rx_wall_us, int *len);
/* Ego: a decoded fragment. 1 when its manifest covers it; 0 when it was
 * rejected or waits in the queue for its manifest. */
int obu_sec_fragment(struct obu_ctx *c, const cp_frame_fragment_t *f);
/* Ego: a verified manifest part; the fragments it releases from the queue
 * go to deliver(ctx, fragment). */
void obu_sec_manifest(struct obu_ctx *c, const cp_frame_manifest_t *m,
                      void (*deliver)(void *ctx, const cp_frame_fragment_t *f), void *ctx);
/* Ego: drops queued fragments older than OBU_SEC_PENDING_NS (counted unsigned). */
void obu_sec_poll(struct obu_ctx *c);
/* Helper: signs and sends the manifest of a frame whose n fragments
 * fill(ctx, k, f) builds. Returns the air bytes sent, or a negative cp_err_t. */
int obu_sec_send_manifest(struct obu_ctx *c, int n, void (*fill)(void *ctx, int k, cp_frame_fragment_t *f),
                          void *ctx, cp_frame_fragment_t *scratch);

#endif
