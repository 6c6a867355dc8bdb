/* Signed over-the-air messages in the OBU, end to end over memq:// with fake
 * time (test/obu/obu_testbed.h): an ego (0) and three helpers (1-3) with
 * keys from a throw-away PKI, plus a rogue node (9) that holds a valid
 * certificate of its own and tries every attack of the over-the-air review:
 * forged requests and grants in the ego's name, tampered and replayed and
 * stale grants, fragments injected into a helper's frame, beacons poisoning
 * a link, a forged manifest, a certificate from another CA. It injects
 * straight into the victims' OTA_RX channels, so every injected packet gets
 * exactly one verdict.
 *
 * Checks: the secured system decides and streams (frames arrive whole, no
 * honest message rejected); its decisions equal those of the same seeded run
 * without security, and of the run with the rogue; 100 % of the rogue's
 * packets are rejected, each for its expected cause, and counted in the
 * ego's cycle report. The same attacks without security change the
 * decisions (so the comparison can fail). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cp_channels.h"
#include "cp_ego_cycle_t.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "obu_testbed.h"
#include "ota.h"
#include "sec_testpki.h"
#include "sec_wire.h"

#define FROM_S 1700000000u
#define UNTIL_S 1900000000u
#define RUN_MS 7000
#define MAX_CYCLES 16

static sec_testpki_t pki, rogue_pki;
static obu_t obus[4];
static testbed_t tb;
static sec_ctx_t rogue, rogue_other_ca;    /* vehicle 9 (project CA); "3" from another CA */

typedef struct {
    int n;
    int forged_grant_obeyed;     /* a helper held the rogue's forged grant right after an attack */
    int64_t frames_whole, frames_partial;
    int32_t ids[MAX_CYCLES][CP_MAX_HELPERS];
    int32_t slots[MAX_CYCLES][CP_MAX_HELPERS];
    int n_sel[MAX_CYCLES];
    cp_ego_cycle_t last;
} decisions_t;

static decisions_t *rec;
/* Captured honest traffic the rogue replays and tampers with. */
static uint8_t cap_grant[2048], cap_beacon[2048], cap_manifest[2048];
static int cap_grant_n, cap_beacon_n, cap_manifest_n;
static int64_t cap_grant_us;     /* when the captured grant went out */
static int64_t injected[SEC_N_VERDICTS];     /* by the verdict expected */
static int inject_ms;                        /* fake time the injections took (1 ms each) */
static uint8_t stale_grant[2048];            /* a grant kept to be replayed 300 ms later */
static int stale_grant_n;

static void on_cycle(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    cp_ego_cycle_t r;
    if (cp_ego_cycle_t_decode(rb->data, 0, (int)rb->data_size, &r) < 0 || rec->n >= MAX_CYCLES)
        return;
    rec->last = r;
    if (!r.needed_help)
        return;
    rec->n_sel[rec->n] = r.n_selected;
    memcpy(rec->ids[rec->n], r.selected_ids, sizeof r.selected_ids);
    memcpy(rec->slots[rec->n], r.slots, sizeof r.slots);
    rec->n++;
}

/* Keeps the newest honest grant (from 0), beacon and manifest (from 1). */
static void on_tx(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (rb->data_size > sizeof cap_grant)
        return;
    cp_ota_packet_t p;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0 || p.src_id == 9)
        return;
    ota_kind_t k = ota_kind(p.data, p.len);
    if (k == OTA_GRANT && p.src_id == 0) {
        memcpy(cap_grant, rb->data, rb->data_size);
        cap_grant_n = (int)rb->data_size;
        cap_grant_us = p.utime;
    } else if (k == OTA_BEACON && p.src_id == 1) {
        memcpy(cap_beacon, rb->data, rb->data_size);
        cap_beacon_n = (int)rb->data_size;
    } else if (k == OTA_MANIFEST && p.src_id == 1) {
        memcpy(cap_manifest, rb->data, rb->data_size);
        cap_manifest_n = (int)rb->data_size;
    }
}

