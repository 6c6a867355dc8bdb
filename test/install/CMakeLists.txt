# Install and deploy (docs/deploy.md): the scratch-prefix install with the
# trees hidden, the Debian package round trip, the service watchdog.
cp_add_script_test(NAME test_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
  LABEL scenario TIMEOUT 300)
cp_add_script_test(NAME test_deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_deb.sh
  LABEL scenario TIMEOUT 600 SERIAL)
cp_add_script_test(NAME test_watchdog
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_watchdog.py ${CMAKE_BINARY_DIR}/bin
  LABEL scenario TIMEOUT 120)
