# The Debian package: cpack -G DEB in the build folder (after the build)
# writes cpobu_<version>_<arch>.deb. Everything installs under /usr, the
# configuration under /etc/cpobu (conffiles: dpkg -r keeps them, dpkg -P
# removes them, as Debian policy wants), the units under /usr/lib/systemd.
# The runtime dependencies come from dpkg-shlibdeps on the installed
# binaries, plus what the scripts need.
set(CPACK_PACKAGE_NAME cpobu)
set(CPACK_PACKAGE_VENDOR "cpobu")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "cooperative-perception on-board unit stack over LTE-V2X Mode 4 sidelinks")
set(CPACK_PACKAGE_DESCRIPTION
  "OBU daemons (helper and ego), a Mode 4 sidelink emulator, helper selection with a deadline-bounded GA, an OpenCV DNN pedestrian detector with late fusion, a scene simulator, and the libraries behind them.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_SET_DESTDIR ON)          # install(CODE) sees CMAKE_INSTALL_PREFIX=/usr
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_STRIP_FILES ON)          # debug info stays in the build tree
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "cpobu developers <cpobu@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Not found by shlibdeps: the asset set-up (python venv, g++ and OpenCV
# headers for the sprite extractor) and lcm-logger for recording.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-venv")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-bin, g++, libopencv-dev")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/deploy/conffiles)
file(GLOB _cp_etc RELATIVE ${CMAKE_SOURCE_DIR}/tools/deploy/etc ${CMAKE_SOURCE_DIR}/tools/deploy/etc/*)
list(APPEND _cp_etc cp-chemu.conf)
list(TRANSFORM _cp_etc PREPEND /etc/cpobu/)
list(JOIN _cp_etc "\n" _cp_conffiles)
file(WRITE ${CMAKE_BINARY_DIR}/deploy/conffiles "${_cp_conffiles}\n")
include(CPack)
