# Tests, one folder per component; each registers its tests with
# cp_add_test / cp_add_script_test (cmake/CpTesting.cmake).
foreach(dir lcmtypes common tools select sidelink detector world obu dds sec experiments)
  add_subdirectory(${dir})
endforeach()
