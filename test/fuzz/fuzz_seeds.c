/* Writes the binary seed corpora of the fuzz targets (test/fuzz/README.md):
 *   fuzz_seeds OUT_DIR
 * makes OUT_DIR/<target>/seed_* for fuzz_lcm_decode, fuzz_ota, fuzz_reasm,
 * fuzz_select, fuzz_link_est and fuzz_sec from real encodings: every LCM
 * type, the four over-the-air messages, real abbreviated stripes of a
 * synthetic image, generated selection instances. Deterministic (seeded). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cp_all_types.h"
#include "cp_rng.h"
#include "instance_dump.h"
#include "obu_testbed.h"
#include "sel_gen.h"
#include "select.h"
#include "stripes.h"

static char out[512];
static uint8_t buf[1 << 20];
static stripe_set_t stripes;
static uint8_t rgb[320 * 240 * 3];

static void put(const char *target, const char *name, const uint8_t *d, size_t n)
{
    char path[700];
    (void)snprintf(path, sizeof path, "%s/%s", out, target);
    (void)mkdir(path, 0755);
    (void)snprintf(path, sizeof path, "%s/%s/%s", out, target, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(d, 1, n, f) != n || fclose(f) != 0) {
        fprintf(stderr, "fuzz_seeds: cannot write %s\n", path);
        exit(1);
    }
}

/* One record of fuzz_ota: flags, src, u16 length, bytes. */
static size_t ota_record(uint8_t *p, int dst, int raw, int ms, int src, const uint8_t *d, int n)
{
    p[0] = (uint8_t)(dst | (raw ? 4 : 0) | (ms << 3));
    p[1] = (uint8_t)src;
    p[2] = (uint8_t)(n >> 8);
    p[3] = (uint8_t)n;
    memcpy(p + 4, d, (size_t)n);
    return 4 + (size_t)n;
}

