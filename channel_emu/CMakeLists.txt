# The sidelink: LTE-V2X Mode 4 library (cp_sidelink, pure and seedable: no
# clock reads, explicit cp_rng_t state) and the cp-chemu daemon over it.
# docs/sidelink.md is the reference for every file.
# The sidelink model (cp_slmodel): path loss, shadowing, BLER, TBS, the
# resource grid, the reservation-interval rule and the analytical model.
# Both the emulator and the OBU's link estimator link it.
add_library(cp_slmodel STATIC
  model/analytical.c
  model/bler.c
  model/grid.c
  model/pathloss.c
  model/tbs.c)
target_include_directories(cp_slmodel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/model)
target_link_libraries(cp_slmodel PUBLIC cp_common m)
cp_warnings(cp_slmodel)

# The emulation over it: SPS, sensing, reception, the offline highway and
# the live emulator library.
add_library(cp_sidelink STATIC
  emu.c
  emu_bg.c
  emu_config.c
  emu_rx.c
  emu_stats.c
  emu_tx.c
  highway_rx.c
  highway_sim.c
  reception.c
  reselect.c
  sensing.c
  sps.c)
target_include_directories(cp_sidelink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_sidelink PUBLIC cp_slmodel cp_common Threads::Threads m)
cp_warnings(cp_sidelink)

# cp-chemu: the live daemon, a thin main over the library.
add_executable(cp-chemu main.c emu_main.c)
target_link_libraries(cp-chemu PRIVATE cp_sidelink cp_common)
cp_warnings(cp-chemu)

# cp-slsim: the offline highway or the analytical model, the same CLI.
add_executable(cp-slsim slsim_main.c)
target_link_libraries(cp-slsim PRIVATE cp_sidelink cp_common)
cp_warnings(cp-slsim)
