/* The live emulator library driven with fake time (no clock, no sockets):
 * delivery to the right receivers at the modelled time, perfect mode,
 * multi-part packets, losses by distance, malformed/unknown/overflow
 * counting, LINK_STATS contents, background load and determinism. */
#include "sl_test.h"

#include "cp_channels.h"
#include "cp_link_stats_t.h"
#include "cp_log.h"
#include "emu.h"

#define T0_NS 1000000000LL
#define T0_US 1700000000000000LL

static sl_emu_t emu;

typedef struct {
    int rx[8];                 /* deliveries per receiver id 0..7 */
    int stats;
    cp_link_stats_t last;
    int64_t max_latency_us;    /* deliver_utime - utime */
    int64_t min_latency_us;
    uint64_t hash;
    int64_t last_rx_seq[8];    /* rx_seq of the last delivery per receiver */
    int rx_seq_breaks;         /* deliveries not numbered last + 1 */
    int ego_lost[4];           /* OBU 1's packets lost at the others: HD, SEN,
                                  PRO, COL, summed over LINK_STATS */
    int64_t stat_sent[8][8], stat_lost[8][8];   /* [tx][rx], summed over LINK_STATS */
    /* per [tx][rx][first payload byte, the inner type's stand-in here] */
    int64_t link_seq[8][8][2], link_lost[8][8][2], link_rx[8][8][2];
    int link_seq_breaks;       /* a gap in link_seq not matched by link_lost */
} cap_t;

static void capture(void *ctx, const char *channel, const void *buf, int len)
{
    cap_t *c = ctx;
    for (int i = 0; i < len; i++)
        c->hash = (c->hash ^ ((const uint8_t *)buf)[i]) * 1099511628211ULL;
    if (!strcmp(channel, CP_CH_LINK_STATS)) {
        assert_true(cp_link_stats_t_decode(buf, 0, len, &c->last) > 0);
        c->stats++;
        for (int i = 0; i < c->last.n_links; i++) {
            const cp_link_stat_t *l = &c->last.links[i];
            if (l->tx_id >= 0 && l->tx_id < 8 && l->rx_id >= 0 && l->rx_id < 8) {
                c->stat_sent[l->tx_id][l->rx_id] += l->sent;
                c->stat_lost[l->tx_id][l->rx_id] += l->sent - l->delivered;
            }
            if (l->tx_id == 1) {
                c->ego_lost[0] += l->lost_hd;
                c->ego_lost[1] += l->lost_sen;
                c->ego_lost[2] += l->lost_pro;
                c->ego_lost[3] += l->lost_col;
            }
        }
        return;
    }
    int id = -1;
    assert_int_equal(sscanf(channel, "OTA_RX_%d", &id), 1);
    assert_true(id >= 0 && id < 8);
    c->rx[id]++;
    static cp_ota_packet_t p;
    assert_true(cp_ota_packet_t_decode(buf, 0, len, &p) > 0);
    if (p.rx_seq != c->last_rx_seq[id] + 1)
        c->rx_seq_breaks++;
    c->last_rx_seq[id] = p.rx_seq;
    if (p.src_id >= 0 && p.src_id < 8 && p.len > 0 && p.data[0] < 2) {
        int k = p.data[0];
        /* in-process there is no bus: every number skipped is one not delivered */
        if (p.link_seq - c->link_seq[p.src_id][id][k] - 1 != p.link_lost - c->link_lost[p.src_id][id][k])
            c->link_seq_breaks++;
        c->link_seq[p.src_id][id][k] = p.link_seq;
        c->link_lost[p.src_id][id][k] = p.link_lost;
        c->link_rx[p.src_id][id][k]++;
    }
    int64_t lat = p.deliver_utime - p.utime;
    if (lat > c->max_latency_us)
        c->max_latency_us = lat;
    if (lat < c->min_latency_us)
        c->min_latency_us = lat;
}

static void state(int id, int role, double x, int64_t now_ns)
{
    cp_vehicle_state_t s;
    memset(&s, 0, sizeof s);
    s.vehicle_id = id;
    s.role = (int8_t)role;
    s.x = x;
    s.y = 0;
    sl_emu_on_vehicle_state(&emu, &s, now_ns);
}

