# libFuzzer targets (FUZZ=ON, clang; cmake/CpFuzz.cmake). Each target
# fuzz_<x> has a seed corpus in corpus/fuzz_<x>/ (regression inputs of
# crashes found are kept there too) and a CTest test of the same name, label
# fuzz, that runs it for FUZZ_SMOKE_SECONDS (run_fuzz.sh). tools/fuzz.sh runs
# the long campaign and the coverage report.
set(FUZZ_SMOKE_SECONDS 20 CACHE STRING "seconds each fuzz target runs under CTest")

function(cp_add_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:${name}>
           ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${FUZZ_SMOKE_SECONDS})
  math(EXPR timeout "${FUZZ_SMOKE_SECONDS} * 3 + 60")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
  set_property(GLOBAL APPEND PROPERTY CP_FUZZ_TARGETS ${name})
endfunction()

cp_add_fuzz(fuzz_lcm_decode SOURCES fuzz_lcm_decode.c LIBS cp_lcmtypes)
target_include_directories(fuzz_lcm_decode PRIVATE ${CMAKE_SOURCE_DIR}/test/lcmtypes)
cp_add_fuzz(fuzz_ota SOURCES fuzz_ota.c LIBS obu_testbed)
target_include_directories(fuzz_ota PRIVATE ${CMAKE_SOURCE_DIR}/test/obu)
cp_add_fuzz(fuzz_reasm SOURCES fuzz_reasm.c LIBS cp_obu)
cp_add_fuzz(fuzz_select SOURCES fuzz_select.c LIBS cp_select_json)
cp_add_fuzz(fuzz_link_est SOURCES fuzz_link_est.c LIBS cp_obu)
cp_add_fuzz(fuzz_config SOURCES fuzz_config.c LIBS cp_obu)
cp_add_fuzz(fuzz_routes SOURCES fuzz_routes.c LIBS cp_dds_bridge)
cp_add_fuzz(fuzz_sec SOURCES fuzz_sec.c LIBS sec_testpki)
target_include_directories(fuzz_sec PRIVATE ${CMAKE_SOURCE_DIR}/test/sec)
cp_add_fuzz(fuzz_scenario SOURCES fuzz_scenario.cpp LIBS cp_world)
cp_add_fuzz(fuzz_dataset SOURCES fuzz_dataset.cpp LIBS cp_world)
cp_add_fuzz(fuzz_coco SOURCES fuzz_coco.cpp LIBS cp_detect)

add_executable(fuzz_seeds fuzz_seeds.c)
set_target_properties(fuzz_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
target_include_directories(fuzz_seeds PRIVATE ${CMAKE_SOURCE_DIR}/test/lcmtypes ${CMAKE_SOURCE_DIR}/test/obu)
target_link_libraries(fuzz_seeds PRIVATE obu_testbed cp_select_gen)

get_property(all GLOBAL PROPERTY CP_FUZZ_TARGETS)
add_custom_target(fuzz_all DEPENDS ${all} fuzz_seeds)
