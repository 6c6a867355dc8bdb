/* The band-crop detector (detector/band_detect.h) on the registry test
 * images with the real YOLOv3-tiny: a band that is the whole frame finds
 * what the full-frame detector finds, at the same places; a band of the
 * lower rows puts its boxes back in frame coordinates (the band's offset);
 * the network input is the band's scaled size rounded up to 32. */
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "band_detect.h"
#include "cp_err.h"
#include "cp_time.h"
#include "model_resolve.h"
#include "t2_test_util.h"

using namespace cpd;

static std::string testdata(const char *name)
{
    const char *home = std::getenv("CPOBU_HOME");
    const char *h = std::getenv("HOME");
    return (home && *home ? std::string(home) : std::string(h ? h : ".") + "/.cache/cpobu") + "/testdata/" + name;
}

static void test_net_height(void **)
{
    assert_int_equal(band_net_height(640, 360, 416), 256);   /* 234 -> 256 */
    assert_int_equal(band_net_height(640, 240, 416), 160);   /* 156 -> 160 */
    assert_int_equal(band_net_height(640, 480, 416), 320);   /* 312 -> 320 */
    assert_int_equal(band_net_height(640, 0, 416), 0);
}

/* Best IoU of b among d's boxes. */
static float best_iou(const Box &b, const Detections &d)
{
    float m = 0;
    for (std::size_t i = 0; i < d.n; ++i)
        m = std::max(m, iou(b, d[i]));
    return m;
}

static void compare(const char *image, float y0, int *n_checked)
{
    cv::Mat img = cv::imread(testdata(image));
    if (img.empty()) {
        print_error("cannot read %s (run tools/setup.sh)\n", testdata(image).c_str());
        fail();
    }
    ModelSpec spec;
    std::string err;
    assert_int_equal(resolve_model("yolov3-tiny", "", 0, "", spec, err), 0);
    DetectorParams p;
    Detector full;
    assert_int_equal(full.load(spec, p, err), 0);
    BandDetector band;
    BandSpec bs;
    bs.y0 = y0;
    bs.y1 = 1.0f;
    assert_int_equal(band.load(spec, p, bs, img.cols, img.rows, err), 0);
    assert_int_equal(band.net_size().width, 416);
    assert_int_equal(band.net_size().height % 32, 0);
    Detections df, db;
    StageTimes t;
    assert_int_equal(full.detect(&img, 1, &df, &t, err), 0);
    assert_int_equal(band.detect(img, db, &t, err), 0);
    const float top = y0 * static_cast<float>(img.rows);
    for (std::size_t i = 0; i < db.n; ++i)   /* every band box lies in the band's rows */
        assert_true(db[i].y >= top - 1.0f && db[i].y + db[i].h <= static_cast<float>(img.rows) + 0.5f);
    for (std::size_t i = 0; i < df.n; ++i) {
        if (df[i].score < 0.5f || df[i].y < top)
            continue;
        const float m = best_iou(df[i], db);
        std::printf("# %s band from %.2f: full box %.0f,%.0f %.0fx%.0f score %.2f -> best band IoU %.2f\n", image,
                    static_cast<double>(y0), static_cast<double>(df[i].x), static_cast<double>(df[i].y),
                    static_cast<double>(df[i].w), static_cast<double>(df[i].h), static_cast<double>(df[i].score),
                    static_cast<double>(m));
        assert_true(m >= 0.5f);
        if (*n_checked == 0)   /* the most confident person: nearly the same box */
            assert_true(m >= 0.85f);
        ++*n_checked;
    }
}

static void test_whole_frame_band(void **)
{
    int n = 0;
    compare("zidane.jpg", 0.0f, &n);
    assert_true(n >= 2);
}

static void test_lower_band(void **)
{
    int n = 0;
    compare("bus.jpg", 0.3f, &n);
    assert_true(n >= 2);
}

static void test_bad_input(void **)
{
    ModelSpec spec;
    std::string err;
    assert_int_equal(resolve_model("yolov3-tiny", "", 0, "", spec, err), 0);
    BandDetector band;
    BandSpec bs;
    bs.y0 = 0.8f;
    bs.y1 = 0.2f;
    assert_true(band.load(spec, DetectorParams(), bs, 640, 480, err) < 0);
    bs.y0 = 0.25f;
    bs.y1 = 1.0f;
    assert_int_equal(band.load(spec, DetectorParams(), bs, 640, 480, err), 0);
    cv::Mat wrong(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
    Detections d;
    assert_true(band.detect(wrong, d, nullptr, err) < 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_net_height),
        cmocka_unit_test(test_whole_frame_band),
        cmocka_unit_test(test_lower_band),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
