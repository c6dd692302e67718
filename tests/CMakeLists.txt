# The Catch2 (v2) suite: one executable per component directory (tests/<component>/), each
# registered with ctest test case by test case. Tests that need ../shared/data read the folder
# from the PUPPETRY_DATA environment variable (default: ../shared/data beside the checkout) and
# are skipped with a message when it is absent.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(puppetry_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(puppetry_catch_main PUBLIC Catch2::Catch2)
# Catch2's runner (CATCH_CONFIG_MAIN) is test infrastructure, not code under test: compiled without
# optimisation it builds in a fraction of the time (28 s CPU at -O3) and runs the same.
if(NOT MSVC)
  target_compile_options(puppetry_catch_main PRIVATE -O0)
endif()

# The test executables' own code is compiled at -O1 whatever the build type (the compiled units,
# the example programs the tests run and the benchmark keep the build type's -O3): tests check
# behaviour, not speed, and without -ffast-math the results are the same bits at any level
# (docs/building.md "The test suite": tests/eval's unity TU 29.5 -> 19.3 s CPU, its run
# 12.7 -> 13.3 s). -DPUPPETRY_TEST_OPTIMIZE= keeps the build type's level.
set(PUPPETRY_TEST_OPTIMIZE "$<$<NOT:$<CXX_COMPILER_ID:MSVC>>:-O1>" CACHE STRING
    "Optimisation flags of the test executables' own code (empty: the build type's)")

# With PUPPETRY_PCH every test executable reuses one precompiled header: the programs' headers
# (top-level CMakeLists.txt) and Catch2 (compiled with the tests' flags: a PCH is only reused by
# TUs compiled as it was).
if(PUPPETRY_PCH)
  puppetry_add_pch(puppetry_pch_tests LIBS Catch2::Catch2 HEADERS <catch2/catch.hpp>)
  target_compile_options(puppetry_pch_tests PRIVATE ${PUPPETRY_TEST_OPTIMIZE})
endif()

# Each test executable is one unity translation unit (PUPPETRY_TEST_UNITY, on by default): the
# library's inline code is compiled once per executable instead of once per test file, which is
# most of the suite's build time (see docs/building.md). The test sources are unity-clean: no two
# files of one executable define the same name at file scope (shared helpers live in
# tests/support). -DPUPPETRY_TEST_UNITY=OFF builds one object per test file.
option(PUPPETRY_TEST_UNITY "Build each test executable as one unity translation unit" ON)

# puppetry_add_test(NAME name SOURCES a.cpp b.cpp [LIBS targets...])
function(puppetry_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES} $<TARGET_OBJECTS:puppetry_catch_main>)
  target_link_libraries(${T_NAME} PRIVATE puppetry::puppetry Catch2::Catch2 ${T_LIBS})
  if(TARGET puppetry::offline)  # the default types and the builders compiled once, not in every test
    target_link_libraries(${T_NAME} PRIVATE puppetry::offline)
  endif()
  target_include_directories(${T_NAME} PRIVATE ${PUPPETRY_SOURCE_DIR}/tests/support ${PUPPETRY_SOURCE_DIR}/examples)
  target_compile_definitions(${T_NAME} PRIVATE
    PUPPETRY_SOURCE_DIR="${PUPPETRY_SOURCE_DIR}"
    PUPPETRY_DEFAULT_DATA="${PUPPETRY_DEFAULT_DATA}"
    PUPPETRY_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT MSVC)
    target_compile_options(${T_NAME} PRIVATE -Wall -Wextra)
  endif()
  target_compile_options(${T_NAME} PRIVATE ${PUPPETRY_TEST_OPTIMIZE})
  if(PUPPETRY_TEST_UNITY)
    set_target_properties(${T_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  if(TARGET puppetry_pch_tests)
    target_precompile_headers(${T_NAME} REUSE_FROM puppetry_pch_tests)
  endif()
  # -w NoTests: a registered name that matches no test case (a `;` in a name splits it) fails
  catch_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}: " EXTRA_ARGS -w NoTests PROPERTIES TIMEOUT 600)
  set_property(GLOBAL APPEND PROPERTY PUPPETRY_TEST_TARGETS ${T_NAME})
endfunction()

puppetry_add_component_dirs()

# `puppetry-tests` builds everything ctest runs (every test executable and the tools ctest tests
# call, appended to PUPPETRY_TEST_TARGETS by the component directories) and nothing else: the
# sanitizer trees (tests/sanitize) build it instead of all targets.
get_property(_puppetry_test_targets GLOBAL PROPERTY PUPPETRY_TEST_TARGETS)
add_custom_target(puppetry-tests)
add_dependencies(puppetry-tests ${_puppetry_test_targets})
