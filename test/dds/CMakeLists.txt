# Tests of cp-dds-bridge (tools/dds_bridge). Unit tests link the library;
# test_dds_bridge_loop and _status run a real DDS participant, so they run
# in a private loopback namespace (NETNS) with a loopback-only Cyclone config
# (tools/dds_bridge/README.md). two_hosts.sh builds two namespaces joined by a veth
# pair. The benchmark (label bench) is tools/bench/dds.sh.
cp_requires("test/dds/" CycloneDDS)
add_library(dds_probe_msgs STATIC probe_msgs.c)
target_link_libraries(dds_probe_msgs PUBLIC cp_dds_bridge cp_common)
cp_warnings(dds_probe_msgs)

add_executable(dds_probe dds_probe.c)
target_link_libraries(dds_probe PRIVATE dds_probe_msgs m)
set_target_properties(dds_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test)
cp_warnings(dds_probe)
cp_add_script_test(NAME test_dds_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli.sh
  LABEL unit TIMEOUT 30)
cp_add_script_test(NAME test_dds_ros2_msgs COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/check_ros2_msgs.py LABEL unit TIMEOUT 30)

# Two hosts on one machine: needs root (ip netns add) and the independent
# DDS client from tools/setup.d/60-dds.sh. Runs its own namespaces, so no NETNS.
cp_add_script_test(NAME test_dds_two_hosts
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts.sh LABEL scenario TIMEOUT 90 SERIAL)

cp_add_test(NAME test_dds_convert SOURCES test_dds_convert.c LIBS dds_probe_msgs
  LABEL unit TIMEOUT 30 WRAP malloc)
cp_add_test(NAME test_dds_routes SOURCES test_dds_routes.c LIBS cp_dds_bridge
  LABEL unit TIMEOUT 30)
cp_add_test(NAME test_dds_loopguard SOURCES test_dds_loopguard.c LIBS cp_dds_bridge
  LABEL unit TIMEOUT 30)
cp_add_test(NAME test_dds_bridge SOURCES test_dds_bridge.c LIBS dds_probe_msgs
  LABEL unit TIMEOUT 60 NETNS)

# The benchmark (not run by tools/test.sh): ctest -L bench -R bench_dds, or
# run tools/bench/dds.sh directly and read its lines.
cp_add_script_test(NAME bench_dds COMMAND ${CMAKE_SOURCE_DIR}/tools/bench/dds.sh
  LABEL bench TIMEOUT 600 SERIAL)