static int64_t next_seq[16];  /* each OBU numbers its OTA_TX packets (ids 0..15) */
static uint8_t next_type;     /* first payload byte: stands in for the inner type's fingerprint */

/* One packet from src to dst (-1: broadcast) of air_bytes in subframe sf,
 * reserving rsv slots per 100 ms; returns sl_emu_on_ota_tx's result. */
static int send_rsv(int src, int dst, int air_bytes, int rsv, int64_t sf)
{
    static cp_ota_packet_t p;
    static uint8_t buf[2048];
    memset(&p, 0, sizeof p);
    p.utime = T0_US + sf * 1000;
    p.src_id = src;
    p.dst_id = dst;
    p.seq = src >= 0 && src < 16 ? next_seq[src]++ : 0;
    p.priority = 4;
    p.air_bytes = (int16_t)air_bytes;
    p.rsv_slots = (int16_t)rsv;
    p.rri_ms = 100;
    p.len = 10;
    memset(p.data, next_type, 8);
    int len = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    return sl_emu_on_ota_tx(&emu, buf, len);
}

static int send(int src, int dst, int air_bytes, int64_t sf) { return send_rsv(src, dst, air_bytes, 0, sf); }

/* Runs subframes [from, to); OBUs 1..n_obu send every 100 ms (phase id)
 * and refresh their state every 100 ms. */
static void run(cap_t *c, int64_t from, int64_t to, const double *x, int n_obu, int dst,
                int air_bytes, int *sent)
{
    for (int64_t sf = from; sf < to; sf++) {
        int64_t now = T0_NS + sf * 1000000 + 20000;
        for (int i = 1; i <= n_obu; i++) {
            if (sf % 100 == 0)
                state(i, i == 1 ? CP_VEHICLE_STATE_T_ROLE_EGO : CP_VEHICLE_STATE_T_ROLE_HELPER,
                      x[i], now);
            if (sent && sf % 100 == i * 7 && sf >= 0)
                sent[i] += send(i, dst, air_bytes, sf) == 0;
        }
        sl_emu_tick(&emu, sf, now, capture, c);
    }
}

static void init_pdb(int perfect, double bg_density, uint64_t seed, int pdb_ms)
{
    sl_emu_cfg_t cfg;
    sl_emu_cfg_default(&cfg);
    cfg.obu_pdb_ms = pdb_ms;
    cfg.perfect = perfect;
    cfg.bg_density = bg_density;
    cfg.seed = (long long)seed;
    assert_int_equal(sl_emu_init(&emu, &cfg, T0_NS, T0_US), 0);
    memset(next_seq, 0, sizeof next_seq);   /* the OBUs start afresh with it */
}

static void init(int perfect, double bg_density, uint64_t seed) { init_pdb(perfect, bg_density, seed, 0); }

static void test_perfect_broadcast(void **state_)
{
    (void)state_;
    init(1, 0.0, 1);
    cap_t c = {.min_latency_us = INT64_MAX};
    double x[4] = {0, 0, 100, 3000};   /* OBU 3 far away: still delivered */
    int sent[4] = {0};
    run(&c, 0, 3050, x, 3, -1, 190, sent);
    run(&c, 3050, 3250, x, 3, -1, 190, NULL);   /* drain: nothing new is sent */
    assert_int_equal(sent[1], 31);
    /* every OBU hears every other one; nobody hears itself */
    assert_int_equal(c.rx[1], sent[2] + sent[3]);
    assert_int_equal(c.rx[2], sent[1] + sent[3]);
    assert_int_equal(c.rx[3], sent[1] + sent[2]);
    assert_int_equal(c.stats, 3);
    /* modelled time: after the next SPS occurrence, within one RRI + 1 ms */
    assert_true(c.min_latency_us >= 2000);
    assert_true(c.max_latency_us <= 102000);
    assert_int_equal(c.last.n_links, 6);
    for (int i = 0; i < c.last.n_links; i++) {
        assert_int_equal(c.last.links[i].sent, c.last.links[i].delivered);
        assert_true(c.last.links[i].sent >= 9 && c.last.links[i].sent <= 11);
    }
    assert_true(c.last.late_max_us <= 1000.0f);
    assert_int_equal(c.last.rx_malformed, 0);
}

