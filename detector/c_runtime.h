/* The project's C runtime (obu/common) seen from C++: its headers carry no
 * extern "C" guards, so the detector includes them through this one file. */
#ifndef CP_DETECT_C_RUNTIME_H
#define CP_DETECT_C_RUNTIME_H

extern "C" {
#include "cp_config.h"
#include "cp_err.h"
#include "cp_lcm.h"
#include "cp_log.h"
#include "cp_signal.h"
#include "cp_time.h"
}

#endif
