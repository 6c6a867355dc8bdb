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

# Optional: each daemon builds with just what it needs. A folder whose
# targets need a package that is missing skips them with one message
# (cp_requires below); cp-chemu and the runtime need only LCM, cp-obu also
# libturbojpeg and OpenSSL (its over-the-air messages are signed, obu/sec).
# tools/setup.sh installs everything, so the default build has
# every target. -DCMAKE_DISABLE_FIND_PACKAGE_<name>=ON (OpenCV, Eigen3,
# CycloneDDS, cJSON, OpenSSL) leaves one out on purpose.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs dnn videoio video)
find_package(Eigen3 3.3 QUIET NO_MODULE)
find_package(CycloneDDS 0.10 QUIET CONFIG)
find_package(OpenSSL 3.0 QUIET COMPONENTS Crypto)
if(NOT CMAKE_DISABLE_FIND_PACKAGE_cJSON)
  pkg_check_modules(CJSON QUIET IMPORTED_TARGET libcjson)
endif()
set(CP_HAVE_OpenCV ${OpenCV_FOUND})
set(CP_HAVE_Eigen3 ${Eigen3_FOUND})
set(CP_HAVE_CycloneDDS ${CycloneDDS_FOUND})
set(CP_HAVE_cJSON ${CJSON_FOUND})
set(CP_HAVE_OpenSSL ${OPENSSL_FOUND})
set(CP_PACKAGE_HINT_OpenCV "apt-get install libopencv-dev")
set(CP_PACKAGE_HINT_Eigen3 "apt-get install libeigen3-dev")
set(CP_PACKAGE_HINT_CycloneDDS "apt-get install cyclonedds-dev cyclonedds-tools")
set(CP_PACKAGE_HINT_cJSON "apt-get install libcjson-dev")
set(CP_PACKAGE_HINT_OpenSSL "apt-get install libssl-dev")
foreach(p OpenCV Eigen3 CycloneDDS cJSON OpenSSL)
  if(NOT CP_HAVE_${p})
    message(STATUS "cpobu: ${p} not found (${CP_PACKAGE_HINT_${p}}); the targets that need it are skipped")
  endif()
endforeach()

# cp_requires(<what> <package>...): in a folder's CMakeLists.txt, skips the
# rest of the file (return()) with a message when a package is missing.
macro(cp_requires what)
  set(_cp_missing "")
  foreach(_cp_p ${ARGN})
    if(NOT CP_HAVE_${_cp_p})
      list(APPEND _cp_missing ${_cp_p})
    endif()
  endforeach()
  if(_cp_missing)
    message(STATUS "cpobu: skipping ${what} (needs ${_cp_missing})")
    return()
  endif()
endmacro()

# libsystemd: sd_notify readiness and watchdog (obu/common/cp_service.c);
# without it the daemons run the same, only unsupervised.
if(NOT CMAKE_DISABLE_FIND_PACKAGE_systemd)
  pkg_check_modules(SYSTEMD QUIET IMPORTED_TARGET libsystemd)
endif()
set(CP_HAVE_systemd ${SYSTEMD_FOUND})
if(NOT CP_HAVE_systemd)
  message(STATUS "cpobu: libsystemd not found (apt-get install libsystemd-dev); no sd_notify watchdog")
endif()

find_package(Java COMPONENTS Development)
find_package(Python3 COMPONENTS Interpreter)
find_package(Threads REQUIRED)
