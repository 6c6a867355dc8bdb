/* Shared bits of the Table II tests: cmocka for C++ (include this last). */
#ifndef T2_TEST_UTIL_H
#define T2_TEST_UTIL_H

#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
extern "C" {
#include <cmocka.h>
}

#endif
