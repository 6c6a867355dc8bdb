# The OBU side: shared C runtime (common), the selector library and cp-select
# (select), message security (sec), the OBU protocol core and the cp-obu
# daemon (core).
add_subdirectory(common)
add_subdirectory(select)
add_subdirectory(sec)
add_subdirectory(core)
