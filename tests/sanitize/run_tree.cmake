# Configures, builds and runs one sanitizer tree of puppetry (called by tests/sanitize as a ctest
# test; cmake -P). Variables:
#   SOURCE   puppetry source folder          TREE     build folder (reused between runs)
#   CXX      C++ compiler                    FLAGS    extra cmake -D options (;-list)
#   TARGETS  targets to build (;-list; empty: all)
#   CTEST_ARGS  arguments of the inner ctest (;-list), e.g. -LE;slow|package or -R;^test_threads
#   JOBS     build / test parallelism
foreach(v SOURCE TREE CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_tree.cmake: ${v} not set")
  endif()
endforeach()
if(NOT DEFINED JOBS)
  set(JOBS 2)
endif()
# A tree configured with another compiler is started afresh (CMake cannot switch compilers).
if(EXISTS ${TREE}/CMakeCache.txt)
  file(STRINGS ${TREE}/CMakeCache.txt _cached REGEX "^CMAKE_CXX_COMPILER:")
  string(REGEX REPLACE "^[^=]*=" "" _cached "${_cached}")
  if(NOT _cached STREQUAL CXX)
    message(STATUS "sanitizer tree ${TREE}: compiler ${_cached} -> ${CXX}, starting afresh")
    file(REMOVE_RECURSE ${TREE})
  endif()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${TREE} -DCMAKE_CXX_COMPILER=${CXX}
                        -DCMAKE_BUILD_TYPE= "-DCMAKE_CXX_FLAGS=-O1 -g1 -fno-omit-frame-pointer"
                        -DPUPPETRY_TEST_SANITIZERS=OFF -DPUPPETRY_BUILD_BENCHMARKS=OFF -DPUPPETRY_INSTALL=OFF ${FLAGS}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sanitizer tree ${TREE}: configure failed (${rc})")
endif()
set(_targets)
foreach(t ${TARGETS})
  list(APPEND _targets --target ${t})
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${TREE} -j ${JOBS} ${_targets} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sanitizer tree ${TREE}: build failed (${rc})")
endif()
# Sanitizer reports are errors: abort on the first, print stacks.
set(ENV{ASAN_OPTIONS} "abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1")
set(ENV{UBSAN_OPTIONS} "print_stacktrace=1:halt_on_error=1")
set(ENV{TSAN_OPTIONS} "halt_on_error=1:second_deadlock_stack=1")
execute_process(COMMAND ${CMAKE_CTEST_COMMAND} --output-on-failure -j ${JOBS} ${CTEST_ARGS}
                WORKING_DIRECTORY ${TREE} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sanitizer tree ${TREE}: tests failed (${rc})")
endif()
