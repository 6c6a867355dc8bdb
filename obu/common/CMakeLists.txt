# cp_common: the C runtime every daemon shares: monotonic/wall time and
# absolute-deadline periods, levelled logging with event ids (and their
# registry, cp_events.h), explicit PRNG state, sequence-gap tracking (bus
# loss), over-the-air message types by fingerprint, the signal flag, error
# codes, table-driven config and the one command line over it (cp_cli.h),
# LCM helpers.
add_library(cp_common STATIC
  cp_cli.c cp_config.c cp_err.c cp_lcm.c cp_log.c cp_msg_kind.c cp_rng.c cp_seq.c cp_service.c cp_signal.c
  cp_time.c)
target_include_directories(cp_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_common PUBLIC cp_lcmtypes PkgConfig::LCM m)
set_target_properties(cp_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(CP_HAVE_systemd)
  target_compile_definitions(cp_common PRIVATE CP_HAVE_SYSTEMD)
  target_link_libraries(cp_common PRIVATE PkgConfig::SYSTEMD)
endif()
cp_warnings(cp_common)