static void lcm_seeds(void)
{
    int k = 0;
    char name[64];
#define SEED(T)                                                        \
    {                                                                  \
        static T m;                                                    \
        memset(&m, 0, sizeof m);                                       \
        buf[0] = (uint8_t)k;                                           \
        int n = T##_encode(buf + 1, 0, (int)sizeof buf - 1, &m);       \
        (void)snprintf(name, sizeof name, "seed_%s", #T);              \
        if (n > 0)                                                     \
            put("fuzz_lcm_decode", name, buf, (size_t)n + 1);          \
        k++;                                                           \
    }
    CP_FIXED_TYPES(SEED)
    static cp_camera_frame_t cf;
    static uint8_t jpeg[16] = {0xFF, 0xD8, 0xFF, 0xD9};
    memset(&cf, 0, sizeof cf);
    cf.jpeg_size = 4;
    cf.jpeg = jpeg;
    buf[0] = (uint8_t)k;
    int n = cp_camera_frame_t_encode(buf + 1, 0, (int)sizeof buf - 1, &cf);
    put("fuzz_lcm_decode", "seed_cp_camera_frame_t", buf, (size_t)n + 1);
    static cp_helper_frame_t hf;
    memset(&hf, 0, sizeof hf);
    hf.jpeg_size = 4;
    hf.jpeg = jpeg;
    buf[0] = (uint8_t)(k + 1);
    n = cp_helper_frame_t_encode(buf + 1, 0, (int)sizeof buf - 1, &hf);
    put("fuzz_lcm_decode", "seed_cp_helper_frame_t", buf, (size_t)n + 1);
}

static int frag_encode(int k, int src, int64_t frame, uint8_t *p, int cap)
{
    static cp_frame_fragment_t f;
    memset(&f, 0, sizeof f);
    f.src_id = src;
    f.dst_id = 0;
    f.frame_id = frame;
    f.frag_index = (int16_t)k;
    f.frag_count = (int16_t)stripes.n;
    f.width = (int16_t)stripes.width;
    f.height = (int16_t)stripes.height;
    f.stripe_y = stripes.y[k];
    f.stripe_h = stripes.h[k];
    f.jpeg_quality = stripes.quality[k];
    f.payload_len = stripes.len[k];
    f.camera.width = stripes.width;
    f.camera.height = stripes.height;
    f.camera.fx = f.camera.fy = 277;
    memcpy(f.payload, stripes.data[k], (size_t)stripes.len[k]);
    return cp_frame_fragment_t_encode(p, 0, cap, &f);
}

static void ota_seeds(void)
{
    static uint8_t inner[2048], rec[1 << 16];
    size_t at = 0;
    cp_beacon_t b;
    memset(&b, 0, sizeof b);
    b.vehicle_id = 5;
    b.seq = 3;
    b.request_id = 0;
    b.volunteer = 1;
    b.x = 45;
    b.visual_range_m = 120;
    b.tx_power_dbm = 23;
    b.demand_bits = 80000;
    int n = cp_beacon_t_encode(inner, 0, sizeof inner, &b);
    at += ota_record(rec + at, 0, 0, 2, 5, inner, n);
    put("fuzz_ota", "seed_ack", rec, at);
    cp_help_request_t r;
    memset(&r, 0, sizeof r);
    r.ego_id = 7;
    r.request_id = 99;
    r.max_helpers = 3;
    r.ack_window_ms = 350;
    n = cp_help_request_t_encode(inner, 0, sizeof inner, &r);
    at = ota_record(rec, 1, 0, 2, 7, inner, n);
    put("fuzz_ota", "seed_request", rec, at);
    cp_grant_t g;
    memset(&g, 0, sizeof g);
    g.ego_id = 7;
    g.seq = 1;
    g.n_helpers = 1;
    g.helper_ids[0] = 2;
    g.slots[0] = 40;
    g.slot_bits = 1544;
    g.period_ms = 100;
    g.valid_until_utime = INT64_C(1) << 52;
    n = cp_grant_t_encode(inner, 0, sizeof inner, &g);
    at = ota_record(rec, 2, 0, 5, 7, inner, n);
    put("fuzz_ota", "seed_grant", rec, at);
    at = 0;
    for (int k = 0; k < stripes.n && k < 4; k++) {
        n = frag_encode(k, 1, 1, inner, sizeof inner);
        at += ota_record(rec + at, 0, 0, 1, 1, inner, n);
    }
    put("fuzz_ota", "seed_fragments", rec, at);
    static cp_ota_packet_t env;
    memset(&env, 0, sizeof env);
    env.src_id = 4;
    env.len = 8;
    n = cp_ota_packet_t_encode(inner, 0, sizeof inner, &env);
    at = ota_record(rec, 0, 1, 1, 4, inner, n);
    put("fuzz_ota", "seed_envelope", rec, at);
}

static void reasm_seeds(void)
{
    static uint8_t rec[1 << 17];
    size_t at = 0;
    for (int k = 0; k < stripes.n; k++) {
        uint8_t *p = rec + at;
        p[0] = 1;                        /* helper */
        p[1] = 3;                        /* frame */
        p[2] = (uint8_t)k;
        p[3] = (uint8_t)stripes.n;
        p[4] = (uint8_t)(stripes.width >> 8);
        p[5] = (uint8_t)stripes.width;
        p[6] = (uint8_t)(stripes.height >> 8);
        p[7] = (uint8_t)stripes.height;
        p[8] = (uint8_t)(stripes.y[k] >> 8);
        p[9] = (uint8_t)stripes.y[k];
        p[10] = (uint8_t)stripes.h[k];
        p[11] = (uint8_t)stripes.quality[k];
        p[12] = 2;                       /* ms */
        p[13] = (uint8_t)(stripes.len[k] >> 8);
        p[14] = (uint8_t)stripes.len[k];
        memcpy(p + 15, stripes.data[k], (size_t)stripes.len[k]);
        at += 15 + (size_t)stripes.len[k];
        if (k == 3)
            put("fuzz_reasm", "seed_first4", rec, at);
    }
    put("fuzz_reasm", "seed_frame", rec, at);
}

static void select_seeds(void)
{
    char dir[600];
    (void)snprintf(dir, sizeof dir, "%s/fuzz_select", out);
    (void)mkdir(dir, 0755);
    sel_gen_cfg_t gc;
    sel_gen_defaults(&gc);
    cp_rng_t rng;
    cp_rng_seed(&rng, 14);
    static sel_instance_t inst;
    static sel_workspace_t ws;
    sel_params_t p;
    sel_params_defaults(&p);
    for (int i = 0; i < 3; i++) {
        sel_gen_instance(&gc, &rng, &inst);
        inst.n_vehicles = inst.n_vehicles > 6 + 2 * i ? 6 + 2 * i : inst.n_vehicles;
        sel_result_t res;
        if (sel_solve(&inst, &p, &ws, &res) == 0)
            (void)instance_dump(dir, i, &inst, &p, &res, &res, 0);
    }
}

static void link_seeds(void)
{
    uint8_t d[512];
    size_t n = 0;
    d[n++] = 20;   /* memory */
    d[n++] = 40;   /* prior weight * 8 */
    for (int i = 0; i < 100; i++) {
        d[n++] = (uint8_t)(i % 3);
        d[n++] = 0;
        d[n++] = (uint8_t)(8 + 1 + (i % 7 == 0));  /* step 1, sometimes 2 */
        d[n++] = 30;
        d[n++] = 100;
        if (n > sizeof d - 16)
            break;
    }
    put("fuzz_link_est", "seed_steady", d, n);
}

static void sec_seeds(void)
{
    uint8_t d[300];
    memset(d, 0, sizeof d);
    d[0] = 3;   /* sign, then tamper */
    d[2] = 1;   /* with the certificate */
    memcpy(d + 6, "beacon bytes stand in here", 26);
    put("fuzz_sec", "seed_sign_cert", d, 32);
    d[2] = 0;
    put("fuzz_sec", "seed_sign_digest", d, 32);
    d[5] = 1;   /* one mutation */
    d[6] = 0;
    d[7] = 10;
    d[8] = 0x40;
    memcpy(d + 9, "beacon bytes stand in here", 26);
    put("fuzz_sec", "seed_tamper", d, 35);
    d[0] = 2;   /* DER r = 1, s = 1 */
    static const uint8_t der[] = {0x30, 0x06, 0x02, 0x01, 0x01, 0x02, 0x01, 0x01};
    memcpy(d + 1, der, sizeof der);
    put("fuzz_sec", "seed_der", d, 1 + sizeof der);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: fuzz_seeds OUT_DIR\n");
        return 2;
    }
    (void)snprintf(out, sizeof out, "%s", argv[1]);
    (void)mkdir(out, 0755);
    static jpeg_codec_t codec;
    if (jpeg_codec_init(&codec) != 0)
        return 1;
    tb_pattern(rgb, 320, 240, 1);
    if (stripes_build(&stripes, &codec, rgb, 320, 240, 16, 60) != 0)
        return 1;
    lcm_seeds();
    ota_seeds();
    reasm_seeds();
    select_seeds();
    link_seeds();
    sec_seeds();
    jpeg_codec_fini(&codec);
    return 0;
}
