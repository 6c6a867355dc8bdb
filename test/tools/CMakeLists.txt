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
# A short demo run; its folder is the fixture of the MCAP and browser checks.
cp_add_script_test(NAME test_demo_short COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_demo_short.sh
  LABEL scenario TIMEOUT 300 SERIAL)
cp_add_script_test(NAME test_mcap_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_mcap_demo.sh
  LABEL scenario TIMEOUT 120)
cp_add_script_test(NAME test_report_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_report_browser.sh
  LABEL scenario TIMEOUT 120)
set_tests_properties(test_demo_short PROPERTIES FIXTURES_SETUP demo_short)
set_tests_properties(test_mcap_demo test_report_browser PROPERTIES FIXTURES_REQUIRED demo_short)
# tools/experiments/control_plane.py on a run folder made with real LCM
# messages, every metric worked out by hand.
cp_add_script_test(NAME test_control_plane COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_control_plane.sh
  LABEL unit TIMEOUT 60)
