cp_requires("test/sec/" OpenSSL)
add_library(sec_testpki STATIC sec_testpki.c)
target_link_libraries(sec_testpki PUBLIC cp_sec)
cp_warnings(sec_testpki)

cp_add_test(NAME test_sec SOURCES test_sec.c LIBS sec_testpki LABEL unit TIMEOUT 60)
cp_add_test(NAME test_sec_manifest SOURCES test_sec_manifest.c LIBS sec_testpki LABEL unit TIMEOUT 60)

add_executable(sec-bench sec_bench.c)
target_link_libraries(sec-bench PRIVATE sec_testpki)
cp_warnings(sec-bench)
cp_add_script_test(NAME bench_sec COMMAND $<TARGET_FILE:sec-bench> --n 2000 LABEL bench TIMEOUT 300 SERIAL)

# DDS Security between two namespaces (root, iproute2; like test_dds_two_hosts).
cp_add_script_test(NAME test_sec_dds COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_secure.sh
  LABEL scenario TIMEOUT 90 SERIAL)

# The OBU with security on, over memq with fake time: honest decisions
# unchanged, every attack of a rogue node rejected.
cp_add_test(NAME test_sec_obu SOURCES test_sec_obu.c LIBS sec_testpki obu_testbed LABEL unit TIMEOUT 180)
target_include_directories(test_sec_obu PRIVATE ${CMAKE_SOURCE_DIR}/test/obu)

add_executable(bench-sec-ego bench_sec_ego.c)
target_link_libraries(bench-sec-ego PRIVATE sec_testpki obu_testbed)
target_include_directories(bench-sec-ego PRIVATE ${CMAKE_SOURCE_DIR}/test/obu)
cp_warnings(bench-sec-ego)
cp_add_script_test(NAME bench_sec_ego COMMAND $<TARGET_FILE:bench-sec-ego> --seconds 60 LABEL bench TIMEOUT 600 SERIAL)
