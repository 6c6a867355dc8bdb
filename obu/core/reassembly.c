#include "reassembly.h"

#include <string.h>

#define GREY 128
#define MAX_STRIPE_ROWS 64

void reasm_init(reasm_t *r, jpeg_codec_t *codec, int64_t timeout_ns, int64_t idle_ns, reasm_done_fn done,
                void *ctx)
{
    r->idle_ns = idle_ns;
    for (int i = 0; i < OBU_REASM_SLOTS; i++)   /* not the frame buffers: open_frame fills them */
        r->slot[i].in_use = 0;
    memset(r->helpers, 0, sizeof r->helpers);
    for (int i = 0; i < CP_MAX_VEHICLES; i++)
        r->helpers[i].helper_id = -1;
    r->timeout_ns = timeout_ns;
    r->done = done;
    r->done_ctx = ctx;
    r->codec = codec;
    r->accepted = r->duplicates = r->stale = r->invalid = r->corrupt = 0;
    r->evicted = r->closed_whole = r->closed_partial = 0;
    r->out_of_window = r->resets = r->rate_limited = r->helpers_evicted = 0;
    memset(r->tables.len, 0, sizeof r->tables.len);
}

static int helper_has_open_frame(const reasm_t *r, int32_t id)
{
    for (int i = 0; i < OBU_REASM_SLOTS; i++)
        if (r->slot[i].in_use && r->slot[i].helper_id == id)
            return 1;
    return 0;
}

/* The entry of id; with create, a free one or the one idle longest (not
 * one with a frame open). */
static reasm_helper_t *helper_entry(reasm_t *r, int32_t id, int create, int64_t now_ns)
{
    reasm_helper_t *free_e = NULL, *idle = NULL;
    for (int i = 0; i < CP_MAX_VEHICLES; i++) {
        reasm_helper_t *h = &r->helpers[i];
        if (h->helper_id == id)
            return h;
        if (h->helper_id < 0) {
            if (!free_e)
                free_e = h;
        } else if ((!idle || h->last_ns < idle->last_ns) && !helper_has_open_frame(r, h->helper_id)) {
            idle = h;
        }
    }
    if (!create)
        return NULL;
    if (!free_e && idle) {
        r->helpers_evicted++;
        free_e = idle;
    }
    if (free_e) {
        memset(free_e, 0, sizeof *free_e);
        free_e->helper_id = id;
        free_e->last_ns = now_ns;
    }
    return free_e;
}

/* Frame id within the window of the helper's newest closed frame, or a
 * recognised reset. Returns REASM_ACCEPTED, REASM_STALE or
 * REASM_OUT_OF_WINDOW. Differences in unsigned arithmetic: any int64. */
static reasm_status_t check_window(reasm_t *r, reasm_helper_t *h, int64_t frame_id)
{
    if (!h->have_closed)
        return REASM_ACCEPTED;
    if (frame_id <= h->last_closed && (uint64_t)h->last_closed - (uint64_t)frame_id <= REASM_LATE_WINDOW)
        return REASM_STALE;
    if (frame_id > h->last_closed && (uint64_t)frame_id - (uint64_t)h->last_closed <= REASM_FRAME_WINDOW)
        return REASM_ACCEPTED;
    /* Outside the window. A frame that continues from an earlier
     * out-of-window one means the sender's numbering started over. */
    if (h->have_candidate && frame_id > h->candidate &&
        (uint64_t)frame_id - (uint64_t)h->candidate <= REASM_FRAME_WINDOW) {
        h->have_closed = 0;
        h->have_candidate = 0;
        r->resets++;
        return REASM_ACCEPTED;
    }
    h->have_candidate = 1;
    h->candidate = frame_id;
    return REASM_OUT_OF_WINDOW;
}

static void close_frame(reasm_t *r, reasm_frame_t *f, int64_t now_ns)
{
    reasm_helper_t *h = helper_entry(r, f->helper_id, 1, now_ns);
    if (h && (!h->have_closed || f->frame_id > h->last_closed)) {
        h->last_closed = f->frame_id;
        h->have_closed = 1;
    }
    if (f->n_received == f->frag_count)
        r->closed_whole++;
    else
        r->closed_partial++;
    if (r->done)
        r->done(r->done_ctx, f, now_ns);
    f->in_use = 0;
}

static int valid_geometry(const cp_frame_fragment_t *f)
{
    return f->frag_count >= 1 && f->frag_count <= CP_MAX_FRAGMENTS && f->frag_index >= 0 &&
           f->frag_index < f->frag_count && f->width > 0 && f->width <= OBU_MAX_FRAME_W &&
           f->height > 0 && f->height <= OBU_MAX_FRAME_H && f->stripe_y >= 0 && f->stripe_h > 0 &&
           f->stripe_h <= MAX_STRIPE_ROWS && f->stripe_y + f->stripe_h <= f->height &&
           f->payload_len > 0 && f->payload_len <= CP_FRAG_MAX_PAYLOAD;
}

