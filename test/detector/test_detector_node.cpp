/* cp-detect's engine over memq:// (detect_node.h): frames in, DETECTIONS /
 * FUSED / EVAL out; newest-frame-per-source with drop counting; malformed
 * messages, corrupt JPEG and bad camera models counted, never a crash. Uses
 * the default model and bus.jpg from tools/setup.sh. */
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cp_config.h"
#include "cp_time.h"
#include "camera.h"
#include "camera_lcm.h"
#include "cp_channels.h"
#include "cp_detections_t.h"
#include "cp_eval_metrics_t.h"
#include "cp_ego_cycle_t.h"
#include "cp_fused_objects_t.h"
#include "cp_ground_truth_t.h"
#include "cp_camera_frame_t.h"
#include "cp_helper_frame_t.h"
#include "detect_node.h"
#include "testdata.h"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

using namespace cpd;

static const double kPi = 3.14159265358979323846;

struct Sink {
    int dets = 0, fused = 0, eval = 0;
    cp_detections_t last_det;
    cp_fused_objects_t last_fused;
    std::vector<cp_eval_metrics_t> evals;
};

static void on_det(const lcm_recv_buf_t *, const char *, const cp_detections_t *m, void *u)
{
    Sink *s = static_cast<Sink *>(u);
    ++s->dets;
    s->last_det = *m;
}
static void on_fused(const lcm_recv_buf_t *, const char *, const cp_fused_objects_t *m, void *u)
{
    Sink *s = static_cast<Sink *>(u);
    ++s->fused;
    s->last_fused = *m;
}
static void on_eval(const lcm_recv_buf_t *, const char *, const cp_eval_metrics_t *m, void *u)
{
    Sink *s = static_cast<Sink *>(u);
    ++s->eval;
    s->evals.push_back(*m);
}

static void drain(lcm_t *lc)
{
    while (lcm_handle_timeout(lc, 0) > 0) {
    }
}

struct Fixture {
    lcm_t *lc = nullptr;
    DetectNode *node = nullptr;
    Sink sink;
    std::vector<std::uint8_t> jpeg;   /* bus.jpg scaled to 640x480 */
    Camera cam;
    cp_detections_t_subscription_t *sd = nullptr;
    cp_fused_objects_t_subscription_t *sf = nullptr;
    cp_eval_metrics_t_subscription_t *se = nullptr;
};

static int setup(void **state)
{
    Fixture *f = new Fixture();
    f->lc = lcm_create("memq://");
    std::size_t n;
    const cp_cfg_entry_t *tab = detect_config_table(&n);
    DetectConfig cfg;
    if (!f->lc || cp_config_defaults(tab, n, &cfg) < 0)
        return -1;
    char err[128];
    (void)cp_config_set_pair(tab, n, &cfg, "eval_every=1", err, sizeof err);
    f->node = new DetectNode();
    std::string e;
    if (f->node->init(cfg, 1, f->lc, e) < 0) {
        std::fprintf(stderr, "init: %s (run tools/setup.sh)\n", e.c_str());
        return -1;
    }
    f->sd = cp_detections_t_subscribe(f->lc, "DETECTIONS_1", on_det, &f->sink);
    f->sf = cp_fused_objects_t_subscribe(f->lc, "FUSED_1", on_fused, &f->sink);
    f->se = cp_eval_metrics_t_subscribe(f->lc, "EVAL_1", on_eval, &f->sink);
    cv::Mat img = cv::imread(cp_testdata("bus.jpg")), small;
    if (img.empty())
        return -1;
    cv::resize(img, small, cv::Size(640, 480));
    cv::imencode(".jpg", small, f->jpeg);
    f->cam = make_camera(640, 480, 60 * kPi / 180, 0, 0, 1.5, 0, 0.02);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    Fixture *f = static_cast<Fixture *>(*state);
    delete f->node;
    cp_detections_t_unsubscribe(f->lc, f->sd);
    cp_fused_objects_t_unsubscribe(f->lc, f->sf);
    cp_eval_metrics_t_unsubscribe(f->lc, f->se);
    lcm_destroy(f->lc);
    delete f;
    return 0;
}

