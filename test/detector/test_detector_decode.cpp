/* Decoders (Darknet YOLO, YOLOv8, SSD) and NMS on synthetic tensors,
 * letterbox inverse, tiling grid. Numbers are worked by hand in comments. */
#include <cmath>
#include <cstring>

#include <opencv2/core.hpp>

#include "cp_err.h"
#include "letterbox.h"
#include "nms.h"
#include "ssd_decode.h"
#include "tiling.h"
#include "yolo_decode.h"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

#include "test_util.h"

using namespace cpd;

static InputMap identity_map(float w, float h)
{
    InputMap m;
    m.clip_w = w;
    m.clip_h = h;
    return m;
}

/* Darknet rows [cx, cy, w, h, obj, c0..c2] relative to a 100x100 input. */
static void test_darknet_decode(void **)
{
    float rows[3][8] = {
        {0.5f, 0.5f, 0.2f, 0.4f, 0.9f, 0.8f, 0.0f, 0.1f},   /* person 0.8: box 40..60 x 30..70 */
        {0.2f, 0.2f, 0.1f, 0.1f, 0.9f, 0.1f, 0.7f, 0.0f},   /* class 1 only: not a person */
        {0.9f, 0.9f, 0.4f, 0.4f, 0.5f, 0.3f, 0.0f, 0.0f},   /* person 0.3, clipped to 70..100 */
    };
    cv::Mat out(3, 8, CV_32F, rows);
    ClassSet persons;   /* {0} */
    Candidates cand;
    assert_int_equal(decode_darknet(out, 0, 100, 100, identity_map(100, 100), 0.25f, persons, cand), 2);
    assert_int_equal(cand.n, 2);
    assert_near(cand[0].x, 40, 1e-4);
    assert_near(cand[0].y, 30, 1e-4);
    assert_near(cand[0].w, 20, 1e-4);
    assert_near(cand[0].h, 40, 1e-4);
    assert_near(cand[0].score, 0.8, 1e-6);
    assert_near(cand[1].x, 70, 1e-4);
    assert_near(cand[1].w, 30, 1e-4);   /* 70..110 clipped at 100 */
    /* Threshold above both. */
    cand.clear();
    assert_int_equal(decode_darknet(out, 0, 100, 100, identity_map(100, 100), 0.85f, persons, cand), 0);
    /* Persons = {0,1}: row 1 counts with its class-1 score. */
    ClassSet two;
    assert_int_equal(parse_class_set("0,1", two), 0);
    cand.clear();
    assert_int_equal(decode_darknet(out, 0, 100, 100, identity_map(100, 100), 0.25f, two, cand), 3);
    /* A batch [2, 3, 8]: image 1 only. */
    float batch[2][3][8];
    std::memset(batch, 0, sizeof batch);
    std::memcpy(batch[1], rows, sizeof rows);
    int sz[3] = {2, 3, 8};
    cv::Mat b(3, sz, CV_32F, batch);
    cand.clear();
    assert_int_equal(decode_darknet(b, 0, 100, 100, identity_map(100, 100), 0.25f, persons, cand), 0);
    assert_int_equal(decode_darknet(b, 1, 100, 100, identity_map(100, 100), 0.25f, persons, cand), 2);
    /* Wrong shapes. */
    assert_int_equal(decode_darknet(b, 2, 100, 100, identity_map(100, 100), 0.25f, persons, cand), CP_ERR_RANGE);
    cv::Mat narrow(3, 5, CV_32F, cv::Scalar(0));
    assert_int_equal(decode_darknet(narrow, 0, 100, 100, identity_map(100, 100), 0.25f, persons, cand), CP_ERR_RANGE);
    cv::Mat ints(3, 8, CV_32S, cv::Scalar(0));
    assert_int_equal(decode_darknet(ints, 0, 100, 100, identity_map(100, 100), 0.25f, persons, cand), CP_ERR_RANGE);
    ClassSet far;
    far.ids[0] = 79;   /* COCO has 80 classes; this tensor has 3 */
    assert_int_equal(decode_darknet(out, 0, 100, 100, identity_map(100, 100), 0.25f, far, cand), CP_ERR_RANGE);
}

