cp_add_script_test(NAME test_log_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_log_roundtrip.sh
  LABEL scenario TIMEOUT 60 NETNS)
cp_add_script_test(NAME test_scripts_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_scripts_bad_input.sh
  LABEL unit TIMEOUT 60)
# The run report, the summary's failure handling and the MCAP export on run
# folders made with real LCM logs (no daemons).
cp_add_script_test(NAME test_report_unit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_report_unit.sh
  LABEL unit TIMEOUT 300)
# A run that cannot start says so; a daemon that dies mid-run is named.
cp_add_script_test(NAME test_demo_failures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_failures.sh
  LABEL scenario TIMEOUT 300 SERIAL)
# The live Foxglove view: bridge in the namespace, relay to the host, a client.
cp_add_script_test(NAME test_foxglove_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_foxglove_live.sh
  LABEL scenario TIMEOUT 240 SERIAL)