static int setup(void **state)
{
    (void)state;
    int32_t ids[] = {0, 1, 2, 3, 9};
    char err[256];
    cp_log_init("test", getenv("SEC_TEST_LOG") ? CP_LOG_WARN : CP_LOG_ERROR);
    if (sec_testpki_make(&pki, ids, 5, FROM_S, UNTIL_S) != 0 ||
        sec_testpki_make(&rogue_pki, ids + 3, 1, FROM_S, UNTIL_S) != 0)
        return -1;
    sec_config_t c = {.dir = pki.dir, .freshness_us = 200000, .cert_period_us = 1000000};
    sec_config_t o = {.dir = rogue_pki.dir, .freshness_us = 200000, .cert_period_us = 1000000};
    int64_t wall = 1800000000LL * 1000000LL;
    if (sec_init(&rogue, &c, 9, wall, err, sizeof err) != 0 || sec_init(&rogue_other_ca, &o, 3, wall, err, sizeof err) != 0)
        return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    sec_fini(&rogue);
    sec_fini(&rogue_other_ca);
    sec_testpki_remove(&pki);
    sec_testpki_remove(&rogue_pki);
    return 0;
}

/* ---- the rogue's tools ---------------------------------------------------- */

static int64_t rejected_total(sec_verdict_t v);

static void inject(int32_t dst, int32_t claimed_src, const uint8_t *inner, int len, sec_verdict_t expect)
{
    static cp_ota_packet_t p;
    static uint8_t buf[CP_OTA_MAX_BYTES + 256];
    memset(&p, 0, sizeof p);
    p.utime = tb.wall_us;
    p.src_id = claimed_src;
    p.dst_id = -1;
    p.seq = 77;
    p.len = (int16_t)len;
    p.air_bytes = (int16_t)len;
    memcpy(p.data, inner, (size_t)len);
    char ch[CP_CHANNEL_MAX];
    assert_int_equal(CP_PUBLISH(tb.lc, cp_channel(ch, CP_CH_OTA_RX, dst), cp_ota_packet_t, &p, buf, sizeof buf), CP_OK);
    injected[expect]++;
    int64_t before[SEC_N_VERDICTS];
    for (int v = 0; v < SEC_N_VERDICTS; v++)
        before[v] = rejected_total((sec_verdict_t)v);
    tb_run(&tb, 1);
    inject_ms++;
    if (getenv("SEC_TEST_LOG"))
        for (int v = 1; v < SEC_N_VERDICTS; v++)
            if (rejected_total((sec_verdict_t)v) != before[v])
                printf("inject to %d as %d: expected %s, got %s\n", dst, claimed_src, sec_verdict_name(expect),
                       sec_verdict_name((sec_verdict_t)v));
}

/* Re-sends a captured envelope to dst, with one byte of its inner message
 * flipped when flip >= 0. */
static void replay(int32_t dst, const uint8_t *env, int n, int flip, sec_verdict_t expect)
{
    cp_ota_packet_t p;
    assert_true(n > 0);
    assert_true(cp_ota_packet_t_decode(env, 0, n, &p) > 0);
    if (flip >= 0)
        p.data[flip % p.len] ^= 0x10;
    inject(dst, p.src_id, p.data, p.len, expect);
}

static int encode_request(uint8_t *b, int64_t request_id)
{
    cp_help_request_t r;
    memset(&r, 0, sizeof r);
    r.utime = tb.wall_us;
    r.ego_id = 0;
    r.request_id = request_id;
    r.max_helpers = 3;
    r.ack_window_ms = 200;
    return cp_help_request_t_encode(b, 0, 1500, &r);
}

/* The rogue's grant in the ego's name, bound the way the protocol checks
 * (obu/core/binding.h): the request and grant numbers it heard on the air,
 * the next grant number, slots within the pool. Only a signature tells it
 * from the ego's. */
#define FORGED_SLOTS 390
static int encode_grant(uint8_t *b, int32_t helper, int32_t slots)
{
    cp_grant_t g;
    memset(&g, 0, sizeof g);
    g.utime = tb.wall_us;
    g.seq = obus[0].ego.grant.seq + 1;
    g.ego_id = 0;
    g.request_id = obus[0].ego.request_id;
    g.n_helpers = 1;
    g.helper_ids[0] = helper;
    g.slots[0] = slots;
    g.slot_bits = 1544;
    g.period_ms = 100;
    g.valid_until_utime = tb.wall_us + 60000000;
    return cp_grant_t_encode(b, 0, 1500, &g);
}

