// Test support: counts global operator new calls while enabled (replaced in alloc_counter.cpp,
// for the test_recognition binary only).
#pragma once

namespace puppetry_rec_test {
void alloc_count_begin();
long alloc_count_end();  ///< allocations since alloc_count_begin()

/// Allocations per call of f, averaged over `reps` calls after one warm-up call.
template <class F>
double allocations_per_call(F&& f, int reps = 100) {
  f();
  alloc_count_begin();
  for (int r = 0; r < reps; ++r) f();
  return double(alloc_count_end()) / reps;
}
}  // namespace puppetry_rec_test