static std::vector<std::uint8_t> cam_msg(Fixture &f, std::int64_t frame_id, const std::vector<std::uint8_t> &jpeg)
{
    cp_camera_frame_t m;
    std::memset(&m, 0, sizeof m);
    m.vehicle_id = 1;
    m.frame_id = frame_id;
    m.capture_utime = 1000000 + frame_id * 100000;
    camera_to_msg(f.cam, m.camera);
    m.jpeg_size = static_cast<int32_t>(jpeg.size());
    m.jpeg = const_cast<uint8_t *>(jpeg.data());
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_camera_frame_t_encoded_size(&m)));
    assert_true(cp_camera_frame_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &m) > 0);
    return buf;
}

static std::vector<std::uint8_t> helper_msg(Fixture &f, int ego, int helper, std::int64_t frame_id,
                                            const std::vector<std::uint8_t> &jpeg, const Camera &c)
{
    cp_helper_frame_t m;
    std::memset(&m, 0, sizeof m);
    m.ego_id = ego;
    m.helper_id = helper;
    m.frame_id = frame_id;
    m.capture_utime = 1000000 + frame_id * 100000;
    camera_to_msg(c, m.camera);
    m.frag_count = 4;
    m.n_missing = 1;
    m.missing[2] = 1;
    m.missing_fraction = 0.25f;
    m.jpeg_size = static_cast<int32_t>(jpeg.size());
    m.jpeg = const_cast<uint8_t *>(jpeg.data());
    (void)f;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_helper_frame_t_encoded_size(&m)));
    assert_true(cp_helper_frame_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &m) > 0);
    return buf;
}

/* The ego's cycle report naming the helpers it granted. */
static std::vector<std::uint8_t> cycle_msg(int ego, std::int64_t seq, std::initializer_list<int> ids)
{
    cp_ego_cycle_t m;
    std::memset(&m, 0, sizeof m);
    m.ego_id = ego;
    m.seq = seq;
    m.needed_help = ids.size() > 0;
    for (int id : ids)
        m.selected_ids[m.n_selected++] = id;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_ego_cycle_t_encoded_size(&m)));
    assert_true(cp_ego_cycle_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &m) > 0);
    return buf;
}

/* Truth of one pedestrian: the 640x480 bus frame's left man, scaled from the
 * regression box (45,400,164,488) in 810x1080 by (0.790, 0.444). */
static cp_ground_truth_t left_man_truth(int vehicle, std::int64_t frame_id, int ped_id)
{
    cp_ground_truth_t g;
    std::memset(&g, 0, sizeof g);
    g.vehicle_id = vehicle;
    g.frame_id = frame_id;
    g.n = 1;
    cp_gt_pedestrian_t &p = g.pedestrians[0];
    p.ped_id = ped_id;
    p.in_view = 1;
    p.visible_fraction = 1.0f;
    p.box[0] = 35.6f;
    p.box[1] = 177.8f;
    p.box[2] = 129.6f;
    p.box[3] = 216.9f;
    return g;
}

static void test_frames_and_drops(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const DetectStats before = f.node->stats();
    /* Two ego frames before the detector runs: the first is dropped. */
    auto a = cam_msg(f, 1, f.jpeg), b = cam_msg(f, 2, f.jpeg);
    f.node->on_camera(a.data(), static_cast<int>(a.size()), cp_mono_now());
    f.node->on_camera(b.data(), static_cast<int>(b.size()), cp_mono_now());
    assert_true(f.node->pending());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_false(f.node->pending());
    assert_int_equal(f.node->step(cp_mono_now()), 0);
    drain(f.lc);
    const DetectStats &s = f.node->stats();
    assert_int_equal(s.dropped - before.dropped, 1);
    assert_int_equal(s.frames_detected - before.frames_detected, 1);
    assert_int_equal(f.sink.dets, 1);
    assert_int_equal(f.sink.last_det.frame_id, 2);
    assert_int_equal(f.sink.last_det.source_id, 1);
    assert_int_equal(f.sink.last_det.ego_id, 1);
    assert_true(f.sink.last_det.n >= 2);   /* bus.jpg at 640x480: the two big men at least */
    assert_true(f.sink.last_det.forward_ms > 0);
    assert_int_equal(f.sink.fused, 1);
    assert_int_equal(f.sink.last_fused.ego_frame_id, 2);
    assert_int_equal(f.sink.last_fused.n_frames, 1);
}

