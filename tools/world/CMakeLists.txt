# cp-world: the scenario-driven camera simulator. Library cp_world
# (everything but argument parsing) + thin mains: cp-world and
# cp-world-sprites (the silhouette extractor setup also builds on its own).
cp_requires("tools/world/ (cp-world)" OpenCV Eigen3 cJSON)
add_library(cp_world STATIC
  scenario.cpp road.cpp kinematics.cpp vehicle_camera.cpp road_texture.cpp render.cpp
  pedestrian_sprites.cpp fog.cpp blur.cpp night.cpp ground_truth.cpp
  simulation.cpp export.cpp replay.cpp publish.cpp live.cpp camera_focus.cpp world_config.cpp)
target_include_directories(cp_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_world PUBLIC cp_camera cp_common cp_lcmtypes PkgConfig::LCM PkgConfig::CJSON
  Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
cp_warnings(cp_world)

add_executable(cp-world main.cpp)
target_link_libraries(cp-world PRIVATE cp_world)
cp_warnings(cp-world)

add_executable(cp-world-sprites sprite_extract_main.cpp)
target_link_libraries(cp-world-sprites PRIVATE cp_world)
cp_warnings(cp-world-sprites)
