# cp_sec: signed over-the-air messages (ECDSA P-256 via OpenSSL 3), the
# project's compact certificates, replay windows; cp-sec-tool makes keys and
# certificates (tools/sec_keys.sh drives it).
cp_requires("obu/sec/ (cp_sec, cp-sec-tool)" OpenSSL)
add_library(cp_sec STATIC cp_sec.c sec_cert.c sec_crypto.c sec_manifest.c sec_replay.c sec_wire.c)
target_include_directories(cp_sec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cp_sec PUBLIC cp_common OpenSSL::Crypto)
cp_warnings(cp_sec)

add_executable(cp-sec-tool sec_tool_main.c)
target_link_libraries(cp-sec-tool PRIVATE cp_sec)
cp_warnings(cp-sec-tool)
