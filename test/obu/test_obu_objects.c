/* Helpers in share = objects mode, end to end over memq:// on fake time
 * (obu_testbed.h): the own perception taken from OBJECTS_<id>, the Ack's
 * demand for one list, the lists the generation rules let go under the
 * grant (docs/object_lists.md), trimmed to the budget, and the ego's checks
 * before it passes a list on to cp-detect on HELPER_OBJECTS_<ego>.
 *
 * Expected values are worked out here from the rules and the message's
 * documented sizes (114 bytes plus 40 per object), not read back from the code. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "cp_beacon_t.h"
#include "cp_channels.h"
#include "cp_ego_cycle_t.h"
#include "cp_grant_t.h"
#include "cp_log.h"
#include "cp_object_list.h"
#include "cp_time.h"
#include "obu_testbed.h"
#include "ota.h"

#define MAX_LISTS 64
#define SLOT_BITS 1544          /* the configuration's default slot */
#define PERCEPT_DELAY_US 30000  /* capture to the perception's arrival */

static obu_t ego, h1, h2, h3;
static testbed_t tb;
static int bed_is_up;
static obu_config_t cfg;
static cp_ego_cycle_t last_cycle;
static int n_cycles;
static cp_object_list_t lists[MAX_LISTS];   /* HELPER_OBJECTS_0, in order */
static int64_t list_at_ns[MAX_LISTS];
static int n_lists;
static int64_t ack_demand[4];                /* the newest Ack's demand per helper id */
static int64_t percept_seq[4];
static uint8_t buf[4096];

static void on_cycle(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (cp_ego_cycle_t_decode(rb->data, 0, (int)rb->data_size, &last_cycle) > 0)
        n_cycles++;
}

static void on_list(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (n_lists < MAX_LISTS && cp_object_list_t_decode(rb->data, 0, (int)rb->data_size, &lists[n_lists]) > 0)
        list_at_ns[n_lists++] = tb.mono_ns;
}

static void on_tx(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    static cp_ota_packet_t p;
    cp_beacon_t b;
    if (cp_ota_packet_t_decode(rb->data, 0, (int)rb->data_size, &p) < 0 || ota_kind(p.data, p.len) != OTA_BEACON ||
        cp_beacon_t_decode(p.data, 0, p.len, &b) < 0)
        return;
    if (b.request_id >= 0 && b.vehicle_id >= 1 && b.vehicle_id <= 3)
        ack_demand[b.vehicle_id] = b.demand_bits;
}

/* |a - b| <= tol, in double (cmocka's float check rounds to float). */
#define assert_near(a, b, tol) assert_true(fabs((double)(a) - (double)(b)) <= (tol))

static const double state_x[] = {0.0, 30.0, 45.0, 120.0};
static const double state_v[] = {15.0, 14.0, 12.0, 10.0};

static void publish_states(void)
{
    for (int id = 0; id < 4; id++)
        tb_publish_pose(&tb, id, state_x[id], 0.0, 0.0, 0, state_v[id], id == 0 ? 1 : 0);
}

/* A perception as vehicle id's cp-detect publishes it: referenced to its
 * camera 1 m ahead of the vehicle, heading 0, captured PERCEPT_DELAY_US
 * ago; n persons, ids first_id + k, best first, at (20 + 2k, k % 3 - 1) m
 * from the camera. */
static void make_percept(cp_object_list_t *l, int32_t id, int n, int first_id)
{
    memset(l, 0, sizeof *l);
    l->utime = tb.wall_us;
    l->seq = percept_seq[id]++;
    l->src_id = id;
    l->dst_id = -1;
    l->grant_seq = -1;
    l->frame_id = tb.wall_us / 100000;
    l->reference_utime = tb.wall_us - PERCEPT_DELAY_US;
    l->ref_x = state_x[id] + 1.0;
    l->ref_y = 0.0;
    l->sensor_z = 1.5f;
    l->sensor_pitch_rad = 0.05f;
    l->hfov_rad = 1.0f;
    l->range_m = 120.0f;
    l->image_w = 640;
    l->image_h = 480;
    l->n = (int16_t)n;
    for (int k = 0; k < n; k++) {
        cp_list_object_t *o = &l->objects[k];
        o->object_id = (int16_t)(first_id + k);
        o->score = 0.9f - 0.01f * (float)k;
        o->x_m = 20.0f + 2.0f * (float)k;
        o->y_m = (float)(k % 3 - 1);
        o->sigma_m = 0.5f;
        o->box[0] = 300;
        o->box[1] = 200;
        o->box[2] = 20;
        o->box[3] = 50;
    }
    assert_int_equal(objl_check(l), OBJL_OK);
}

