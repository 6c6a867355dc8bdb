# Tests, one folder per component; each registers its tests with
# cp_add_test / cp_add_script_test (cmake/CpTesting.cmake).
foreach(dir lcmtypes common tools select sidelink detector world obu dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
