# Runs one packaging test (see CMakeLists.txt). Inputs: MODE (installed|subdirectory),
# PUPPETRY_SOURCE, CONSUMER, COMMON, WORK, GENERATOR, CXX; installed mode also EMBED_SOURCE (the
# README snippet, examples/tutorials/embed.cpp) and PUPPET (puppetry-puppet, the agreement to match),
# and BUILD_TREE (install that built tree; without it, configure and build a package-only tree).
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}${err}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(gen -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release)

if(MODE STREQUAL "installed")
  set(prefix ${WORK}/prefix)
  if(BUILD_TREE)
    # `cmake --install` of the build ctest runs in (already built: the compiled unit is not
    # compiled a second time), as a user installs what they built.
    step("install puppetry" ${CMAKE_COMMAND} --install ${BUILD_TREE} --prefix ${prefix})
  else()
    step("configure puppetry" ${CMAKE_COMMAND} -S ${PUPPETRY_SOURCE} -B ${WORK}/puppetry-build ${gen}
         -DCMAKE_INSTALL_PREFIX=${prefix} -DPUPPETRY_BUILD_TESTS=OFF -DPUPPETRY_BUILD_EXAMPLES=OFF
         -DPUPPETRY_BUILD_BENCHMARKS=OFF -DPUPPETRY_INSTALL=ON)
    step("build puppetry" ${CMAKE_COMMAND} --build ${WORK}/puppetry-build --parallel 2)  # the compiled unit: one TU per block
    step("install puppetry" ${CMAKE_COMMAND} --install ${WORK}/puppetry-build)
  endif()
  foreach(f include/puppetry/core/skeleton.hpp include/puppetry/puppetry.hpp include/puppetry/version.hpp
            include/puppetry/concepts.hpp include/puppetry_formats/adapters/asf/asf.hpp
            include/puppetry_formats/adapters/bvh/bvh.hpp include/puppetry_formats/adapters/recording/recording.hpp
            include/puppetry_formats/adapters/common/text.hpp)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "install did not write ${prefix}/${f}")
    endif()
  endforeach()
  file(GLOB_RECURSE cfg ${prefix}/*/puppetryConfig.cmake)
  if(NOT cfg)
    message(FATAL_ERROR "install did not write puppetryConfig.cmake under ${prefix}")
  endif()
  # The consumer must find the installed package, not the source tree or a build tree.
  step("configure consumer" ${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/consumer-build ${gen}
       -DCMAKE_PREFIX_PATH=${prefix} -DEXPECTED_PREFIX=${prefix} -DCOMMON=${COMMON}
       -DDEMO_DATA=${PUPPETRY_SOURCE}/data/demo -DEMBED_SOURCE=${EMBED_SOURCE}
       -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
  message("${step_output}")
else()
  step("configure consumer" ${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/consumer-build ${gen}
       -DPUPPETRY_DIR=${PUPPETRY_SOURCE} -DCOMMON=${COMMON})
  message("${step_output}")
endif()
step("build consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer-build --parallel 2)
step("run consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer-build --target run_consumer)
message("${step_output}")
if(NOT step_output MATCHES "consumer core: ok")
  message(FATAL_ERROR "the core consumer program did not report success")
endif()
if(MODE STREQUAL "installed")
  foreach(prog json formats compiled)
    if(NOT step_output MATCHES "consumer ${prog}: ok")
      message(FATAL_ERROR "the ${prog} consumer program did not report success")
    endif()
  endforeach()
endif()
if(MODE STREQUAL "installed" AND EMBED_SOURCE AND PUPPET)
  # The README snippet, built against the installed package: the same agreement as the puppet.
  step("README snippet against the installed package" ${CMAKE_COMMAND} -DEMBED=${WORK}/consumer-build/readme_embed
       -DPUPPET=${PUPPET} -DDEMO=${PUPPETRY_SOURCE}/data/demo -DOUT=${WORK}/embed-check
       -P ${PUPPETRY_SOURCE}/examples/tutorials/check_embed.cmake)
  message("${step_output}")
endif()
file(REMOVE_RECURSE ${WORK})