static void publish_percept(const cp_object_list_t *l, int32_t on_id)
{
    char ch[CP_CHANNEL_MAX];
    int len = cp_object_list_t_encode(buf, 0, (int)sizeof buf, l);
    assert_true(len > 0);
    tb_publish_raw(&tb, cp_channel(ch, CP_CH_OBJECTS, on_id), buf, len);
}

static void bed_up(void)
{
    tb_init(&tb);
    bed_is_up = 1;
    n_cycles = n_lists = 0;
    memset(ack_demand, 0, sizeof ack_demand);
    memset(percept_seq, 0, sizeof percept_seq);
    assert_int_equal(tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h1, 1, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h2, 2, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h3, 3, OBU_ROLE_HELPER, &cfg), 0);
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE "0", on_cycle, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_HELPER_OBJECTS "0", on_list, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_OTA_TX, on_tx, NULL);
    publish_states();
}

static int setup(void **state)
{
    (void)state;
    cp_log_init("test", CP_LOG_ERROR);
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &cfg), 0);
    cfg.visibility_from_gt = 0;
    cfg.max_helpers = 2;
    cfg.cycle_ms = 1000;
    cfg.ack_window_ms = 200;
    cfg.grant_validity_ms = 1500;
    cfg.silent_ms = 400;
    (void)snprintf(cfg.objective, sizeof cfg.objective, "paper");
    (void)snprintf(cfg.share, sizeof cfg.share, "objects");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (bed_is_up)
        tb_fini(&tb);
    bed_is_up = 0;
    return 0;
}

static obu_t *helper_by_id(int id) { return id == 1 ? &h1 : id == 2 ? &h2 : &h3; }

/* Runs to the first decision (cycle 1 at t = 1 s, window 200 ms). */
static void first_decision(void)
{
    tb_run(&tb, 1000 + 200 + 20);
    assert_int_equal(n_cycles, 1);
    assert_int_equal(last_cycle.n_selected, 2);
}

/* Bits a list of n objects occupies: whole slots of SLOT_BITS. */
static int64_t list_cost_bits(int n)
{
    int64_t bits = (114 + 40 * (int64_t)n) * 8;
    return (bits + SLOT_BITS - 1) / SLOT_BITS * SLOT_BITS;
}

/* Before any perception the Ack asks for a list of 8 (3 slots), and the
 * grant gives at least that. */
static void test_demand_is_one_list(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    for (int k = 0; k < 2; k++) {
        int id = last_cycle.selected_ids[k];
        assert_int_equal(ack_demand[id], list_cost_bits(8));
        assert_int_equal(list_cost_bits(8), 3 * SLOT_BITS);
        assert_true(helper_by_id(id)->helper.granted);
        assert_true((int64_t)helper_by_id(id)->helper.slots * SLOT_BITS >= list_cost_bits(8));
    }
}

/* A granted helper fed a perception every 100 ms (4 tracked persons, a
 * fifth from the third perception on) sends a list at the first one (all
 * new), at the third (a new person), and 500 ms after that (T_GenCpmMax /
 * 2 since the persons were last included), nothing in between; each
 * arrives at the ego, is passed on, and says where the helper's camera saw
 * its persons, referenced to the vehicle where it was at the capture. */
