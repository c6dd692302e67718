# Packaging: ctest builds and runs two small consumer projects against puppetry —
#   package_installed:        `cmake --install` of this build tree (already built) into a temporary prefix, then
#                             find_package(puppetry CONFIG REQUIRED [COMPONENTS json])
#   package_add_subdirectory: add_subdirectory(puppetry) inside another project (checks that
#                             puppetry's tests, examples, benchmarks and install rules are off)
# Each test runs run_consumer.cmake (configure, build, run) in its own work folder.
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(_common -DPUPPETRY_SOURCE=${PUPPETRY_SOURCE_DIR} -DGENERATOR=${CMAKE_GENERATOR}
            -DCXX=${CMAKE_CXX_COMPILER} -DCOMMON=${CMAKE_CURRENT_SOURCE_DIR}/common)
# package_installed also builds the README's embedding snippet against the installed package and
# checks its demo agreement against puppetry-puppet's (when the puppet is built).
set(_embed)
if(TARGET puppetry-puppet)
  set(_embed -DEMBED_SOURCE=${PUPPETRY_SOURCE_DIR}/examples/tutorials/embed.cpp -DPUPPET=$<TARGET_FILE:puppetry-puppet>)
endif()
add_test(NAME package_installed
  COMMAND ${CMAKE_COMMAND} ${_common} ${_embed} -DMODE=installed -DWORK=${_work}/installed -DBUILD_TREE=${CMAKE_BINARY_DIR}
          -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer_installed -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
add_test(NAME package_add_subdirectory
  COMMAND ${CMAKE_COMMAND} ${_common} -DMODE=subdirectory -DWORK=${_work}/subdirectory
          -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer_subdirectory -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(package_installed package_add_subdirectory PROPERTIES TIMEOUT 1800 LABELS package)
