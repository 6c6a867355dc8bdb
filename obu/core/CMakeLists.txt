# The OBU core (protocol, fragmentation, reassembly, link estimation) and the
# cp-obu daemon, a thin main over it.
cp_requires("obu/core (cp_obu, cp-obu: its messages are signed with obu/sec)" OpenSSL)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
add_library(cp_obu STATIC
  beacon.c ego.c helper.c instance_dump.c jpeg_abbrev.c jpeg_codec.c link_est.c need_inputs.c neighbours.c obu.c
  binding.c obu_config.c obu_sec.c obu_tx.c ota.c plausibility.c reassembly.c stripes.c
  token_bucket.c cpm_rules.c helper_objects.c)
target_include_directories(cp_obu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_obu PUBLIC cp_common cp_lcmtypes cp_sec cp_select cp_slmodel PkgConfig::TURBOJPEG m)
cp_warnings(cp_obu)

add_executable(cp-obu main.c)
target_link_libraries(cp-obu PRIVATE cp_obu)
cp_warnings(cp-obu)
