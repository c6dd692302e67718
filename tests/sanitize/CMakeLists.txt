# Sanitizers in the suite (issue 7). `make test` (CI's only command) runs these ctest tests, each
# of which configures, builds and runs a separate tree below this build folder (run_tree.cmake):
#   sanitize_asan_ubsan      the whole suite (parser/input suites only with
#                            -DPUPPETRY_TEST_SANITIZERS_FULL=OFF) under AddressSanitizer + UBSan
#                            (-DPUPPETRY_SANITIZE=ON, -O1 -g1), without the tests labelled `slow`
#                            (none at present) or `package` (install/consumer builds);
#                            it includes test_reliability, so the fuzz regression corpus and the
#                            seed corpora are replayed through the fuzz entry points under ASan+UBSan
#   sanitize_tsan_threads    test_threads (N controllers over one shared model) under
#                            ThreadSanitizer (-DPUPPETRY_TSAN=ON), building only that target
# Turn them off for quick runs with -DPUPPETRY_TEST_SANITIZERS=OFF (on by default when puppetry is
# the top-level project). Both are RUN_SERIAL: they use both cores themselves.
if(NOT PUPPETRY_TEST_SANITIZERS OR PUPPETRY_SANITIZE OR PUPPETRY_TSAN)
  return()
endif()
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_tree.cmake)
set(_common -DSOURCE=${PUPPETRY_SOURCE_DIR} -DJOBS=2)
# The ASan+UBSan tree is compiled with clang when clang and its sanitizer runtime are installed
# (`make test` installs clang and libclang-rt-14-dev): GCC 12's UBSan instrumentation doubles the
# tree's compile time (tests/recognition's unity TU at -O1 -g1 with -fsanitize=address,undefined:
# GCC 93.6 s, clang 14 49.5 s CPU; docs/building.md), and a second compiler checks the code too.
# Without a working clang the build's own compiler is used. The TSan tree uses the build's compiler.
set(_asan_cxx ${CMAKE_CXX_COMPILER})
find_program(PUPPETRY_CLANGXX NAMES clang++ clang++-14)
if(PUPPETRY_CLANGXX)
  set(_probe ${CMAKE_CURRENT_BINARY_DIR}/clang_sanitizer_probe.cpp)
  file(WRITE ${_probe} "#include <vector>\nint main() { std::vector<int> v(3); return v[1]; }\n")
  execute_process(COMMAND ${PUPPETRY_CLANGXX} -std=c++17 -fsanitize=address,undefined ${_probe}
                          -o ${CMAKE_CURRENT_BINARY_DIR}/clang_sanitizer_probe
                  RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(_probe_rc EQUAL 0)
    set(_asan_cxx ${PUPPETRY_CLANGXX})
  else()
    message(STATUS "puppetry: ${PUPPETRY_CLANGXX} cannot link -fsanitize=address,undefined (libclang-rt missing?): ASan tree uses ${CMAKE_CXX_COMPILER}")
  endif()
endif()
message(STATUS "puppetry: ASan+UBSan tree compiler: ${_asan_cxx}")
# In CI (`make test`) the ASan+UBSan tree builds and runs the whole suite (minus `package`):
# PUPPETRY_TEST_SANITIZERS_FULL, on by default (timed end to end in docs/reliability.md).
# -DPUPPETRY_TEST_SANITIZERS_FULL=OFF scopes it to the parser and input suites (test_core,
# test_io, test_inputs: every file format and dataset reader, the malformed-input tables and the
# truncation/mutation sweep) for quicker local runs.
# The full tree builds only `puppetry-tests` (the test executables and the tools ctest runs; no
# other examples, no tests/headers or adapter-header compile checks), at -O1 with line tables
# only (-g1: file:line in reports, less to compile than -g). Each test executable is one unity
# translation unit (PUPPETRY_TEST_UNITY, tests/CMakeLists.txt) and links puppetry::compiled (the
# default types instantiated once), which is what brings the tree's compile time down
# (docs/building.md). -O0 compiled tests/controller/test_composer.cpp in 32 s CPU against 54 s at
# -O1 -g1, but the tree stays at -O1: Eigen depends on inlining, and the suite's run time under
# ASan at -O0 has not been measured.
option(PUPPETRY_TEST_SANITIZERS_FULL "ASan+UBSan tree runs the whole suite, not only the parser/input suites" ON)
if(PUPPETRY_TEST_SANITIZERS_FULL)
  set(_asan_targets "-DTARGETS=puppetry-tests")
  set(_asan_flags "-DFLAGS=-DPUPPETRY_SANITIZE=ON")
  set(_asan_ctest "-DCTEST_ARGS=-LE;slow|package")
else()
  set(_asan_targets "-DTARGETS=test_core;test_io;test_inputs")
  set(_asan_flags "-DFLAGS=-DPUPPETRY_SANITIZE=ON")
  set(_asan_ctest "-DCTEST_ARGS=-R;^test_(core|io|inputs): ")
endif()
add_test(NAME sanitize_asan_ubsan
  COMMAND ${CMAKE_COMMAND} ${_common} -DCXX=${_asan_cxx} -DTREE=${CMAKE_BINARY_DIR}/sanitize-asan
          "${_asan_flags}" "${_asan_targets}" "${_asan_ctest}" -P ${_run})
add_test(NAME sanitize_tsan_threads
  COMMAND ${CMAKE_COMMAND} ${_common} -DCXX=${CMAKE_CXX_COMPILER} -DTREE=${CMAKE_BINARY_DIR}/sanitize-tsan
          "-DFLAGS=-DPUPPETRY_TSAN=ON;-DPUPPETRY_BUILD_EXAMPLES=OFF" -DTARGETS=test_threads
          "-DCTEST_ARGS=-R;^test_threads" -P ${_run})
set_tests_properties(sanitize_asan_ubsan sanitize_tsan_threads PROPERTIES RUN_SERIAL TRUE TIMEOUT 5400 LABELS sanitize)
