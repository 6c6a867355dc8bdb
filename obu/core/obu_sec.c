#include "obu_sec.h"

#include <string.h>

#include "cp_ego_cycle_t.h"
#include "cp_err.h"
#include "cp_log.h"
#include "obu_ctx.h"
#include "obu_events.h"
#include "obu_tx.h"
#include "ota.h"

_Static_assert(SEC_N_CAUSES == CP_EGO_CYCLE_T_SEC_CAUSES, "ego_cycle_t.sec_rejected has one entry per cause");

int obu_sec_init(obu_ctx_t *c)
{
    obu_sec_t *s = &c->sec;
    char err[300];
    memset(s, 0, sizeof *s);
    manifest_book_init(&s->book);
    if (!c->cfg.sec_enable)
        return CP_OK;
    sec_config_t sc = {.dir = c->cfg.sec_dir,
                       .freshness_us = c->cfg.sec_freshness_ms * 1000,
                       .cert_period_us = c->cfg.sec_cert_period_ms * 1000};
    int rc = sec_init(&s->ctx, &sc, c->id, c->now.wall_us, err, sizeof err);
    if (rc != CP_OK) {
        CP_ERROR(OBU_EV_SEC_START, "%s", err);
        sec_fini(&s->ctx);
        return rc;
    }
    s->on = 1;
    CP_INFO(OBU_EV_SEC_START, "security on: keys from %s, freshness %lld ms, epoch %u", c->cfg.sec_dir,
            (long long)c->cfg.sec_freshness_ms, (unsigned)s->ctx.epoch);
    return CP_OK;
}

void obu_sec_fini(obu_ctx_t *c)
{
    if (c->sec.on)
        sec_fini(&c->sec.ctx);
    c->sec.on = 0;
}

int obu_sec_seal(obu_ctx_t *c, int32_t dst, const uint8_t *inner, int len, int with_cert,
                 const uint8_t **out, int *out_len)
{
    obu_sec_t *s = &c->sec;
    *out = inner;
    *out_len = len;
    if (!s->on || ota_kind(inner, len) == OTA_FRAGMENT)
        return CP_OK;
    if (len < 0 || len > (int)sizeof s->buf)
        return CP_ERR_FULL;
    memcpy(s->buf, inner, (size_t)len);
    int n = sec_sign(&s->ctx, dst, s->buf, len, (int)sizeof s->buf, c->now.wall_us, with_cert);
    if (n < 0)
        return n;
    *out = s->buf;
    *out_len = n;
    return CP_OK;
}

/* One warning per power of two of a cause's count: a flood cannot flood the log. */
static void rejected(obu_ctx_t *c, sec_verdict_t v, const char *what, int32_t src)
{
    int64_t n = c->sec.ctx.cnt.rejected[v];
    if ((n & (n - 1)) == 0)
        CP_WARN(OBU_EV_SEC_REJECT, "%s from %d rejected: %s (%lld so far)", what, src, sec_verdict_name(v),
                (long long)n);
}

int64_t obu_sec_heard_at(const obu_ctx_t *c, int64_t recv_utime)
{
    int64_t now = c->now.wall_us;
    return recv_utime > 0 && recv_utime <= now && now - recv_utime < OBU_SEC_RX_LAG_US ? recv_utime : now;
}

int obu_sec_open(obu_ctx_t *c, const cp_ota_packet_t *p, int64_t rx_wall_us, int *len)
{
    *len = p->len;
    if (!c->sec.on)
        return 1;
    ota_kind_t kind = ota_kind(p->data, p->len);
    if (kind == OTA_FRAGMENT)
        return 1;
    sec_verdict_t v = sec_verify(&c->sec.ctx, p->src_id, p->dst_id, p->data, p->len, rx_wall_us, len);
    if (v == SEC_OK)
        return 1;
    rejected(c, v, ota_kind_name(kind), p->src_id);
    return 0;
}

static void count(obu_ctx_t *c, sec_verdict_t v, const cp_frame_fragment_t *f)
{
    if (v == SEC_OK) {
        c->sec.ctx.cnt.accepted++;
        return;
    }
    c->sec.ctx.cnt.rejected[v]++;
    rejected(c, v, "fragment", f->src_id);
}

