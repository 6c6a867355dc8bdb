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

/* The node's wall clock in these tests (DetectNode::set_wall_clock): frames
 * are stamped from it, each new frame 100 ms after the last (10 Hz), and the
 * outputs are compensated to it, so ages do not depend on how long a
 * forward takes on the test machine. */
static cp_wall_us_t g_wall_us = 1700000000000000LL;
static cp_wall_us_t fake_wall() { return g_wall_us; }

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
    f->node->set_wall_clock(fake_wall);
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

/* Frames are stamped as on the bus, from the (fake) wall clock; age_us
 * back from it. */
static std::vector<std::uint8_t> cam_msg(Fixture &f, std::int64_t frame_id, const std::vector<std::uint8_t> &jpeg,
                                         std::int64_t age_us = 0)
{
    cp_camera_frame_t m;
    std::memset(&m, 0, sizeof m);
    m.vehicle_id = 1;
    m.frame_id = frame_id;
    m.seq = frame_id;   /* as cp-world numbers them */
    g_wall_us += 100000;
    m.capture_utime = g_wall_us - age_us;
    camera_to_msg(f.cam, m.camera);
    m.jpeg_size = static_cast<int32_t>(jpeg.size());
    m.jpeg = const_cast<uint8_t *>(jpeg.data());
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_camera_frame_t_encoded_size(&m)));
    assert_true(cp_camera_frame_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &m) > 0);
    return buf;
}

