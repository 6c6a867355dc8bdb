/* Hostile frames at cp-detect's engine (detect_node.h): a few hundred bytes
 * of JPEG that claim a huge image must be refused from the header, before
 * the decoder allocates, in well under a millisecond of CPU and with no
 * memory growth; the header reader itself on truncated and odd input. */
#include <sys/resource.h>
#include <unistd.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "cp_err.h"
#include "cp_config.h"
#include "cp_time.h"
#include "camera_lcm.h"
#include "coco.h"
#include "cp_camera_frame_t.h"
#include "cp_ground_truth_t.h"
#include "cp_helper_frame_t.h"
#include "detect_node.h"
#include "jpeg_header.h"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

using namespace cpd;

namespace {

std::vector<std::uint8_t> small_jpeg(int w, int h, const std::vector<int> &params = {})
{
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(90, 120, 150));
    std::vector<std::uint8_t> out;
    cv::imencode(".jpg", img, out, params);
    return out;
}

/* Offset of the first SOF marker's height field (the image must have one). */
std::size_t sof_dims_at(const std::vector<std::uint8_t> &j)
{
    for (std::size_t i = 2; i + 9 < j.size(); ++i)
        if (j[i] == 0xFF && (j[i + 1] == 0xC0 || j[i + 1] == 0xC2))
            return i + 5;
    return 0;
}

/* A real small JPEG whose frame header claims w x h pixels. */
std::vector<std::uint8_t> lying_jpeg(int w, int h)
{
    std::vector<std::uint8_t> j = small_jpeg(16, 16);
    const std::size_t at = sof_dims_at(j);
    assert_true(at > 0);
    j[at] = static_cast<std::uint8_t>(h >> 8);
    j[at + 1] = static_cast<std::uint8_t>(h & 0xFF);
    j[at + 2] = static_cast<std::uint8_t>(w >> 8);
    j[at + 3] = static_cast<std::uint8_t>(w & 0xFF);
    return j;
}

std::vector<std::uint8_t> cam_msg(std::int64_t frame_id, const std::vector<std::uint8_t> &jpeg)
{
    cp_camera_frame_t m;
    std::memset(&m, 0, sizeof m);
    m.vehicle_id = 1;
    m.frame_id = frame_id;
    m.capture_utime = 1000000 + frame_id * 100000;
    m.camera.width = 640;
    m.camera.height = 480;
    m.camera.fx = m.camera.fy = 554;
    m.jpeg_size = static_cast<int32_t>(jpeg.size());
    m.jpeg = const_cast<std::uint8_t *>(jpeg.data());
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_camera_frame_t_encoded_size(&m)));
    assert_true(cp_camera_frame_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &m) > 0);
    return buf;
}

long max_rss_kb()
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

long long thread_cpu_ns()
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<long long>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

struct Fixture {
    lcm_t *lc = nullptr;
    DetectNode node;
};

int setup(void **state)
{
    Fixture *f = new Fixture();
    f->lc = lcm_create("memq://");
    std::size_t n;
    const cp_cfg_entry_t *tab = detect_config_table(&n);
    DetectConfig cfg;
    std::string e;
    if (!f->lc || cp_config_defaults(tab, n, &cfg) < 0 || f->node.init(cfg, 1, f->lc, e) < 0) {
        std::fprintf(stderr, "init: %s (run tools/setup.sh)\n", e.c_str());
        return -1;
    }
    *state = f;
    return 0;
}

int teardown(void **state)
{
    Fixture *f = static_cast<Fixture *>(*state);
    lcm_destroy(f->lc);
    delete f;
    return 0;
}

/* One hostile frame in, one step: nothing decoded or detected, counted,
 * under a millisecond of CPU, resident high-water mark unchanged. */
void refuse(Fixture &f, int w, int h, std::int64_t frame_id)
{
    const std::vector<std::uint8_t> j = lying_jpeg(w, h);
    const std::vector<std::uint8_t> m = cam_msg(frame_id, j);
    const DetectStats before = f.node.stats();
    const long rss0 = max_rss_kb();
    const long long t0 = thread_cpu_ns();
    f.node.on_camera(m.data(), static_cast<int>(m.size()), cp_mono_now());
    const int n = f.node.step(cp_mono_now());
    const long long cpu_ns = thread_cpu_ns() - t0;
    const long grew_kb = max_rss_kb() - rss0;
    std::printf("%dx%d header in a %zu-byte JPEG: %lld us CPU, max RSS +%ld kB\n", w, h, j.size(),
                cpu_ns / 1000, grew_kb);
    assert_int_equal(n, 0);
    assert_int_equal(f.node.stats().frames_detected, before.frames_detected);
    assert_int_equal(f.node.stats().too_large - before.too_large, 1);
    assert_false(f.node.pending());
    assert_true(cpu_ns < 1000000);
    assert_true(grew_kb < 1024);
}

} // namespace

static void test_huge_header_refused(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    refuse(f, 32768, 32768, 1);
}

