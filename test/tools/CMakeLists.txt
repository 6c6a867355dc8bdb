cp_add_script_test(NAME test_log_roundtrip COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_log_roundtrip.sh
  LABEL scenario TIMEOUT 60 NETNS)
cp_add_script_test(NAME test_scripts_bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_scripts_bad_input.sh
  LABEL unit TIMEOUT 60)
