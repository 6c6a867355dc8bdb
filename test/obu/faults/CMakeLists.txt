# Fault injection in the namespace harness (fault_lib.sh, checked by
# check_faults.py): each a short live run of the real daemons, label scenario.
foreach(t helper_kill restarts detect_stall bus_loss bus_load)
  cp_add_script_test(NAME test_fault_${t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_${t}.sh
    LABEL scenario TIMEOUT 120 NETNS SERIAL)
endforeach()