/* The finding: 630 bytes claiming 12000 x 12000 decoded to 577 MB in 2.2 s. */
static void test_finding_12000_refused(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    refuse(f, 12000, 12000, 2);
    refuse(f, 4097, 100, 3);            /* one side over the limit */
    refuse(f, 4096, 4096, 4);           /* each side fine, the product not */
}

/* A genuine 640x480 frame still goes through. */
static void test_genuine_frame_passes(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const std::vector<std::uint8_t> m = cam_msg(5, small_jpeg(640, 480));
    const DetectStats before = f.node.stats();
    f.node.on_camera(m.data(), static_cast<int>(m.size()), cp_mono_now());
    assert_int_equal(f.node.step(cp_mono_now()), 1);
    assert_int_equal(f.node.stats().frames_detected - before.frames_detected, 1);
    assert_int_equal(f.node.stats().too_large, before.too_large);
}

static void test_header_reader(void **state)
{
    (void)state;
    int w = -1, h = -1;
    const std::vector<std::uint8_t> base = small_jpeg(640, 480);
    assert_int_equal(jpeg_header_size(base.data(), static_cast<int>(base.size()), w, h), 0);
    assert_int_equal(w, 640);
    assert_int_equal(h, 480);
    const std::vector<std::uint8_t> prog = small_jpeg(320, 200, {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
    assert_int_equal(jpeg_header_size(prog.data(), static_cast<int>(prog.size()), w, h), 0);
    assert_int_equal(w, 320);
    assert_int_equal(h, 200);
    /* Every truncation before the frame header ends is refused, never read past. */
    const std::size_t sof_end = sof_dims_at(base) + 4;
    for (std::size_t n = 0; n < sof_end; ++n) {
        std::vector<std::uint8_t> cut(base.begin(), base.begin() + static_cast<long>(n));
        assert_true(jpeg_header_size(cut.data(), static_cast<int>(n), w, h) < 0);
    }
    const std::uint8_t junk[] = {0xFF, 0xD8, 0xFF, 0xE0, 0x00, 0x01, 0x00, 0x00};   /* segment length 1 */
    assert_true(jpeg_header_size(junk, sizeof junk, w, h) < 0);
    const std::uint8_t scan_first[] = {0xFF, 0xD8, 0xFF, 0xDA, 0x00, 0x08, 0, 0, 0, 0, 0, 0};
    assert_true(jpeg_header_size(scan_first, sizeof scan_first, w, h) < 0);
    assert_true(jpeg_header_size(nullptr, 100, w, h) < 0);
    int lw, lh;
    const std::vector<std::uint8_t> zero_h = lying_jpeg(640, 0);
    assert_false(jpeg_size_acceptable(zero_h.data(), static_cast<int>(zero_h.size()), lw, lh));
}

/* COCO numbers that are undefined behaviour to cast to int are refused. */
static void test_coco_numbers_checked(void **state)
{
    (void)state;
    const std::string path = "/tmp/cp_hostile_coco_" + std::to_string(::getpid()) + ".json";
    auto load = [&](const std::string &images, const std::string &anns, const std::string &cat_id) {
        std::ofstream(path) << "{\"images\": [" << images << "], \"annotations\": [" << anns
                            << "], \"categories\": [{\"id\": " << cat_id << ", \"name\": \"person\"}]}";
        CocoGt gt;
        std::string err;
        const int rc = coco_load_gt(path, "person", gt, err);
        if (rc < 0)
            std::printf("refused: %s\n", err.c_str());
        return rc;
    };
    const std::string img = "{\"id\": 1, \"file_name\": \"a.jpg\", \"width\": 640, \"height\": 480}";
    const std::string ann = "{\"image_id\": 1, \"category_id\": 1, \"bbox\": [1, 2, 3, 4]}";
    assert_int_equal(load(img, ann, "1"), 0);
    assert_true(load(img, ann, "1e20") < 0);                                          /* category id */
    assert_true(load("{\"id\": 1e300, \"file_name\": \"a.jpg\"}", "", "1") < 0);     /* image id */
    assert_true(load("{\"id\": 1, \"file_name\": \"a.jpg\", \"width\": 1e12}", "", "1") < 0);
    assert_true(load(img, "{\"image_id\": 1, \"category_id\": -1e19, \"bbox\": [1, 2, 3, 4]}", "1") < 0);
    assert_true(load(img, "{\"image_id\": 1, \"category_id\": 1, \"id\": 5e9, \"bbox\": [1, 2, 3, 4]}", "1") < 0);
    assert_true(load(img, "{\"image_id\": 1.5, \"category_id\": 1, \"bbox\": [1, 2, 3, 4]}", "1") < 0);
    std::remove(path.c_str());
}

std::vector<std::uint8_t> helper_msg(int helper, std::int64_t frame_id, const std::vector<std::uint8_t> &jpeg)
{
    cp_helper_frame_t m;
    std::memset(&m, 0, sizeof m);
    m.ego_id = 1;
    m.helper_id = helper;
    m.frame_id = frame_id;
    m.capture_utime = 1000000 + frame_id * 100000;
    m.camera.width = 64;
    m.camera.height = 48;
    m.camera.fx = m.camera.fy = 50;
    m.frag_count = 1;
    m.jpeg_size = static_cast<int32_t>(jpeg.size());
    m.jpeg = const_cast<std::uint8_t *>(jpeg.data());
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_helper_frame_t_encoded_size(&m)));
    assert_true(cp_helper_frame_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &m) > 0);
    return buf;
}

