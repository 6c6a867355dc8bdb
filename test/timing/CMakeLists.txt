# Hardware-in-the-loop-style timing of the live daemons (label timing): the
# OBUs' and the emulator's deadline accounting, idle and under a CPU hog.
# cp-detect's own timing test is test/detector (test_timing_detect).
if(TARGET cp-world AND TARGET cp-obu AND TARGET cp-chemu)
  cp_add_script_test(NAME test_timing_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/timing_live.sh
    LABEL timing TIMEOUT 180 SERIAL)
endif()
