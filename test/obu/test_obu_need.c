/* The ego's live inputs of the need objective and its per-decision seed,
 * over memq:// with fake time (docs/selection.md section 11): an ego and
 * three helpers on the bench, FUSED_0 messages published here, fragments
 * dropped by a pattern so that frames arrive with different holes.
 *
 * Checked against values worked out here from what was published, not
 * taken from the code: each vehicle's camera heading relative to the ego's
 * (wrapped into (-180, 180]); the grid, walking strips and crossings moved
 * into the ego's frame; the sightings (world -> ego frame, aged by capture
 * time, newest first, stale ones and hostile ones left out and counted);
 * each helper's frame delivery as the mean of 1 - missing_fraction over the
 * HELPER_FRAME_0 messages of the last need_delivery_window_ms, with their
 * count; and the random baseline's draws: different across cycles, the same
 * for the same run seed, different for another. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cp_channels.h"
#include "cp_decode_safe.h"
#include "cp_ego_cycle_t.h"
#include "cp_fused_objects_t.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_time.h"
#include "obu_testbed.h"
#include "ota.h"

#define W 320
#define H 240
#define PI 3.14159265358979323846
#define MAX_HF 400

static obu_t ego, h1, h2, h3;
static testbed_t tb;
static int bed_is_up;
static obu_config_t cfg;
static cp_ego_cycle_t last_cycle;
static int n_cycles;
static int64_t cycle_wall_us;

/* Every HELPER_FRAME_0 message: who, when (wall us), what share arrived. */
static struct {
    int32_t helper;
    int64_t utime;
    double delivered;
} hf[MAX_HF];
static int n_hf, hf_at_cycle;   /* frames published before the last cycle report */

/* The vehicles: ego 0 and helpers 1-3, world pose. */
static const double EGO_X = 10.0, EGO_Y = 3.5, EGO_HEADING = 0.2;
static const double HX[] = {0, 40.0, 55.0, 80.0}, HY[] = {0, 0.0, 3.5, 7.0};
static const double HHEAD[] = {0, 0.7, 3.3, -3.0};   /* rad: 28.6, 177.6 and 176.6 deg from the ego's */

static void on_cycle(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    if (cp_ego_cycle_t_decode(rb->data, 0, (int)rb->data_size, &last_cycle) > 0) {
        n_cycles++;
        cycle_wall_us = tb.wall_us;
        hf_at_cycle = n_hf;
    }
}

static void on_frame(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    (void)u;
    static cp_helper_frame_t f;
    if (cp_helper_frame_t_decode_safe(rb->data, (int)rb->data_size, &f) < 0)
        return;
    if (n_hf < MAX_HF) {
        hf[n_hf].helper = f.helper_id;
        hf[n_hf].utime = f.utime;
        hf[n_hf].delivered = 1.0 - (double)f.missing_fraction;
        n_hf++;
    }
    cp_helper_frame_t_decode_cleanup(&f);
}

/* Drops a pattern of fragments that differs from frame to frame. */
static int drop_fn(void *ctx, const cp_ota_packet_t *p, int32_t dst)
{
    (void)ctx;
    (void)dst;
    if (ota_kind(p->data, p->len) != OTA_FRAGMENT)
        return 0;
    static cp_frame_fragment_t f;
    if (cp_frame_fragment_t_decode(p->data, 0, p->len, &f) < 0)
        return 0;
    return (f.frame_id * 7 + f.frag_index * (p->src_id + 1)) % 5 == 0 || (f.frame_id % 3 == 0 && f.frag_index < 4);
}

static void publish_states(void)
{
    tb_publish_pose(&tb, 0, EGO_X, EGO_Y, EGO_HEADING, 1, 8.0, 1);
    for (int i = 1; i <= 3; i++)
        tb_publish_pose(&tb, i, HX[i], HY[i], HHEAD[i], i - 1, 6.0, 0);
}

static void base_config(void)
{
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &cfg), 0);
    cfg.visibility_from_gt = 0;
    cfg.visual_range_m = 40;
    cfg.max_helpers = 2;
    cfg.cycle_ms = 1000;
    cfg.ack_window_ms = 200;
    cfg.grant_validity_ms = 1500;
    cfg.silent_ms = 400;
    cfg.need_hfov_deg = 50;
    cfg.need_delivery_window_ms = 600;   /* the first frames fall out */
    cfg.need_sighting_max_age_ms = 6000;
    (void)snprintf(cfg.need_crossings, sizeof cfg.need_crossings, "60:64:0.01");
}

