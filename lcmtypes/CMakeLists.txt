# The cpobu message set (package cp): C, C++, Java (a jar for lcm-spy) and
# Python bindings generated from the explicit list below. A new .lcm file is
# added here and to README.md.
set(CP_LCM_TYPES
  camera_model_t vehicle_state_t camera_frame_t beacon_t help_request_t
  grant_t frame_fragment_t ota_packet_t helper_frame_t detection_t
  detections_t fused_object_t fused_objects_t gt_pedestrian_t ground_truth_t
  link_stat_t link_stats_t ego_cycle_t eval_metrics_t bridge_status_t frame_manifest_t
  list_object_t object_list_t)

set(GEN ${CMAKE_CURRENT_BINARY_DIR})
set(LCM_FILES)
set(C_SRCS)
set(GEN_OUT)
set(JAVA_SRCS)
foreach(t ${CP_LCM_TYPES})
  list(APPEND LCM_FILES ${CMAKE_CURRENT_SOURCE_DIR}/cp_${t}.lcm)
  list(APPEND C_SRCS ${GEN}/c/cp_${t}.c)
  list(APPEND GEN_OUT ${GEN}/c/cp_${t}.c ${GEN}/c/cp_${t}.h ${GEN}/cpp/cp/${t}.hpp
       ${GEN}/python/cp/${t}.py)
  list(APPEND JAVA_SRCS ${GEN}/java/cp/${t}.java)
endforeach()

add_custom_command(OUTPUT ${GEN_OUT} ${JAVA_SRCS} ${GEN}/python/cp/__init__.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${GEN}/c ${GEN}/cpp ${GEN}/java ${GEN}/python
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}/c ${GEN}/cpp ${GEN}/java ${GEN}/python
  COMMAND ${LCM_GEN} -c --c-cpath ${GEN}/c --c-hpath ${GEN}/c ${LCM_FILES}
  COMMAND ${LCM_GEN} -x --cpp-std c++11 --cpp-hpath ${GEN}/cpp ${LCM_FILES}
  COMMAND ${LCM_GEN} -j --jpath ${GEN}/java ${LCM_FILES}
  COMMAND ${LCM_GEN} -p --ppath ${GEN}/python ${LCM_FILES}
  DEPENDS ${LCM_FILES}
  COMMENT "lcm-gen: C, C++, Java and Python bindings of ${CMAKE_CURRENT_SOURCE_DIR}"
  VERBATIM)

# C bindings plus the capacity checks. Generated code is built without the
# project warnings (lcm-gen output trips -Wformat).
add_library(cp_lcmtypes STATIC ${C_SRCS} cp_limits_check.c cp_decode_safe.c cp_object_list.c)
target_include_directories(cp_lcmtypes PUBLIC ${GEN}/c ${GEN}/cpp ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_lcmtypes PUBLIC PkgConfig::LCM m)
set_target_properties(cp_lcmtypes PROPERTIES POSITION_INDEPENDENT_CODE ON)
set_source_files_properties(cp_limits_check.c cp_decode_safe.c cp_object_list.c PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wconversion;-Wshadow")
# lcm_coretypes.h memcpy()s from a NULL pointer for empty arrays (length 0,
# harmless but UB by the letter); keep that one check off for generated code
# so the sanitizer leg reports our bugs, not LCM's.
if(SANITIZER MATCHES "undefined")
  set_source_files_properties(${C_SRCS} PROPERTIES COMPILE_OPTIONS "-fno-sanitize=nonnull-attribute")
endif()
add_custom_target(cp_lcmtypes_py ALL DEPENDS ${GEN}/python/cp/__init__.py)

# Java types jar for lcm-spy (tools/lcm-spy.sh puts it on the classpath).
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE)
  set(CP_TYPES_JAR ${GEN}/cp_types.jar)
  add_custom_command(OUTPUT ${CP_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${GEN}/jclasses
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}/jclasses
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${GEN}/jclasses ${JAVA_SRCS}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${CP_TYPES_JAR} -C ${GEN}/jclasses .
    DEPENDS ${JAVA_SRCS}
    COMMENT "javac + jar: ${CP_TYPES_JAR}"
    VERBATIM)
  add_custom_target(cp_types_jar ALL DEPENDS ${CP_TYPES_JAR})
else()
  message(WARNING "javac/jar not found: no types jar for lcm-spy (apt-get install openjdk-17-jdk-headless)")
endif()
