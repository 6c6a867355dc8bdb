# An out-of-tree consumer of an installed cpobu: two lines find and link the
# selector (cmake -S . -B b -DCMAKE_PREFIX_PATH=<cpobu prefix>).
cmake_minimum_required(VERSION 3.16)
project(select_consumer LANGUAGES C)

find_package(cpobu 0.1 REQUIRED)
add_executable(select_consumer main.c)
target_link_libraries(select_consumer PRIVATE cpobu::select_json cpobu::select)
