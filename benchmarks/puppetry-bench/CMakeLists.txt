# puppetry-bench: the Google Benchmark suite (issue 6). `make bench` runs it through
# scripts/run-bench.sh, which writes BUILD/bench/bench.json and the Fig. 8 picture/table.
# Cases whose component header is not in the tree yet are compiled out (__has_include).
add_executable(puppetry-bench
  bench_main.cpp
  bench_search.cpp
  bench_features.cpp
  bench_flann.cpp
  bench_update.cpp
  bench_asf.cpp
  bench_recogniser.cpp)
target_link_libraries(puppetry-bench PRIVATE puppetry::puppetry benchmark::benchmark)
puppetry_use_compiled(puppetry-bench)
# One unity translation unit (as the test executables): the library's inline code compiled once.
set_target_properties(puppetry-bench PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
if(TARGET puppetry::flann)
  target_link_libraries(puppetry-bench PRIVATE puppetry::flann)
  target_compile_definitions(puppetry-bench PRIVATE PUPPETRY_BENCH_HAVE_FLANN=1)
endif()
if(TARGET puppetry::json)
  target_link_libraries(puppetry-bench PRIVATE puppetry::json)
  target_compile_definitions(puppetry-bench PRIVATE PUPPETRY_BENCH_HAVE_JSON=1)
endif()
# tests/support: synthetic_frames.hpp, the frame generator shared with tests/alloc.
target_include_directories(puppetry-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PUPPETRY_SOURCE_DIR}/examples ${PUPPETRY_SOURCE_DIR}/tests/support)
target_compile_definitions(puppetry-bench PRIVATE
  PUPPETRY_SOURCE_DIR="${PUPPETRY_SOURCE_DIR}"
  PUPPETRY_DEFAULT_DATA="${PUPPETRY_DEFAULT_DATA}")
if(NOT MSVC)
  target_compile_options(puppetry-bench PRIVATE -Wall -Wextra)
endif()
