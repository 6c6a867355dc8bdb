/* Counts heap calls in a test linked with -Wl,--wrap=malloc,calloc,realloc
 * (cp_add_test ... WRAP malloc calloc realloc): include once per test file,
 * compare heap_calls before and after the code that must not allocate. */
#ifndef SEL_TEST_HEAP_COUNT_H
#define SEL_TEST_HEAP_COUNT_H

#include <stddef.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);
static long heap_calls;
void *__wrap_malloc(size_t n) { heap_calls++; return __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t m) { heap_calls++; return __real_calloc(n, m); }
void *__wrap_realloc(void *p, size_t n) { heap_calls++; return __real_realloc(p, n); }

#endif /* SEL_TEST_HEAP_COUNT_H */
