// Soak, shortened for the suite (issue 7): 5 simulated minutes (9000 frames at 30 Hz) of real
// clips with noise, jitter, dropouts and one fault a minute; every frame gives a valid pose,
// nothing non-finite, resident memory flat after the first minute. The full hour:
// `make soak` (puppetry-soak --minutes 60).
#include <catch2/catch.hpp>

#include "soak.hpp"

using namespace reliability;

TEST_CASE("soak: 5 simulated minutes, every frame a finite pose, memory flat", "[reliability][soak]") {
  const Rig rig = make_rig();
  const SoakResult r = soak(rig, 5.0);
  print(r);
  CHECK(r.frames >= 5 * 60 * 30 - 200);  // dropped-frame faults remove up to 90 frames each
  CHECK(r.updates == r.frames);
  CHECK(r.poses == r.updates);
  CHECK(r.non_finite == 0);
  CHECK(r.faults >= 5);
#if !defined(PUPPETRY_SANITIZE) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  // Resident memory may not grow after the first minute (the runtime loop allocates nothing
  // that lives; 2 MB of slack for the allocator's own bookkeeping).
  if (r.rss_start_kb > 0) CHECK(r.rss_end_kb - r.rss_start_kb < 2048);
#else
  // Under the sanitizers (PUPPETRY_SANITIZE: the ASan+UBSan tree, built with clang, which does not
  // define __SANITIZE_ADDRESS__) ASan's quarantine keeps freed blocks, so RSS says nothing about
  // the loop's memory; the Release run of this test checks it.
  WARN("RSS bound not checked under the sanitizers (ASan quarantine)");
#endif
}