/* YOLOv8 [1, 4+nc, N] columns in input pixels, through a letterbox map. */
static void test_yolov8_decode(void **)
{
    const int n = 4, ch = 6;   /* nc = 2 */
    float t[ch][n] = {
        {320, 100, 600, 50},   /* cx */
        {320, 100, 600, 50},   /* cy */
        {64, 20, 100, 10},     /* w */
        {128, 20, 100, 10},    /* h */
        {0.9f, 0.1f, 0.6f, 0.2f},   /* class 0 */
        {0.0f, 0.95f, 0.0f, 0.0f},  /* class 1 */
    };
    int sz[3] = {1, ch, n};
    cv::Mat out(3, sz, CV_32F, t);
    /* A 1280x960 frame letterboxed to 640: scale 0.5, pad_y 80. */
    cv::Mat frame(960, 1280, CV_8UC3, cv::Scalar(0)), in;
    InputMap m = letterbox(frame, 640, cv::Scalar(114, 114, 114), in);
    assert_near(m.sx, 0.5, 1e-6);
    assert_near(m.pad_y, 80, 1e-6);
    ClassSet persons;
    Candidates cand;
    assert_int_equal(decode_yolov8(out, 0, m, 0.25f, persons, cand), 2);
    /* Column 0: net box 288..352 x 256..384 -> frame x (288)/0.5 = 576, y (256-80)/0.5 = 352, w 128, h 256. */
    assert_near(cand[0].x, 576, 1e-3);
    assert_near(cand[0].y, 352, 1e-3);
    assert_near(cand[0].w, 128, 1e-3);
    assert_near(cand[0].h, 256, 1e-3);
    assert_near(cand[0].score, 0.9, 1e-6);
    /* Column 2: net 550..650 clipped at frame 1280. */
    assert_near(cand[1].x, 1100, 1e-3);
    assert_near(cand[1].w, 180, 1e-3);
    /* Column 3 lies in the top padding (net y 45..55 < pad 80): clipped away. */
    ClassSet low;
    cand.clear();
    assert_int_equal(decode_yolov8(out, 0, m, 0.15f, low, cand), 2);
    /* Wrong shapes: 2-D, too few channels, batch index. */
    cv::Mat flat(6, 4, CV_32F, t);
    assert_int_equal(decode_yolov8(flat, 0, m, 0.25f, persons, cand), CP_ERR_RANGE);
    int sz2[3] = {1, 4, n};
    cv::Mat nocls(3, sz2, CV_32F, t);
    assert_int_equal(decode_yolov8(nocls, 0, m, 0.25f, persons, cand), CP_ERR_RANGE);
    assert_int_equal(decode_yolov8(out, 1, m, 0.25f, persons, cand), CP_ERR_RANGE);
}

/* SSD [1,1,K,7]: (image, class, score, x1, y1, x2, y2) normalised. */
static void test_ssd_decode(void **)
{
    float rows[4][7] = {
        {0, 1, 0.9f, 0.1f, 0.2f, 0.3f, 0.8f},   /* person */
        {0, 2, 0.9f, 0.5f, 0.5f, 0.6f, 0.6f},   /* another class */
        {0, 1, 0.2f, 0.5f, 0.5f, 0.6f, 0.6f},   /* below threshold */
        {1, 1, 0.9f, 0.5f, 0.5f, 0.6f, 0.6f},   /* another image */
    };
    int sz[4] = {1, 1, 4, 7};
    cv::Mat out(4, sz, CV_32F, rows);
    cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(0)), in;
    InputMap m = stretch(frame, 300, in);
    ClassSet persons;
    persons.ids[0] = 1;
    Candidates cand;
    assert_int_equal(decode_ssd(out, 0, 300, m, 0.3f, persons, cand), 1);
    assert_near(cand[0].x, 64, 1e-3);    /* 0.1 * 640 */
    assert_near(cand[0].y, 96, 1e-3);    /* 0.2 * 480 */
    assert_near(cand[0].w, 128, 1e-3);   /* 0.2 * 640 */
    assert_near(cand[0].h, 288, 1e-3);   /* 0.6 * 480 */
    cand.clear();
    assert_int_equal(decode_ssd(out, 1, 300, m, 0.3f, persons, cand), 1);
    int bad[4] = {1, 1, 4, 6};
    cv::Mat wrong(4, bad, CV_32F, cv::Scalar(0));
    assert_int_equal(decode_ssd(wrong, 0, 300, m, 0.3f, persons, cand), CP_ERR_RANGE);
}

