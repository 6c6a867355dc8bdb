/* The security layer: certificate format, signing and verifying, each
 * rejection cause, the replay window and start-up checks, with keys made
 * for the test in a temporary folder. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cp_err.h"
#include "cp_rng.h"
#include "cp_sec.h"
#include "sec_testpki.h"
#include "sec_wire.h"

#define NOW_US INT64_C(1700000000000000)
#define NOW_S (NOW_US / 1000000)

typedef struct {
    sec_testpki_t pki, rogue;   /* the project's CA, and another one */
    sec_ctx_t a, b, c;          /* vehicles 3, 7 (project) and 9 (project) */
    sec_ctx_t r;                /* vehicle 3 again, certified by the rogue CA */
} fx_t;

static sec_config_t config(const char *dir)
{
    sec_config_t c = {.dir = dir, .freshness_us = 200000, .cert_period_us = 1000000};
    return c;
}

static int setup(void **state)
{
    static fx_t fx;
    int32_t ids[] = {3, 7, 9};
    char err[256];
    memset(&fx, 0, sizeof fx);
    if (sec_testpki_make(&fx.pki, ids, 3, (uint32_t)NOW_S - 100, (uint32_t)NOW_S + 100000) != 0 ||
        sec_testpki_make(&fx.rogue, ids, 1, (uint32_t)NOW_S - 100, (uint32_t)NOW_S + 100000) != 0)
        return -1;
    sec_config_t cp = config(fx.pki.dir), cr = config(fx.rogue.dir);
    if (sec_init(&fx.a, &cp, 3, NOW_US, err, sizeof err) != CP_OK ||
        sec_init(&fx.b, &cp, 7, NOW_US, err, sizeof err) != CP_OK ||
        sec_init(&fx.c, &cp, 9, NOW_US, err, sizeof err) != CP_OK ||
        sec_init(&fx.r, &cr, 3, NOW_US, err, sizeof err) != CP_OK) {
        fprintf(stderr, "setup: %s\n", err);
        return -1;
    }
    *state = &fx;
    return 0;
}

static int teardown(void **state)
{
    fx_t *fx = *state;
    sec_fini(&fx->a);
    sec_fini(&fx->b);
    sec_fini(&fx->c);
    sec_fini(&fx->r);
    sec_testpki_remove(&fx->pki);
    sec_testpki_remove(&fx->rogue);
    return 0;
}

/* Each test starts with fresh receiver state. */
static void reset_receiver(sec_ctx_t *s)
{
    for (int i = 0; i < SEC_MAX_CERTS; i++) {
        sec_key_free(s->certs[i].key);
        s->certs[i].key = NULL;
        s->certs[i].used = 0;
    }
    sec_replay_init(&s->replay, s->freshness_us);
    memset(&s->cnt, 0, sizeof s->cnt);
    s->last_cert_us = INT64_MIN;
}

static int make_msg(sec_ctx_t *s, uint8_t *buf, size_t cap, int32_t dst, int64_t now, int with_cert)
{
    static const char text[] = "an encoded beacon stands in here";
    memcpy(buf, text, sizeof text);
    return sec_sign(s, dst, buf, (int)sizeof text, (int)cap, now, with_cert);
}

static void test_cert_roundtrip_and_rejects(void **state)
{
    fx_t *fx = *state;
    uint8_t b[SEC_CERT_BYTES], e[SEC_CERT_BYTES];
    sec_cert_t c;
    memcpy(b, fx->a.own_cert, sizeof b);
    assert_int_equal(sec_cert_parse(b, sizeof b, &c), CP_OK);
    assert_int_equal(c.subject_id, 3);
    assert_int_equal(c.kind, SEC_CERT_VEHICLE);
    assert_memory_equal(c.issuer, fx->a.ca_digest, SEC_HASHED_ID_BYTES);
    assert_int_equal(sec_cert_encode(&c, e, sizeof e), SEC_CERT_BYTES);
    assert_memory_equal(b, e, sizeof b);
    assert_int_equal(sec_cert_parse(b, sizeof b - 1, &c), CP_ERR_DECODE);   /* short */
    struct { int off; uint8_t v; } bad[] = {
        {0, 2},           /* version */
        {1, 3},           /* kind */
        {1, SEC_CERT_ROOT},  /* a root whose subject is not -1 */
        {2, 0x80},        /* negative vehicle id */
        {22, 0x04},       /* uncompressed point marker */
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memcpy(e, b, sizeof e);
        e[bad[i].off] = bad[i].v;
        assert_int_equal(sec_cert_parse(e, sizeof e, &c), CP_ERR_DECODE);
    }
    memcpy(e, b, sizeof e);
    memcpy(e + 10, e + 6, 4);    /* valid_until == valid_from */
    assert_int_equal(sec_cert_parse(e, sizeof e, &c), CP_ERR_DECODE);
    assert_int_equal(sec_cert_encode(&c, e, sizeof e - 1), CP_ERR_FULL);
    assert_int_equal(sec_cert_parse(b, sizeof b, &c), CP_OK);
    assert_true(sec_cert_valid_at(&c, NOW_S));
    assert_false(sec_cert_valid_at(&c, NOW_S - 101));
    assert_false(sec_cert_valid_at(&c, NOW_S + 100000));
}

