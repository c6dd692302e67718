// puppetry-bench — the default recogniser's per-frame call (DESIGN.md item 6: HeadingFeatures,
// standardised + PCA space, k-NN over all training windows, per-part thresholds): push() of one
// tracker frame = features + projection + k-NN + voting + per-part distances.
#include <benchmark/benchmark.h>

#if __has_include(<puppetry/recognition/recogniser.hpp>) && __has_include(<puppetry/recognition/motion_database.hpp>)
#include "recogniser_fixture.hpp"

namespace {

namespace pb = puppetry_bench;

void BM_RecogniserPush(benchmark::State& state) {
  const pb::TrainedRecogniser& t = pb::trained_recogniser();
  puppetry::Recogniser<puppetry::BruteForceSearch> rec(t.model);
  const std::size_t n = t.replay.size();
  std::size_t k = 0;
  double time = 0.0;
  const double dt = 1.0 / t.model->rate;
  // Fill the window first: push() only searches once the window is full.
  for (int w = 0; w < rec.window_frames(); ++w, ++k, time += dt) {
    puppetry::TrackerFrame f = t.replay[k % n];
    f.time = time;
    rec.push(f);
  }
  long long mc = 0;
  for (auto _ : state) {
    puppetry::TrackerFrame f = t.replay[k % n];
    f.time = time;
    ++k;
    time += dt;
    const puppetry::Intention& i = rec.push(f);
    mc += i.mode != puppetry::Mode::DM;
    benchmark::DoNotOptimize(i.motion);
  }
  state.counters["windows"] = t.model->size();
  state.counters["dims"] = t.model->space.out_dims;
  state.counters["not_dm"] = static_cast<double>(mc) / static_cast<double>(state.iterations());
  state.SetLabel(t.source);
}
BENCHMARK(BM_RecogniserPush)->Unit(benchmark::kMicrosecond);

}  // namespace
#endif