/* Gaps in an OBU's OTA_TX numbers are bus loss, counted apart from the air's
 * (LINK_STATS stays exact); a number going back is a restart; every
 * receiver's deliveries are numbered 1, 2, 3... so it can do the same. */
static void test_bus_loss_told_apart(void **state_)
{
    (void)state_;
    init(1, 0.0, 1);
    cap_t c = {.min_latency_us = INT64_MAX};
    double x[4] = {0, 0, 50, 100};
    int sent[4] = {0};
    run(&c, 0, 1000, x, 3, -1, 190, sent);
    assert_int_equal(emu.bus_lost, 0);
    next_seq[2] += 3;                            /* three of OBU 2's packets lost on the bus */
    run(&c, 1000, 2000, x, 3, -1, 190, sent);
    next_seq[3] += 1;
    run(&c, 2000, 2500, x, 3, -1, 190, sent);
    assert_int_equal(emu.bus_lost, 4);
    assert_int_equal(emu.bus_gaps, 2);
    assert_int_equal(emu.obu[1].tx_seq.lost, 3);  /* slot 1: OBU 2, the second to appear */
    assert_int_equal(emu.bus_restarts, 0);
    next_seq[2] = 0;                             /* OBU 2 restarted: not loss */
    run(&c, 2500, 3100, x, 3, -1, 190, sent);
    run(&c, 3100, 3300, x, 3, -1, 190, NULL);    /* drain */
    assert_int_equal(emu.bus_lost, 4);
    assert_int_equal(emu.bus_restarts, 1);
    /* the air lost nothing (perfect), and the statistics say so */
    assert_int_equal(c.rx[1], sent[2] + sent[3]);
    for (int i = 0; i < c.last.n_links; i++)
        assert_int_equal(c.last.links[i].sent, c.last.links[i].delivered);
    assert_int_equal(c.rx_seq_breaks, 0);
    for (int id = 1; id <= 3; id++)
        assert_int_equal(c.last_rx_seq[id], c.rx[id]);
}

static void test_unicast_and_parts(void **state_)
{
    (void)state_;
    init(1, 0.0, 2);
    cap_t c = {.min_latency_us = INT64_MAX};
    double x[4] = {0, 0, 50, 80};
    int sent[4] = {0};
    /* 1200 bytes: 7 slots, two resources of 4 sub-channels per RRI */
    run(&c, 0, 1000, x, 3, 3, 1200, sent);
    run(&c, 1000, 1200, x, 3, 3, 1200, NULL);
    assert_int_equal(c.rx[3], sent[1] + sent[2]);
    assert_int_equal(c.rx[2], 0);
    assert_int_equal(c.rx[1], 0);
    assert_int_equal(emu.obu[0].n_res, 2);
    assert_int_equal(emu.obu[0].l_subch, 4);
}

static void test_losses_by_distance(void **state_)
{
    (void)state_;
    init(0, 0.0, 3);
    cap_t c = {.min_latency_us = INT64_MAX};
    double x[3] = {0, 0, 2000};   /* -113 dBm: every packet below P_sen */
    int sent[3] = {0};
    run(&c, 0, 2001, x, 2, -1, 190, sent);
    assert_int_equal(c.rx[1] + c.rx[2], 0);
    assert_int_equal(c.last.n_links, 2);
    for (int i = 0; i < 2; i++) {
        assert_true(c.last.links[i].sent > 0);
        assert_int_equal(c.last.links[i].lost_sen, c.last.links[i].sent);
        assert_near(c.last.links[i].distance_m, 2000.0, 1.0);
    }
    /* close: nearly everything arrives (HD and the BLER floor remain) */
    init(0, 0.0, 4);
    memset(&c, 0, sizeof c);
    c.min_latency_us = INT64_MAX;
    double y[3] = {0, 0, 100};
    memset(sent, 0, sizeof sent);
    run(&c, 0, 10001, y, 2, -1, 190, sent);
    run(&c, 10001, 10201, y, 2, -1, 190, NULL);
    assert_true(c.rx[2] >= sent[1] - 3);
}