static int encode_beacon(uint8_t *b, int32_t id, int64_t seq)
{
    cp_beacon_t x;
    memset(&x, 0, sizeof x);
    x.utime = tb.wall_us;
    x.vehicle_id = id;
    x.seq = seq;
    x.request_id = -1;
    x.x = 30;
    x.visual_range_m = 500;
    x.tx_power_dbm = 20;
    x.demand_bits = 80000;
    return cp_beacon_t_encode(b, 0, 1500, &x);
}

static int sign_as(sec_ctx_t *s, uint8_t *b, int len, int32_t dst)
{
    int n = sec_sign(s, dst, b, len, 1500, tb.wall_us, 1);
    assert_true(n > len);
    return n;
}

/* Every attack, once each round. */
static void attack(void)
{
    uint8_t b[1600];
    int n;
    /* The ego impersonated: requests, unsigned and signed with the rogue's key. */
    n = encode_request(b, 999);
    inject(1, 0, b, n, SEC_REJ_UNSIGNED);
    n = sign_as(&rogue, b, encode_request(b, 999), -1);
    inject(2, 0, b, n, SEC_REJ_UNKNOWN_SIGNER);
    /* A grant of FORGED_SLOTS slots in the ego's name, unsigned; then with the
     * ego's (public) certificate attached to a signature made with the rogue's key. */
    n = encode_grant(b, 1, FORGED_SLOTS);
    inject(1, 0, b, n, SEC_REJ_UNSIGNED);
    n = sign_as(&rogue, b, encode_grant(b, 1, FORGED_SLOTS), -1);
    sec_wire_t w;
    assert_int_equal(sec_wire_parse(b, (size_t)n, &w), CP_OK);
    memcpy(b + (w.signer - b), obus[0].ctx.sec.ctx.own_cert, SEC_CERT_BYTES);
    inject(1, 0, b, n, SEC_REJ_BAD_SIGNATURE);
    /* The honest grant, tampered, replayed, and (below) stale. */
    replay(2, cap_grant, cap_grant_n, 60, SEC_REJ_BAD_SIGNATURE);
    replay(2, cap_grant, cap_grant_n, -1, SEC_REJ_REPLAYED);
    /* Link poisoning: helper 1's name with an extreme sequence number. */
    n = encode_beacon(b, 1, INT64_MAX);
    inject(0, 1, b, n, SEC_REJ_UNSIGNED);
    n = sign_as(&rogue, b, encode_beacon(b, 1, INT64_MAX), -1);
    inject(0, 1, b, n, SEC_REJ_UNKNOWN_SIGNER);
    replay(0, cap_beacon, cap_beacon_n, -1, SEC_REJ_REPLAYED);
    /* Another CA's certificate for vehicle 3. */
    n = sign_as(&rogue_other_ca, b, encode_beacon(b, 3, 5), -1);
    inject(0, 3, b, n, SEC_REJ_UNKNOWN_SIGNER);
    /* A manifest for helper 1's frames, signed by the rogue. */
    cp_ota_packet_t p;
    cp_frame_manifest_t m;
    memset(&m, 0, sizeof m);
    m.src_id = 1;
    m.dst_id = 0;
    m.frag_count = 15;
    m.n_hashes = 15;
    if (cap_manifest_n > 0) {     /* security on: helper 1's newest manifest */
        assert_true(cp_ota_packet_t_decode(cap_manifest, 0, cap_manifest_n, &p) > 0);
        assert_true(cp_frame_manifest_t_decode(p.data, 0, p.len, &m) > 0);
    }
    m.frame_id += 1;
    n = cp_frame_manifest_t_encode(b, 0, 1500, &m);
    n = sign_as(&rogue, b, n, 0);
    inject(0, 1, b, n, SEC_REJ_UNKNOWN_SIGNER);
    /* Fragments injected into helper 1's frame: the frame its verified
     * manifest covers (digest mismatch) and one far ahead (never covered:
     * it waits for a manifest, then expires). */
    cp_frame_fragment_t f;
    memset(&f, 0, sizeof f);
    f.src_id = 1;
    f.dst_id = 0;
    f.frame_id = m.frame_id - 1;
    f.frag_index = 0;
    f.frag_count = m.frag_count;
    f.width = 320;
    f.height = 240;
    f.stripe_h = 16;
    f.jpeg_quality = 60;
    f.payload_len = 100;
    memset(f.payload, 0x55, 100);
    n = cp_frame_fragment_t_encode(b, 0, 1600, &f);
    inject(0, 1, b, n, SEC_REJ_BAD_SIGNATURE);
    f.frame_id = INT64_MAX;
    n = cp_frame_fragment_t_encode(b, 0, 1600, &f);
    inject(0, 1, b, n, SEC_REJ_UNSIGNED);
}

