# Consumer of the *installed* puppetry package (tests/package, run by ctest).
cmake_minimum_required(VERSION 3.16)
project(puppetry_consumer_installed LANGUAGES CXX)

find_package(puppetry 0.1 CONFIG REQUIRED COMPONENTS json formats compiled offline)
foreach(t puppetry::puppetry puppetry::json puppetry::formats puppetry::compiled puppetry::offline)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "find_package(puppetry) did not define ${t}")
  endif()
endforeach()
get_target_property(inc puppetry::puppetry INTERFACE_INCLUDE_DIRECTORIES)
string(FIND "${inc}" "${EXPECTED_PREFIX}" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "puppetry::puppetry include directories '${inc}' are not in the install prefix ${EXPECTED_PREFIX}")
endif()
message(STATUS "puppetry ${puppetry_VERSION} found at ${puppetry_DIR}")

# A component that does not exist must make find_package fail (not silently succeed).
find_package(puppetry CONFIG QUIET COMPONENTS no_such_component)
if(puppetry_FOUND)
  message(FATAL_ERROR "find_package(puppetry COMPONENTS no_such_component) succeeded")
endif()
# The optional flann component, when FLANN is installed.
find_package(puppetry CONFIG QUIET COMPONENTS flann)
if(puppetry_FOUND AND NOT TARGET puppetry::flann)
  message(FATAL_ERROR "find_package(puppetry COMPONENTS flann) succeeded without puppetry::flann")
endif()
find_package(puppetry CONFIG REQUIRED COMPONENTS json formats compiled offline)  # restore puppetry_FOUND

add_executable(core_only ${COMMON}/core_only.cpp)
target_link_libraries(core_only PRIVATE puppetry::puppetry)
add_executable(with_json ${COMMON}/with_json.cpp)
target_link_libraries(with_json PRIVATE puppetry::json)
# COMPONENTS formats: the ASF/AMC, BVH and recording readers, included as <adapters/...>.
add_executable(formats ${COMMON}/formats.cpp)
target_link_libraries(formats PRIVATE puppetry::formats)
target_compile_definitions(formats PRIVATE "DEMO_DATA=\"${DEMO_DATA}\"")
# COMPONENTS compiled: the static library with the default types instantiated once.
add_executable(drive_compiled ${COMMON}/drive_compiled.cpp)
target_link_libraries(drive_compiled PRIVATE puppetry::compiled)
# The README's embedding snippet as written (examples/tutorials/embed.cpp, EMBED_SOURCE), against
# the installed package; run_consumer.cmake runs it on data/demo and compares its agreement with
# puppetry-puppet's (examples/tutorials/check_embed.cmake: within 1 point).
if(EMBED_SOURCE)
  add_executable(readme_embed ${EMBED_SOURCE})
  target_link_libraries(readme_embed PRIVATE puppetry::formats puppetry::offline)  # build_puppet + Character
endif()
add_custom_target(run_consumer COMMAND core_only COMMAND with_json COMMAND formats COMMAND drive_compiled
                  DEPENDS core_only with_json formats drive_compiled)
