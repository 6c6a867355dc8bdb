/* Helpers shared by the detector's cmocka tests. Include after cmocka.h
 * (it uses print_error and fail). */
#ifndef CP_TEST_DETECTOR_UTIL_H
#define CP_TEST_DETECTOR_UTIL_H

#include <cmath>

#include "box.h"

/* Fails the test when |a - b| > tol, printing both. */
static inline void assert_near(double a, double b, double tol)
{
    if (std::fabs(a - b) > tol) {
        print_error("expected %.6f, got %.6f (tol %.6f)\n", b, a, tol);
        fail();
    }
}

static inline cpd::Box bx(float x, float y, float w, float h, float score = 0.9f)
{
    cpd::Box b;
    b.x = x;
    b.y = y;
    b.w = w;
    b.h = h;
    b.score = score;
    return b;
}

#endif
