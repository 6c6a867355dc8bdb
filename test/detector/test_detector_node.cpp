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
#include "cp_object_list.h"
#include "cp_object_list_t.h"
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

/* A node of its own (vehicle 1) on a bus of its own, with extra settings. */
struct OwnBus {
    lcm_t *lc = nullptr;
    DetectNode node;
    std::vector<cp_object_list_t> lists;
    std::vector<cp_detections_t> dets;
    cp_object_list_t_subscription_t *so = nullptr;
    cp_detections_t_subscription_t *sd = nullptr;
    ~OwnBus()
    {
        if (so)
            cp_object_list_t_unsubscribe(lc, so);
        if (sd)
            cp_detections_t_unsubscribe(lc, sd);
        if (lc)
            lcm_destroy(lc);
    }
};

static void on_list(const lcm_recv_buf_t *, const char *, const cp_object_list_t *m, void *u)
{
    static_cast<OwnBus *>(u)->lists.push_back(*m);
}
static void on_own_det(const lcm_recv_buf_t *, const char *, const cp_detections_t *m, void *u)
{
    static_cast<OwnBus *>(u)->dets.push_back(*m);
}

static void own_bus(OwnBus &b, std::initializer_list<const char *> sets)
{
    std::size_t n;
    const cp_cfg_entry_t *tab = detect_config_table(&n);
    DetectConfig cfg;
    assert_int_equal(cp_config_defaults(tab, n, &cfg), 0);
    char err[128];
    for (const char *kv : sets)
        assert_int_equal(cp_config_set_pair(tab, n, &cfg, kv, err, sizeof err), 0);
    b.lc = lcm_create("memq://");
    assert_non_null(b.lc);
    b.node.set_wall_clock(fake_wall);
    std::string e;
    assert_int_equal(b.node.init(cfg, 1, b.lc, e), 0);
    b.so = cp_object_list_t_subscribe(b.lc, "OBJECTS_1", on_list, &b);
    b.sd = cp_detections_t_subscribe(b.lc, "DETECTIONS_1", on_own_det, &b);
}

/* publish_objects: each detected own frame goes out on OBJECTS_1 as a list
 * referenced to the camera that passes objl_check; its objects are the
 * person boxes with a ground point, highest score first, each at its box's
 * foot point; the same pedestrians keep their ids and age with the
 * captures; the numbering counts lists. */
