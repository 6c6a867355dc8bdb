/* The project's C libraries seen from the experiment's C++: their headers
 * carry no extern "C" guards, so they come in through this one file. */
#ifndef T2_C_DEPS_H
#define T2_C_DEPS_H

/* C11's _Static_assert in those headers is static_assert in C++. */
#define _Static_assert static_assert
extern "C" {
#include "cp_err.h"
#include "cp_rng.h"
#include "jpeg_abbrev.h"
#include "jpeg_codec.h"
#include "reassembly.h"
#include "select.h"
#include "sl_analytical.h"
#include "stripes.h"
}
#undef _Static_assert

#endif