static void test_bad_inputs(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const DetectStats b = f.node->stats();
    auto good = cam_msg(f, 3, f.jpeg);
    /* Truncated, empty and garbage messages. */
    f.node->on_camera(good.data(), static_cast<int>(good.size() / 2), cp_mono_now());
    f.node->on_camera(good.data(), 0, cp_mono_now());
    std::vector<std::uint8_t> junk(300, 0xff);
    f.node->on_camera(junk.data(), static_cast<int>(junk.size()), cp_mono_now());
    f.node->on_helper(junk.data(), static_cast<int>(junk.size()), cp_mono_now());
    f.node->on_gt(junk.data(), 10);
    assert_int_equal(f.node->stats().bad_msgs - b.bad_msgs, 5);
    assert_false(f.node->pending());
    /* A well-formed message whose JPEG is garbage, and one cut short. */
    std::vector<std::uint8_t> notjpeg(5000, 0x42);
    auto m1 = cam_msg(f, 4, notjpeg);
    f.node->on_camera(m1.data(), static_cast<int>(m1.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 0);
    assert_int_equal(f.node->stats().bad_jpeg - b.bad_jpeg, 1);
    /* A helper frame for another ego, and one claiming to be from the ego. */
    auto h1 = helper_msg(f, 9, 5, 1, f.jpeg, f.cam), h2 = helper_msg(f, 1, 1, 1, f.jpeg, f.cam);
    f.node->on_helper(h1.data(), static_cast<int>(h1.size()), cp_mono_now());
    f.node->on_helper(h2.data(), static_cast<int>(h2.size()), cp_mono_now());
    assert_int_equal(f.node->stats().bad_msgs - b.bad_msgs, 7);
    /* A camera model that does not match the image: detected, not fused. */
    Camera wrong = make_camera(1280, 720, 1.0, 0, 0, 1.5, 0, 0);
    auto h3 = helper_msg(f, 1, 6, 1, f.jpeg, wrong);
    f.node->on_helper(h3.data(), static_cast<int>(h3.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_int_equal(f.node->stats().bad_camera - b.bad_camera, 1);
    drain(f.lc);
    assert_int_equal(f.sink.last_det.source_id, 6);
    assert_true(std::fabs(f.sink.last_det.missing_fraction - 0.25f) < 1e-6f);
}

/* Ego and helper frames with ground truth: detections per source, fusion
 * with the helper, EVAL for each source, SOURCE_FUSED and SOURCE_ORACLE. */
static void test_fusion_and_eval(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    f.sink.evals.clear();
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 0, 0.2, 1.5, 0, 0.02);
    /* Truth: the left man (a hit) and a box where nobody stands (a miss). */
    cp_ground_truth_t g = left_man_truth(0, 0, 11);
    g.n = 2;
    g.pedestrians[1] = g.pedestrians[0];
    g.pedestrians[1].ped_id = 12;
    g.pedestrians[1].box[0] = 500;   /* nobody there: a miss */
    g.pedestrians[1].box[1] = 50;
    g.pedestrians[1].box[2] = 20;
    g.pedestrians[1].box[3] = 40;
    std::uint8_t buf[8192];
    for (int veh : {1, 5}) {
        g.vehicle_id = veh;
        g.frame_id = 10;
        const int len = cp_ground_truth_t_encode(buf, 0, sizeof buf, &g);
        assert_true(len > 0);
        f.node->on_gt(buf, len);
    }
    auto c = cycle_msg(1, 1, {5});   /* the ego granted helper 5 */
    f.node->on_cycle(c.data(), static_cast<int>(c.size()), cp_mono_now());
    auto h = helper_msg(f, 1, 5, 10, f.jpeg, hel);
    f.node->on_helper(h.data(), static_cast<int>(h.size()), cp_mono_now());
    auto e = cam_msg(f, 10, f.jpeg);
    f.node->on_camera(e.data(), static_cast<int>(e.size()), cp_mono_now());
    /* One frame per step (batch_max 1), round robin: the helper, never
     * served yet, goes first; then the ego, whose fusion takes it in. */
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    drain(f.lc);
    assert_int_equal(f.sink.last_det.source_id, 5);
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_int_equal(f.node->step(cp_mono_now()), 0);
    drain(f.lc);
    assert_int_equal(f.sink.last_det.source_id, 1);
    assert_int_equal(f.sink.last_fused.ego_frame_id, 10);
    assert_int_equal(f.sink.last_fused.n_frames, 2);
    /* The same image from a camera 0.2 m to the left: most objects were seen by both. */
    int both = 0;
    for (int i = 0; i < f.sink.last_fused.n; ++i)
        both += f.sink.last_fused.objects[i].n_sources == 2;
    assert_true(both >= 1);
    bool ego = false, helper = false, fused = false, oracle = false;
    for (const cp_eval_metrics_t &m : f.sink.evals) {
        if (m.source_id == 1) {
            ego = true;
            assert_int_equal(m.n_gt, 2);
            assert_int_equal(m.tp, 1);
            assert_true(std::fabs(m.recall - 0.5f) < 1e-6f);
        }
        helper |= m.source_id == 5;
        std::printf("# eval source %d: frames %d gt %d det %d tp %d\n", m.source_id, m.n_frames, m.n_gt, m.n_det, m.tp);
        if (m.source_id == CP_EVAL_METRICS_T_SOURCE_ORACLE) {
            oracle = true;
            assert_int_equal(m.n_gt, 2);
            assert_int_equal(m.tp, 1);
        }
        fused |= m.source_id == CP_EVAL_METRICS_T_SOURCE_FUSED;
    }
    assert_true(ego && helper && fused && oracle);
}

/* Round robin: a source that keeps sending cannot starve another. */
static void test_round_robin(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 0, 0.2, 1.5, 0, 0.02);
    auto h = helper_msg(f, 1, 8, 20, f.jpeg, hel);
    f.node->on_helper(h.data(), static_cast<int>(h.size()), cp_mono_now());
    int helper_seen = 0;
    for (int k = 0; k < 3; ++k) {
        auto e = cam_msg(f, 30 + k, f.jpeg);
        f.node->on_camera(e.data(), static_cast<int>(e.size()), cp_mono_now());
        assert_int_equal(f.node->step(cp_mono_now()), 1);
        drain(f.lc);
        helper_seen += f.sink.last_det.source_id == 8;
    }
    assert_int_equal(helper_seen, 1);
    assert_true(f.node->stats().max_wait_ms >= 0.0);
    while (f.node->step(cp_mono_now()) > 0) {
    }
}

/* Ground truth that arrives after its frame was detected still counts. */
static void test_late_truth(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const Counts before = *f.node->eval_counts(1);
    auto e = cam_msg(f, 50, f.jpeg);
    f.node->on_camera(e.data(), static_cast<int>(e.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_int_equal(f.node->eval_counts(1)->n_frames, before.n_frames);
    cp_ground_truth_t g = left_man_truth(1, 50, 3);
    std::uint8_t buf[8192];
    const int len = cp_ground_truth_t_encode(buf, 0, sizeof buf, &g);
    f.node->on_gt(buf, len);
    assert_int_equal(f.node->eval_counts(1)->n_frames, before.n_frames + 1);
    assert_int_equal(f.node->eval_counts(1)->tp, before.tp + 1);
    /* A frame whose truth never comes is counted when the next replaces it. */
    const long long no_gt = f.node->stats().eval_no_gt;
    auto e2 = cam_msg(f, 51, f.jpeg), e3 = cam_msg(f, 52, f.jpeg);
    f.node->on_camera(e2.data(), static_cast<int>(e2.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    f.node->on_camera(e3.data(), static_cast<int>(e3.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_true(f.node->stats().eval_no_gt >= no_gt + 1);
    drain(f.lc);
}

/* Detects the ego frame fid with the given helpers' frames of the same
 * capture, all arriving at now; returns the FUSED message of that frame. */
static cp_fused_objects_t fuse_round(Fixture &f, std::int64_t fid, std::initializer_list<int> helpers,
                                     cp_mono_ns_t now)
{
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 0, 0.2, 1.5, 0, 0.02);
    for (int h : helpers) {
        auto m = helper_msg(f, 1, h, fid, f.jpeg, hel);
        f.node->on_helper(m.data(), static_cast<int>(m.size()), now);
    }
    auto e = cam_msg(f, fid, f.jpeg);
    f.node->on_camera(e.data(), static_cast<int>(e.size()), now);
    while (f.node->step(now) > 0) {
    }
    drain(f.lc);
    assert_int_equal(f.sink.last_fused.ego_frame_id, fid);
    return f.sink.last_fused;
}

/* Sources of a fused message lie within the ego and the allowed helpers. */
static void assert_sources_within(const cp_fused_objects_t &m, std::initializer_list<int> allowed)
{
    assert_true(m.n > 0);
    for (int i = 0; i < m.n; ++i)
        for (int k = 0; k < m.objects[i].n_sources; ++k) {
            const int id = m.objects[i].source_ids[k];
            bool ok = id == 1;
            for (int a : allowed)
                ok |= id == a;
            if (!ok)
                fail_msg("fused object %d has source %d outside the grant", i, id);
        }
}

/* cp-detect fuses only the helpers of the ego's newest grant: a helper
 * heard but not granted, a helper of the previous grant whose detections
 * are still fresh, and every helper once the reports stop are left out;
 * hostile reports change nothing. */
static void test_fuses_only_granted(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const cp_mono_ns_t t0 = cp_mono_now();
    const long long not_granted = f.node->stats().not_granted;
    auto g1 = cycle_msg(1, 10, {21});
    f.node->on_cycle(g1.data(), static_cast<int>(g1.size()), t0);
    cp_fused_objects_t m = fuse_round(f, 60, {21, 22}, t0);
    assert_int_equal(m.n_frames, 2);                       /* the ego and 21; 22 was never granted */
    assert_sources_within(m, {21});
    assert_int_equal(f.node->stats().not_granted, not_granted + 1);
    /* The grant moves to 22: 21's detections of frame 60 (100 ms older, within
     * fuse_max_age_ms) are no longer fused. */
    auto g2 = cycle_msg(1, 11, {22});
    f.node->on_cycle(g2.data(), static_cast<int>(g2.size()), t0);
    m = fuse_round(f, 61, {22}, t0);
    assert_int_equal(m.n_frames, 2);
    assert_sources_within(m, {22});
    /* Hostile reports: another ego's, one naming 17 helpers, a truncated one. */
    const long long bad = f.node->stats().bad_msgs;
    auto other = cycle_msg(9, 12, {21});
    f.node->on_cycle(other.data(), static_cast<int>(other.size()), t0);
    auto many = cycle_msg(1, 12, {22});
    cp_ego_cycle_t big;
    assert_true(cp_ego_cycle_t_decode(many.data(), 0, static_cast<int>(many.size()), &big) > 0);
    big.n_selected = CP_MAX_HELPERS + 1;
    assert_true(cp_ego_cycle_t_encode(many.data(), 0, static_cast<int>(many.size()), &big) > 0);
    f.node->on_cycle(many.data(), static_cast<int>(many.size()), t0);
    f.node->on_cycle(g1.data(), static_cast<int>(g1.size()) / 2, t0);
    assert_int_equal(f.node->stats().bad_msgs, bad + 3);
    m = fuse_round(f, 62, {21, 22}, t0);
    assert_int_equal(m.n_frames, 2);
    assert_sources_within(m, {22});
    /* An empty grant (the ego needed no help): the ego alone. */
    auto none = cycle_msg(1, 13, {});
    f.node->on_cycle(none.data(), static_cast<int>(none.size()), t0);
    m = fuse_round(f, 63, {21, 22}, t0);
    assert_int_equal(m.n_frames, 1);
    /* No report for longer than kGrantHoldNs: the last grant lapses. */
    f.node->on_cycle(g2.data(), static_cast<int>(g2.size()), t0);
    m = fuse_round(f, 64, {22}, t0 + kGrantHoldNs + CP_NS_PER_S);
    assert_int_equal(m.n_frames, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frames_and_drops),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_fusion_and_eval),
        cmocka_unit_test(test_round_robin),
        cmocka_unit_test(test_late_truth),
        cmocka_unit_test(test_fuses_only_granted),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
