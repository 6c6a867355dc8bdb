# Third-party dependencies, all from Debian bookworm (tools/setup.sh installs
# them). Each find names the package that provides it when it fails.
find_package(PkgConfig REQUIRED)

# LCM 1.3.1: Debian ships only lcm.pc (no CMake config); it Requires glib.
pkg_check_modules(LCM IMPORTED_TARGET lcm>=1.3)
if(NOT LCM_FOUND)
  message(FATAL_ERROR "LCM not found: apt-get install liblcm-dev libglib2.0-dev (tools/setup.sh)")
endif()
find_program(LCM_GEN lcm-gen)
if(NOT LCM_GEN)
  message(FATAL_ERROR "lcm-gen not found: apt-get install liblcm-bin")
endif()
pkg_get_variable(LCM_JAR lcm-java classpath)
if(NOT LCM_JAR)
  set(LCM_JAR /usr/share/java/lcm.jar)
endif()

# cmocka 1.1.5: its config sets variables only; wrap them in a target.
find_package(cmocka 1.1 CONFIG)
if(NOT cmocka_FOUND)
  message(FATAL_ERROR "cmocka not found: apt-get install libcmocka-dev")
endif()
if(NOT TARGET cmocka::cmocka)
  add_library(cmocka::cmocka INTERFACE IMPORTED)
  set_target_properties(cmocka::cmocka PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CMOCKA_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${CMOCKA_LIBRARIES}")
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs dnn videoio video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CycloneDDS 0.10 REQUIRED CONFIG)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)

find_package(Java COMPONENTS Development)
find_package(Python3 COMPONENTS Interpreter)
find_package(Threads REQUIRED)