static void test_sign_verify(void **state)
{
    fx_t *fx = *state;
    reset_receiver(&fx->b);
    uint8_t buf[512];
    int len = make_msg(&fx->a, buf, sizeof buf, 7, NOW_US, 0);
    assert_int_equal(len, 33 + SEC_TRAILER_CERT);    /* first message carries the certificate */
    int pl = -1;
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US + 1000, &pl), SEC_OK);
    assert_int_equal(pl, 33);
    assert_string_equal((const char *)buf, "an encoded beacon stands in here");
    /* Within the certificate period a digest is enough, once it is known. */
    len = make_msg(&fx->a, buf, sizeof buf, 7, NOW_US + 10000, 0);
    assert_int_equal(len, 33 + SEC_TRAILER_DIGEST);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US + 11000, &pl), SEC_OK);
    assert_int_equal(fx->b.cnt.certs_learnt, 1);
    assert_int_equal(fx->b.cnt.accepted, 2);
    /* ... to a receiver that never saw the certificate it is an unknown signer. */
    reset_receiver(&fx->c);
    assert_int_equal(sec_verify(&fx->c, 3, 7, buf, len, NOW_US + 11000, &pl), SEC_REJ_UNKNOWN_SIGNER);
    /* After the period the certificate comes again. */
    len = make_msg(&fx->a, buf, sizeof buf, 7, NOW_US + 1010000, 0);
    assert_int_equal(len, 33 + SEC_TRAILER_CERT);
    assert_int_equal(sec_trailer_bytes(0), SEC_TRAILER_DIGEST);
    assert_int_equal(sec_trailer_bytes(1), SEC_TRAILER_CERT);
}

static void test_tamper_every_byte(void **state)
{
    fx_t *fx = *state;
    uint8_t buf[512], t[512];
    int len = make_msg(&fx->a, buf, sizeof buf, 7, NOW_US, 1);
    int pl, bad_sig = 0;
    for (int i = 0; i < len; i++) {
        for (int bit = 0; bit < 8; bit += 3) {
            reset_receiver(&fx->b);
            memcpy(t, buf, (size_t)len);
            t[i] ^= (uint8_t)(1u << bit);
            sec_verdict_t v = sec_verify(&fx->b, 3, 7, t, len, NOW_US, &pl);
            assert_int_not_equal(v, SEC_OK);
            if (i < 33)
                assert_int_equal(v, SEC_REJ_BAD_SIGNATURE);   /* payload bytes */
            bad_sig += v == SEC_REJ_BAD_SIGNATURE;
        }
    }
    assert_true(bad_sig > 0);
    /* Truncated anywhere: never accepted. */
    for (int n = 0; n < len; n++) {
        reset_receiver(&fx->b);
        assert_int_not_equal(sec_verify(&fx->b, 3, 7, buf, n, NOW_US, &pl), SEC_OK);
    }
    reset_receiver(&fx->b);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US, &pl), SEC_OK);
}

static void test_envelope_binding(void **state)
{
    fx_t *fx = *state;
    uint8_t buf[512];
    int pl;
    int len = make_msg(&fx->a, buf, sizeof buf, 7, NOW_US, 1);
    reset_receiver(&fx->b);
    /* Another sender id in the envelope: the certificate names 3. */
    assert_int_equal(sec_verify(&fx->b, 4, 7, buf, len, NOW_US, &pl), SEC_REJ_UNKNOWN_SIGNER);
    /* Another receiver: the signature binds 7. */
    assert_int_equal(sec_verify(&fx->b, 3, 8, buf, len, NOW_US, &pl), SEC_REJ_BAD_SIGNATURE);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US, &pl), SEC_OK);
    assert_int_equal(fx->b.cnt.rejected[SEC_REJ_UNKNOWN_SIGNER], 1);
    assert_int_equal(fx->b.cnt.rejected[SEC_REJ_BAD_SIGNATURE], 1);
}