static void test_lists_follow_the_rules_to_the_ego(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    int id = last_cycle.selected_ids[0];
    obu_t *h = helper_by_id(id);
    int64_t grant_seq = h->helper.grant_seq;   /* the next cycle's grant comes after the lists */
    static cp_object_list_t sent[10];
    int64_t at[10];
    for (int k = 0; k < 10; k++) {
        publish_states();
        make_percept(&sent[k], id, k < 2 ? 4 : 5, 0);
        at[k] = tb.mono_ns;
        publish_percept(&sent[k], id);
        tb_run(&tb, 100);
    }
    int mine[MAX_LISTS], n = 0;
    for (int i = 0; i < n_lists; i++)
        if (lists[i].src_id == id)
            mine[n++] = i;
    assert_int_equal(n, 3);
    const int from[] = {0, 2, 7};
    for (int j = 0; j < 3; j++) {
        const cp_object_list_t *l = &lists[mine[j]];
        const cp_object_list_t *p = &sent[from[j]];
        assert_int_equal(list_at_ns[mine[j]], at[from[j]]);   /* sent as the perception came */
        assert_int_equal(l->seq, j);
        assert_int_equal(l->dst_id, 0);
        assert_int_equal(l->grant_seq, grant_seq);
        assert_int_equal(l->reference_utime, p->reference_utime);
        assert_int_equal(l->n, p->n);
        assert_int_equal(objl_check(l), OBJL_OK);
        /* the vehicle at the capture: its state moved back 30 ms at its speed */
        assert_near(l->ref_x, state_x[id] - state_v[id] * PERCEPT_DELAY_US / 1e6, 1e-9);
        assert_near(l->ref_y, 0.0, 1e-9);
        assert_near(l->sensor_dx, 1.0 + state_v[id] * PERCEPT_DELAY_US / 1e6, 1e-5);
        assert_near(l->speed_mps, state_v[id], 1e-6);
        for (int k = 0; k < l->n; k++) {
            double wx, wy, px, py;
            objl_world(l, k, &wx, &wy);
            objl_world(p, k, &px, &py);
            assert_near(wx, px, 1e-4);
            assert_near(wy, py, 1e-4);
            assert_int_equal(l->objects[k].object_id, k);
        }
    }
    assert_int_equal(h->helper.lists_sent, 3);
    assert_int_equal(h->helper.lists_trimmed, 0);
    assert_int_equal(ego.ego.lists_published, n_lists);
}

/* The helper sees nobody after one list with objects: T_GenCpmMax (1 s)
 * after that list a list without objects, of the newest perception, tells
 * the ego its sensor is there and sees nobody; none goes before. A helper
 * whose perception stalls while it saw someone sends nothing more. */
static void test_list_without_objects_after_a_second(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    tb_run(&tb, 300);
    int a = last_cycle.selected_ids[0], b = last_cycle.selected_ids[1];
    static cp_object_list_t p, nobody;
    publish_states();
    make_percept(&p, a, 2, 0);
    int64_t t0 = tb.mono_ns;
    publish_percept(&p, a);
    make_percept(&p, b, 3, 0);
    publish_percept(&p, b);
    tb_run(&tb, 100);
    make_percept(&nobody, a, 0, 0);
    publish_percept(&nobody, a);
    tb_run(&tb, 1000);
    assert_true(helper_by_id(a)->helper.granted && helper_by_id(b)->helper.granted);
    int mine[MAX_LISTS], n = 0, of_b = 0;
    for (int i = 0; i < n_lists; i++) {
        if (lists[i].src_id == a)
            mine[n++] = i;
        of_b += lists[i].src_id == b;
    }
    assert_int_equal(n, 2);
    assert_int_equal(lists[mine[0]].n, 2);
    assert_int_equal(list_at_ns[mine[0]], t0);
    const cp_object_list_t *e = &lists[mine[1]];
    assert_int_equal(e->n, 0);
    assert_int_equal(list_at_ns[mine[1]], t0 + 1000 * CP_NS_PER_MS);
    assert_int_equal(e->reference_utime, nobody.reference_utime);
    assert_int_equal(objl_check(e), OBJL_OK);
    assert_int_equal(helper_by_id(a)->helper.lists_empty, 1);
    assert_int_equal(of_b, 1);   /* stalled after seeing three: quiet */
    assert_int_equal(helper_by_id(b)->helper.lists_empty, 0);
}

