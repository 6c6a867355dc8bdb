/* The bridge core with real LCM (memq://) and real DDS participants in one
 * process, inside a loopback-only namespace (NETNS) with a loopback-only
 * Cyclone config: LCM -> DDS forwarding, DDS -> LCM injection with loop
 * prevention on a "both" route (the injected message comes back to the
 * bridge's own LCM subscription and is not written to DDS again),
 * conversion errors (counted exactly, logged sparsely), the deadline counter,
 * and the status report published
 * once per period (time given as an argument, no burst after a stall). */
#define _POSIX_C_SOURCE 200809L
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "bridge.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "probe_msgs.h"

#define DDS_LO "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>" \
               "<AllowMulticast>false</AllowMulticast></General><Discovery>"     \
               "<ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/>" \
               "</Peers></Discovery>"

static cpb_bridge_t bridge;
static cpb_routes_t rt;
static lcm_t *lc;
static dds_entity_t pp_bridge, pp_peer;
static cpb_lcm_any_t msg;
static uint8_t jpeg[1000], buf[CPB_LCM_BUF_MAX];
static cpb_dds_any_t peer_sample;

/* LCM-side observer of one channel. */
typedef struct {
    int n;
    int len;
    uint8_t data[8192];
} seen_t;
static seen_t seen_fused, seen_status;

static void on_seen(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    seen_t *s = u;
    (void)ch;
    s->n++;
    s->len = (int)rb->data_size;
    if (rb->data_size <= sizeof s->data)
        memcpy(s->data, rb->data, rb->data_size);
}

static void add_route(const char *ch, const char *topic, const char *type, cpb_dir_t dir, long long deadline)
{
    cpb_route_t *r = &rt.r[rt.n++];
    memset(r, 0, sizeof *r);
    (void)snprintf(r->channel, sizeof r->channel, "%s", ch);
    (void)snprintf(r->topic, sizeof r->topic, "%s", topic);
    r->type = cpb_type_find(type);
    r->dir = dir;
    r->reliable = 1;
    r->history = 16;
    r->deadline_ms = deadline;
}

static dds_entity_t peer_endpoint(const char *topic, const char *type, int writer, long long deadline_ms)
{
    dds_entity_t tp = dds_create_topic(pp_peer, cpb_type_find(type)->desc, topic, NULL, NULL);
    assert_true(tp > 0);
    dds_qos_t *q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 16);
    if (deadline_ms > 0)
        dds_qset_deadline(q, DDS_MSECS(deadline_ms));
    dds_entity_t e = writer ? dds_create_writer(pp_peer, tp, q, NULL) : dds_create_reader(pp_peer, tp, q, NULL);
    dds_delete_qos(q);
    assert_true(e > 0);
    return e;
}

/* Runs the bridge until cond() or 5 s (generous: a loaded 2-core box). */
static void run_until(int (*cond)(void))
{
    cp_mono_ns_t end = cp_mono_now() + 5 * CP_NS_PER_S;
    while (!cond() && cp_mono_now() < end) {
        cp_mono_ns_t now = cp_mono_now();
        assert_true(cpb_bridge_step(&bridge, now, now + 20 * CP_NS_PER_MS, NULL) >= 0);
    }
}

static dds_entity_t g_writer, g_reader;
static int writer_matched(void)
{
    dds_publication_matched_status_t st;
    return dds_get_publication_matched_status(g_writer, &st) == 0 && st.current_count >= 1;
}

static int setup(void **state)
{
    (void)state;
    lc = lcm_create("memq://");
    pp_bridge = dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL);
    pp_peer = dds_create_participant(DDS_DOMAIN_DEFAULT, NULL, NULL);
    if (!lc || pp_bridge <= 0 || pp_peer <= 0)
        return -1;
    rt.n = 0;
    add_route("FUSED_1", "rt/cpobu/veh1/fused_objects", "fused_objects", CPB_BOTH, 0);
    add_route("VEH_STATE_2", "rt/cpobu/veh2/vehicle_state", "vehicle_state", CPB_DDS_TO_LCM, 50);
    add_route("GRANT_1", "rt/cpobu/veh1/grant", "grant", CPB_LCM_TO_DDS, 0);
    memset(&seen_fused, 0, sizeof seen_fused);
    memset(&seen_status, 0, sizeof seen_status);
    if (!lcm_subscribe(lc, "FUSED_1", on_seen, &seen_fused) ||
        !lcm_subscribe(lc, "BRIDGE_STATUS", on_seen, &seen_status))
        return -1;
    return cpb_bridge_init(&bridge, &rt, lc, pp_bridge, "BRIDGE_STATUS", CP_NS_PER_S, 0) == CP_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    cpb_bridge_fini(&bridge);
    (void)dds_delete(pp_peer);
    (void)dds_delete(pp_bridge);
    lcm_destroy(lc);
    return 0;
}