static int64_t rejected_total(sec_verdict_t v)
{
    int64_t t = 0;
    for (int i = 0; i < 4; i++)
        t += obus[i].ctx.sec.ctx.cnt.rejected[v];
    return t;
}

/* One seeded run of the system: sec on or off, with or without the rogue. */
static void run(decisions_t *d, int sec_on, int with_rogue)
{
    obu_config_t cfg;
    memset(d, 0, sizeof *d);
    rec = d;
    memset(injected, 0, sizeof injected);
    cap_grant_n = cap_beacon_n = cap_manifest_n = 0;
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &cfg), 0);
    cfg.visibility_from_gt = 0;
    cfg.max_helpers = 2;
    cfg.ack_window_ms = 200;
    cfg.grant_validity_ms = 1500;
    cfg.silent_ms = 400;
    cfg.stream_scale = 2;
    cfg.sec_enable = sec_on;
    assert_true(strlen(pki.dir) < sizeof cfg.sec_dir);
    memcpy(cfg.sec_dir, pki.dir, strlen(pki.dir) + 1);
    tb_init(&tb);
    for (int i = 0; i < 4; i++)
        assert_int_equal(tb_start(&tb, &obus[i], i, i == 0 ? OBU_ROLE_EGO : OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(obus[0].ctx.sec.on, sec_on);
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE "0", on_cycle, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_OTA_TX, on_tx, NULL);
    static const double xs[] = {0, 30, 45, 120};
    int stale_due = -1;
    for (int t = 0; t < RUN_MS; t += 100) {
        inject_ms = 0;
        for (int i = 0; i < 4; i++)
            tb_publish_state(&tb, i, xs[i] + 0.001 * t, i % 2, 10.0, i == 0);
        if (t % 500 == 0)
            for (int i = 1; i < 4; i++)
                tb_publish_camera(&tb, i, t / 500, 640, 480, i);
        /* Once a cycle, within 100 ms of the ego's grant (still fresh to replay). */
        if (with_rogue && t == stale_due)   /* the grant kept 300 ms ago */
            replay(1, stale_grant, stale_grant_n, -1, sec_on ? SEC_REJ_STALE : SEC_OK);
        if (with_rogue && t >= 2000 && cap_grant_n > 0 && tb.wall_us - cap_grant_us < 100000 &&
            (cap_manifest_n > 0 || !sec_on)) {
            attack();
            d->forged_grant_obeyed += obus[1].helper.granted && obus[1].helper.slots == FORGED_SLOTS;
            memcpy(stale_grant, cap_grant, (size_t)cap_grant_n);
            stale_grant_n = cap_grant_n;
            stale_due = t + 300;
        }
        tb_run(&tb, 100 - inject_ms);   /* the same fake time with or without the rogue */
    }
    tb_run(&tb, 500);     /* queued fragments expire */
    d->frames_whole = obus[0].ego.frames_whole;
    d->frames_partial = obus[0].ego.frames_partial;
}

static void assert_same_decisions(const decisions_t *a, const decisions_t *b)
{
    assert_int_equal(a->n, b->n);
    for (int c = 0; c < a->n; c++) {
        assert_int_equal(a->n_sel[c], b->n_sel[c]);
        assert_memory_equal(a->ids[c], b->ids[c], sizeof a->ids[c]);
        assert_memory_equal(a->slots[c], b->slots[c], sizeof a->slots[c]);
    }
}

