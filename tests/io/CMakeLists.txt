# File formats: ASF/AMC, clip index, BVH (examples/adapters/{asf,bvh}), on hand-written inputs,
# a malformed-input table and the real CMU clips (skipped when ../shared/data is absent).
# glTF / VRMA export (test_gltf.cpp) when TinyGLTF was found (examples/adapters/gltf: puppetry::gltf);
# its puppet case runs puppetry-puppet, so the puppet is built with test_io.
set(_io_gltf_sources)
set(_io_gltf_libs)
if(TARGET puppetry::gltf)
  set(_io_gltf_sources test_gltf.cpp)
  set(_io_gltf_libs puppetry::gltf)
else()
  message(STATUS "puppetry: TinyGLTF not found; test_io runs without the glTF export tests")
endif()
puppetry_add_test(NAME test_io SOURCES
  test_asf.cpp test_bvh.cpp test_clip_index.cpp test_malformed.cpp test_real_data.cpp
  test_blender.cpp ${_io_gltf_sources} LIBS ${_io_gltf_libs})
if(TARGET puppetry::gltf AND TARGET puppetry-puppet)
  add_dependencies(test_io puppetry-puppet)
endif()

# Each adapter header compiles on its own (one TU per header, an OBJECT library). Not in the
# sanitizer trees: these TUs run nothing (tests/headers does the same).
if(NOT PUPPETRY_SANITIZE AND NOT PUPPETRY_TSAN)
set(_io_adapter_headers common/text.hpp asf/asf.hpp asf/clip_index.hpp bvh/bvh.hpp)
set(_io_header_tus)
foreach(_h ${_io_adapter_headers})
  string(MAKE_C_IDENTIFIER "${_h}" _id)
  set(_tu ${CMAKE_CURRENT_BINARY_DIR}/adapter_header_${_id}.cpp)
  set(_content "#include <adapters/${_h}>\n#include <adapters/${_h}>\n")
  puppetry_write_if_changed(${_tu} "${_content}")
  list(APPEND _io_header_tus ${_tu})
endforeach()
add_library(test_io_adapter_headers OBJECT ${_io_header_tus})
target_link_libraries(test_io_adapter_headers PRIVATE puppetry::puppetry)
target_include_directories(test_io_adapter_headers PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
if(NOT MSVC)
  target_compile_options(test_io_adapter_headers PRIVATE -Wall -Wextra)
endif()
add_dependencies(test_io test_io_adapter_headers)
endif()

# puppetry-inspect, run through ctest: good input (exit 0, expected lines) and bad input (exit 1,
# the error with file:line), never a crash.
if(TARGET puppetry-inspect)
  set_property(GLOBAL APPEND PROPERTY PUPPETRY_TEST_TARGETS puppetry-inspect)
  set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_inspect.cmake)
  set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/malformed)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/inspect_out)
  function(puppetry_inspect_test name expect_rc expect_regex)
    add_test(NAME puppetry_inspect_${name}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:puppetry-inspect> "-DARGS=${ARGN}"
              -DEXPECT_RC=${expect_rc} "-DEXPECT=${expect_regex}" -DWORKDIR=${_out} -P ${_run})
    set_tests_properties(puppetry_inspect_${name} PROPERTIES TIMEOUT 120)
  endfunction()
  puppetry_inspect_test(usage 1 "usage: puppetry-inspect")
  puppetry_inspect_test(missing-file 1 "no/such.asf: cannot open file" no/such.asf)
  puppetry_inspect_test(empty-asf 1 "empty.asf:1: empty file" ${_bad}/empty.asf)
  puppetry_inspect_test(no-bonedata 1 "no_bonedata.asf:13: missing ':bonedata'" ${_bad}/no_bonedata.asf)
  puppetry_inspect_test(cycle 1 "cycle.asf:[0-9]+: cycle" ${_bad}/cycle.asf)
  puppetry_inspect_test(not-asf 1 "not_a_skeleton.asf:1: not an ASF file" ${_bad}/not_a_skeleton.asf)
  puppetry_inspect_test(truncated-bvh 1 "truncated.bvh:15: truncated" ${_bad}/truncated.bvh)
  puppetry_inspect_test(unknown-option 1 "unknown option" ${_bad}/truncated.bvh --frobnicate)
  if(TARGET puppetry::gltf)  # the shipped demo clip: no data needed
    puppetry_inspect_test(demo-to-gltf 0 "wrote .*demo_05.glb .glTF 2.0 binary: 31 joints.*wrote .*demo_05.vrma .VRM animation: 22 humanoid bones"
      ${PUPPETRY_SOURCE_DIR}/data/demo/demo.asf ${PUPPETRY_SOURCE_DIR}/data/demo/demo_05.amc --gltf ${_out}/demo_05.glb --vrma ${_out}/demo_05.vrma)
  else()
    puppetry_inspect_test(no-gltf 1 "no glTF export" ${_bad}/truncated.bvh --gltf ${_out}/x.glb)
  endif()
  set(_cmu ${PUPPETRY_DEFAULT_DATA}/cmu)
  if(DEFINED ENV{PUPPETRY_DATA})
    set(_cmu $ENV{PUPPETRY_DATA}/cmu)
  endif()
  if(EXISTS ${_cmu}/16/16.asf)
    puppetry_inspect_test(cmu-asf 0 "joints: 31.*lfemur" ${_cmu}/16/16.asf)
    puppetry_inspect_test(cmu-amc-to-bvh 0 "frames: 471.*rate: 120.*duration: 3.917 s.*wrote .*16_15.bvh"
      ${_cmu}/16/16.asf ${_cmu}/16/16_15.amc --bvh ${_out}/16_15.bvh)
    puppetry_inspect_test(cmu-bvh 0 "joints: 31.*frames: 471.*rate: 120" ${_out}/16_15.bvh)
    set_tests_properties(puppetry_inspect_cmu-bvh PROPERTIES DEPENDS puppetry_inspect_cmu-amc-to-bvh)
    if(TARGET puppetry::gltf)
      puppetry_inspect_test(cmu-amc-to-gltf 0 "wrote .*16_15.glb .glTF 2.0 binary: 31 joints, 471 frames at 120 fps.*wrote .*16_15.vrma .VRM animation: 22 humanoid bones, cmu names"
        ${_cmu}/16/16.asf ${_cmu}/16/16_15.amc --gltf ${_out}/16_15.glb --vrma ${_out}/16_15.vrma)
    endif()
    puppetry_inspect_test(amc-with-wrong-asf 1 "dof_mismatch_crlf.amc:[0-9]+: bone" ${_cmu}/16/16.asf ${_bad}/dof_mismatch_crlf.amc)
  else()
    message(STATUS "puppetry: CMU data not found at ${_cmu}; puppetry-inspect data tests not registered")
  endif()
endif()
