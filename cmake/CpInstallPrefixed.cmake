# Runs at install time (cmake/CpInstall.cmake's install(CODE)), when
# CMAKE_INSTALL_PREFIX is the real prefix: installs the configuration folder
# and the systemd units, whose contents name absolute installed paths.
# file(INSTALL) honours DESTDIR (CPack stages through it).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(CP_INSTALLED_CONFDIR /etc/cpobu)
else()
  set(CP_INSTALLED_CONFDIR ${CMAKE_INSTALL_PREFIX}/etc/cpobu)
endif()
set(CP_INSTALLED_BINDIR ${CMAKE_INSTALL_PREFIX}/${CP_BINDIR})
set(CP_INSTALLED_DATADIR ${CMAKE_INSTALL_PREFIX}/${CP_DATADIR})
set(CP_INSTALLED_DOCDIR ${CMAKE_INSTALL_PREFIX}/${CP_DOCDIR})

file(GLOB etc_files ${CP_SOURCE_DIR}/tools/deploy/etc/*)
list(APPEND etc_files ${CP_SOURCE_DIR}/channel_emu/cp-chemu.conf)
file(INSTALL DESTINATION ${CP_INSTALLED_CONFDIR} TYPE FILE FILES ${etc_files})

file(GLOB unit_templates ${CP_SOURCE_DIR}/tools/deploy/systemd/*.in)
set(units "")
foreach(t ${unit_templates})
  get_filename_component(name ${t} NAME_WLE)
  configure_file(${t} ${CP_BINARY_DIR}/deploy/systemd/${name} @ONLY)
  list(APPEND units ${CP_BINARY_DIR}/deploy/systemd/${name})
endforeach()
file(INSTALL DESTINATION ${CMAKE_INSTALL_PREFIX}/lib/systemd/system TYPE FILE FILES ${units})
