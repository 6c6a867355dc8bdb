# Detector tests: CMocka from C++ (cmocka.h included last,
# inside extern "C", since cmocka.h has no C++ guards).
cp_requires("test/detector/" OpenCV Eigen3 cJSON)
cp_add_test(NAME test_detector_decode SOURCES test_detector_decode.cpp LIBS cp_detect LABEL unit TIMEOUT 30)
cp_add_test(NAME test_detector_fusion SOURCES test_detector_fusion.cpp LIBS cp_detect LABEL unit TIMEOUT 30)
cp_add_test(NAME test_detector_metrics SOURCES test_detector_metrics.cpp LIBS cp_detect LABEL unit TIMEOUT 30)
cp_add_test(NAME test_detector_model SOURCES test_detector_model.cpp LIBS cp_detect LABEL unit TIMEOUT 120)
cp_add_test(NAME test_detector_node SOURCES test_detector_node.cpp LIBS cp_detect LABEL unit TIMEOUT 120)
cp_add_test(NAME test_detector_eval SOURCES test_detector_eval.cpp LIBS PkgConfig::CJSON LABEL unit TIMEOUT 120)
add_dependencies(test_detector_eval cp-eval)
cp_add_script_test(NAME test_detector_live COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_detect.sh LABEL scenario TIMEOUT 90 NETNS)
# One process perceiving for two vehicles: their object lists, each on its own channel.
cp_add_script_test(NAME test_detector_live_objects COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_objects.sh LABEL scenario TIMEOUT 120 NETNS)
# The benchmark, label bench: run by tools/bench/detector.sh, not by tools/test.sh.
cp_add_script_test(NAME bench_detector COMMAND ${CMAKE_SOURCE_DIR}/tools/bench/detector.sh --quick LABEL bench TIMEOUT 900)
# Hostile frames (pixel cap before decoding); its own file, next to the node tests.
cp_add_test(NAME test_detector_hostile SOURCES test_detector_hostile.cpp LIBS cp_detect LABEL unit TIMEOUT 120)
# Deadline accounting of cp-detect live (ego + three helpers at 10 Hz, then
# under a CPU hog on both cores); label timing, run by tools/test.sh.
cp_add_script_test(NAME test_timing_detect COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/timing_detect.sh LABEL timing TIMEOUT 180 NETNS)