static int fused_forwarded(void) { return bridge.cnt.lcm_to_dds >= 1; }

static void test_lcm_to_dds(void **state)
{
    (void)state;
    g_reader = peer_endpoint("rt/cpobu/veh1/grant", "grant", 0, 0);
    /* The bridge's GRANT_1 writer must see the peer reader before we publish. */
    g_writer = bridge.routes[2].writer;
    run_until(writer_matched);
    assert_true(writer_matched());
    const cpb_type_t *t = cpb_type_find("grant");
    probe_fill(t, 11, 42, &msg, jpeg, 0);
    int n = probe_encode(t, &msg, buf, (int)sizeof buf);
    assert_int_equal(lcm_publish(lc, "GRANT_1", buf, (unsigned)n), 0);
    run_until(fused_forwarded);
    assert_int_equal(bridge.cnt.lcm_to_dds, 1);
    void *ptrs[1] = { NULL };
    dds_sample_info_t si[1];
    int got = 0;
    for (int i = 0; i < 500 && got == 0; i++) {
        got = dds_take(g_reader, ptrs, si, 1, 1);
        if (got == 0)
            dds_sleepfor(DDS_MSECS(10));
    }
    assert_int_equal(got, 1);
    const cpobu_msgs_msg_dds__Grant_ *g = ptrs[0];
    assert_int_equal(g->seq, 42);
    assert_int_equal(g->n_helpers, msg.grant.n_helpers);
    assert_int_equal(g->helper_ids[15], msg.grant.helper_ids[15]);
    assert_true(g->valid_until_utime == msg.grant.valid_until_utime);
    (void)dds_return_loan(g_reader, ptrs, got);
}

static int fused_injected_and_echoed(void) { return seen_fused.n >= 1 && bridge.cnt.loops_suppressed >= 1; }

static void test_dds_to_lcm_does_not_loop(void **state)
{
    (void)state;
    g_writer = peer_endpoint("rt/cpobu/veh1/fused_objects", "fused_objects", 1, 0);
    g_reader = peer_endpoint("rt/cpobu/veh1/fused_objects", "fused_objects", 0, 0);
    run_until(writer_matched);
    const cpb_type_t *t = cpb_type_find("fused_objects");
    probe_fill(t, 12, 7, &msg, jpeg, 0);
    int n = probe_encode(t, &msg, buf, (int)sizeof buf);
    assert_int_equal(t->lcm_to_dds(buf, n, &peer_sample, &bridge.scratch), CP_OK);
    assert_int_equal(dds_write(g_writer, &peer_sample), 0);
    run_until(fused_injected_and_echoed);
    /* Injected once into LCM, byte-identical to what a LCM publisher would send. */
    assert_int_equal(seen_fused.n, 1);
    assert_int_equal(seen_fused.len, n);
    assert_memory_equal(seen_fused.data, buf, (size_t)n);
    assert_int_equal(bridge.cnt.dds_to_lcm, 1);
    assert_int_equal(bridge.cnt.loops_suppressed, 1);
    assert_int_equal(bridge.cnt.lcm_to_dds, 0);
    /* Give a wrongly forwarded echo time to arrive: the peer reader saw only
     * its own participant's sample if anything (the peer writer is local to
     * it, so it sees that one), never a second copy from the bridge. */
    cp_mono_ns_t end = cp_mono_now() + 300 * CP_NS_PER_MS;
    while (cp_mono_now() < end)
        (void)cpb_bridge_step(&bridge, cp_mono_now(), end, NULL);
    void *ptrs[4] = { NULL };
    dds_sample_info_t si[4];
    int got = dds_take(g_reader, ptrs, si, 4, 4);
    assert_true(got <= 1);
    if (got > 0)
        (void)dds_return_loan(g_reader, ptrs, got);
    assert_int_equal(bridge.cnt.lcm_to_dds, 0);

    /* The same bytes published later by a real LCM publisher are forwarded. */
    assert_int_equal(lcm_publish(lc, "FUSED_1", buf, (unsigned)n), 0);
    run_until(fused_forwarded);
    assert_int_equal(bridge.cnt.lcm_to_dds, 1);
    assert_int_equal(bridge.cnt.loops_suppressed, 1);
}

static int conv_error(void) { return bridge.cnt.conversion_errors >= 1; }
static int ten_conv_errors(void) { return bridge.cnt.conversion_errors >= 10; }
static int status_seen(void) { return seen_status.n >= 1; }