/* A grant too small for the whole perception: the list carries the best
 * objects that fit (the perception is best first) and counts the cut. */
static void test_list_trimmed_to_the_budget(void **state)
{
    (void)state;
    cfg.rb_slots = 6;   /* two helpers share 6 slots: one of them has at most 3 */
    bed_up();
    cfg.rb_slots = 300;
    first_decision();
    int a = last_cycle.selected_ids[0], b = last_cycle.selected_ids[1];
    int id = helper_by_id(a)->helper.slots <= helper_by_id(b)->helper.slots ? a : b;
    obu_t *h = helper_by_id(id);
    int slots = h->helper.slots;
    assert_true(slots >= 1 && slots <= 3);
    int fit = -1;   /* the most objects whose list fits the slots */
    for (int n = 0; n <= CP_MAX_LIST_OBJECTS; n++)
        if (list_cost_bits(n) <= (int64_t)slots * SLOT_BITS)
            fit = n;
    assert_true(fit >= 0 && fit < CP_MAX_LIST_OBJECTS);
    static cp_object_list_t p;
    publish_states();
    make_percept(&p, id, CP_MAX_LIST_OBJECTS, 100);
    publish_percept(&p, id);
    tb_run(&tb, 1);
    int last = -1;
    for (int i = 0; i < n_lists; i++)
        if (lists[i].src_id == id)
            last = i;
    if (fit == 0) {   /* not even one object: nothing goes ("nobody seen" would be false) */
        assert_int_equal(h->helper.lists_no_budget, 1);
        return;
    }
    assert_true(last >= 0);
    assert_int_equal(lists[last].n, fit);
    for (int k = 0; k < fit; k++)
        assert_int_equal(lists[last].objects[k].object_id, 100 + k);
    assert_int_equal(h->helper.lists_trimmed, 1);
}

/* What the helper refuses on OBJECTS_<id>: another vehicle's list, numbers
 * out of range, bytes that do not decode, a list not newer than the one
 * kept; each counted, the kept perception unchanged. A helper in frames
 * mode does not listen at all. */
static void test_helper_refuses_bad_perceptions(void **state)
{
    (void)state;
    bed_up();
    static cp_object_list_t p;
    make_percept(&p, 1, 3, 0);
    publish_percept(&p, 1);
    assert_true(h1.helper.have_percept);
    assert_int_equal(h1.helper.percept.n, 3);
    int64_t kept = h1.helper.percept.reference_utime;

    make_percept(&p, 2, 5, 0);   /* vehicle 2's, on vehicle 1's channel */
    publish_percept(&p, 1);
    assert_int_equal(h1.helper.percepts_not_own, 1);
    tb_run(&tb, 10);
    make_percept(&p, 1, 5, 0);
    p.objects[2].x_m = NAN;
    {
        char ch[CP_CHANNEL_MAX];
        int len = cp_object_list_t_encode(buf, 0, (int)sizeof buf, &p);
        tb_publish_raw(&tb, cp_channel(ch, CP_CH_OBJECTS, 1), buf, len);
        assert_int_equal(h1.helper.percepts_refused[OBJL_NOT_FINITE], 1);
        tb_publish_raw(&tb, ch, buf, 20);   /* truncated */
        assert_int_equal(h1.helper.percepts_refused[OBJL_COUNT], 1);
    }
    make_percept(&p, 1, 6, 0);
    p.reference_utime = kept;   /* not newer */
    publish_percept(&p, 1);
    assert_int_equal(h1.helper.percepts_stale, 1);
    assert_int_equal(h1.helper.percept.n, 3);
    assert_int_equal(h1.helper.percept.reference_utime, kept);
    assert_int_equal(h1.helper.percepts_rx, 5);
}

static void test_frames_mode_ignores_perceptions(void **state)
{
    (void)state;
    (void)snprintf(cfg.share, sizeof cfg.share, "frames");
    bed_up();
    (void)snprintf(cfg.share, sizeof cfg.share, "objects");
    static cp_object_list_t p;
    make_percept(&p, 1, 3, 0);
    publish_percept(&p, 1);
    assert_false(h1.helper.have_percept);
    assert_int_equal(h1.helper.percepts_rx, 0);
}