static void test_forgery(void **state)
{
    fx_t *fx = *state;
    uint8_t buf[512];
    int pl;
    /* Vehicle 9 signs with its own valid certificate but claims to be 3. */
    reset_receiver(&fx->b);
    int len = make_msg(&fx->c, buf, sizeof buf, 7, NOW_US, 1);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US, &pl), SEC_REJ_UNKNOWN_SIGNER);
    /* Vehicle 9 attaches 3's certificate and signs with its own key. */
    len = make_msg(&fx->c, buf, sizeof buf, 7, NOW_US, 1);
    sec_wire_t w;
    assert_int_equal(sec_wire_parse(buf, (size_t)len, &w), CP_OK);
    memcpy(buf + (w.signer - buf), fx->a.own_cert, SEC_CERT_BYTES);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US, &pl), SEC_REJ_BAD_SIGNATURE);
    /* A certificate for id 3 from another CA. */
    reset_receiver(&fx->b);
    len = make_msg(&fx->r, buf, sizeof buf, 7, NOW_US, 1);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US, &pl), SEC_REJ_UNKNOWN_SIGNER);
    assert_int_equal(fx->b.cnt.certs_learnt, 0);
    /* Unsigned: a plain message, and garbage with the magic byte. */
    static const uint8_t plain[] = {1, 2, 3, 4, 5};
    assert_int_equal(sec_verify(&fx->b, 3, 7, plain, sizeof plain, NOW_US, &pl), SEC_REJ_UNSIGNED);
    memset(buf, 0xC5, 200);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, 200, NOW_US, &pl), SEC_REJ_UNSIGNED);
    assert_int_equal(sec_verify(&fx->b, 3, 7, NULL, 0, NOW_US, &pl), SEC_REJ_UNSIGNED);
}

static void test_stale_and_future(void **state)
{
    fx_t *fx = *state;
    uint8_t buf[512];
    int pl;
    reset_receiver(&fx->b);
    int len = make_msg(&fx->a, buf, sizeof buf, 7, NOW_US, 1);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US + 200001, &pl), SEC_REJ_STALE);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US - 200001, &pl), SEC_REJ_STALE);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, INT64_MIN, &pl), SEC_REJ_STALE);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, INT64_MAX, &pl), SEC_REJ_STALE);
    assert_int_equal(sec_verify(&fx->b, 3, 7, buf, len, NOW_US + 200000, &pl), SEC_OK);
    assert_int_equal(fx->b.cnt.rejected[SEC_REJ_STALE], 4);
}

static void test_replay_window(void **state)
{
    fx_t *fx = *state;
    enum { N = 80 };
    static uint8_t msgs[N][512];
    int lens[N], pl;
    reset_receiver(&fx->b);
    for (int i = 0; i < N; i++)
        lens[i] = make_msg(&fx->a, msgs[i], sizeof msgs[i], 7, NOW_US + i * 100, i == 0);
    /* Delivered out of order: every message once is fine, twice is not. */
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[0], lens[0], NOW_US, &pl), SEC_OK);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[5], lens[5], NOW_US, &pl), SEC_OK);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[2], lens[2], NOW_US, &pl), SEC_OK);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[2], lens[2], NOW_US, &pl), SEC_REJ_REPLAYED);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[5], lens[5], NOW_US, &pl), SEC_REJ_REPLAYED);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[0], lens[0], NOW_US, &pl), SEC_REJ_REPLAYED);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[1], lens[1], NOW_US, &pl), SEC_OK);
    /* Far ahead: the window slides, what falls below it is replayed. */
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[79], lens[79], NOW_US, &pl), SEC_OK);
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[15], lens[15], NOW_US, &pl), SEC_REJ_REPLAYED); /* 64 back */
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[16], lens[16], NOW_US, &pl), SEC_OK);           /* 63 back */
    assert_int_equal(sec_verify(&fx->b, 3, 7, msgs[16], lens[16], NOW_US, &pl), SEC_REJ_REPLAYED);
}

