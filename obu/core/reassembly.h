/* Reassembly of helper frames at the ego. Fragments arrive in any order, may
 * repeat, may never come. Each stripe is decoded into its frame's buffer on
 * arrival (spreading the cost); a frame closes when all its fragments are
 * in; shortly (REASM_LAST_GRACE_NS) after its last fragment arrived (a
 * helper sends in index order over a first-in first-out sidelink queue, so
 * little can still come; the grace covers reordering); when no
 * fragment of it arrived for idle_ns; when its timeout passes; when a newer
 * frame of the same helper starts; or when the slot is needed for a newer
 * frame. Rows of missing stripes stay mid-grey. Fixed pool of
 * OBU_REASM_SLOTS frames; nothing is allocated.
 *
 * Bounded against a misbehaving sender: frame ids are accepted up to
 * REASM_FRAME_WINDOW ahead of the newest frame closed for that helper, and
 * refused as stale up to REASM_LATE_WINDOW behind it; one outside (a forged
 * INT64_MAX, or a camera that restarted at 0) is refused unless the next
 * frame continues from it, which is recognised as a sequence reset.
 * Opening a frame costs a grey fill and, at close, a re-encode, so new frames
 * are rate-limited per helper (REASM_NEW_FRAMES_PER_S, burst
 * REASM_NEW_FRAME_BURST) before anything is decoded or closed. The per-helper
 * table gives the entry idle longest to a newcomer. */
#ifndef OBU_REASSEMBLY_H
#define OBU_REASSEMBLY_H

#include <stdint.h>

#include "cp_camera_model_t.h"
#include "cp_frame_fragment_t.h"
#include "jpeg_abbrev.h"
#include "jpeg_codec.h"
#include "obu_limits.h"
#include "token_bucket.h"

typedef enum {
    REASM_ACCEPTED = 0,
    REASM_DUPLICATE,      /* fragment already received */
    REASM_STALE,          /* fragment of a frame already closed */
    REASM_INVALID,        /* index past count, bad geometry, count mismatch */
    REASM_CORRUPT,        /* stripe JPEG did not decode (counted as missing) */
    REASM_OUT_OF_WINDOW,  /* frame id too far from the helper's newest closed frame */
    REASM_RATE            /* a new frame beyond the helper's new-frame rate */
} reasm_status_t;

#define REASM_FRAME_WINDOW     300   /* frame ids ahead: 30 s of a 10 Hz camera */
#define REASM_LATE_WINDOW      8     /* frame ids behind whose fragments are late, not a restart */
#define REASM_NEW_FRAMES_PER_S 30    /* three times the camera rate */
#define REASM_NEW_FRAME_BURST  5

typedef struct {
    int in_use;
    int32_t helper_id;
    int64_t frame_id;
    int64_t capture_utime;
    int64_t grant_seq;
    cp_camera_model_t camera;
    int64_t first_rx_ns;
    int64_t last_rx_ns;
    int got_last;               /* the highest index arrived */
    int frag_count;
    int n_received;
    int width, height;
    uint8_t received[CP_MAX_FRAGMENTS];
    int16_t stripe_y[CP_MAX_FRAGMENTS];
    int16_t stripe_h[CP_MAX_FRAGMENTS];
    uint8_t rgb[OBU_MAX_FRAME_W * OBU_MAX_FRAME_H * 3];
} reasm_frame_t;

#define REASM_LAST_GRACE_NS (20 * 1000000LL)

typedef void (*reasm_done_fn)(void *ctx, const reasm_frame_t *f, int64_t now_ns);

typedef struct {
    int32_t helper_id;          /* -1 free */
    int64_t last_closed;        /* newest frame id closed for this helper */
    int have_closed;            /* last_closed is set */
    int have_candidate;         /* an out-of-window frame id that a reset may start from */
    int64_t candidate;
    int64_t last_ns;            /* last fragment (the idle-longest entry goes to a newcomer) */
    token_bucket_t new_frames;  /* new-frame rate */
} reasm_helper_t;

typedef struct {
    reasm_frame_t slot[OBU_REASM_SLOTS];
    reasm_helper_t helpers[CP_MAX_VEHICLES];
    int64_t timeout_ns;
    int64_t idle_ns;
    reasm_done_fn done;
    void *done_ctx;
    jpeg_codec_t *codec;
    uint8_t stripe_rgb[OBU_MAX_FRAME_W * 64 * 3]; /* decode scratch: one stripe */
    uint8_t stripe_jpeg[CP_FRAG_MAX_PAYLOAD + JPEG_TABLES_MAX]; /* with its tables back */
    jpeg_tables_t tables;
    /* counters */
    int64_t accepted, duplicates, stale, invalid, corrupt, evicted, closed_whole, closed_partial;
    int64_t out_of_window, resets, rate_limited, helpers_evicted;
} reasm_t;

void reasm_init(reasm_t *r, jpeg_codec_t *codec, int64_t timeout_ns, int64_t idle_ns, reasm_done_fn done,
                void *ctx);
reasm_status_t reasm_fragment(reasm_t *r, const cp_frame_fragment_t *f, int64_t now_ns);
/* Closes frames whose timeout or idle time passed. */
void reasm_poll(reasm_t *r, int64_t now_ns);
/* Earliest time a frame times out (INT64_MAX if none). */
int64_t reasm_next_deadline(const reasm_t *r);
/* Fraction of image rows missing in a frame. */
double reasm_missing_fraction(const reasm_frame_t *f);

#endif
