# Tests of cp_select and cp-select (docs/selection.md).
cp_add_test(NAME test_select_objective SOURCES test_select_objective.c
  LIBS cp_select LABEL unit TIMEOUT 30)
cp_add_test(NAME test_select_solvers SOURCES test_select_solvers.c
  LIBS cp_select_gen cp_select LABEL unit TIMEOUT 120)
cp_add_test(NAME test_select_ga SOURCES test_select_ga.c
  LIBS cp_select_gen cp_select LABEL unit TIMEOUT 60 WRAP malloc calloc realloc)
cp_add_test(NAME test_select_need SOURCES test_select_need.c
  LIBS cp_select_gen cp_select LABEL unit TIMEOUT 120 WRAP malloc calloc realloc)
if(TARGET cp-select)
  cp_add_script_test(NAME test_cp_select_cli
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cp_select_cli.sh $<TARGET_FILE:cp-select> LABEL unit TIMEOUT 60)
  cp_add_test(NAME test_select_json SOURCES test_select_json.c
    LIBS cp_select_json cp_select LABEL unit TIMEOUT 30)
endif()
# The experiment command end to end on a small run, its CSV, PNG and summary
# content checked (check_selection_experiment.py).
cp_add_script_test(NAME test_selection_experiment
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/selection_experiment.sh
  LABEL scenario TIMEOUT 120)
