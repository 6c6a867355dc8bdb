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
    for (int i = 0; i < CP_MAX_VEHICLES; i++) {
        r->helpers[i].helper_id = -1;
        r->helpers[i].last_closed = -1;
    }
    r->timeout_ns = timeout_ns;
    r->done = done;
    r->done_ctx = ctx;
    r->codec = codec;
    r->accepted = r->duplicates = r->stale = r->invalid = r->corrupt = 0;
    r->evicted = r->closed_whole = r->closed_partial = 0;
    memset(r->tables.len, 0, sizeof r->tables.len);
}

static reasm_helper_t *helper_entry(reasm_t *r, int32_t id, int create)
{
    reasm_helper_t *free_e = NULL;
    for (int i = 0; i < CP_MAX_VEHICLES; i++) {
        if (r->helpers[i].helper_id == id)
            return &r->helpers[i];
        if (!free_e && r->helpers[i].helper_id < 0)
            free_e = &r->helpers[i];
    }
    if (create && free_e) {
        free_e->helper_id = id;
        free_e->last_closed = -1;
        return free_e;
    }
    return NULL;
}

static void close_frame(reasm_t *r, reasm_frame_t *f, int64_t now_ns)
{
    reasm_helper_t *h = helper_entry(r, f->helper_id, 1);
    if (h && f->frame_id > h->last_closed)
        h->last_closed = f->frame_id;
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
    reasm_helper_t *h = helper_entry(r, f->src_id, 0);
    if (h && f->frame_id <= h->last_closed) {
        r->stale++;
        return REASM_STALE;
    }
    reasm_frame_t *fr = NULL;
    for (int i = 0; i < OBU_REASM_SLOTS; i++) {
        reasm_frame_t *s = &r->slot[i];
        if (!s->in_use || s->helper_id != f->src_id)
            continue;
        if (s->frame_id == f->frame_id)
            fr = s;
        else if (s->frame_id < f->frame_id)
            close_frame(r, s, now_ns);     /* the helper moved on to a newer frame */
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
