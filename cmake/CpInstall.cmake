# Install rules, the exported CMake package and the pkg-config files, in one
# place (included last by the top CMakeLists.txt, once every target exists).
#
#   cmake --install build --prefix P   puts
#     P/bin                 the daemons and tools (cp-obu, cp-chemu, ...)
#     P/etc/cpobu           default configuration (one file per daemon)
#     P/include/cpobu       public headers: runtime, message set, selector, sidelink model
#     P/lib                 static libraries; cmake/cpobu (find_package) and pkgconfig
#     P/share/cpobu         scenarios, the asset set-up, the LCM types for Python and Java
#     P/lib/systemd/system  the service units (docs/deploy.md)
# Library targets are exported as cpobu::runtime, cpobu::lcmtypes,
# cpobu::select, cpobu::select_json and cpobu::sidelink_model.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CP_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/cpobu)
set(CP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cpobu)
set(CP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/cpobu)
set(CP_INSTALL_SYSTEMDDIR lib/systemd/system)

# ---- executables ---------------------------------------------------------
set(CP_INSTALL_PROGRAMS
  cp-obu cp-chemu cp-slsim cp-detect cp-eval cp-world cp-select cp-dds-bridge cp-sec-tool)
foreach(t ${CP_INSTALL_PROGRAMS})
  if(TARGET ${t})
    install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  endif()
endforeach()