static void test_publish_objects(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    OwnBus b;
    own_bus(b, {"publish_objects=1"});
    const FusionParams fp = fusion_params(b.node.config());
    /* The camera away from the origin and turned, so the list frame is not the world's. */
    const Camera keep = f.cam;
    f.cam = make_camera(640, 480, 60 * kPi / 180, 3, -2, 1.5, 0.7, 0.02);
    const std::int64_t first = g_wall_us + 100000;   /* the first frame's capture (cam_msg) */
    for (int k = 0; k < 3; ++k) {
        auto m = cam_msg(f, 300 + k, f.jpeg);
        b.node.on_camera(m.data(), static_cast<int>(m.size()), cp_mono_now());
        assert_int_equal(b.node.step(cp_mono_now()), 1);
        drain(b.lc);
    }
    assert_int_equal(b.lists.size(), 3);
    assert_int_equal(b.dets.size(), 3);
    assert_int_equal(b.node.stats().own_lists, 3);
    for (int k = 0; k < 3; ++k) {
        const cp_object_list_t &l = b.lists[static_cast<std::size_t>(k)];
        const cp_detections_t &d = b.dets[static_cast<std::size_t>(k)];
        assert_int_equal(objl_check(&l), OBJL_OK);
        assert_true(l.seq == k);
        assert_int_equal(l.src_id, 1);
        assert_int_equal(l.dst_id, -1);
        assert_true(l.grant_seq == -1);
        assert_true(l.frame_id == 300 + k);
        assert_true(l.reference_utime == d.capture_utime);
        assert_true(l.reference_utime == first + 100000LL * k);
        assert_true(l.utime == l.reference_utime);   /* the fake wall clock, at the frame's capture */
        /* the camera: at (3, -2), 1.5 m up, heading 0.7 rad, pitched 0.02 rad down, 60 degrees wide */
        assert_true(std::fabs(l.ref_x - 3) < 1e-9 && std::fabs(l.ref_y + 2) < 1e-9);
        assert_true(std::fabs(l.heading_rad - 0.7f) < 1e-6f);
        assert_true(std::fabs(l.sensor_z - 1.5f) < 1e-6f);
        assert_true(std::fabs(l.sensor_pitch_rad - 0.02f) < 1e-6f);
        assert_true(std::fabs(l.hfov_rad - static_cast<float>(60 * kPi / 180)) < 1e-5f);
        assert_true(l.sensor_dx == 0 && l.sensor_dy == 0 && l.sensor_yaw_rad == 0 && l.speed_mps == 0);
        assert_true(std::fabs(l.range_m - 120.0f) < 1e-6f);
        assert_int_equal(l.image_w, 640);
        assert_int_equal(l.image_h, 480);
        /* n = the person boxes whose foot point is on the ground within range */
        int expect = 0;
        for (int i = 0; i < d.n; ++i) {
            Box bx;
            bx.x = d.dets[i].x, bx.y = d.dets[i].y, bx.w = d.dets[i].w, bx.h = d.dets[i].h;
            Eigen::Vector2d g;
            double range;
            expect += d.dets[i].class_id == 0 && foot_point(f.cam, bx, fp, g, range);
        }
        assert_true(expect >= 2);   /* the two big men at least */
        assert_int_equal(l.n, expect);
        for (int o = 0; o < l.n; ++o) {
            const cp_list_object_t &ob = l.objects[o];
            if (o > 0)
                assert_true(ob.score <= l.objects[o - 1].score);
            int found = -1;
            for (int i = 0; i < d.n && found < 0; ++i)
                if (std::lround(d.dets[i].x) == ob.box[0] && std::lround(d.dets[i].y) == ob.box[1] &&
                    std::lround(d.dets[i].w) == ob.box[2] && std::lround(d.dets[i].h) == ob.box[3])
                    found = i;
            assert_true(found >= 0);
            Box bx;
            bx.x = d.dets[found].x, bx.y = d.dets[found].y, bx.w = d.dets[found].w, bx.h = d.dets[found].h;
            Eigen::Vector2d g;
            double range, wx, wy;
            assert_true(foot_point(f.cam, bx, fp, g, range));
            objl_world(&l, o, &wx, &wy);
            assert_true(std::hypot(wx - g.x(), wy - g.y()) < 1e-3);
            assert_true(std::fabs(ob.sigma_m - static_cast<float>(fp.sigma0_m + fp.sigma_per_m * range)) < 1e-5f);
            assert_true(std::fabs(ob.score - d.dets[found].score) < 1e-6f);
            assert_int_equal(ob.class_id, 0);
            assert_int_equal(ob.meas_delta_ms, 0);
            /* the same image each frame: the same tracks, aging 100 ms a frame, a velocity (zero) from the third */
            assert_true(ob.object_id >= 0);
            assert_int_equal(ob.object_id, b.lists[0].objects[o].object_id);
            assert_int_equal(ob.age_ms, 100 * k);
            assert_int_equal(ob.has_velocity, k >= 2);
            assert_true(std::fabs(ob.vx_mps) < 1e-3f && std::fabs(ob.vy_mps) < 1e-3f);
        }
        for (int o = 1; o < l.n; ++o)
            assert_int_not_equal(l.objects[o].object_id, l.objects[0].object_id);
    }
    assert_int_equal(b.node.stats().own_skipped, 0);
    f.cam = keep;
}

/* own_max_hz = 5: own frames arriving sooner than 200 ms after the last one
 * taken are skipped and counted; the others are detected and listed. */
