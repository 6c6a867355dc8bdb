# The sidelink: LTE-V2X Mode 4 library (cp_sidelink, pure and seedable: no
# clock reads, explicit cp_rng_t state) and the cp-chemu daemon over it.
# specs/sidelink.md is the reference for every file.
add_library(cp_sidelink STATIC
  analytical.c
  bler.c
  emu.c
  grid.c
  highway_rx.c
  highway_sim.c
  pathloss.c
  reception.c
  reselect.c
  sensing.c
  sps.c
  tbs.c)
target_include_directories(cp_sidelink PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_sidelink PUBLIC cp_common Threads::Threads m)
cp_warnings(cp_sidelink)

# cp-chemu: thin main over the library (--simulate offline, else the daemon).
add_executable(cp-chemu main.c offline.c emu_main.c)
target_link_libraries(cp-chemu PRIVATE cp_sidelink cp_common)
target_compile_definitions(cp-chemu PRIVATE CP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cp_warnings(cp-chemu)