static void test_nms(void **)
{
    Candidates c;
    c.push(bx(0, 0, 10, 10, 0.5f));
    c.push(bx(1, 0, 10, 10, 0.9f));    /* IoU with the first: 90/110 = 0.818 */
    c.push(bx(20, 20, 10, 10, 0.7f));  /* apart */
    c.push(bx(5, 0, 10, 10, 0.6f));    /* IoU with box 2 (x 1..11): 6*10/(200-60) = 0.4286 */
    Detections d;
    nms(c, 0.45f, d);
    assert_int_equal(d.n, 3);
    assert_near(d[0].score, 0.9, 1e-6);
    assert_near(d[1].score, 0.7, 1e-6);
    assert_near(d[2].score, 0.6, 1e-6);
    /* A stricter threshold drops the 0.4286 overlap too. */
    Candidates c2;
    c2.push(bx(0, 0, 10, 10, 0.5f));
    c2.push(bx(1, 0, 10, 10, 0.9f));
    c2.push(bx(5, 0, 10, 10, 0.6f));
    nms(c2, 0.4f, d);
    assert_int_equal(d.n, 1);
    assert_near(iou(bx(0, 0, 10, 10, 0), bx(1, 0, 10, 10, 0)), 90.0 / 110.0, 1e-6);
    assert_near(iou(bx(0, 0, 10, 10, 0), bx(10, 0, 10, 10, 0)), 0.0, 1e-9);
    /* Overflow is counted, not written past the capacity. */
    Candidates many;
    for (int i = 0; i < 100; ++i)
        many.push(bx(static_cast<float>(i) * 20, 0, 10, 10, 0.5f));
    nms(many, 0.45f, d);
    assert_int_equal(d.n, kMaxDetections);
    assert_int_equal(d.overflow, 100 - kMaxDetections);
}

static void test_letterbox_roundtrip(void **)
{
    cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(10, 20, 30)), in;
    InputMap m = letterbox(frame, 416, cv::Scalar(114, 114, 114), in);
    assert_int_equal(in.cols, 416);
    assert_int_equal(in.rows, 416);
    assert_near(m.pad_x, 0, 1e-6);
    assert_near(m.pad_y, 52, 1e-6);   /* 480 * 0.65 = 312, (416-312)/2 */
    assert_int_equal(in.at<cv::Vec3b>(10, 200)[0], 114);
    assert_int_equal(in.at<cv::Vec3b>(200, 200)[0], 10);
    Box net = bx(65, 52 + 65, 130, 65, 1);   /* frame 100,100,200,100 */
    Box f = to_frame(net, m);
    assert_near(f.x, 100, 1e-3);
    assert_near(f.y, 100, 1e-3);
    assert_near(f.w, 200, 1e-3);
    assert_near(f.h, 100, 1e-3);
}

static void test_tiling(void **)
{
    cv::Rect t[kMaxTiles];
    TileSpec s;   /* 1x1 whole frame */
    assert_int_equal(make_tiles(640, 480, s, t), 1);
    assert_true(t[0] == cv::Rect(0, 0, 640, 480));
    /* 2x2 with 20 % overlap: tile = 640 / (2 - 0.2) = 355.6 -> 356 wide, second starts at 284.4 -> 284. */
    s.rows = 2;
    s.cols = 2;
    s.overlap = 0.2f;
    assert_int_equal(make_tiles(640, 480, s, t), 5);
    assert_true(t[0] == cv::Rect(0, 0, 640, 480));
    assert_int_equal(t[1].width, 356);
    assert_int_equal(t[2].x, 284);
    assert_int_equal(t[2].x + t[2].width, 640);
    assert_int_equal(t[4].y + t[4].height, 480);
    /* A 1x2 band over the horizon, no full frame. */
    TileSpec band;
    band.cols = 2;
    band.full = false;
    band.roi_y0 = 0.25f;
    band.roi_y1 = 0.75f;
    assert_int_equal(make_tiles(640, 480, band, t), 2);
    assert_int_equal(t[0].y, 120);
    assert_int_equal(t[0].height, 240);
    /* Bad specs. */
    TileSpec bad;
    bad.overlap = 1.0f;
    assert_int_equal(make_tiles(640, 480, bad, t), CP_ERR_ARG);
    bad = TileSpec();
    bad.roi_x0 = 0.6f;
    bad.roi_x1 = 0.5f;
    assert_int_equal(make_tiles(640, 480, bad, t), CP_ERR_ARG);
    bad = TileSpec();
    bad.rows = 4;
    bad.cols = 4;   /* 16 + full > kMaxTiles */
    assert_int_equal(make_tiles(640, 480, bad, t), CP_ERR_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_darknet_decode), cmocka_unit_test(test_yolov8_decode),
        cmocka_unit_test(test_ssd_decode),     cmocka_unit_test(test_nms),
        cmocka_unit_test(test_letterbox_roundtrip), cmocka_unit_test(test_tiling),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
