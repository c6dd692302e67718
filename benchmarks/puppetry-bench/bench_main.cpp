// puppetry-bench — entry point. Cases live in bench_*.cpp; see docs/benchmarks.md.
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