static void test_restart_epochs(void **state)
{
    fx_t *fx = *state;
    uint8_t old[512], fresh[512];
    int pl;
    char err[256];
    reset_receiver(&fx->b);
    int lo = make_msg(&fx->a, old, sizeof old, 7, NOW_US, 1);
    assert_int_equal(sec_verify(&fx->b, 3, 7, old, lo, NOW_US, &pl), SEC_OK);
    /* Vehicle 3 restarts 50 ms later: a new epoch, its sequence from 0. */
    sec_ctx_t again;
    sec_config_t cfg = config(fx->pki.dir);
    assert_int_equal(sec_init(&again, &cfg, 3, NOW_US + 50000, err, sizeof err), CP_OK);
    assert_true(again.epoch > fx->a.epoch);
    int lf = make_msg(&again, fresh, sizeof fresh, 7, NOW_US + 50000, 1);
    assert_int_equal(sec_verify(&fx->b, 3, 7, fresh, lf, NOW_US + 50000, &pl), SEC_OK);
    /* The old epoch's message replayed inside the freshness window. */
    assert_int_equal(sec_verify(&fx->b, 3, 7, old, lo, NOW_US + 60000, &pl), SEC_REJ_REPLAYED);
    sec_fini(&again);
    /* A restart with an older epoch (the clock stepped back) is accepted once
     * the entry is older than the freshness window: nothing of it can be
     * replayed any more without being stale. */
    sec_ctx_t back;
    assert_int_equal(sec_init(&back, &cfg, 3, NOW_US - 10000000, err, sizeof err), CP_OK);
    lf = make_msg(&back, fresh, sizeof fresh, 7, NOW_US + 300000, 1);
    assert_int_equal(sec_verify(&fx->b, 3, 7, fresh, lf, NOW_US + 300000, &pl), SEC_OK);
    assert_int_equal(sec_verify(&fx->b, 3, 7, fresh, lf, NOW_US + 300000, &pl), SEC_REJ_REPLAYED);
    sec_fini(&back);
}

static void test_replay_table(void **state)
{
    (void)state;
    static sec_replay_t r;
    sec_replay_init(&r, 200000);
    /* Window edges. */
    sec_replay_commit(&r, 1, 5, 100, NOW_US, NOW_US);
    assert_int_equal(sec_replay_check(&r, 1, 5, 100, NOW_US, NOW_US), SEC_REPLAYED_MSG);
    assert_int_equal(sec_replay_check(&r, 1, 5, 37, NOW_US, NOW_US), SEC_FRESH);      /* 100-63 */
    assert_int_equal(sec_replay_check(&r, 1, 5, 36, NOW_US, NOW_US), SEC_REPLAYED_MSG); /* 100-64 */
    assert_int_equal(sec_replay_check(&r, 1, 4, 101, NOW_US, NOW_US), SEC_REPLAYED_MSG);
    assert_int_equal(sec_replay_check(&r, 1, 6, 0, NOW_US, NOW_US), SEC_FRESH);
    sec_replay_commit(&r, 1, 5, 164, NOW_US, NOW_US);
    assert_int_equal(sec_replay_check(&r, 1, 5, 100, NOW_US, NOW_US), SEC_REPLAYED_MSG); /* below the window */
    assert_int_equal(sec_replay_check(&r, 1, 5, 101, NOW_US, NOW_US), SEC_FRESH);        /* 63 back, unseen */
    assert_int_equal(sec_replay_check(&r, 1, 5, 164, NOW_US, NOW_US), SEC_REPLAYED_MSG);
    assert_int_equal(sec_replay_check(&r, 1, 5, UINT32_MAX, NOW_US, NOW_US), SEC_FRESH);
    /* A full table: the entry silent longest goes, live ones counted. */
    for (int32_t id = 100; id < 100 + SEC_MAX_SENDERS; id++)
        sec_replay_commit(&r, id, 1, 1, NOW_US + id, NOW_US + id);
    assert_int_equal(r.evictions, 1);     /* id 1 (the oldest, still live) made room */
    assert_int_equal(sec_replay_check(&r, 100, 1, 1, NOW_US + 300, NOW_US + 300), SEC_REPLAYED_MSG);
    sec_replay_commit(&r, 5000, 1, 1, NOW_US + 300001, NOW_US + 300001);
    assert_int_equal(r.evictions, 1);     /* everyone else had expired */
}

