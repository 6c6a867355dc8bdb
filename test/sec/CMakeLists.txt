add_library(sec_testpki STATIC sec_testpki.c)
target_link_libraries(sec_testpki PUBLIC cp_sec)
cp_warnings(sec_testpki)

cp_add_test(NAME test_sec SOURCES test_sec.c LIBS sec_testpki LABEL unit TIMEOUT 60)
