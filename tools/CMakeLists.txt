# Tools: the scene simulator (world), the DDS bridge (dds_bridge) and the
# selection CLI live in subfolders; scripts are used in place.
foreach(dir world dds_bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
