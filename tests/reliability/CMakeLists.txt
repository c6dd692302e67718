# Reliability (issue 7): tracker faults through the whole controller, the fuzz regression corpus
# replayed through the fuzz entry points (fuzz/targets.hpp), and the soak test (5 simulated
# minutes; the full hour is `make soak`, i.e. puppetry-soak --minutes 60).
set(_rel_libs)
if(TARGET puppetry::json)
  list(APPEND _rel_libs puppetry::json)
endif()
puppetry_add_test(NAME test_reliability SOURCES test_faults.cpp test_fuzz_regressions.cpp test_soak.cpp LIBS ${_rel_libs})

add_executable(puppetry-soak soak_main.cpp)
puppetry_use_compiled(puppetry-soak)
target_link_libraries(puppetry-soak PRIVATE puppetry::puppetry)
target_include_directories(puppetry-soak PRIVATE ${PUPPETRY_SOURCE_DIR}/examples)
target_compile_definitions(puppetry-soak PRIVATE PUPPETRY_DEFAULT_DATA="${PUPPETRY_DEFAULT_DATA}")
