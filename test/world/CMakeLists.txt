# cp-world tests and the render benchmark (label bench).
cp_requires("test/world/" OpenCV Eigen3 cJSON)
foreach(t camera fog blur night scenario occlusion replay hostile focus)
  cp_add_test(NAME test_world_${t} SOURCES test_world_${t}.cpp LIBS cp_world LABEL unit TIMEOUT 120)
endforeach()

cp_add_script_test(NAME test_world_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_world_cli.sh
  ${CMAKE_BINARY_DIR}/bin/cp-world LABEL scenario TIMEOUT 120)

cp_add_test(NAME bench_world_render SOURCES bench_world_render.cpp LIBS cp_world LABEL bench TIMEOUT 600 SERIAL)

cp_add_script_test(NAME test_world_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_world_live.sh
  ${CMAKE_BINARY_DIR}/bin/cp-world LABEL scenario TIMEOUT 60 NETNS SERIAL)