/* Each delivery is numbered among its sender's packets of its inner type
 * decided for that receiver, with how many of those before it were lost
 * (ota link_seq, link_lost): per type apart, and adding up to the link
 * statistics. */
static void test_link_numbers_per_type(void **state_)
{
    (void)state_;
    init(0, 0.0, 5);
    cap_t c = {.min_latency_us = INT64_MAX};
    double x[4] = {0, 0, 400, 550};
    int sent[4] = {0};
    for (int64_t t = 0; t < 10000; t += 100) {
        next_type = (uint8_t)(t / 100 % 3 == 0);   /* a third of the packets of type 1 */
        run(&c, t, t + 100, x, 3, -1, 190, sent);
    }
    next_type = 0;
    run(&c, 10000, 10400, x, 3, -1, 190, NULL);   /* drain, and a last statistics period */
    assert_int_equal(c.link_seq_breaks, 0);
    int64_t lost_all = 0, rx_all = 0;
    for (int s = 1; s <= 3; s++)
        for (int r = 1; r <= 3; r++) {
            if (s == r)
                continue;
            int64_t seq = 0, lost = 0, rx = 0;
            for (int k = 0; k < 2; k++) {
                assert_true(c.link_rx[s][r][k] > 0);
                /* numbered 1, 2, 3 ... per type: deliveries and losses make the last number */
                assert_int_equal(c.link_rx[s][r][k] + c.link_lost[s][r][k], c.link_seq[s][r][k]);
                seq += c.link_seq[s][r][k];
                lost += c.link_lost[s][r][k];
                rx += c.link_rx[s][r][k];
            }
            /* losses after a type's last delivery are not yet numbered
             * (at 550 m, a run of ten is rare) */
            assert_true(lost <= c.stat_lost[s][r] && c.stat_lost[s][r] <= lost + 10);
            assert_int_equal(c.stat_sent[s][r] - seq, c.stat_lost[s][r] - lost);
            lost_all += lost;
            rx_all += rx;
        }
    printf("link numbers: %lld delivered, %lld numbered lost\n", (long long)rx_all, (long long)lost_all);
    assert_true(lost_all > 50 && rx_all > 200);
}

static void test_bad_input_counted(void **state_)
{
    (void)state_;
    init(1, 0.0, 5);
    cap_t c = {.min_latency_us = INT64_MAX};
    double x[2] = {0, 0};
    run(&c, 0, 101, x, 1, -1, 190, NULL);
    uint8_t junk[40];
    for (int i = 0; i < 40; i++)
        junk[i] = (uint8_t)(i * 37);
    assert_true(sl_emu_on_ota_tx(&emu, junk, 40) < 0);
    assert_true(sl_emu_on_ota_tx(&emu, NULL, 0) < 0);
    assert_int_equal(emu.rx_malformed, 2);
    /* unknown sender */
    assert_true(send(9, -1, 190, 101) < 0);
    assert_int_equal(emu.rx_unknown, 1);
    /* out-of-range fields */
    static cp_ota_packet_t p;
    static uint8_t buf[2048];
    memset(&p, 0, sizeof p);
    p.src_id = 1;
    p.dst_id = -1;
    p.air_bytes = 100;
    p.len = 2000;   /* more than MAX_BYTES */
    int len = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    assert_true(sl_emu_on_ota_tx(&emu, buf, len) < 0);
    p.len = 10;
    p.rri_ms = 33;
    len = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    assert_true(sl_emu_on_ota_tx(&emu, buf, len) < 0);
    p.rri_ms = 100;
    p.air_bytes = 0;
    len = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    assert_true(sl_emu_on_ota_tx(&emu, buf, len) < 0);
    assert_int_equal(emu.rx_malformed, 5);
    /* truncated valid message */
    p.air_bytes = 100;
    len = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    assert_true(sl_emu_on_ota_tx(&emu, buf, len - 5) < 0);
    assert_int_equal(emu.rx_malformed, 6);
    /* queue overflow: capacity SL_EMU_QUEUE_CAP */
    int ok = 0;
    for (int i = 0; i < SL_EMU_QUEUE_CAP + 8; i++)
        ok += send(1, -1, 190, 101) == 0;
    assert_int_equal(ok, SL_EMU_QUEUE_CAP);
    assert_int_equal(emu.q_overflow, 8);
    /* counters reach LINK_STATS */
    run(&c, 101, 1001, x, 1, -1, 190, NULL);
    assert_true(c.stats >= 1);
    assert_int_equal(c.last.rx_malformed, 6);
    assert_int_equal(c.last.rx_unknown_sender, 1);
}