static void test_own_max_hz(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    OwnBus b;
    own_bus(b, {"publish_objects=1", "own_max_hz=5"});
    const cp_mono_ns_t t0 = cp_mono_now();
    const int at_ms[] = {0, 100, 199, 250, 400, 460, 700};   /* taken: 0, 250, 460, 700 */
    int detected = 0;
    for (int k = 0; k < 7; ++k) {
        const cp_mono_ns_t now = t0 + at_ms[k] * CP_NS_PER_MS;
        auto m = cam_msg(f, 400 + k, f.jpeg);
        b.node.on_camera(m.data(), static_cast<int>(m.size()), now);
        detected += b.node.step(now);
    }
    drain(b.lc);
    assert_int_equal(detected, 4);
    assert_int_equal(b.node.stats().own_skipped, 3);
    assert_int_equal(b.node.stats().cam_msgs, 7);
    assert_int_equal(b.node.stats().dropped, 0);
    assert_int_equal(b.lists.size(), 4);
    assert_true(b.lists[0].frame_id == 400 && b.lists[1].frame_id == 403 && b.lists[2].frame_id == 405 &&
                b.lists[3].frame_id == 406);
    assert_true(b.lists[0].seq == 0);
    assert_true(b.lists[3].seq == 3);
}

/* A helper's object list as on HELPER_OBJECTS_<ego>: from helper, for ego
 * 1 under grant 5, referenced to the helper's vehicle at (10, -20) heading
 * +y; object 0 at (25, 5) ahead/left = world (5, 5) walking 1 m/s ahead
 * (world +y), object 1 at (10, 20) = world (-10, -10) walking 1 m/s left
 * (world -x), measured 100 ms before the reference time. */
static cp_object_list_t helper_list(int helper, std::int64_t reference_utime)
{
    cp_object_list_t l;
    std::memset(&l, 0, sizeof l);
    l.utime = reference_utime + 20000;
    l.seq = 7;
    l.src_id = helper;
    l.dst_id = 1;
    l.grant_seq = 5;
    l.frame_id = 200;
    l.reference_utime = reference_utime;
    l.ref_x = 10;
    l.ref_y = -20;
    l.heading_rad = static_cast<float>(kPi / 2);
    l.speed_mps = 3;
    l.sensor_dx = 1.5f;
    l.sensor_z = 1.4f;
    l.sensor_pitch_rad = 0.02f;
    l.hfov_rad = 1.0f;
    l.range_m = 120;
    l.image_w = 640;
    l.image_h = 480;
    l.n = 2;
    const float xy[2][2] = {{25, 5}, {10, 20}}, v[2][2] = {{1, 0}, {0, 1}};
    for (int k = 0; k < 2; ++k) {
        cp_list_object_t &o = l.objects[k];
        o.object_id = static_cast<int16_t>(40 + k);
        o.has_velocity = 1;
        o.score = 0.7f;
        o.age_ms = 500;
        o.meas_delta_ms = static_cast<int16_t>(k == 0 ? 0 : -100);
        o.x_m = xy[k][0];
        o.y_m = xy[k][1];
        o.sigma_m = 0.5f;
        o.vx_mps = v[k][0];
        o.vy_mps = v[k][1];
        o.box[0] = 100;
        o.box[1] = 200;
        o.box[2] = 40;
        o.box[3] = 120;
    }
    return l;
}

static std::vector<std::uint8_t> list_msg(const cp_object_list_t &l)
{
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_object_list_t_encoded_size(&l)));
    assert_true(cp_object_list_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &l) > 0);
    return buf;
}

/* The fused object at world (x, y) within 1 cm, or null. */
static const FusedObject *fused_at(const FusedList &fl, double x, double y)
{
    for (std::size_t i = 0; i < fl.n; ++i)
        if (std::hypot(fl.v[i].world.x() - x, fl.v[i].world.y() - y) < 0.01)
            return &fl.v[i];
    return nullptr;
}

static bool has_source(const FusedObject &o, int id)
{
    for (int k = 0; k < o.n_sources; ++k)
        if (o.source_ids[static_cast<std::size_t>(k)] == id)
            return true;
    return false;
}

