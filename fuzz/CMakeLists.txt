# libFuzzer targets for every parser (issue 7). Built only with -DPUPPETRY_BUILD_FUZZERS=ON and
# clang (`make fuzz` configures build-fuzz that way and runs each for FUZZ_SECONDS). Each target
# links -fsanitize=fuzzer,address,undefined; seed corpora are in fuzz/corpus/<target>/, inputs
# that once crashed are in fuzz/regressions/<target>/ (replayed by tests/reliability).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "puppetry: PUPPETRY_BUILD_FUZZERS needs clang (configure with CXX=clang++); fuzzers skipped")
  return()
endif()

set(PUPPETRY_FUZZ_TARGETS asf amc bvh clip_index utkinect msr_action3d mimicry)
if(TARGET puppetry::json)
  list(APPEND PUPPETRY_FUZZ_TARGETS labels_json recording mediapipe k4abt stream)
else()
  message(STATUS "puppetry: nlohmann-json not found; labels_json, recording, mediapipe and k4abt fuzzers skipped")
endif()

foreach(_t ${PUPPETRY_FUZZ_TARGETS})
  add_executable(fuzz_${_t} fuzz_${_t}.cpp)
  target_link_libraries(fuzz_${_t} PRIVATE puppetry::puppetry)
  if(TARGET puppetry::json)
    target_link_libraries(fuzz_${_t} PRIVATE puppetry::json)
  endif()
  target_include_directories(fuzz_${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../examples)
  target_compile_options(fuzz_${_t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
list(TRANSFORM PUPPETRY_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE _fuzz_exes)
add_custom_target(fuzzers DEPENDS ${_fuzz_exes})
set(PUPPETRY_FUZZ_TARGETS ${PUPPETRY_FUZZ_TARGETS} PARENT_SCOPE)
