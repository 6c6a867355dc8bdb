/* Shared includes of the sidelink tests (cmocka needs its prelude). */
#ifndef SL_TEST_H
#define SL_TEST_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

/* |a - b| <= tol, with both values in the failure message. */
#define assert_near(a, b, tol)                                                              \
    do {                                                                                    \
        double a_ = (a), b_ = (b);                                                          \
        if (!(fabs(a_ - b_) <= (tol)))                                                      \
            fail_msg("%s = %.6g, expected %.6g +- %.3g", #a, a_, b_, (double)(tol));        \
    } while (0)

#endif /* SL_TEST_H */