static void test_conversion_error_and_status(void **state)
{
    (void)state;
    const uint8_t junk[40] = { 1, 2, 3 };
    assert_int_equal(lcm_publish(lc, "GRANT_1", junk, sizeof junk), 0);
    run_until(conv_error);
    assert_int_equal(bridge.cnt.conversion_errors, 1);
    assert_int_equal(bridge.cnt.lcm_to_dds, 0);
    /* A malformed stream is counted exactly but logged sparsely (1, 2, 4, 8). */
    const uint64_t warns = cp_log_count[CP_LOG_WARN];
    for (int i = 0; i < 9; i++)
        assert_int_equal(lcm_publish(lc, "GRANT_1", junk, sizeof junk), 0);
    run_until(ten_conv_errors);
    assert_int_equal(bridge.cnt.conversion_errors, 10);
    assert_int_equal(cp_log_count[CP_LOG_WARN] - warns, 3);

    /* Time is an argument: nothing before the period, one report at it. */
    assert_int_equal(cpb_bridge_tick(&bridge, CP_NS_PER_S - 1, 111), 0);
    assert_int_equal(cpb_bridge_tick(&bridge, CP_NS_PER_S, 222), 1);
    run_until(status_seen);
    assert_int_equal(seen_status.n, 1);
    cp_bridge_status_t st;
    assert_true(cp_bridge_status_t_decode(seen_status.data, 0, seen_status.len, &st) > 0);
    assert_int_equal(st.seq, 0);
    assert_int_equal(st.utime, 222);
    assert_int_equal(st.n_routes, 3);
    assert_int_equal(st.conversion_errors, 10);
    assert_int_equal(st.lcm_to_dds, 0);
    assert_int_equal(st.loops_suppressed, 0);
    /* A stall of ten periods gives one report, not ten. */
    assert_int_equal(cpb_bridge_tick(&bridge, 11 * CP_NS_PER_S, 333), 1);
    assert_int_equal(cpb_bridge_tick(&bridge, 11 * CP_NS_PER_S + 1, 334), 0);
    assert_int_equal(cpb_bridge_next_tick(&bridge), 12 * CP_NS_PER_S);
}

static int vs_injected(void) { return bridge.cnt.dds_to_lcm >= 1; }

static void test_deadline_missed_counted(void **state)
{
    (void)state;
    /* Route VEH_STATE_2 requests a 50 ms deadline; the peer offers 50 ms too
     * and writes once, then falls silent for 400 ms. */
    g_writer = peer_endpoint("rt/cpobu/veh2/vehicle_state", "vehicle_state", 1, 50);
    run_until(writer_matched);
    const cpb_type_t *t = cpb_type_find("vehicle_state");
    probe_fill(t, 13, 1, &msg, jpeg, 0);
    int n = probe_encode(t, &msg, buf, (int)sizeof buf);
    assert_int_equal(t->lcm_to_dds(buf, n, &peer_sample, &bridge.scratch), CP_OK);
    assert_int_equal(dds_write(g_writer, &peer_sample), 0);
    run_until(vs_injected);
    assert_int_equal(bridge.cnt.dds_to_lcm, 1);
    dds_sleepfor(DDS_MSECS(400));
    assert_int_equal(cpb_bridge_tick(&bridge, CP_NS_PER_S, 1), 1);
    assert_true(bridge.cnt.deadline_missed >= 1);
    assert_int_equal(bridge.cnt.dropped, 0);
}

static void test_init_rejects_bad_arguments(void **state)
{
    (void)state;
    static cpb_bridge_t b2;
    assert_int_equal(cpb_bridge_init(&b2, &rt, NULL, pp_bridge, "", CP_NS_PER_S, 0), CP_ERR_ARG);
    assert_int_equal(cpb_bridge_init(&b2, &rt, lc, 0, "", CP_NS_PER_S, 0), CP_ERR_ARG);
    assert_int_equal(cpb_bridge_init(&b2, &rt, lc, pp_bridge, "", 0, 0), CP_ERR_ARG);
}

int main(void)
{
    if (setenv("CYCLONEDDS_URI", DDS_LO, 1) != 0)
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_lcm_to_dds, setup, teardown),
        cmocka_unit_test_setup_teardown(test_dds_to_lcm_does_not_loop, setup, teardown),
        cmocka_unit_test_setup_teardown(test_conversion_error_and_status, setup, teardown),
        cmocka_unit_test_setup_teardown(test_deadline_missed_counted, setup, teardown),
        cmocka_unit_test_setup_teardown(test_init_rejects_bad_arguments, setup, teardown),
    };
    return cmocka_run_group_tests_name("dds_bridge", tests, NULL, NULL);
}
