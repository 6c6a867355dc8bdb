# The Table II experiment (tools/experiments/table2.sh runs it): library
# cp_table2 (episodes, channel, detection cache, fusion and evaluation,
# statistics, report) over the project's real libraries, and the thin main
# cp-table2.
cp_requires("tools/experiments/table2/ (cp-table2)" OpenCV Eigen3 cJSON)
add_library(cp_table2 STATIC
  channel.cpp episode.cpp evaluate.cpp frame_detector.cpp methods.cpp need_select.cpp report.cpp runner.cpp
  object_share.cpp scene.cpp share.cpp share_report.cpp stats.cpp)
target_include_directories(cp_table2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_table2 PUBLIC cp_world cp_detect cp_obu cp_select cp_slmodel cp_common cp_lcmtypes)
cp_warnings(cp_table2)
# The need objective comes with the selector's grid mode (obu/select/select_need.h).
if(EXISTS ${CMAKE_SOURCE_DIR}/obu/select/select_need.h)
  target_compile_definitions(cp_table2 PRIVATE T2_HAVE_NEED=1)
else()
  target_compile_definitions(cp_table2 PRIVATE T2_HAVE_NEED=0)
endif()

add_executable(cp-table2 table2_main.cpp)
target_link_libraries(cp-table2 PRIVATE cp_table2 Threads::Threads)
cp_warnings(cp-table2)