/* The fake clock of the tests that turn the source table over: ahead of
 * every real time the earlier tests used (a fixed start would lie behind
 * them on a machine up for less than it, and their sources would look live),
 * and never going back from one test to the next. */
static cp_mono_ns_t fake_now;

/* Helpers come and go: after 10 x the table of distinct helpers, each heard
 * once, a new helper still gets a source; live helpers are never replaced. */
static void test_sources_evicted(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    const std::vector<std::uint8_t> j = small_jpeg(64, 48);
    const DetectStats b = f.node.stats();
    cp_mono_ns_t t = cp_mono_now() + 1000 * CP_NS_PER_S;
    for (int k = 0; k < 10 * CP_MAX_HELPERS; ++k) {
        t += kSourceIdleNs / 4;              /* 4 newcomers per idle period: the table turns over */
        const std::vector<std::uint8_t> m = helper_msg(100 + k, 1, j);
        f.node.on_helper(m.data(), static_cast<int>(m.size()), t);
    }
    std::printf("sources: %lld helpers, %lld evicted, %lld refused\n", 10LL * CP_MAX_HELPERS,
                f.node.stats().sources_evicted - b.sources_evicted, f.node.stats().sources_full - b.sources_full);
    assert_int_equal(f.node.stats().sources_full, b.sources_full);
    assert_true(f.node.stats().sources_evicted - b.sources_evicted >= 10 * CP_MAX_HELPERS - CP_MAX_HELPERS);
    /* CP_MAX_HELPERS live helpers at once: the next one is refused, none replaced. */
    t += 10 * kSourceIdleNs;
    for (int k = 0; k <= CP_MAX_HELPERS; ++k) {
        const std::vector<std::uint8_t> m = helper_msg(500 + k, 1, j);
        f.node.on_helper(m.data(), static_cast<int>(m.size()), t + k);
    }
    assert_int_equal(f.node.stats().sources_full - b.sources_full, 1);
    fake_now = t + CP_MAX_HELPERS;
    while (f.node.pending())
        (void)f.node.step(fake_now);
}

/* Truth of 10 x the store's vehicles, then a vehicle's own: its frame is
 * evaluated (the store used to keep the first 64 vehicles for good). */
static void test_gt_store_evicts(void **state)
{
    Fixture &f = *static_cast<Fixture *>(*state);
    auto gt_msg = [](int vehicle, std::int64_t frame) {
        cp_ground_truth_t g;
        std::memset(&g, 0, sizeof g);
        g.vehicle_id = vehicle;
        g.frame_id = frame;
        g.visibility_m = 100;
        std::vector<std::uint8_t> buf(static_cast<std::size_t>(cp_ground_truth_t_encoded_size(&g)));
        assert_true(cp_ground_truth_t_encode(buf.data(), 0, static_cast<int>(buf.size()), &g) > 0);
        return buf;
    };
    for (int v = 0; v < 10 * CP_MAX_VEHICLES; ++v) {
        const std::vector<std::uint8_t> m = gt_msg(2000 + v, 1);
        f.node.on_gt(m.data(), static_cast<int>(m.size()));
    }
    const std::vector<std::uint8_t> g7 = gt_msg(7, 3);
    f.node.on_gt(g7.data(), static_cast<int>(g7.size()));
    /* after the last test's live helpers went idle (it ran on the fake clock) */
    fake_now = std::max(fake_now, cp_mono_now()) + 10 * kSourceIdleNs;
    const std::vector<std::uint8_t> m = helper_msg(7, 3, small_jpeg(640, 480));
    f.node.on_helper(m.data(), static_cast<int>(m.size()), fake_now);
    while (f.node.pending())
        (void)f.node.step(fake_now);
    const Counts *c = f.node.eval_counts(7);
    std::printf("truth of %d vehicles, then vehicle 7's: evaluated %lld frame(s), %lld rings reused\n",
                10 * CP_MAX_VEHICLES, c ? c->n_frames : -1LL, f.node.stats().gt_evicted);
    assert_non_null(c);
    assert_int_equal(c->n_frames, 1);
}

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_header_reader),
        cmocka_unit_test(test_coco_numbers_checked),
        cmocka_unit_test(test_genuine_frame_passes),
        cmocka_unit_test(test_huge_header_refused),
        cmocka_unit_test(test_finding_12000_refused),
        cmocka_unit_test(test_sources_evicted),
        cmocka_unit_test(test_gt_store_evicts),
    };
    return cmocka_run_group_tests_name("detector_hostile", tests, setup, teardown);
}