static reasm_frame_t *open_frame(reasm_t *r, const cp_frame_fragment_t *f, int64_t now_ns)
{
    reasm_frame_t *slot = NULL, *oldest = NULL;
    for (int i = 0; i < OBU_REASM_SLOTS; i++) {
        reasm_frame_t *s = &r->slot[i];
        if (!s->in_use) {
            if (!slot)
                slot = s;
        } else if (!oldest || s->first_rx_ns < oldest->first_rx_ns) {
            oldest = s;
        }
    }
    if (!slot) {            /* pool full: the oldest frame closes with what it has */
        r->evicted++;
        close_frame(r, oldest, now_ns);
        slot = oldest;
    }
    slot->in_use = 1;
    slot->helper_id = f->src_id;
    slot->frame_id = f->frame_id;
    slot->capture_utime = f->capture_utime;
    slot->grant_seq = f->grant_seq;
    slot->camera = f->camera;
    slot->first_rx_ns = now_ns;
    slot->last_rx_ns = now_ns;
    slot->got_last = 0;
    slot->frag_count = f->frag_count;
    slot->n_received = 0;
    slot->width = f->width;
    slot->height = f->height;
    memset(slot->received, 0, sizeof slot->received);
    memset(slot->stripe_y, 0, sizeof slot->stripe_y);
    memset(slot->stripe_h, 0, sizeof slot->stripe_h);
    memset(slot->rgb, GREY, (size_t)f->width * (size_t)f->height * 3u);
    return slot;
}

reasm_status_t reasm_fragment(reasm_t *r, const cp_frame_fragment_t *f, int64_t now_ns)
{
    if (!valid_geometry(f)) {
        r->invalid++;
        return REASM_INVALID;
    }
    reasm_helper_t *h = helper_entry(r, f->src_id, 1, now_ns);
    if (!h) {                              /* every entry has a frame open: not a new helper now */
        r->rate_limited++;
        return REASM_RATE;
    }
    h->last_ns = now_ns;
    reasm_frame_t *fr = NULL;
    for (int i = 0; i < OBU_REASM_SLOTS && !fr; i++)
        if (r->slot[i].in_use && r->slot[i].helper_id == f->src_id && r->slot[i].frame_id == f->frame_id)
            fr = &r->slot[i];
    if (!fr) {
        /* A new frame: its id must be in the window, and the helper within
         * its new-frame rate, before anything is closed or decoded. */
        reasm_status_t w = check_window(r, h, f->frame_id);
        if (w == REASM_STALE) {
            r->stale++;
            return REASM_STALE;
        }
        if (w == REASM_OUT_OF_WINDOW) {
            r->out_of_window++;
            return REASM_OUT_OF_WINDOW;
        }
        if (!token_bucket_take(&h->new_frames, REASM_NEW_FRAMES_PER_S, REASM_NEW_FRAME_BURST, now_ns)) {
            r->rate_limited++;
            return REASM_RATE;
        }
        for (int i = 0; i < OBU_REASM_SLOTS; i++) {
            reasm_frame_t *s = &r->slot[i];
            if (s->in_use && s->helper_id == f->src_id && s->frame_id < f->frame_id)
                close_frame(r, s, now_ns);     /* the helper moved on to a newer frame */
        }
    }
    if (fr && (fr->frag_count != f->frag_count || fr->width != f->width || fr->height != f->height)) {
        r->invalid++;
        return REASM_INVALID;
    }
    if (fr && fr->received[f->frag_index]) {
        r->duplicates++;
        return REASM_DUPLICATE;
    }
    if (!fr)
        fr = open_frame(r, f, now_ns);
    int w = 0, hgt = 0;
    int n = jpeg_restore(&r->tables, r->codec, f->jpeg_quality, f->payload, f->payload_len,
                         r->stripe_jpeg, (int)sizeof r->stripe_jpeg);
    int rc = n < 0 ? n
                   : jpeg_decode(r->codec, r->stripe_jpeg, n, 1, r->stripe_rgb, OBU_MAX_FRAME_W,
                                 MAX_STRIPE_ROWS, &w, &hgt);
    fr->stripe_y[f->frag_index] = f->stripe_y;
    fr->stripe_h[f->frag_index] = f->stripe_h;
    fr->last_rx_ns = now_ns;
    if (rc != 0 || w != f->width || hgt != f->stripe_h) {
        r->corrupt++;                      /* the hole stays grey */
        return REASM_CORRUPT;
    }
    memcpy(fr->rgb + (size_t)f->stripe_y * (size_t)f->width * 3u, r->stripe_rgb,
           (size_t)w * (size_t)hgt * 3u);
    fr->received[f->frag_index] = 1;
    fr->n_received++;
    r->accepted++;
    if (f->frag_index == fr->frag_count - 1)
        fr->got_last = 1;
    if (fr->n_received == fr->frag_count)
        close_frame(r, fr, now_ns);
    return REASM_ACCEPTED;
}

static int64_t close_time(const reasm_t *r, const reasm_frame_t *f)
{
    int64_t idle = f->got_last && REASM_LAST_GRACE_NS < r->idle_ns ? REASM_LAST_GRACE_NS : r->idle_ns;
    int64_t a = f->first_rx_ns + r->timeout_ns, b = f->last_rx_ns + idle;
    return a < b ? a : b;
}

void reasm_poll(reasm_t *r, int64_t now_ns)
{
    for (int i = 0; i < OBU_REASM_SLOTS; i++)
        if (r->slot[i].in_use && now_ns >= close_time(r, &r->slot[i]))
            close_frame(r, &r->slot[i], now_ns);
}

int64_t reasm_next_deadline(const reasm_t *r)
{
    int64_t t = INT64_MAX;
    for (int i = 0; i < OBU_REASM_SLOTS; i++)
        if (r->slot[i].in_use && close_time(r, &r->slot[i]) < t)
            t = close_time(r, &r->slot[i]);
    return t;
}

double reasm_missing_fraction(const reasm_frame_t *f)
{
    if (f->height <= 0)
        return 1.0;
    /* Rows of missing stripes: stripes we never saw have unknown geometry,
     * so count the received rows and take the rest as missing. */
    long got = 0;
    for (int k = 0; k < f->frag_count; k++)
        if (f->received[k])
            got += f->stripe_h[k];
    double m = 1.0 - (double)got / (double)f->height;
    return m < 0.0 ? 0.0 : m;
}
