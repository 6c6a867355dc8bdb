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