int obu_sec_fragment(obu_ctx_t *c, const cp_frame_fragment_t *f)
{
    obu_sec_t *s = &c->sec;
    if (!s->on)
        return 1;
    sec_verdict_t v = manifest_book_check(&s->book, &s->ctx, &s->scratch, f);
    if (v != SEC_REJ_UNSIGNED) {
        count(c, v, f);
        return v == SEC_OK;
    }
    /* No manifest yet: wait for it (the oldest waiting fragment makes room). */
    obu_sec_pending_t *slot = NULL;
    for (int i = 0; i < OBU_SEC_PENDING; i++) {
        obu_sec_pending_t *q = &s->pending[i];
        if (!q->used) {
            slot = q;
            break;
        }
        if (!slot || q->rx_ns < slot->rx_ns)
            slot = q;
    }
    if (slot->used) {
        s->pending_expired++;
        count(c, SEC_REJ_UNSIGNED, &slot->f);
    }
    slot->used = 1;
    slot->rx_ns = c->now.mono_ns;
    slot->f = *f;
    return 0;
}

void obu_sec_manifest(obu_ctx_t *c, const cp_frame_manifest_t *m,
                      void (*deliver)(void *ctx, const cp_frame_fragment_t *f), void *ctx)
{
    obu_sec_t *s = &c->sec;
    if (manifest_book_add(&s->book, m, c->now.mono_ns) != CP_OK)
        return;
    for (int i = 0; i < OBU_SEC_PENDING; i++) {
        obu_sec_pending_t *q = &s->pending[i];
        if (!q->used || q->f.src_id != m->src_id || q->f.frame_id != m->frame_id)
            continue;
        sec_verdict_t v = manifest_book_check(&s->book, &s->ctx, &s->scratch, &q->f);
        if (v == SEC_REJ_UNSIGNED)
            continue;     /* in another part, still to come */
        q->used = 0;
        count(c, v, &q->f);
        if (v == SEC_OK) {
            s->pending_released++;
            deliver(ctx, &q->f);
        }
    }
}

void obu_sec_poll(obu_ctx_t *c)
{
    obu_sec_t *s = &c->sec;
    if (!s->on)
        return;
    for (int i = 0; i < OBU_SEC_PENDING; i++) {
        obu_sec_pending_t *q = &s->pending[i];
        if (q->used && c->now.mono_ns - q->rx_ns > OBU_SEC_PENDING_NS) {
            q->used = 0;
            s->pending_expired++;
            count(c, SEC_REJ_UNSIGNED, &q->f);
        }
    }
}

int obu_sec_send_manifest(obu_ctx_t *c, int n, void (*fill)(void *ctx, int k, cp_frame_fragment_t *f),
                          void *ctx, cp_frame_fragment_t *scratch)
{
    obu_sec_t *s = &c->sec;
    if (!s->on || n <= 0)
        return 0;
    int air = 0;
    int64_t certs = s->ctx.cnt.certs_sent;
    for (int part = 0; part < manifest_parts(n); part++) {
        fill(ctx, 0, scratch);
        manifest_start(&s->manifest, scratch, part, c->now.wall_us);
        int32_t dst = scratch->dst_id;
        for (int k = s->manifest.first_index; k < s->manifest.first_index + s->manifest.n_hashes; k++) {
            uint8_t d[SEC_MANIFEST_DIGEST];
            fill(ctx, k, scratch);
            int rc = manifest_digest(&s->ctx, &s->scratch, scratch, d);
            if (rc == CP_OK)
                rc = manifest_put(&s->manifest, k, d);
            if (rc != CP_OK)
                return rc;
        }
        int len = cp_frame_manifest_t_encode(c->tx.inner, 0, (int)sizeof c->tx.inner, &s->manifest);
        if (len < 0)
            return CP_ERR_FULL;
        int rc = obu_tx_send(c, dst, c->tx.inner, len, len);
        if (rc != CP_OK)
            return rc;
        air += len + sec_trailer_bytes(s->ctx.cnt.certs_sent != certs);
        certs = s->ctx.cnt.certs_sent;
        s->manifests_sent++;
    }
    return air;
}
