cp_add_test(NAME test_common_config SOURCES test_common_config.c LIBS cp_common LABEL unit TIMEOUT 30)
cp_add_test(NAME test_common_rng SOURCES test_common_rng.c LIBS cp_common LABEL unit TIMEOUT 30)
cp_add_test(NAME test_common_period SOURCES test_common_period.c LIBS cp_common LABEL timing TIMEOUT 30)
cp_add_test(NAME test_common_cli SOURCES test_common_cli.c LIBS cp_common LABEL unit TIMEOUT 30)
