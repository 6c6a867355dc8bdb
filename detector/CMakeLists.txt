# The detector: OpenCV DNN pedestrian detection, late fusion (the
# paper's oracle rule and ground-plane fusion), metrics; cp-detect and cp-eval
# are thin mains over the cp_detect library.
# The project's one pinhole camera type and its message converters, shared
# with the scene simulator (tools/world): Eigen only.
if(CP_HAVE_Eigen3)
  add_library(cp_camera STATIC camera.cpp camera_lcm.cpp)
  target_include_directories(cp_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(cp_camera PUBLIC cp_lcmtypes Eigen3::Eigen)
  cp_warnings(cp_camera)
endif()

cp_requires("detector/ (cp-detect, cp-eval)" OpenCV Eigen3 cJSON)
add_library(cp_detect STATIC
  band_detect.cpp
  band_place.cpp
  box.cpp
  classes.cpp
  coco.cpp
  detect_config.cpp
  detect_eval.cpp
  detect_lists.cpp
  detect_msgs.cpp
  detect_node.cpp
  eval_run.cpp
  fusion_eval.cpp
  fusion_ground.cpp
  fusion_oracle.cpp
  grant_filter.cpp
  gt_store.cpp
  ground_track.cpp
  jpeg_header.cpp
  letterbox.cpp
  metrics.cpp
  model.cpp
  model_resolve.cpp
  nms.cpp
  ssd_decode.cpp
  tiling.cpp
  yolo_decode.cpp)
target_include_directories(cp_detect PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_detect PUBLIC cp_camera cp_common cp_lcmtypes ${OpenCV_LIBS} Eigen3::Eigen PkgConfig::CJSON)
target_include_directories(cp_detect SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
cp_warnings(cp_detect)

add_executable(cp-eval cp_eval_main.cpp)
target_link_libraries(cp-eval PRIVATE cp_detect)
cp_warnings(cp-eval)

add_executable(cp-detect cp_detect_main.cpp)
target_link_libraries(cp-detect PRIVATE cp_detect)
cp_warnings(cp-detect)

# Benchmark (tools/bench/detector.sh runs it; not part of CI).
add_executable(cp-bench-detect bench_detect.cpp)
target_link_libraries(cp-bench-detect PRIVATE cp_detect)
cp_warnings(cp-bench-detect)
