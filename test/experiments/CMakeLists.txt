# Tests of the Table II experiment (tools/experiments/table2): CMocka from
# C++ (cmocka.h last, inside extern "C"), and one small end-to-end run.
cp_requires("test/experiments/" OpenCV Eigen3 cJSON)
cp_add_test(NAME test_table2_episode SOURCES test_table2_episode.cpp LIBS cp_table2 LABEL unit TIMEOUT 30)
cp_add_test(NAME test_table2_stats SOURCES test_table2_stats.cpp LIBS cp_table2 LABEL unit TIMEOUT 60)
cp_add_test(NAME test_table2_channel SOURCES test_table2_channel.cpp LIBS cp_table2 LABEL unit TIMEOUT 120)
cp_add_test(NAME test_table2_fusion SOURCES test_table2_fusion.cpp LIBS cp_table2 LABEL unit TIMEOUT 60)
cp_add_test(NAME test_table2_share SOURCES test_table2_share.cpp LIBS cp_table2 LABEL unit TIMEOUT 120)
cp_add_test(NAME test_table2_band SOURCES test_table2_band.cpp LIBS cp_table2 LABEL unit TIMEOUT 120)
cp_add_script_test(NAME test_table2_e2e COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_table2_e2e.sh LABEL scenario TIMEOUT 1200)
