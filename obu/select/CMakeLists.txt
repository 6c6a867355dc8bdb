# cp_select: helper selection and resource allocation (docs/selection.md).
# No I/O, no clock reads: the library the ego OBU links. cp_select_json reads
# instances with libcjson and writes the result JSON; cp-select is the CLI.
add_library(cp_select STATIC
  instance.c objective.c ga.c exact.c baseline.c select.c need.c calibration.c)
target_include_directories(cp_select PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_select PUBLIC cp_common m)
set_target_properties(cp_select PROPERTIES POSITION_INDEPENDENT_CODE ON)
cp_warnings(cp_select)

if(CP_HAVE_cJSON)   # cp-select reads JSON instances
  add_library(cp_select_json STATIC instance_json.c)
  target_link_libraries(cp_select_json PUBLIC cp_select PkgConfig::CJSON)
  cp_warnings(cp_select_json)

  add_executable(cp-select cp_select_main.c)
  target_link_libraries(cp-select PRIVATE cp_select_json cp_select cp_common)
  cp_warnings(cp-select)
endif()

# Random instances with the paper's distributions (tests, bench, experiments).
add_library(cp_select_gen STATIC sel_gen.c)
target_link_libraries(cp_select_gen PUBLIC cp_select)
cp_warnings(cp_select_gen)

# The benchmark (CTest label bench, not run by tools/test.sh; run it with
# tools/bench/select.sh). The heap hooks wrap every allocation call.
add_executable(sel-bench sel_bench.c)
target_link_libraries(sel-bench PRIVATE cp_select_gen cp_select cp_common)
target_link_options(sel-bench PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free)
cp_warnings(sel-bench)
cp_add_script_test(NAME bench_select COMMAND $<TARGET_FILE:sel-bench> --instances 1000
  LABEL bench TIMEOUT 300 SERIAL)

# The experiment driver behind tools/experiments/selection.sh (Figs. 5-8, gaps).
add_executable(sel-experiment sel_experiment.c)
target_link_libraries(sel-experiment PRIVATE cp_select_gen cp_select cp_common)
cp_warnings(sel-experiment)
