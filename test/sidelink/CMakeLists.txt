# Sidelink tests: library units (also under the sanitizers), the short
# validation against the analytical model, the emulator driven with fake
# time, the CLI, and the live daemon inside tools/netns.sh.
cp_add_test(NAME test_sl_phy SOURCES test_sl_phy.c LIBS cp_sidelink LABEL unit TIMEOUT 60)
cp_add_test(NAME test_sl_analytical SOURCES test_sl_analytical.c LIBS cp_sidelink LABEL unit TIMEOUT 120)
cp_add_test(NAME test_sl_sps SOURCES test_sl_sps.c LIBS cp_sidelink LABEL unit TIMEOUT 60)
cp_add_test(NAME test_sl_reception SOURCES test_sl_reception.c LIBS cp_sidelink LABEL unit TIMEOUT 60)
cp_add_test(NAME test_sl_highway SOURCES test_sl_highway.c LIBS cp_sidelink LABEL unit TIMEOUT 120)
cp_add_test(NAME test_sl_validation SOURCES test_sl_validation.c LIBS cp_sidelink LABEL scenario TIMEOUT 420)
cp_add_test(NAME test_sl_emu SOURCES test_sl_emu.c LIBS cp_sidelink LABEL unit TIMEOUT 120)
cp_add_test(NAME test_sl_live SOURCES test_sl_live.c LIBS cp_sidelink LABEL scenario TIMEOUT 90 NETNS SERIAL)
cp_add_test(NAME bench_sl_live SOURCES bench_sl_live.c LIBS cp_sidelink LABEL bench TIMEOUT 300 NETNS SERIAL)
cp_add_script_test(NAME test_sl_cli COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_sl_cli.sh LABEL unit TIMEOUT 60)
# Offline speed (vehicle-seconds per wall second): one 500-vehicle run; the
# 100/500/1000 series is tools/bench/sidelink.sh.
cp_add_script_test(NAME bench_sl_offline COMMAND ${CMAKE_BINARY_DIR}/bin/cp-slsim
  --density 0.1 --road-m 5000 --lanes 3 --duration-s 20 --warmup-s 2 --seed 1 LABEL bench TIMEOUT 300)