static bool any_from(const FusedList &fl, int id)
{
    for (std::size_t i = 0; i < fl.n; ++i)
        if (has_source(fl.v[i], id))
            return true;
    return false;
}

/* HELPER_OBJECTS_<ego>: a granted helper's list is fused at once (a FUSED
 * output, no detector run), its objects at their world points moved to the
 * output time at their velocities; a helper outside the grant is taken but
 * left out and counted, in the list's output and in the ego frame's
 * evaluated fusion; an older list than the newest is refused. */
static void test_helper_objects_fused(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    auto e = cam_msg(f, 500, f.jpeg);   /* the ego's camera, for the output frame */
    f.node->on_camera(e.data(), static_cast<int>(e.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    auto c = cycle_msg(1, 200, {31});
    f.node->on_cycle(c.data(), static_cast<int>(c.size()), cp_mono_now());
    const DetectStats b = f.node->stats();
    const std::int64_t ref = g_wall_us - 200000;   /* 200 ms before the output time */
    auto m = list_msg(helper_list(31, ref));
    f.node->on_helper_objects(m.data(), static_cast<int>(m.size()), cp_mono_now());
    assert_false(f.node->pending());   /* no detector run for a list */
    const DetectStats &s = f.node->stats();
    assert_int_equal(s.lists_msgs - b.lists_msgs, 1);
    assert_int_equal(s.lists_used - b.lists_used, 1);
    assert_int_equal(s.lists_bad - b.lists_bad, 0);
    assert_int_equal(s.fused_outputs - b.fused_outputs, 1);
    assert_int_equal(s.frames_detected - b.frames_detected, 0);
    const FusedList &fl = f.node->last_fused();
    /* object 0: world (5, 5) + 0.2 s x (0, 1); object 1: (-10, -10) + 0.3 s x (-1, 0) */
    const FusedObject *o0 = fused_at(fl, 5.0, 5.2), *o1 = fused_at(fl, -10.3, -10.0);
    assert_non_null(o0);
    assert_non_null(o1);
    assert_int_equal(o0->n_sources, 1);
    assert_int_equal(o0->source_ids[0], 31);
    assert_int_equal(o1->source_ids[0], 31);
    assert_true(std::fabs(o0->vel.y() - 1.0) < 1e-6 && std::fabs(o0->vel.x()) < 1e-6);
    assert_true(o0->capture_utime == ref);
    assert_true(any_from(fl, 1));   /* the ego's own detections too */
    int ids[kMaxSources];
    long long det[kMaxSources], drop[kMaxSources];
    const int ns = f.node->source_counts(ids, det, drop, kMaxSources);
    bool listed = false;
    for (int k = 0; k < ns; ++k)
        if (ids[k] == 31) {
            listed = true;
            assert_int_equal(det[k], 1);   /* a list counts as detected */
        }
    assert_true(listed);
    /* An older list than the newest: refused, nothing fused. */
    auto old = list_msg(helper_list(31, ref - 100000));
    f.node->on_helper_objects(old.data(), static_cast<int>(old.size()), cp_mono_now());
    assert_int_equal(f.node->stats().lists_old - b.lists_old, 1);
    assert_int_equal(f.node->stats().fused_outputs - b.fused_outputs, 1);
    /* The grant moves to 32: the same helper's newer list is taken, not fused. */
    auto c2 = cycle_msg(1, 201, {32});
    f.node->on_cycle(c2.data(), static_cast<int>(c2.size()), cp_mono_now());
    auto m2 = list_msg(helper_list(31, ref + 50000));
    f.node->on_helper_objects(m2.data(), static_cast<int>(m2.size()), cp_mono_now());
    assert_int_equal(f.node->stats().lists_used - b.lists_used, 2);
    assert_int_equal(f.node->stats().lists_not_granted - b.lists_not_granted, 1);
    assert_int_equal(f.node->stats().fused_outputs - b.fused_outputs, 2);
    assert_false(any_from(f.node->last_fused(), 31));
    assert_true(any_from(f.node->last_fused(), 1));
    /* The next ego frame's evaluated fusion leaves it out too, counted. */
    const long long ng = f.node->stats().not_granted;
    auto e2 = cam_msg(f, 501, f.jpeg);
    f.node->on_camera(e2.data(), static_cast<int>(e2.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_int_equal(f.node->stats().not_granted, ng + 1);
    assert_false(any_from(f.node->last_fused(), 31));
    /* Granted again: the list source is fused in the ego frame's output. */
    auto c3 = cycle_msg(1, 202, {31});
    f.node->on_cycle(c3.data(), static_cast<int>(c3.size()), cp_mono_now());
    auto e3 = cam_msg(f, 502, f.jpeg);
    f.node->on_camera(e3.data(), static_cast<int>(e3.size()), cp_mono_now());
    assert_int_equal(f.node->step(cp_mono_now()), 1);
    assert_true(any_from(f.node->last_fused(), 31));
    drain(f.lc);
}

/* Hostile lists: each refused and counted, nothing fused, FUSED unchanged. */
static void test_helper_objects_hostile(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    auto c = cycle_msg(1, 210, {33});
    f.node->on_cycle(c.data(), static_cast<int>(c.size()), cp_mono_now());
    const std::int64_t ref = g_wall_us;
    const FusedList before = f.node->last_fused();
    const DetectStats b = f.node->stats();
    std::vector<std::vector<std::uint8_t>> bad;
    cp_object_list_t l = helper_list(33, ref);
    l.objects[1].x_m = std::nanf("");
    bad.push_back(list_msg(l));   /* NaN position */
    l = helper_list(33, ref);
    l.n = 25;
    bad.push_back(list_msg(l));   /* more objects than a list holds */
    l = helper_list(33, ref);
    l.dst_id = 2;
    bad.push_back(list_msg(l));   /* for another ego */
    l = helper_list(33, ref);
    l.src_id = 1;
    bad.push_back(list_msg(l));   /* from the ego itself */
    l = helper_list(33, ref);
    l.grant_seq = -1;
    bad.push_back(list_msg(l));   /* under no grant */
    l = helper_list(33, ref);
    l.objects[0].sigma_m = 0;
    bad.push_back(list_msg(l));   /* out of range */
    std::vector<std::uint8_t> cut = list_msg(helper_list(33, ref));
    cut.resize(cut.size() - 1);
    bad.push_back(cut);           /* truncated */
    std::vector<std::uint8_t> junk(1074, 0x5a);
    bad.push_back(junk);          /* not an object list */
    for (const auto &m : bad)
        f.node->on_helper_objects(m.data(), static_cast<int>(m.size()), cp_mono_now());
    f.node->on_helper_objects(junk.data(), 0, cp_mono_now());
    f.node->on_helper_objects(nullptr, 0, cp_mono_now());
    const DetectStats &s = f.node->stats();
    assert_int_equal(s.lists_msgs - b.lists_msgs, 10);
    assert_int_equal(s.lists_bad - b.lists_bad, 10);
    assert_int_equal(s.lists_used - b.lists_used, 0);
    assert_int_equal(s.fused_outputs - b.fused_outputs, 0);
    assert_false(f.node->pending());
    assert_null(f.node->eval_counts(33));   /* no source was made */
    const FusedList &after = f.node->last_fused();
    assert_int_equal(after.n, before.n);
    for (std::size_t i = 0; i < after.n; ++i) {
        assert_true(after.v[i].world == before.v[i].world);
        assert_int_equal(after.v[i].n_sources, before.v[i].n_sources);
    }
    /* The valid list from the same helper is taken. */
    auto good = list_msg(helper_list(33, ref));
    f.node->on_helper_objects(good.data(), static_cast<int>(good.size()), cp_mono_now());
    assert_int_equal(f.node->stats().lists_used - b.lists_used, 1);
    assert_non_null(fused_at(f.node->last_fused(), 5.0, 5.0));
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
        cmocka_unit_test(test_publish_objects),
        cmocka_unit_test(test_own_max_hz),
        cmocka_unit_test(test_helper_objects_fused),
        cmocka_unit_test(test_helper_objects_hostile),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