static void test_background_and_determinism(void **state_)
{
    (void)state_;
    uint64_t h[2];
    float cbr = 0;
    for (int k = 0; k < 2; k++) {
        init(0, 0.1, 77);
        cap_t c = {.min_latency_us = INT64_MAX};
        double x[3] = {0, 0, 250};
        int sent[3] = {0};
        run(&c, 0, 3001, x, 2, -1, 190, sent);
        h[k] = c.hash;
        cbr = c.last.cbr;
        assert_int_equal(c.last.n_background, 300);
        assert_true(c.rx[1] > 0 && c.rx[2] > 0);
    }
    assert_true(h[0] == h[1]);
    print_message("CBR with 0.1 veh/m background: %.3f\n", (double)cbr);
    assert_true(cbr > 0.1f && cbr < 0.4f);
}

/* A burst of n packets of two slots from OBU 2 to OBU 1 in subframe sf,
 * reserving rsv slots per 100 ms. */
static void burst(int n, int rsv, int64_t sf)
{
    static cp_ota_packet_t p;
    static uint8_t buf[2048];
    for (int k = 0; k < n; k++) {
        memset(&p, 0, sizeof p);
        p.utime = T0_US + sf * 1000;
        p.src_id = 2;
        p.dst_id = 1;
        p.priority = 4;
        p.air_bytes = 380;
        p.rsv_slots = (int16_t)rsv;
        p.rri_ms = 100;
        p.len = 10;
        int len = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
        assert_int_equal(sl_emu_on_ota_tx(&emu, buf, len), 0);
    }
}

/* Latest delivery of a burst sent at phase 30 of every 100 ms, over 40 s
 * (each resource reselected about 40 times): 20 two-slot packets filling
 * all 10 resources of 4 sub-channels it reserves. */
static int64_t worst_burst_latency_us(int pdb_ms)
{
    init_pdb(1, 0.0, 11, pdb_ms);
    cap_t c = {.min_latency_us = INT64_MAX};
    for (int64_t sf = 0; sf < 40000; sf++) {
        int64_t now = T0_NS + sf * 1000000 + 20000;
        if (sf % 100 == 0) {
            state(1, CP_VEHICLE_STATE_T_ROLE_EGO, 0, now);
            state(2, CP_VEHICLE_STATE_T_ROLE_HELPER, 30, now);
        }
        if (sf % 100 == 30 && sf >= 1000)
            burst(20, 40, sf);
        if (sf == 2000)
            c.max_latency_us = 0;   /* the first reservations settle */
        sl_emu_tick(&emu, sf, now, capture, &c);
    }
    assert_true(c.rx[1] > 7000);
    return c.max_latency_us;
}

/* With a delay budget the reservations stay within it after the burst's
 * arrival however often they are reselected; without one a resource is
 * reselected mid-queue, anywhere in the 100 ms window. */
static void test_delay_budget_keeps_bursts(void **state_)
{
    (void)state_;
    int64_t with = worst_burst_latency_us(20), without = worst_burst_latency_us(0);
    print_message("worst burst latency: %lld us with a 20 ms budget, %lld us without\n", (long long)with,
                  (long long)without);
    /* arrival one subframe after sending, window to pdb after the arrival,
     * delivery at the end of that subframe */
    assert_true(with <= 22000);
    assert_true(without > 40000);
}

