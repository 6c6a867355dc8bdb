# Tests, one folder per component; each registers its tests with
# cp_add_test / cp_add_script_test (cmake/CpTesting.cmake). One folder a
# line, in alphabetical order.
foreach(dir
    common
    dds
    detector
    experiments
    install
    lcmtypes
    mutations
    obu
    sec
    select
    sidelink
    timing
    tools
    world)
  add_subdirectory(${dir})
endforeach()
if(FUZZ)
  add_subdirectory(fuzz)
endif()