static void bed_up(void)
{
    tb_init(&tb);
    bed_is_up = 1;
    n_cycles = n_hf = 0;
    memset(&last_cycle, 0, sizeof last_cycle);
    assert_int_equal(tb_start(&tb, &ego, 0, OBU_ROLE_EGO, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h1, 1, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h2, 2, OBU_ROLE_HELPER, &cfg), 0);
    assert_int_equal(tb_start(&tb, &h3, 3, OBU_ROLE_HELPER, &cfg), 0);
    tb.drop = drop_fn;
    (void)lcm_subscribe(tb.lc, CP_CH_EGO_CYCLE "0", on_cycle, NULL);
    (void)lcm_subscribe(tb.lc, CP_CH_HELPER_FRAME "0", on_frame, NULL);
    publish_states();
}

static int setup(void **state)
{
    (void)state;
    cp_log_init("test", CP_LOG_ERROR);
    base_config();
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

/* Runs ms of bench time with camera frames on every helper every 100 ms. */
static void run_with_frames(int ms, int64_t *frame_id)
{
    for (int t = 0; t < ms; t += 100) {
        if (t % 500 == 0)
            publish_states();
        for (int i = 1; i <= 3; i++)
            tb_publish_camera(&tb, i, *frame_id, W, H, i);
        (*frame_id)++;
        tb_run(&tb, 100);
    }
}

static const sel_vehicle_t *vehicle(const sel_instance_t *in, int32_t id)
{
    for (int i = 0; i < in->n_vehicles; i++)
        if (in->vehicles[i].id == id)
            return &in->vehicles[i];
    fail_msg("vehicle %d not in the instance", id);
    return NULL;
}

static void publish_fused(int32_t ego_id, int64_t seq, int64_t capture_utime, int n, const double (*xyc)[3])
{
    cp_fused_objects_t m;
    memset(&m, 0, sizeof m);
    m.utime = tb.wall_us;
    m.seq = seq;
    m.ego_id = ego_id;
    m.oldest_capture_utime = capture_utime;
    m.n = (int16_t)n;
    for (int k = 0; k < n; k++) {
        m.objects[k].object_id = k;
        m.objects[k].world_x = xyc[k][0];
        m.objects[k].world_y = xyc[k][1];
        m.objects[k].confidence = (float)xyc[k][2];
    }
    static uint8_t buf[16384];
    (void)CP_PUBLISH(tb.lc, CP_CH_FUSED "0", cp_fused_objects_t, &m, buf, sizeof buf);
    tb_run(&tb, 1);
}

#define CLOSE(a, b, tol) assert_true(fabs((a) - (b)) <= (tol))

/* Beacons, FUSED and reassembly become the need instance. */
static void test_need_inputs_live(void **state)
{
    (void)state;
    bed_up();
    int64_t fid = 1;
    run_with_frames(1300, &fid);                 /* cycle 1 decided at 1.2 s */
    assert_int_equal(n_cycles, 1);
    assert_true(last_cycle.n_selected >= 1);
    /* Sightings: an old message (beyond need_sighting_max_age_ms at the
     * decision), a good one, and hostile ones. */
    const int64_t t_now = tb.wall_us;
    const double old_objs[1][3] = {{30.0, 1.0, 0.9}};
    publish_fused(0, 1, t_now - 5900 * 1000LL, 1, old_objs);   /* 6.5 s old at the 2.2 s decision */
    const double objs[3][3] = {{50.0, -2.0, 0.8}, {NAN, 1.0, 0.5}, {65.0, 5.0, 0.6}};
    publish_fused(0, 2, t_now - 1500 * 1000LL, 3, objs);       /* the NaN object is left out */
    const double bad_conf[1][3] = {{45.0, 0.0, 1.5}};
    publish_fused(0, 3, t_now - 100 * 1000LL, 1, bad_conf);   /* confidence 1.5: left out */
    const double other[1][3] = {{42.0, 0.0, 0.7}};
    publish_fused(5, 4, t_now - 100 * 1000LL, 1, other);      /* another ego's: ignored */
    publish_fused(0, 5, t_now + 10 * 1000000LL, 1, other);    /* captured 10 s ahead: ignored */
    const int64_t malformed_before = ego.ctx.cnt.rx_malformed;
    tb_publish_raw(&tb, CP_CH_FUSED "0", "\x01\x02\x03", 3);
    assert_int_equal(ego.ctx.cnt.rx_malformed, malformed_before + 1);
    run_with_frames(1000 - 5, &fid);             /* cycle 2 decided at 2.2 s */
    assert_int_equal(n_cycles, 2);
    const sel_instance_t *in = &ego.ego.inst;
    const int64_t now = cycle_wall_us;

    /* objective, grid and bands in the ego's frame */
    assert_int_equal(in->objective, SEL_OBJECTIVE_NEED);
    const sel_need_t *g = &in->need;
    CLOSE(g->x_min_m, 1.2, 1e-9);
    CLOSE(g->x_max_m, 101.2, 1e-9);
    CLOSE(g->y_min_m, -7.25 - EGO_Y, 1e-9);
    CLOSE(g->y_max_m, 7.25 - EGO_Y, 1e-9);
    CLOSE(g->cell_x_m, 2.0, 1e-9);
    CLOSE(g->ego_hfov_deg, 50.0, 1e-9);
    assert_int_equal(g->n_sidewalks, 2);
    CLOSE(g->sidewalks[0].lo_m, 5.5 - EGO_Y, 1e-9);
    CLOSE(g->sidewalks[0].hi_m, 7.0 - EGO_Y, 1e-9);
    CLOSE(g->sidewalks[1].lo_m, -7.0 - EGO_Y, 1e-9);
    CLOSE(g->sidewalks[0].density_per_m2, 0.0052, 1e-12);
    assert_int_equal(g->n_crossings, 1);
    CLOSE(g->crossings[0].lo_m, 60.0 - EGO_X, 1e-9);
    CLOSE(g->crossings[0].hi_m, 64.0 - EGO_X, 1e-9);
    CLOSE(in->visibility_m, 40.0, 1e-9);

    /* sightings: the good message's two objects, newest-first order within it */
    assert_int_equal(g->n_sightings, 2);
    const double c = cos(EGO_HEADING), s = sin(EGO_HEADING);
    const int want_obj[2] = {2, 0};
    for (int k = 0; k < 2; k++) {
        const double *o = objs[want_obj[k]];
        const double dx = o[0] - EGO_X, dy = o[1] - EGO_Y;
        CLOSE(g->sightings[k].x_m, dx * c + dy * s, 1e-6);
        CLOSE(g->sightings[k].y_m, -dx * s + dy * c, 1e-6);
        CLOSE(g->sightings[k].weight, o[2], 1e-6);
        CLOSE(g->sightings[k].age_s, (double)(now - (t_now - 1500 * 1000LL)) / 1e6, 1e-6);
    }
    assert_int_equal(ego.ego.need.fused_other_ego, 1);
    assert_int_equal(ego.ego.need.fused_future, 1);
    assert_int_equal(ego.ego.need.objects_bad, 2);

    /* per vehicle: heading relative to the ego's, camera, measured delivery */
    const double want_head[4] = {0, (0.7 - 0.2) * 180 / PI, (3.3 - 0.2) * 180 / PI, (-3.0 - 0.2 + 2 * PI) * 180 / PI};
    int measured = 0, older_total = 0;
    for (int id = 1; id <= 3; id++) {
        const sel_vehicle_t *v = vehicle(in, id);
        CLOSE(v->heading_deg, want_head[id], 1e-6);
        assert_true(v->heading_deg > -180.0 && v->heading_deg <= 180.0);
        CLOSE(v->hfov_deg, 50.0, 1e-9);
        double sum = 0;
        int n = 0, older = 0;
        for (int k = 0; k < hf_at_cycle; k++) {
            if (hf[k].helper != id)
                continue;
            if (now - hf[k].utime <= cfg.need_delivery_window_ms * 1000) {
                sum += hf[k].delivered;
                n++;
            } else {
                older++;
            }
        }
        assert_int_equal(v->frame_count, n);
        CLOSE(v->frame_delivery, n ? sum / n : 0.0, 1e-6);
        older_total += older;
        if (n > 0) {
            measured++;
            printf("helper %d: %d frames in the window (%d older), delivery %.4f\n", id, n, older, v->frame_delivery);
        }
    }
    assert_true(measured >= 1);                  /* a granted helper streamed with holes */
    assert_true(older_total >= 1);               /* and the window left its first frames out */
    /* the decision is the selector's on that instance */
    sel_result_t r;
    static sel_workspace_t ws;
    sel_params_t p = ego.ego.params;
    p.now_ns = NULL;
    assert_int_equal(p.algo, SEL_ALGO_EXACT);    /* auto: exact in need mode at N = 3 */
    assert_int_equal(sel_solve(in, &p, &ws, &r), 0);
    if (!ego.ego.kept_previous) {
        assert_int_equal(r.n_selected, last_cycle.n_selected);
        for (int k = 0; k < r.n_selected; k++)
            assert_int_equal(r.selected[k], last_cycle.selected_ids[k]);
    }
}

/* The helpers' frame delivery moves the decision: with helper delivery
 * measured at 0 over many frames, the same geometry is worth less. */
static void test_delivery_weight_reaches_objective(void **state)
{
    (void)state;
    bed_up();
    int64_t fid = 1;
    run_with_frames(2300, &fid);                 /* two decisions, frames measured */
    assert_int_equal(n_cycles, 2);
    const sel_instance_t *in = &ego.ego.inst;
    int id = -1;
    for (int i = 0; i < in->n_vehicles; i++)
        if (in->vehicles[i].frame_count > 0)
            id = in->vehicles[i].id;
    assert_true(id > 0);
    const sel_vehicle_t *v = vehicle(in, id);
    const double k = in->need.delivery_prior_frames, n = v->frame_count;
    CLOSE(sel_delivery_weight(in, (int)(v - in->vehicles)), (k * (1 - v->beta) + n * v->frame_delivery) / (k + n),
          1e-12);
    assert_true(v->frame_delivery < 1.0);        /* the dropped fragments show */
}

/* Selected sets of the random baseline over 8 decisions for one run seed. */
static void random_sets(long long seed, int32_t sets[8][2])
{
    base_config();
    (void)snprintf(cfg.algo, sizeof cfg.algo, "random");
    cfg.seed = seed;
    bed_up();
    tb.drop = NULL;
    for (int c = 0; c < 8; c++) {
        publish_states();
        tb_run(&tb, c == 0 ? 1220 : 1000);
        assert_int_equal(n_cycles, c + 1);
        assert_int_equal(last_cycle.n_selected, 2);
        assert_int_equal(last_cycle.n_candidates, 3);
        assert_true(ego.ego.params.seed == sel_cycle_seed((uint64_t)seed, (uint64_t)last_cycle.seq));
        sets[c][0] = last_cycle.selected_ids[0];
        sets[c][1] = last_cycle.selected_ids[1];
    }
    tb_fini(&tb);
    bed_is_up = 0;
}

static void test_random_draws_afresh_per_run_seed(void **state)
{
    (void)state;
    int32_t a[8][2], b[8][2], c[8][2];
    random_sets(7, a);
    random_sets(7, b);
    random_sets(8, c);
    int distinct = 0, differs = 0;
    for (int k = 0; k < 8; k++) {
        assert_memory_equal(a[k], b[k], sizeof a[k]);         /* the same run seed repeats */
        distinct += k > 0 && memcmp(a[k], a[0], sizeof a[k]) != 0;
        differs += memcmp(a[k], c[k], sizeof a[k]) != 0;
    }
    printf("random: %d of 7 later cycles differ from the first; seed 8 differs in %d of 8\n", distinct, differs);
    assert_true(distinct >= 1);                               /* draws afresh */
    assert_true(differs >= 1);                                /* another run seed, other draws */
    base_config();
}

/* The configuration refuses bad bands and objectives, naming the key. */
static void test_config_need_keys(void **state)
{
    (void)state;
    obu_config_t c;
    obu_resolved_t rs;
    char err[200];
    assert_int_equal(cp_config_defaults(obu_config_table, obu_config_table_len, &c), 0);
    assert_int_equal(obu_config_resolve(&c, &rs, err, sizeof err), 0);
    assert_int_equal(rs.objective, SEL_OBJECTIVE_NEED);   /* the default */
    assert_true(rs.auto_algo);
    assert_int_equal(rs.n_sidewalks, 2);
    const char *bad[] = {"7:5.5:0.01", "1:2", "1:2:0.1;3:4:0.1", "1:2:-0.1", "1:2:0.1,3:4:0.1,5:6:0.1,7:8:0.1,9:10:0.1"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        (void)snprintf(c.need_sidewalks, sizeof c.need_sidewalks, "%s", bad[k]);
        assert_true(obu_config_resolve(&c, &rs, err, sizeof err) < 0);
        assert_non_null(strstr(err, "need_sidewalks"));
    }
    (void)snprintf(c.need_sidewalks, sizeof c.need_sidewalks, "%s", "");
    (void)snprintf(c.objective, sizeof c.objective, "paper");
    assert_int_equal(obu_config_resolve(&c, &rs, err, sizeof err), 0);
    assert_int_equal(rs.objective, SEL_OBJECTIVE_PAPER);
    assert_int_equal(rs.n_sidewalks, 0);
    (void)snprintf(c.objective, sizeof c.objective, "coverage");
    assert_true(obu_config_resolve(&c, &rs, err, sizeof err) < 0);
    assert_non_null(strstr(err, "objective"));
}

int main(int argc, char **argv)
{
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_need_inputs_live, setup, teardown),
        cmocka_unit_test_setup_teardown(test_delivery_weight_reaches_objective, setup, teardown),
        cmocka_unit_test_setup_teardown(test_random_draws_afresh_per_run_seed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_config_need_keys, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