/* The live shape over 20 s: the ego (OBU 1) beacons once per 100 ms; three
 * granted helpers (OBUs 2-4, 20-50 m away) each stream a one-slot fragment
 * per subframe to it (a full queue drops the rest) on grants of 92-100
 * slots that change every second, so each reselects its 24-26 resources of
 * 4 sub-channels then; a fifth OBU only beacons; 0.1 veh/m background.
 * The channel is nearly full, and the helpers' selections raise the RSRP
 * threshold far. Returns the ego's packets lost at the four others after
 * the first 2 s, by cause in lost[4] (HD, SEN, PRO, COL). */
static int ego_packets_lost(int protect, uint64_t seed, int *lost)
{
    sl_emu_cfg_t cfg;
    sl_emu_cfg_default(&cfg);
    cfg.protect_peer = protect;
    cfg.seed = (long long)seed;
    assert_int_equal(sl_emu_init(&emu, &cfg, T0_NS, T0_US), 0);
    memset(next_seq, 0, sizeof next_seq);
    cap_t c = {.min_latency_us = INT64_MAX};
    const double x[6] = {0, 0, 20, 35, 50, -30};
    int base[4] = {0};
    for (int64_t sf = 0; sf < 22000; sf++) {
        int64_t now = T0_NS + sf * 1000000 + 20000;
        if (sf % 100 == 0)
            for (int i = 1; i <= 5; i++)
                state(i, i == 1 ? CP_VEHICLE_STATE_T_ROLE_EGO : CP_VEHICLE_STATE_T_ROLE_HELPER, x[i], now);
        if (sf == 2000)
            memcpy(base, c.ego_lost, sizeof base);   /* the first reservations settle */
        if (sf % 100 == 7)
            assert_int_equal(send_rsv(1, -1, 190, 4, sf), 0);
        if (sf % 100 == 57)
            assert_int_equal(send_rsv(5, -1, 190, 4, sf), 0);
        for (int h = 2; h <= 4 && sf >= 1000; h++)
            (void)send_rsv(h, 1, 190, 4 + ((sf / 1000 + h) % 2 ? 100 : 92), sf);
        sl_emu_tick(&emu, sf, now, capture, &c);
    }
    int n = 0;
    for (int k = 0; k < 4; k++) {
        lost[k] += c.ego_lost[k] - base[k];
        n += c.ego_lost[k] - base[k];
    }
    return n;
}

/* A helper whose streaming resources take the subframe of its ego's
 * resource transmits whenever the ego does: it hears none of the ego's
 * packets (half duplex), requests and grants included, and drowns them at
 * every other receiver (docs/protocol.md). With the channel nearly full,
 * its selection raises the RSRP threshold above the ego's margin, so the
 * standard's exclusion no longer keeps it out; protect_peer does. */
static void test_helpers_keep_out_of_their_egos_subframe(void **state_)
{
    (void)state_;
    int with[4] = {0}, without[4] = {0}, n_with = 0, n_without = 0;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        n_with += ego_packets_lost(1, seed, with);
        n_without += ego_packets_lost(0, seed, without);
    }
    print_message("ego packets lost at 4 OBUs over 3 x 20 s (2400 receptions): %d with protect_peer "
                  "(HD %d, COL %d), %d without (HD %d, COL %d)\n",
                  n_with, with[0], with[3], n_without, without[0], without[3]);
    assert_true(n_without >= 300);   /* the harm is there to remove */
    assert_true(n_with * 3 <= n_without);
    assert_true(with[0] * 4 <= without[0]);
    assert_true(with[3] * 2 <= without[3]);
}

int main(void)
{
    cp_log_init("test_sl_emu", CP_LOG_ERROR);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_perfect_broadcast),
        cmocka_unit_test(test_unicast_and_parts),
        cmocka_unit_test(test_bus_loss_told_apart),
        cmocka_unit_test(test_losses_by_distance),
        cmocka_unit_test(test_link_numbers_per_type),
        cmocka_unit_test(test_bad_input_counted),
        cmocka_unit_test(test_background_and_determinism),
        cmocka_unit_test(test_delay_budget_keeps_bursts),
        cmocka_unit_test(test_helpers_keep_out_of_their_egos_subframe),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