static std::vector<std::uint8_t> helper_msg(Fixture &f, int ego, int helper, std::int64_t frame_id,
                                            const std::vector<std::uint8_t> &jpeg, const Camera &c,
                                            std::int64_t age_us = 0, std::int64_t seq = 0)
{
    cp_helper_frame_t m;
    std::memset(&m, 0, sizeof m);
    m.seq = seq;
    m.ego_id = ego;
    m.helper_id = helper;
    m.frame_id = frame_id;
    g_wall_us += 100000;
    m.capture_utime = g_wall_us - age_us;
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
    const int fused0 = f.sink.fused;
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    drain(f.lc);
    assert_int_equal(f.sink.last_det.source_id, 5);
    assert_int_equal(f.sink.fused, fused0 + 1);   /* FUSED per detected frame, helper ones too */
    assert_int_equal(f.sink.last_fused.trigger_source_id, 5);
    assert_int_equal(f.sink.last_fused.trigger_frame_id, 10);
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_int_equal(f.node->step(cp_mono_now()), 0);
    drain(f.lc);
    assert_int_equal(f.sink.last_det.source_id, 1);
    assert_int_equal(f.sink.fused, fused0 + 2);
    assert_int_equal(f.sink.last_fused.trigger_source_id, 1);
    assert_int_equal(f.sink.last_fused.ego_frame_id, 10);
    assert_int_equal(f.sink.last_fused.n_frames, 2);
    assert_true(f.sink.last_fused.output_utime >= f.sink.last_fused.oldest_capture_utime);
    assert_true(f.sink.last_fused.output_utime == g_wall_us);
    for (int i = 0; i < f.sink.last_fused.n; ++i) {
        const cp_fused_object_t &o = f.sink.last_fused.objects[i];
        assert_true(o.capture_utime >= f.sink.last_fused.oldest_capture_utime);
        assert_true(std::fabs(o.age_ms - static_cast<float>(f.sink.last_fused.output_utime - o.capture_utime) / 1000.0f) <
                    0.01f);
    }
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

/* A helper whose newest frame is older than fuse_max_age_ms at the output
 * time is listed stale and left out; fresh again, it is fused. */
static void test_stale_source_flagged(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const Camera hel = make_camera(640, 480, 60 * kPi / 180, 0, 0.2, 1.5, 0, 0.02);
    auto c = cycle_msg(1, 40, {9});   /* the ego granted helper 9 */
    f.node->on_cycle(c.data(), static_cast<int>(c.size()), cp_mono_now());
    auto h = helper_msg(f, 1, 9, 80, f.jpeg, hel, 8000000);   /* captured 8 s ago */
    f.node->on_helper(h.data(), static_cast<int>(h.size()), cp_mono_now());
    while (f.node->step(cp_mono_now()) > 0) {
    }
    const long long stale0 = f.node->stats().stale_inputs;
    auto e = cam_msg(f, 81, f.jpeg);
    f.node->on_camera(e.data(), static_cast<int>(e.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    drain(f.lc);
    const cp_fused_objects_t &m = f.sink.last_fused;
    assert_int_equal(m.trigger_source_id, 1);
    bool listed = false;
    for (int k = 0; k < m.n_inputs; ++k)
        if (m.input_ids[k] == 9) {
            listed = true;
            assert_true(m.input_stale[k]);
        } else if (m.input_ids[k] == 1) {
            assert_false(m.input_stale[k]);
        }
    assert_true(listed);
    for (int i = 0; i < m.n; ++i)
        for (int k = 0; k < m.objects[i].n_sources; ++k)
            assert_int_not_equal(m.objects[i].source_ids[k], 9);
    assert_true(f.node->stats().stale_inputs > stale0);
    /* A fresh frame from it: fused again. */
    auto h2 = helper_msg(f, 1, 9, 82, f.jpeg, hel);
    f.node->on_helper(h2.data(), static_cast<int>(h2.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    drain(f.lc);
    assert_int_equal(f.sink.last_fused.trigger_source_id, 9);
    int from9 = 0;
    for (int i = 0; i < f.sink.last_fused.n; ++i)
        for (int k = 0; k < f.sink.last_fused.objects[i].n_sources; ++k)
            from9 += f.sink.last_fused.objects[i].source_ids[k] == 9;
    assert_true(from9 >= 1);
    assert_int_equal(f.sink.last_fused.n_frames, 2);   /* the ego and 9: the others are stale or not granted */
}

/* Band mode: a source's first frame through the whole frame, the next
 * through its camera's horizon band; both find the bus's big men. */
static void test_band_mode(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    std::size_t n;
    const cp_cfg_entry_t *tab = detect_config_table(&n);
    DetectConfig cfg;
    assert_int_equal(cp_config_defaults(tab, n, &cfg), 0);
    char err[128];
    assert_int_equal(cp_config_set_pair(tab, n, &cfg, "band=1", err, sizeof err), 0);
    assert_int_equal(cp_config_set_pair(tab, n, &cfg, "full_every=5", err, sizeof err), 0);
    assert_int_equal(cp_config_set_pair(tab, n, &cfg, "deadline_ms=3000", err, sizeof err), 0);
    DetectNode node;
    node.set_wall_clock(fake_wall);
    std::string e;
    assert_int_equal(node.init(cfg, 1, nullptr, e), 0);
    for (int k = 0; k < 2; ++k) {
        auto m = cam_msg(f, 70 + k, f.jpeg);
        node.on_camera(m.data(), static_cast<int>(m.size()), cp_mono_now());
        assert_int_equal(node.step(cp_mono_now()), 1);
        assert_int_equal(node.stats().full_frames, 1);
        assert_int_equal(node.stats().band_frames, k);
        std::printf("# band mode frame %d: %zu fused\n", k, node.last_fused().n);
        assert_true(node.last_fused().n >= 1);
    }
    assert_int_equal(node.stats().fused_outputs, 2);
    /* Deadline accounting: fresh frames are on time, one captured 4 s ago is late. */
    assert_int_equal(node.stats().late_outputs, 0);
    auto old_frame = cam_msg(f, 72, f.jpeg, 4000000);
    node.on_camera(old_frame.data(), static_cast<int>(old_frame.size()), cp_mono_now());
    assert_int_equal(node.step(cp_mono_now()), 1);
    assert_int_equal(node.stats().late_outputs, 1);
    assert_true(node.stats().max_output_age_ms >= 4000.0);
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

/* What the bus lost on each input is told from gaps in its publisher's
 * numbers: the ego's camera, the helper frames of the ego's OBU (not one
 * addressed to another ego), the ego's cycle reports, each vehicle's truth
 * on its own; a number going back is a restart, never loss. */
static void test_bus_loss_counted(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    auto put_cam = [&](std::int64_t id) {
        auto m = cam_msg(f, id, f.jpeg);
        f.node->on_camera(m.data(), static_cast<int>(m.size()), cp_mono_now());
    };
    auto put_helper = [&](int ego, std::int64_t seq) {
        auto m = helper_msg(f, ego, 5, seq, f.jpeg, f.cam, 0, seq);
        f.node->on_helper(m.data(), static_cast<int>(m.size()), cp_mono_now());
    };
    auto put_gt = [&](int vehicle, std::int64_t seq) {
        cp_ground_truth_t g = left_man_truth(vehicle, seq, 1);
        g.seq = seq;
        std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_ground_truth_t_encoded_size(&g)));
        assert_true(cp_ground_truth_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &g) > 0);
        f.node->on_gt(buf.data(), static_cast<int>(buf.size()));
    };
    /* each stream's first number, after the other tests' */
    put_cam(100);
    put_helper(1, 7);
    put_gt(2, 20);
    put_gt(3, 5);
    auto put_cycle = [&](std::int64_t seq) {
        auto m = cycle_msg(1, seq, {5});
        f.node->on_cycle(m.data(), static_cast<int>(m.size()), cp_mono_now());
    };
    put_cycle(30);
    const DetectStats b = f.node->stats();
    put_cam(101);
    put_cam(104);               /* 102 and 103 lost */
    put_helper(1, 8);
    put_helper(9, 50);          /* another ego's: not this channel's numbering */
    put_helper(1, 10);          /* 9 lost */
    put_gt(2, 21);
    put_gt(3, 6);               /* vehicle 3 has its own numbers */
    put_gt(2, 25);              /* 22-24 lost */
    put_gt(CP_MAX_VEHICLES + 6, 1);   /* beyond the table: untracked */
    put_cycle(31);
    put_cycle(33);              /* 32 lost */
    const DetectStats &s = f.node->stats();
    assert_int_equal(s.cam_lost - b.cam_lost, 2);
    assert_int_equal(s.helper_lost - b.helper_lost, 1);
    assert_int_equal(s.gt_lost - b.gt_lost, 3);
    assert_int_equal(s.cycle_lost - b.cycle_lost, 1);
    assert_int_equal(s.seq_restarts - b.seq_restarts, 0);
    put_cam(0);                 /* cp-world restarted */
    assert_int_equal(f.node->stats().seq_restarts - b.seq_restarts, 1);
    assert_int_equal(f.node->stats().cam_lost - b.cam_lost, 2);
    while (f.node->pending())
        (void)f.node->step(cp_mono_now());
    drain(f.lc);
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
        cmocka_unit_test(test_stale_source_flagged),
        cmocka_unit_test(test_band_mode),
        cmocka_unit_test(test_bus_loss_counted),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
