# The detector (issue 5): OpenCV DNN pedestrian detection, late fusion (the
# paper's oracle rule and ground-plane fusion), metrics; cp-detect and cp-eval
# are thin mains over the cp_detect library.
cp_requires("detector/ (cp-detect, cp-eval)" OpenCV Eigen3 cJSON)
add_library(cp_detect STATIC
  band_detect.cpp
  box.cpp
  camera.cpp
  camera_lcm.cpp
  classes.cpp
  coco.cpp
  detect_config.cpp
  detect_node.cpp
  eval_run.cpp
  fusion_eval.cpp
  fusion_ground.cpp
  fusion_oracle.cpp
  letterbox.cpp
  metrics.cpp
  model.cpp
  model_resolve.cpp
  nms.cpp
  ssd_decode.cpp
  tiling.cpp
  yolo_decode.cpp)
target_include_directories(cp_detect PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_detect PUBLIC cp_common cp_lcmtypes ${OpenCV_LIBS} Eigen3::Eigen PkgConfig::CJSON)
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
