# Tools with code to build: the scene simulator (world) and the DDS bridge
# (dds_bridge). The scripts beside them are used in place.
add_subdirectory(world)
add_subdirectory(dds_bridge)
