cp_requires("test/obu/ (needs cp_obu)" OpenSSL)
add_library(obu_testbed STATIC obu_testbed.c)
target_link_libraries(obu_testbed PUBLIC cp_obu)

cp_add_test(NAME test_obu_protocol SOURCES test_obu_protocol.c LIBS obu_testbed LABEL unit TIMEOUT 120)
cp_add_test(NAME test_obu_jpeg_abbrev SOURCES test_obu_jpeg_abbrev.c LIBS obu_testbed LABEL unit TIMEOUT 30)
cp_add_test(NAME test_obu_reassembly SOURCES test_obu_reassembly.c LIBS obu_testbed LABEL unit TIMEOUT 60)
cp_add_test(NAME test_obu_link_est SOURCES test_obu_link_est.c LIBS obu_testbed LABEL unit TIMEOUT 60)
cp_add_test(NAME test_obu_cpm SOURCES test_obu_cpm.c LIBS obu_testbed LABEL unit TIMEOUT 60)
cp_add_test(NAME test_obu_objects SOURCES test_obu_objects.c LIBS obu_testbed LABEL unit TIMEOUT 60)
cp_add_test(NAME test_obu_neighbours SOURCES test_obu_neighbours.c LIBS obu_testbed LABEL unit TIMEOUT 30)
cp_add_test(NAME test_obu_beacon SOURCES test_obu_beacon.c LIBS obu_testbed LABEL unit TIMEOUT 30)
cp_add_test(NAME test_obu_need SOURCES test_obu_need.c LIBS obu_testbed LABEL unit TIMEOUT 120)
cp_add_test(NAME test_obu_bad_input SOURCES test_obu_bad_input.c LIBS obu_testbed LABEL unit TIMEOUT 120)
if(TARGET cp-world AND TARGET cp-detect AND TARGET cp-select)   # the whole system
  cp_add_script_test(NAME test_live_scenario COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_live_scenario.sh
    LABEL scenario TIMEOUT 240 SERIAL)
endif()
# Faults and misbehaving nodes (one test per finding of the over-the-air review).
# Each test failed on the code it was written against; arguments, when given,
# choose tests by name prefix.
cp_add_test(NAME test_obu_faults SOURCES test_obu_faults.c LIBS obu_testbed LABEL unit TIMEOUT 300)
if(TARGET cp-world AND TARGET cp-detect)   # the fault-injection harness runs the whole system
  add_subdirectory(faults)
endif()
