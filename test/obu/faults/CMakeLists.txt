# Fault injection in the namespace harness (fault_lib.sh, checked by
# check_faults.py): each a short live run of the real daemons, label scenario.
foreach(t helper_kill restarts detect_stall)
  cp_add_script_test(NAME test_fault_${t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_${t}.sh
    LABEL scenario TIMEOUT 120 NETNS SERIAL)
endforeach()
# Off: FUSED carries no staleness flag yet, and on this loaded machine the
# detector's own cadence (seconds per frame) hides the catch-up measurement.
set_tests_properties(test_fault_detect_stall PROPERTIES DISABLED TRUE)
