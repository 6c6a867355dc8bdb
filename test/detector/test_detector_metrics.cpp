/* Matching with ignored boxes, counts and VOC all-point AP against values
 * worked by hand (metrics.h). */
#include <cmath>
#include <vector>

#include "metrics.h"

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
}

#include "test_util.h"

using namespace cpd;

/* GT: three boxes and one crowd box. Dets (score): 0.9 on gt0 (TP), 0.8 a
 * duplicate of gt0 (FP), 0.7 on gt1 (TP), 0.6 on the crowd box (ignored),
 * 0.5 nowhere (FP). gt2 is missed.
 * AP: hits in score order T F T F with n_gt 3: precision 1, 1/2, 2/3, 1/2,
 * recall 1/3, 1/3, 2/3, 2/3; monotone precision 1, 2/3, 2/3, 1/2;
 * AP = 1/3 * 1 + 1/3 * 2/3 = 5/9. */
static void test_match_and_ap(void **)
{
    GtBox gt[4];
    gt[0].box = bx(0, 0, 10, 20, 1);
    gt[1].box = bx(50, 0, 10, 20, 1);
    gt[2].box = bx(100, 0, 10, 20, 1);
    gt[3].box = bx(200, 0, 40, 40, 1);
    gt[3].ignore = true;
    Box d[5] = {bx(0, 0, 10, 20, 0.9f), bx(1, 1, 10, 20, 0.8f), bx(51, 0, 10, 20, 0.7f), bx(201, 0, 40, 40, 0.6f),
                bx(300, 300, 10, 10, 0.5f)};
    std::int8_t st[5];
    float gi[4];
    int gd[4];
    assert_int_equal(match_image(d, 5, gt, 4, 0.5f, st, gi, gd), 0);
    assert_int_equal(st[0], kDetTp);
    assert_int_equal(st[1], kDetFp);
    assert_int_equal(st[2], kDetTp);
    assert_int_equal(st[3], kDetIgnored);
    assert_int_equal(st[4], kDetFp);
    assert_int_equal(gd[0], 0);
    assert_int_equal(gd[1], 2);
    assert_int_equal(gd[2], -1);
    assert_near(gi[1], 180.0 / 220.0, 1e-6);   /* 9x20 overlap */

    Counts c;
    assert_int_equal(count_image(d, 5, gt, 4, 0.5f, 0.0f, c), 0);
    assert_int_equal(c.n_gt, 3);
    assert_int_equal(c.n_det, 4);
    assert_int_equal(c.tp, 2);
    assert_int_equal(c.n_ignored_det, 1);
    assert_near(c.precision(), 0.5, 1e-9);
    assert_near(c.recall(), 2.0 / 3.0, 1e-9);
    assert_near(c.f1(), 2 * 0.5 * (2.0 / 3.0) / (0.5 + 2.0 / 3.0), 1e-9);   /* 4/7 */
    assert_near(c.mean_iou(), (1.0 + 180.0 / 220.0) / 2.0, 1e-6);

    /* At score 0.75 only the two best count: tp 1, n_det 2. */
    Counts c75;
    assert_int_equal(count_image(d, 5, gt, 4, 0.5f, 0.75f, c75), 0);
    assert_int_equal(c75.tp, 1);
    assert_int_equal(c75.n_det, 2);

    std::vector<ScoredHit> hits = {{0.5f, false}, {0.9f, true}, {0.7f, true}, {0.8f, false}};
    std::vector<double> r, p;
    assert_near(ap_all_point(hits, 3, &r, &p), 5.0 / 9.0, 1e-12);
    assert_int_equal(r.size(), 4);
    assert_near(p[1], 0.5, 1e-12);
    assert_near(r[3], 2.0 / 3.0, 1e-12);
    /* No ground truth, no detections: AP 0, no division by zero. */
    std::vector<ScoredHit> none;
    assert_near(ap_all_point(none, 3), 0.0, 0);
    assert_near(ap_all_point(hits, 0), 0.0, 0);
    /* Perfect ranking: AP 1. */
    std::vector<ScoredHit> perfect = {{0.9f, true}, {0.8f, true}, {0.1f, false}};
    assert_near(ap_all_point(perfect, 2), 1.0, 1e-12);
}

/* A detection takes the best unmatched box, not a box already taken. */
static void test_match_prefers_unmatched(void **)
{
    GtBox gt[2];
    gt[0].box = bx(0, 0, 10, 10, 1);
    gt[1].box = bx(2, 0, 10, 10, 1);
    Box d[2] = {bx(0, 0, 10, 10, 0.9f), bx(1, 0, 10, 10, 0.8f)};
    std::int8_t st[2];
    float gi[2];
    int gd[2];
    assert_int_equal(match_image(d, 2, gt, 2, 0.5f, st, gi, gd), 0);
    assert_int_equal(st[0], kDetTp);
    assert_int_equal(st[1], kDetTp);
    assert_int_equal(gd[1], 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_match_and_ap),
        cmocka_unit_test(test_match_prefers_unmatched),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