/* Sends a list straight to the ego's OTA_RX as the air would deliver it:
 * the envelope from env_src, its air encoding cut to len_cut bytes less. */
static void deliver(const cp_object_list_t *l, int32_t env_src, int len_cut)
{
    static cp_ota_packet_t p;
    static uint8_t air[CP_OTA_PACKET_T_MAX_BYTES];
    int len = objl_encode_air(l, air, (int)sizeof air);
    assert_true(len > len_cut);
    memset(&p, 0, sizeof p);
    p.utime = tb.wall_us;
    p.src_id = env_src;
    p.dst_id = l->dst_id;
    p.seq = 1;
    p.len = (int16_t)(len - len_cut);
    p.air_bytes = p.len;
    memcpy(p.data, air, (size_t)p.len);
    int n = cp_ota_packet_t_encode(buf, 0, (int)sizeof buf, &p);
    assert_true(n > 0);
    tb_publish_raw(&tb, CP_CH_OTA_RX "0", buf, n);
}

/* The ego passes on only a whole, checked list from a helper it granted,
 * addressed to it; everything else is counted where it was refused. */
static void test_ego_refuses_hostile_lists(void **state)
{
    (void)state;
    bed_up();
    first_decision();
    int g = last_cycle.selected_ids[0];
    int other = 6 - last_cycle.selected_ids[0] - last_cycle.selected_ids[1];   /* the helper not granted */
    static cp_object_list_t l;
    make_percept(&l, g, 4, 0);
    objl_rereference(&l, state_x[g], 0.0, 0.0);
    l.dst_id = 0;
    l.grant_seq = 1;
    deliver(&l, g, 0);
    assert_int_equal(n_lists, 1);
    assert_int_equal(lists[0].src_id, g);

    l.src_id = other;
    deliver(&l, other, 0);
    assert_int_equal(ego.ego.lists_ungranted, 1);
    l.src_id = 9;
    deliver(&l, 9, 0);
    assert_int_equal(ego.ego.lists_ungranted, 2);
    l.src_id = g;

    l.objects[1].y_m = INFINITY;
    deliver(&l, g, 0);
    assert_int_equal(ego.ego.lists_refused[OBJL_NOT_FINITE], 1);
    l.objects[1].y_m = 0.0f;
    l.objects[0].x_m = 900.0f;   /* beyond its range */
    deliver(&l, g, 0);
    assert_int_equal(ego.ego.lists_refused[OBJL_OBJECT], 1);
    l.objects[0].x_m = 20.0f;

    int64_t malformed = ego.ctx.cnt.rx_malformed, bad_sender = ego.ctx.cnt.rx_bad_sender,
            not_for_me = ego.ctx.cnt.rx_not_for_me;
    deliver(&l, g, 1);   /* a byte short of its n objects */
    assert_int_equal(ego.ctx.cnt.rx_malformed, malformed + 1);
    deliver(&l, other, 0);   /* the envelope's sender is not the list's */
    assert_int_equal(ego.ctx.cnt.rx_bad_sender, bad_sender + 1);
    l.dst_id = 7;
    deliver(&l, g, 0);
    assert_int_equal(ego.ctx.cnt.rx_not_for_me, not_for_me + 1);

    assert_int_equal(n_lists, 1);
    assert_int_equal(ego.ego.lists_published, 1);
    assert_int_equal(ego.ego.lists_rx, 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_demand_is_one_list, setup, teardown),
        cmocka_unit_test_setup_teardown(test_lists_follow_the_rules_to_the_ego, setup, teardown),
        cmocka_unit_test_setup_teardown(test_list_without_objects_after_a_second, setup, teardown),
        cmocka_unit_test_setup_teardown(test_list_trimmed_to_the_budget, setup, teardown),
        cmocka_unit_test_setup_teardown(test_helper_refuses_bad_perceptions, setup, teardown),
        cmocka_unit_test_setup_teardown(test_frames_mode_ignores_perceptions, setup, teardown),
        cmocka_unit_test_setup_teardown(test_ego_refuses_hostile_lists, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
