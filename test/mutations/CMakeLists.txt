# The mutation list of tools/mutate.sh cannot rot silently: every entry's
# snippet must match its file exactly once and every named test must exist.
cp_add_script_test(NAME test_mutation_list
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutation.py check ${CMAKE_SOURCE_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/mutations.txt --ctest-dir ${CMAKE_BINARY_DIR}
  LABEL unit TIMEOUT 30)
