// puppetry tests — the allocation counter of alloc_hook.hpp without the replaced allocators:
// include this from any file of a test executable whose one other TU includes <alloc_hook.hpp>
// (the executable that counts; ARCHITECTURE.md "runtime (per frame): no heap allocation").
#pragma once

#include <atomic>

namespace alloc_hook {
inline std::atomic<long long> g_count{0};  // constant-initialised: usable before main()
inline long long allocation_count() { return g_count.load(std::memory_order_relaxed); }
inline void note() { g_count.fetch_add(1, std::memory_order_relaxed); }

/// Allocations per call of f, averaged over `reps` calls after one warm-up call.
template <class F>
double allocations_per_call(F&& f, int reps = 100) {
  f();
  const long long before = allocation_count();
  for (int r = 0; r < reps; ++r) f();
  return double(allocation_count() - before) / reps;
}
}  // namespace alloc_hook

/// Allocations made while running `f` (call it once before, as warm-up, when it may grow
/// buffers on first use).
template <class F>
long long allocations_during(F&& f) {
  const long long before = alloc_hook::allocation_count();
  f();
  return alloc_hook::allocation_count() - before;
}
