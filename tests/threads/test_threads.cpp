// Sharing (issue 7): the trained recogniser model (database windows, feature space, thresholds,
// search data), the motion library's clips and the character skeleton are immutable after
// construction and safe to share: N controllers in N threads over one model give exactly the
// results of one thread. Its own executable so the ThreadSanitizer tree (tests/sanitize) builds
// only this.
#include <catch2/catch.hpp>

#include "../reliability/faults.hpp"
#include "../reliability/rig.hpp"

#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

using namespace reliability;

namespace {

/// FNV-1a over every pose value, mode and motion of a run: equal hashes = identical output.
struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(double v) { add(&v, sizeof v); }
};

std::uint64_t run(const Rig& rig, int stream, double seconds) {
  SimulatorOptions o;
  o.duration = seconds;
  o.loop = true;
  o.in_place = true;
  o.noise = 0.005;
  o.seed = static_cast<std::uint64_t>(stream + 1);
  PerformerSimulator sim(rig.performer[static_cast<std::size_t>(stream) % rig.performer.size()], o);
  FaultSpan s;
  s.fault = Fault::kLimbLost;
  s.begin = 2.0;
  s.end = 3.0;
  s.joints = right_arm();
  FaultInjector<PerformerSimulator> in(sim, {s});
  auto ctl = rig.controller();
  Hash h;
  TrackerFrame f;
  while (in.next(f)) {
    const CharacterState& st = ctl->update(f, 1.0 / 30.0);
    h.add(st.pose.root.data(), sizeof(double) * 3);
    for (const auto& q : st.pose.local) h.add(q.coeffs().data(), sizeof(double) * 4);
    h.add(static_cast<double>(st.mode));
    h.add(static_cast<double>(st.motion));
  }
  return h.h;
}

}  // namespace

TEST_CASE("threads: N controllers over one shared model give the single-thread results", "[threads]") {
  const Rig rig = make_rig();
#if defined(__SANITIZE_THREAD__)
  const double seconds = 4.0;
#else
  const double seconds = 8.0;
#endif
  const int N = 4;
  std::vector<std::uint64_t> single(N), multi(N), same(N);
  for (int i = 0; i < N; ++i) single[i] = run(rig, i, seconds);
  // Different streams in parallel, then the same stream in every thread.
  {
    std::vector<std::thread> ts;
    for (int i = 0; i < N; ++i) ts.emplace_back([&, i] { multi[i] = run(rig, i, seconds); });
    for (auto& t : ts) t.join();
  }
  {
    std::vector<std::thread> ts;
    for (int i = 0; i < N; ++i) ts.emplace_back([&, i] { same[i] = run(rig, 0, seconds); });
    for (auto& t : ts) t.join();
  }
  for (int i = 0; i < N; ++i) {
    CHECK(multi[i] == single[i]);
    CHECK(same[i] == single[0]);
  }
}

TEST_CASE("threads: recognisers share one model while searching concurrently", "[threads]") {
  const Rig rig = make_rig();
  const int N = 4, frames = 200;
  auto intentions = [&](int seed) {
    SimulatorOptions o;
    o.duration = frames / 30.0;
    o.in_place = true;
    o.noise = 0.01;
    o.seed = static_cast<std::uint64_t>(seed);
    PerformerSimulator sim(rig.performer[1 % rig.performer.size()], o);
    Recogniser<> r(rig.model);
    Hash h;
    TrackerFrame f;
    while (sim.next(f)) {
      const Intention& it = r.push(f);
      h.add(static_cast<double>(it.mode));
      h.add(static_cast<double>(it.motion));
      h.add(it.distance);
    }
    return h.h;
  };
  const std::uint64_t want = intentions(7);
  std::vector<std::uint64_t> got(N);
  std::vector<std::thread> ts;
  for (int i = 0; i < N; ++i) ts.emplace_back([&, i] { got[i] = intentions(7); });
  for (auto& t : ts) t.join();
  for (int i = 0; i < N; ++i) CHECK(got[i] == want);
  CHECK(rig.model.use_count() == 1);  // every recogniser released its share
}
