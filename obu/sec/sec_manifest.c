#include "sec_manifest.h"

#include <string.h>

#include "cp_err.h"

int manifest_digest(sec_ctx_t *s, manifest_scratch_t *x, const cp_frame_fragment_t *f,
                    uint8_t out[SEC_MANIFEST_DIGEST])
{
    uint8_t d[SEC_HASHED_ID_BYTES];
    _Static_assert(SEC_MANIFEST_DIGEST == SEC_HASHED_ID_BYTES, "sec_digest8 gives the digest");
    x->frag = *f;
    x->frag.utime = 0;
    x->frag.grant_seq = 0;
    int n = cp_frame_fragment_t_encode(x->enc, 0, (int)sizeof x->enc, &x->frag);
    if (n < 0)
        return CP_ERR_FULL;
    const void *parts[1] = {x->enc};
    size_t lens[1] = {(size_t)n};
    int rc = sec_digest8(s, parts, lens, 1, d);
    if (rc == CP_OK)
        memcpy(out, d, SEC_MANIFEST_DIGEST);
    return rc;
}

int manifest_parts(int n)
{
    return n <= 0 ? 0 : (n + CP_FRAME_MANIFEST_T_MAX_HASHES - 1) / CP_FRAME_MANIFEST_T_MAX_HASHES;
}

void manifest_start(cp_frame_manifest_t *m, const cp_frame_fragment_t *f, int part, int64_t now_wall_us)
{
    memset(m, 0, sizeof *m);
    m->utime = now_wall_us;
    m->src_id = f->src_id;
    m->dst_id = f->dst_id;
    m->frame_id = f->frame_id;
    m->frag_count = f->frag_count;
    m->first_index = (int16_t)(part * CP_FRAME_MANIFEST_T_MAX_HASHES);
    int left = f->frag_count - m->first_index;
    m->n_hashes = (int16_t)(left < 0 ? 0 : left > CP_FRAME_MANIFEST_T_MAX_HASHES ? CP_FRAME_MANIFEST_T_MAX_HASHES : left);
}

int manifest_put(cp_frame_manifest_t *m, int k, const uint8_t d[SEC_MANIFEST_DIGEST])
{
    int i = k - m->first_index;
    if (i < 0 || i >= m->n_hashes)
        return CP_ERR_RANGE;
    memcpy(m->hashes + (size_t)i * SEC_MANIFEST_DIGEST, d, SEC_MANIFEST_DIGEST);
    return CP_OK;
}

void manifest_book_init(manifest_book_t *b)
{
    memset(b, 0, sizeof *b);
    for (int i = 0; i < SEC_MANIFEST_HELPERS; i++)
        b->e[i].src_id = -1;
}

int manifest_book_add(manifest_book_t *b, const cp_frame_manifest_t *m, int64_t now_ns)
{
    if (m->frag_count < 1 || m->frag_count > CP_MAX_FRAGMENTS || m->first_index < 0 || m->n_hashes < 1 ||
        m->n_hashes > CP_FRAME_MANIFEST_T_MAX_HASHES || m->first_index + m->n_hashes > m->frag_count) {
        b->parts_invalid++;
        return CP_ERR_DECODE;
    }
    manifest_entry_t *e = NULL, *victim = NULL;
    for (int i = 0; i < SEC_MANIFEST_HELPERS && !e; i++) {
        manifest_entry_t *x = &b->e[i];
        if (x->src_id == m->src_id)
            e = x;
        else if (!victim || (victim->src_id >= 0 && (x->src_id < 0 || x->last_ns < victim->last_ns)))
            victim = x;
    }
    if (e && m->frame_id < e->frame_id) {     /* an older frame's manifest: keep the newer */
        b->parts_invalid++;
        return CP_ERR_DECODE;
    }
    if (!e || e->frame_id != m->frame_id || e->frag_count != m->frag_count) {
        if (!e)
            e = victim;
        e->src_id = m->src_id;
        e->frame_id = m->frame_id;
        e->frag_count = m->frag_count;
        memset(e->have, 0, sizeof e->have);
    }
    for (int i = 0; i < m->n_hashes; i++) {
        int k = m->first_index + i;
        memcpy(e->digest[k], m->hashes + (size_t)i * SEC_MANIFEST_DIGEST, SEC_MANIFEST_DIGEST);
        e->have[k] = 1;
    }
    e->last_ns = now_ns;
    b->parts_kept++;
    return CP_OK;
}

sec_verdict_t manifest_book_check(const manifest_book_t *b, sec_ctx_t *s, manifest_scratch_t *x,
                                  const cp_frame_fragment_t *f)
{
    const manifest_entry_t *e = NULL;
    for (int i = 0; i < SEC_MANIFEST_HELPERS; i++)
        if (b->e[i].src_id == f->src_id)
            e = &b->e[i];
    if (!e || e->frame_id != f->frame_id || f->frag_index < 0 || f->frag_index >= CP_MAX_FRAGMENTS ||
        !e->have[f->frag_index])
        return SEC_REJ_UNSIGNED;
    if (f->frag_count != e->frag_count)
        return SEC_REJ_BAD_SIGNATURE;
    uint8_t d[SEC_MANIFEST_DIGEST];
    if (manifest_digest(s, x, f, d) != CP_OK || memcmp(d, e->digest[f->frag_index], sizeof d) != 0)
        return SEC_REJ_BAD_SIGNATURE;
    return SEC_OK;
}
