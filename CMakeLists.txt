cmake_minimum_required(VERSION 3.16)
project(cpobu VERSION 0.1.0 LANGUAGES C CXX)

# cpobu: on-board-unit stack for cooperative perception over LTE-V2X Mode 4.
# Out-of-tree only: cmake -S . -B build -G Ninja (tools/test.sh does this).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "build out of tree: cmake -S . -B build -G Ninja")
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "build type" FORCE)
endif()

option(WERROR "treat warnings in project sources as errors" OFF)
set(SANITIZER "" CACHE STRING "sanitizers to build with, e.g. address,undefined")

# Executables land in build/bin so scripts find them in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(CpWarnings)
include(CpDeps)
include(CpTesting)
include(CpFuzz)

enable_testing()

add_subdirectory(lcmtypes)
add_subdirectory(obu)
add_subdirectory(channel_emu)
add_subdirectory(detector)
add_subdirectory(tools)
add_subdirectory(test)

# Install rules and the Debian package (docs/deploy.md).
include(CpInstall)
include(CpPackage)
