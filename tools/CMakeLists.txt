# Tools with code to build: the scene simulator (world), the DDS bridge
# (dds_bridge) and the Table II experiment (experiments/table2). The scripts
# beside them are used in place.
add_subdirectory(world)
add_subdirectory(dds_bridge)
add_subdirectory(experiments/table2)
