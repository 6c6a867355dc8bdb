# The OBU side: shared C runtime (common), the selector library (select),
# the OBU protocol core and the cp-obu daemon (core).
foreach(dir common select core)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
