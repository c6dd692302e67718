cmake_minimum_required(VERSION 3.16)
# The version is stated once, in include/puppetry/version.hpp (PUPPETRY_VERSION_MAJOR/MINOR/PATCH).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/puppetry/version.hpp _puppetry_version_lines
     REGEX "^#define PUPPETRY_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+")
foreach(_part MAJOR MINOR PATCH)
  if(NOT _puppetry_version_lines MATCHES "PUPPETRY_VERSION_${_part} +([0-9]+)")
    message(FATAL_ERROR "include/puppetry/version.hpp: no '#define PUPPETRY_VERSION_${_part} <number>'")
  endif()
  set(_puppetry_version_${_part} ${CMAKE_MATCH_1})
endforeach()
project(puppetry VERSION ${_puppetry_version_MAJOR}.${_puppetry_version_MINOR}.${_puppetry_version_PATCH} DESCRIPTION "Performance-driven hybrid full-body character control" LANGUAGES CXX)

# Tests, examples and benchmarks are built only when puppetry is the top-level project
# (add_subdirectory(puppetry) in an engine builds nothing but the interface targets).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(PUPPETRY_IS_TOP_LEVEL ON)
else()
  set(PUPPETRY_IS_TOP_LEVEL OFF)
endif()
option(PUPPETRY_BUILD_TESTS "Build the Catch2 test suite" ${PUPPETRY_IS_TOP_LEVEL})
option(PUPPETRY_BUILD_EXAMPLES "Build the example programs" ${PUPPETRY_IS_TOP_LEVEL})
option(PUPPETRY_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PUPPETRY_IS_TOP_LEVEL})
option(PUPPETRY_INSTALL "Generate the install target" ${PUPPETRY_IS_TOP_LEVEL})
option(PUPPETRY_SANITIZE "Build tests with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PUPPETRY_TSAN "Build tests with ThreadSanitizer" OFF)
option(PUPPETRY_BUILD_COMPILED "Build puppetry::compiled and puppetry::offline (src/: the default types instantiated once, the facade; the offline builders)" ON)
option(PUPPETRY_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(PUPPETRY_PCH "Precompile the standard, Eigen, nlohmann-json and Catch2 headers of the tests, examples and benchmark (build speed only)" ${PUPPETRY_IS_TOP_LEVEL})
option(PUPPETRY_TEST_SANITIZERS "Register the sanitizer trees (ASan+UBSan suite, TSan threads, fuzz regressions) as ctest tests" ${PUPPETRY_IS_TOP_LEVEL})

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# --- the core: header-only, Eigen only -------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(puppetry INTERFACE)
add_library(puppetry::puppetry ALIAS puppetry)
target_include_directories(puppetry INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(puppetry INTERFACE Eigen3::Eigen)
target_compile_features(puppetry INTERFACE cxx_std_17)

# --- optional components: headers that need nlohmann-json or FLANN --------------------------
include(PuppetryComponents)
puppetry_define_components()

if(PUPPETRY_SANITIZE)
  # PUPPETRY_SANITIZE=1 is visible to the code: a test whose cost is only data volume may use a
  # smaller size under the sanitizers (each such test says so where it does).
  add_compile_definitions(PUPPETRY_SANITIZE=1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PUPPETRY_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# --- the optional compiled units: puppetry::compiled (runtime) and puppetry::offline ------------
# Static libraries, ozz-animation's runtime/offline split (docs/building.md "The compiled units"):
#   puppetry::compiled  src/compiled/*.cpp: what an engine links to drive a character from a saved
#                       model: the Character facade, the default recognisers and searches
#                       instantiated once, the controller core, the model file's reader/writer;
#   puppetry::offline   src/offline/*.cpp: the offline builders (build_puppet, train_recogniser);
#                       links puppetry::compiled.
# One TU per group of definitions blocks (detail/header_only.hpp); the TUs build in parallel.
# Linking either defines PUPPETRY_COMPILED: the headers then only declare those functions, and
# the matching `extern template` declarations (include/puppetry/detail/compiled.hpp) are on, so a
# program that calls build_puppet links puppetry::offline. The tests, examples and benchmarks
# link both (puppetry_use_compiled).
if(PUPPETRY_BUILD_COMPILED)
  file(GLOB PUPPETRY_COMPILED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/compiled/*.cpp)
  file(GLOB PUPPETRY_OFFLINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/offline/*.cpp)
  list(SORT PUPPETRY_COMPILED_SOURCES)
  list(SORT PUPPETRY_OFFLINE_SOURCES)
  add_library(puppetry_compiled STATIC ${PUPPETRY_COMPILED_SOURCES})
  add_library(puppetry::compiled ALIAS puppetry_compiled)
  set_target_properties(puppetry_compiled PROPERTIES EXPORT_NAME compiled OUTPUT_NAME puppetry
                        POSITION_INDEPENDENT_CODE ON)
  add_library(puppetry_offline STATIC ${PUPPETRY_OFFLINE_SOURCES})
  add_library(puppetry::offline ALIAS puppetry_offline)
  set_target_properties(puppetry_offline PROPERTIES EXPORT_NAME offline OUTPUT_NAME puppetry_offline
                        POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(puppetry_compiled PUBLIC puppetry)
  target_link_libraries(puppetry_offline PUBLIC puppetry_compiled)
  if(TARGET puppetry_formats)
    target_link_libraries(puppetry_compiled PUBLIC puppetry_formats)
  elseif(TARGET puppetry_json)
    target_link_libraries(puppetry_compiled PUBLIC puppetry_json)
  endif()
  target_compile_definitions(puppetry_compiled INTERFACE PUPPETRY_COMPILED=1)
  if(NOT PUPPETRY_IS_TOP_LEVEL)
    set_target_properties(puppetry_compiled puppetry_offline PROPERTIES EXCLUDE_FROM_ALL ON)  # built when linked
  endif()
  list(APPEND PUPPETRY_INSTALL_TARGETS puppetry_compiled puppetry_offline)
endif()

if(PUPPETRY_IS_TOP_LEVEL)
  set(PUPPETRY_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  if(NOT DEFINED PUPPETRY_DEFAULT_DATA)
    get_filename_component(PUPPETRY_DEFAULT_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" ABSOLUTE)
  endif()
endif()

# --- precompiled headers (PUPPETRY_PCH; build speed only, docs/building.md) ---------------------
# Only third-party headers are precompiled: the standard library, Eigen, nlohmann-json and (for the
# tests) Catch2 — never puppetry's own, whose meaning depends on PUPPETRY_COMPILED. Every program
# and test executable is one translation unit, so one PCH is built per kind and reused
# (REUSE_FROM) by all of them (puppetry-record: 24.5 -> 20.9 s CPU with GCC 12 at -O3). The
# compiled unit does not use one (its TUs measured the same with and without), nor does
# tests/headers: a header-alone check must see only what the header includes.
set(PUPPETRY_PCH_HEADERS <algorithm> <array> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <functional>
    <limits> <map> <memory> <sstream> <string> <utility> <vector> <Eigen/Core> <Eigen/Geometry>)
if(TARGET nlohmann_json::nlohmann_json)
  list(APPEND PUPPETRY_PCH_HEADERS <nlohmann/json.hpp>)
endif()

# Example programs, tools and benchmarks link puppetry::offline (and so puppetry::compiled) when
# they are built (the tests do, tests/CMakeLists.txt): they then see the offline builders' and the
# controller core's declarations only and do not compile them again (detail/header_only.hpp,
# docs/building.md).
# With PUPPETRY_PCH they also reuse the programs' precompiled header.
function(puppetry_use_compiled target)
  if(TARGET puppetry::offline)
    target_link_libraries(${target} PRIVATE puppetry::offline)
  endif()
  if(TARGET puppetry_pch_programs)
    target_precompile_headers(${target} REUSE_FROM puppetry_pch_programs)
  endif()
endfunction()

# Writes a generated source only when its content changed (no needless rebuilds).
function(puppetry_write_if_changed path content)
  set(_old "")
  if(EXISTS ${path})
    file(READ ${path} _old)
  endif()
  if(NOT _old STREQUAL content)
    file(WRITE ${path} "${content}")
  endif()
endfunction()

# puppetry_add_pch(name [LIBS targets...] [HEADERS headers...]): an object library that only builds
# the precompiled header of PUPPETRY_PCH_HEADERS plus HEADERS, for targets to REUSE_FROM.
function(puppetry_add_pch name)
  cmake_parse_arguments(P "" "" "LIBS;HEADERS" ${ARGN})
  set(_src ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
  puppetry_write_if_changed(${_src} "// builds the precompiled header of ${name} (PUPPETRY_PCH)\n")
  add_library(${name} OBJECT ${_src})
  target_link_libraries(${name} PRIVATE puppetry ${P_LIBS})
  if(TARGET nlohmann_json::nlohmann_json)
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  target_precompile_headers(${name} PRIVATE ${PUPPETRY_PCH_HEADERS} ${P_HEADERS})
endfunction()
if(PUPPETRY_PCH)
  puppetry_add_pch(puppetry_pch_programs)  # reused by the example programs, tools and the benchmark
endif()

# Every directory below the calling directory with a CMakeLists.txt is a component.
macro(puppetry_add_component_dirs)
  file(GLOB _puppetry_children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _puppetry_children)
  foreach(_child ${_puppetry_children})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_child}/CMakeLists.txt)
      add_subdirectory(${_child})
    endif()
  endforeach()
endmacro()

if(PUPPETRY_BUILD_EXAMPLES OR PUPPETRY_BUILD_TESTS OR PUPPETRY_BUILD_BENCHMARKS)
  add_subdirectory(examples)
endif()
if(PUPPETRY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PUPPETRY_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(PUPPETRY_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "puppetry: Google Benchmark not found (Debian libbenchmark-dev); benchmarks skipped")
  endif()
endif()

# --- install: headers, targets, package config ----------------------------------------------
if(PUPPETRY_INSTALL)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/puppetry DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(TARGET puppetry_formats)
    # COMPONENTS formats: the file-format readers, included as <adapters/asf/asf.hpp> etc. exactly
    # as in the source tree (their include folder is include/puppetry_formats).
    foreach(_dir asf bvh recording common)
      install(DIRECTORY examples/adapters/${_dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/puppetry_formats/adapters
              FILES_MATCHING PATTERN "*.hpp")
    endforeach()
  endif()
  install(TARGETS ${PUPPETRY_INSTALL_TARGETS} EXPORT puppetryTargets)
  install(EXPORT puppetryTargets NAMESPACE puppetry:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetry)
  configure_package_config_file(cmake/puppetryConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/puppetryConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetry)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/puppetryConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/puppetryConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/puppetryConfigVersion.cmake
                cmake/PuppetryComponents.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/puppetry)
endif()
