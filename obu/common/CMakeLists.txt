# cp_common: the C runtime every daemon shares: monotonic/wall time and
# absolute-deadline periods, levelled logging with event ids, explicit PRNG
# state, the signal flag, error codes, table-driven config and the one
# command line over it (cp_cli.h), LCM helpers.
add_library(cp_common STATIC
  cp_cli.c cp_config.c cp_err.c cp_lcm.c cp_log.c cp_rng.c cp_signal.c cp_time.c)
target_include_directories(cp_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_common PUBLIC cp_lcmtypes PkgConfig::LCM m)
set_target_properties(cp_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
cp_warnings(cp_common)
