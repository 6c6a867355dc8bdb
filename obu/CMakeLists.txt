# The OBU side: shared C runtime (common), the selector library and cp-select
# (select), the OBU protocol core and the cp-obu daemon (core).
add_subdirectory(common)
add_subdirectory(select)
add_subdirectory(core)
