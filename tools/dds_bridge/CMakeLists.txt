# cp-dds-bridge: LCM <-> Cyclone DDS for chosen channels (README.md).
# DDS types from idl/cpobu_msgs.idl by idlc; the core is the library
# cp_dds_bridge (tests link it), the daemon a thin main.
cp_requires("tools/dds_bridge/ (cp-dds-bridge)" CycloneDDS)
idlc_generate(TARGET cp_dds_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/cpobu_msgs.idl
  WARNINGS no-implicit-extensibility)

add_library(cp_dds_bridge STATIC
  bridge.c bridge_types.c counters.c loopguard.c qos.c routes.c wake.c
  conv_common.c conv_fused_objects.c conv_detections.c conv_ego_cycle.c
  conv_link_stats.c conv_grant.c conv_vehicle_state.c conv_camera_frame.c
  conv_bridge_status.c)
# The idlc target carries its generated .c as an interface source; link it
# PRIVATE so that source is compiled here only (its GENERATED property is
# visible in this directory alone), and export the generated header's dir.
target_include_directories(cp_dds_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(cp_dds_bridge PRIVATE cp_dds_idl)
target_link_libraries(cp_dds_bridge PUBLIC cp_common cp_lcmtypes CycloneDDS::ddsc)
cp_warnings(cp_dds_bridge)

add_executable(cp-dds-bridge main.c)
target_link_libraries(cp-dds-bridge PRIVATE cp_dds_bridge Threads::Threads)
cp_warnings(cp-dds-bridge)