# ---- libraries other projects link -----------------------------------------
# The folders give their libraries build-tree include paths; for the export
# each becomes $<BUILD_INTERFACE:...> plus the installed include folder.
function(cp_export_library target export_name)
  if(NOT TARGET ${target})
    return()
  endif()
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(dirs)   # a library without include folders of its own inherits them
    set(wrapped "")
    foreach(d ${dirs})
      if(d MATCHES "^\\$<")
        list(APPEND wrapped "${d}")
      else()
        list(APPEND wrapped "$<BUILD_INTERFACE:${d}>")
      endif()
    endforeach()
    list(APPEND wrapped "$<INSTALL_INTERFACE:${CP_INSTALL_INCLUDEDIR}>")
    set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${wrapped}")
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  install(TARGETS ${target} EXPORT cpobuTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
endfunction()

cp_export_library(cp_lcmtypes lcmtypes)
cp_export_library(cp_common runtime)
cp_export_library(cp_select select)
cp_export_library(cp_select_json select_json)
# The sidelink model: the small library both the emulator and the OBU link
# (path loss, BLER, TBS, the analytical Mode 4 model), else the whole emulator
# library where the tree has no separate one.
if(TARGET cp_slmodel)
  cp_export_library(cp_slmodel sidelink_model)
  set(CP_SIDELINK_TARGET cp_slmodel)
elseif(TARGET cp_sidelink)
  cp_export_library(cp_sidelink sidelink_model)
  set(CP_SIDELINK_TARGET cp_sidelink)
endif()

# Public headers, flat under include/cpobu (their names are unique in the tree).
set(CP_PUBLIC_HEADERS
  obu/common/cp_cli.h obu/common/cp_config.h obu/common/cp_err.h obu/common/cp_lcm.h
  obu/common/cp_log.h obu/common/cp_rng.h obu/common/cp_service.h obu/common/cp_signal.h
  obu/common/cp_time.h
  lcmtypes/cp_limits.h lcmtypes/cp_channels.h lcmtypes/cp_decode_safe.h
  obu/select/select.h obu/select/select_ws.h obu/select/instance_json.h)
file(GLOB CP_SELECT_EXTRA_HEADERS RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/obu/select/select_*.h)
list(APPEND CP_PUBLIC_HEADERS ${CP_SELECT_EXTRA_HEADERS})
if(CP_SIDELINK_TARGET)
  get_target_property(sl_src ${CP_SIDELINK_TARGET} SOURCE_DIR)
  file(GLOB sl_headers ${sl_src}/*.h)
  list(APPEND CP_PUBLIC_HEADERS ${sl_headers})
endif()
list(REMOVE_DUPLICATES CP_PUBLIC_HEADERS)
foreach(h ${CP_PUBLIC_HEADERS})
  if(NOT IS_ABSOLUTE ${h})
    set(h ${CMAKE_SOURCE_DIR}/${h})
  endif()
  if(EXISTS ${h})
    install(FILES ${h} DESTINATION ${CP_INSTALL_INCLUDEDIR} COMPONENT dev)
  endif()
endforeach()
# The generated C headers of the message set.
install(DIRECTORY ${CMAKE_BINARY_DIR}/lcmtypes/c/ DESTINATION ${CP_INSTALL_INCLUDEDIR}
  COMPONENT dev FILES_MATCHING PATTERN "*.h")

install(EXPORT cpobuTargets NAMESPACE cpobu:: DESTINATION ${CP_INSTALL_CMAKEDIR} COMPONENT dev)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/cpobuConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cpobuConfig.cmake INSTALL_DESTINATION ${CP_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cpobuConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cpobuConfig.cmake ${CMAKE_BINARY_DIR}/cpobuConfigVersion.cmake
  DESTINATION ${CP_INSTALL_CMAKEDIR} COMPONENT dev)

# pkg-config: one file per library; Requires.private carries LCM (and cJSON).
file(RELATIVE_PATH PC_PREFIX_REL /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" PC_PREFIX_REL "${PC_PREFIX_REL}")
function(cp_pkgconfig name description libs requires)
  set(PC_NAME ${name})
  set(PC_DESCRIPTION ${description})
  set(PC_LIBS ${libs})
  set(PC_REQUIRES ${requires})
  configure_file(${CMAKE_SOURCE_DIR}/cmake/cpobu.pc.in ${CMAKE_BINARY_DIR}/pkgconfig/${name}.pc @ONLY)
  install(FILES ${CMAKE_BINARY_DIR}/pkgconfig/${name}.pc
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
endfunction()
set(CP_RUNTIME_LIBS "-lcp_common -lcp_lcmtypes -lm")
if(CP_HAVE_systemd)
  set(CP_RUNTIME_REQUIRES "lcm libsystemd")
else()
  set(CP_RUNTIME_REQUIRES "lcm")
endif()
cp_pkgconfig(cpobu-runtime "cpobu runtime: time, logging, config, CLI, message set"
  "${CP_RUNTIME_LIBS}" "${CP_RUNTIME_REQUIRES}")
cp_pkgconfig(cpobu-select "cpobu helper selection and resource allocation"
  "-lcp_select ${CP_RUNTIME_LIBS}" "${CP_RUNTIME_REQUIRES}")
if(TARGET cp_select_json)
  cp_pkgconfig(cpobu-select-json "cpobu selection instances and results as JSON (libcjson)"
    "-lcp_select_json" "cpobu-select libcjson")
endif()
if(CP_SIDELINK_TARGET)
  cp_pkgconfig(cpobu-sidelink "cpobu LTE-V2X Mode 4 sidelink model"
    "-l${CP_SIDELINK_TARGET} ${CP_RUNTIME_LIBS}" "${CP_RUNTIME_REQUIRES}")
endif()

# ---- message set for other languages ---------------------------------------
install(DIRECTORY ${CMAKE_BINARY_DIR}/lcmtypes/python/cp DESTINATION ${CP_INSTALL_DATADIR}/python
  COMPONENT runtime)
if(TARGET cp_types_jar)
  install(FILES ${CMAKE_BINARY_DIR}/lcmtypes/cp_types.jar DESTINATION ${CMAKE_INSTALL_DATADIR}/java
    RENAME cpobu-types.jar COMPONENT runtime)
endif()
file(GLOB CP_LCM_TYPE_FILES ${CMAKE_SOURCE_DIR}/lcmtypes/*.lcm)
install(FILES ${CP_LCM_TYPE_FILES} DESTINATION ${CP_INSTALL_DATADIR}/lcmtypes COMPONENT dev)

# ---- configuration, scenarios, assets, services -----------------------------
install(DIRECTORY ${CMAKE_SOURCE_DIR}/tools/scenarios DESTINATION ${CP_INSTALL_DATADIR}
  COMPONENT runtime)
install(FILES ${CMAKE_SOURCE_DIR}/docs/deploy.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
# The asset set-up (models, pedestrian sprites) with the files it reads, in
# the source layout, so tools/setup.sh's steps run unchanged from there.
install(FILES ${CMAKE_SOURCE_DIR}/tools/setup.d/20-python.sh ${CMAKE_SOURCE_DIR}/tools/setup.d/40-models.sh
  ${CMAKE_SOURCE_DIR}/tools/setup.d/50-world-assets.sh
  DESTINATION ${CP_INSTALL_DATADIR}/setup/tools/setup.d COMPONENT runtime)
install(FILES ${CMAKE_SOURCE_DIR}/tools/requirements.txt ${CMAKE_SOURCE_DIR}/tools/lcm_echo.py
  DESTINATION ${CP_INSTALL_DATADIR}/setup/tools COMPONENT runtime)
install(FILES ${CMAKE_SOURCE_DIR}/detector/convert/yolov8_for_opencv46.py
  DESTINATION ${CP_INSTALL_DATADIR}/setup/detector/convert COMPONENT runtime)
install(FILES ${CMAKE_SOURCE_DIR}/tools/world/pedestrian_sprites.cpp ${CMAKE_SOURCE_DIR}/tools/world/sprites.h
  ${CMAKE_SOURCE_DIR}/tools/world/sprite_extract_main.cpp
  DESTINATION ${CP_INSTALL_DATADIR}/setup/tools/world COMPONENT runtime)
# The wrappers find share/cpobu from their own location (relocatable).
install(PROGRAMS ${CMAKE_SOURCE_DIR}/tools/deploy/cpobu-setup-assets ${CMAKE_SOURCE_DIR}/tools/deploy/cpobu-lcm-echo
  DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)

# The configuration folder and the service units name absolute paths, so
# they are made when the prefix is known: at install time (cmake --install
# --prefix P, or CPack's /usr). /etc/cpobu for the /usr prefix, P/etc/cpobu
# otherwise; units in P/lib/systemd/system.
install(CODE "
  set(CP_SOURCE_DIR \"${CMAKE_SOURCE_DIR}\")
  set(CP_BINARY_DIR \"${CMAKE_BINARY_DIR}\")
  set(CP_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(CP_DATADIR \"${CP_INSTALL_DATADIR}\")
  set(CP_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
  include(\"${CMAKE_SOURCE_DIR}/cmake/CpInstallPrefixed.cmake\")" COMPONENT runtime)
