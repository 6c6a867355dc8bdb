# The fuzz build (test/fuzz): FUZZ=ON compiles the project's code with clang's
# libFuzzer instrumentation under ASan and UBSan (float-cast-overflow spelled
# out: gcc's undefined leaves it out), and registers the fuzz targets with the
# CTest label fuzz. FUZZ_COVERAGE=ON adds clang's source-based coverage
# (tools/fuzz.sh reports it). A separate build folder (build-fuzz) keeps the
# gcc legs untouched:
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DFUZZ=ON
option(FUZZ "libFuzzer targets under ASan+UBSan (clang only)" OFF)
option(FUZZ_COVERAGE "source-based coverage in the fuzz build" OFF)
if(FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FUZZ=ON needs clang: CC=clang-14 CXX=clang++-14 (tools/setup.sh installs it)")
  endif()
  if(SANITIZER)
    message(FATAL_ERROR "FUZZ=ON brings its own sanitizers: leave SANITIZER empty")
  endif()
  if(FUZZ_COVERAGE)
    # Coverage replays the corpus: no sanitizers needed, only the mapping.
    add_compile_options(-fsanitize=fuzzer-no-link -fprofile-instr-generate -fcoverage-mapping
                        -fno-omit-frame-pointer)
    add_link_options(-fprofile-instr-generate -fcoverage-mapping)
  else()
    set(CP_FUZZ_SAN address,undefined,float-cast-overflow)
    # test/fuzz/ubsan_ignore.txt: the one check ignored, in LCM's own header, with its reason.
    add_compile_options(-fsanitize=fuzzer-no-link,${CP_FUZZ_SAN} -fno-sanitize-recover=all
                        -fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/test/fuzz/ubsan_ignore.txt
                        -fno-omit-frame-pointer -gline-tables-only)
    add_link_options(-fsanitize=${CP_FUZZ_SAN})
  endif()
endif()