static void test_secured_system_works(void **state)
{
    (void)state;
    static decisions_t on, off;
    run(&off, 0, 0);
    tb_fini(&tb);
    run(&on, 1, 0);
    printf("secured run: %d cycles with help, ego accepted %lld signed messages and fragments, "
           "%lld manifests released %lld queued fragments\n",
           on.n, (long long)obus[0].ctx.sec.ctx.cnt.accepted, (long long)obus[1].ctx.sec.manifests_sent,
           (long long)obus[0].ctx.sec.pending_released);
    assert_true(on.n >= 5);
    for (int v = SEC_REJ_UNSIGNED; v < SEC_N_VERDICTS; v++)
        assert_int_equal(rejected_total((sec_verdict_t)v), 0);    /* nothing honest is rejected */
    printf("frames whole/partial: %lld/%lld with security, %lld/%lld without\n", (long long)on.frames_whole,
           (long long)on.frames_partial, (long long)off.frames_whole, (long long)off.frames_partial);
    assert_true(on.frames_whole >= 5);
    assert_true(obus[1].ctx.sec.manifests_sent + obus[2].ctx.sec.manifests_sent > 0);
    assert_true(on.last.sec_on);
    assert_true(on.last.sec_accepted > 0);
    assert_same_decisions(&on, &off);   /* the same decisions as without security */
    tb_fini(&tb);
}

static void test_rogue_rejected(void **state)
{
    (void)state;
    static decisions_t clean, attacked;
    run(&clean, 1, 0);
    tb_fini(&tb);
    run(&attacked, 1, 1);
    int64_t total = 0, hits = 0;
    for (int v = SEC_REJ_UNSIGNED; v < SEC_N_VERDICTS; v++)
        printf("  %-15s injected %3lld rejected %3lld\n", sec_verdict_name((sec_verdict_t)v),
               (long long)injected[v], (long long)rejected_total((sec_verdict_t)v));
    for (int v = SEC_REJ_UNSIGNED; v < SEC_N_VERDICTS; v++) {
        assert_int_equal(rejected_total((sec_verdict_t)v), injected[v]);
        total += injected[v];
        hits += injected[v] > 0;
    }
    assert_int_equal(injected[SEC_OK], 0);
    assert_int_equal(hits, SEC_N_CAUSES);   /* every cause was tried */
    assert_true(total >= 3 * 16);           /* at least three rounds */
    printf("rogue: %lld packets injected, %lld rejected (100 %%)\n", (long long)total, (long long)total);
    /* The ego's report counts what reached the ego. */
    int64_t at_ego = 0;
    for (int k = 0; k < SEC_N_CAUSES; k++)
        at_ego += attacked.last.sec_rejected[k];
    int64_t ego_total = 0;
    for (int v = SEC_REJ_UNSIGNED; v < SEC_N_VERDICTS; v++)
        ego_total += obus[0].ctx.sec.ctx.cnt.rejected[v];
    assert_true(at_ego > 0 && at_ego <= ego_total);
    assert_same_decisions(&attacked, &clean);   /* the honest decisions are unchanged */
    tb_fini(&tb);
}

/* Without security the same attacks get through: the decisions or the
 * helpers' grants change, so the comparison above can fail. */
static void test_attacks_bite_without_security(void **state)
{
    (void)state;
    static decisions_t clean, attacked;
    run(&clean, 0, 0);
    tb_fini(&tb);
    run(&attacked, 0, 1);
    int differ = attacked.n != clean.n;
    for (int c = 0; !differ && c < clean.n; c++)
        differ = attacked.n_sel[c] != clean.n_sel[c] ||
                 memcmp(attacked.ids[c], clean.ids[c], sizeof clean.ids[c]) != 0 ||
                 memcmp(attacked.slots[c], clean.slots[c], sizeof clean.slots[c]) != 0;
    printf("without security: decisions %s, helper 1 obeyed the forged %d-slot grant in %d attack rounds\n",
           differ ? "changed" : "unchanged", FORGED_SLOTS, attacked.forged_grant_obeyed);
    assert_true(attacked.forged_grant_obeyed > 0);
    tb_fini(&tb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_secured_system_works),
        cmocka_unit_test(test_rogue_rejected),
        cmocka_unit_test(test_attacks_bite_without_security),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