static void test_init_checks(void **state)
{
    fx_t *fx = *state;
    sec_ctx_t s;
    char err[256];
    sec_config_t cfg = config(fx->pki.dir);
    assert_int_not_equal(sec_init(&s, &cfg, 5, NOW_US, err, sizeof err), CP_OK);   /* no key for 5 */
    assert_non_null(strstr(err, "5.key.pem"));
    sec_fini(&s);
    assert_int_not_equal(sec_init(&s, &cfg, 3, NOW_US + INT64_C(200000) * 1000000, err, sizeof err), CP_OK);
    assert_non_null(strstr(err, "not valid now"));
    sec_fini(&s);
    /* 9's certificate in 3's file. */
    char b[400];
    (void)snprintf(b, sizeof b, "%s/9.cert", fx->pki.dir);
    FILE *in = fopen(b, "rb");
    uint8_t c9[SEC_CERT_BYTES], c3[SEC_CERT_BYTES];
    assert_int_equal(fread(c9, 1, sizeof c9, in), sizeof c9);
    fclose(in);
    (void)snprintf(b, sizeof b, "%s/3.cert", fx->pki.dir);
    in = fopen(b, "rb");
    assert_int_equal(fread(c3, 1, sizeof c3, in), sizeof c3);
    fclose(in);
    FILE *out = fopen(b, "wb");
    assert_int_equal(fwrite(c9, 1, sizeof c9, out), sizeof c9);
    fclose(out);
    assert_int_not_equal(sec_init(&s, &cfg, 3, NOW_US, err, sizeof err), CP_OK);
    assert_non_null(strstr(err, "does not name vehicle 3"));
    sec_fini(&s);
    out = fopen(b, "wb");
    assert_int_equal(fwrite(c3, 1, sizeof c3, out), sizeof c3);
    fclose(out);
    assert_int_equal(sec_init(&s, &cfg, 3, NOW_US, err, sizeof err), CP_OK);
    sec_fini(&s);
    sec_config_t bad = cfg;
    bad.freshness_us = 0;
    assert_int_not_equal(sec_init(&s, &bad, 3, NOW_US, err, sizeof err), CP_OK);
    sec_fini(&s);
}

static void test_der_roundtrip(void **state)
{
    (void)state;
    cp_rng_t rng;
    cp_rng_seed(&rng, 14);
    uint8_t raw[SEC_SIG_BYTES], back[SEC_SIG_BYTES], der[72];
    for (int i = 0; i < 2000; i++) {
        for (int k = 0; k < SEC_SIG_BYTES; k++)
            raw[k] = (uint8_t)cp_rng_u64(&rng);
        int zeros = (int)cp_rng_range(&rng, 0, 33);   /* leading zero bytes in r */
        memset(raw, 0, (size_t)zeros);
        int n = sec_sig_raw_to_der(raw, der);
        assert_true(n >= 8 && n <= 72);
        assert_int_equal(sec_sig_der_to_raw(der, (size_t)n, back), CP_OK);
        assert_memory_equal(raw, back, sizeof raw);
        assert_int_equal(sec_sig_der_to_raw(der, (size_t)n - 1, back), CP_ERR_DECODE);
    }
    static const uint8_t neg[] = {0x30, 0x06, 0x02, 0x01, 0x80, 0x02, 0x01, 0x01};
    static const uint8_t padded[] = {0x30, 0x07, 0x02, 0x02, 0x00, 0x01, 0x02, 0x01, 0x01};
    assert_int_equal(sec_sig_der_to_raw(neg, sizeof neg, back), CP_ERR_DECODE);
    assert_int_equal(sec_sig_der_to_raw(padded, sizeof padded, back), CP_ERR_DECODE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cert_roundtrip_and_rejects),
        cmocka_unit_test(test_sign_verify),
        cmocka_unit_test(test_tamper_every_byte),
        cmocka_unit_test(test_envelope_binding),
        cmocka_unit_test(test_forgery),
        cmocka_unit_test(test_stale_and_future),
        cmocka_unit_test(test_replay_window),
        cmocka_unit_test(test_restart_epochs),
        cmocka_unit_test(test_replay_table),
        cmocka_unit_test(test_init_checks),
        cmocka_unit_test(test_der_roundtrip),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
