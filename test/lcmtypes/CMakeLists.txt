cp_add_test(NAME test_lcmtypes_codec SOURCES test_lcmtypes_codec.c
  LIBS cp_lcmtypes cp_common LABEL unit TIMEOUT 60)
cp_add_test(NAME test_lcmtypes_memq SOURCES test_lcmtypes_memq.c
  LIBS cp_lcmtypes cp_common LABEL unit TIMEOUT 30)
cp_add_test(NAME test_lcmtypes_udpm SOURCES test_lcmtypes_udpm.c
  LIBS cp_lcmtypes cp_common LABEL unit TIMEOUT 30 NETNS)
