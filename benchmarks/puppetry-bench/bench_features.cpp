// puppetry-bench — feature extraction for one window (paper Eq. 1-2 and the default recogniser's
// richer heading-frame set, DESIGN.md items 1 and 6): 15 tracker joints and 31 (the full CMU
// skeleton), windows of 8 frames (256 ms at 30 Hz) and 31 frames (256 ms at 120 Hz).
#include <synthetic_frames.hpp>  // tests/support

#include <benchmark/benchmark.h>

#if __has_include(<puppetry/recognition/paper/features.hpp>)
#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/paper/features.hpp>
#include <vector>

namespace {

puppetry::FeatureWindow filled_window(int frames, int joints, double rate_hz) {
  puppetry::FeatureWindow w(frames);
  for (int k = 0; k < frames; ++k) w.push(puppetry_support::synthetic_frame(k, joints, rate_hz));
  return w;
}

/// PaperFeatures<float>: 15 joints = the TrackerJoints (root: hip midpoint); 31 = every joint of
/// a 31-joint frame (root: joint 0, as for a CMU skeleton through skeleton_identity_map()).
void BM_PaperFeatures(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const puppetry::PaperFeatures<float> fs =
      joints == puppetry::kTrackerJointCount ? puppetry::PaperFeatures<float>() : puppetry::PaperFeatures<float>::all_joints(joints, 0);
  const puppetry::FeatureWindow w = filled_window(frames, joints, frames > 8 ? 120.0 : 30.0);
  std::vector<float> out(static_cast<std::size_t>(fs.dimension()));
  for (auto _ : state) {
    const puppetry::JointMask valid = fs.compute(w, out.data());
    benchmark::DoNotOptimize(valid);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["dims"] = fs.dimension();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PaperFeatures)->ArgNames({"joints", "frames"})->ArgsProduct({{15, 31}, {8, 31}})->Unit(benchmark::kNanosecond);

}  // namespace
#endif

#if __has_include(<puppetry/recognition/heading_features.hpp>)
#include <puppetry/recognition/heading_features.hpp>

namespace {

/// HeadingFeatures (default recogniser): defined on the 15 TrackerJoints only, so only joints:15.
void BM_HeadingFeatures(benchmark::State& state) {
  const int joints = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const int parts = static_cast<int>(state.range(2));
  const double rate = frames > 8 ? 120.0 : 30.0;
  const puppetry::HeadingFeatures fs(parts);
  puppetry::FeatureWindow w(frames);
  for (int k = 0; k < frames; ++k) w.push(puppetry_support::synthetic_frame(k, joints, rate));
  std::vector<double> out(static_cast<std::size_t>(fs.dims()));
  for (auto _ : state) {
    fs.compute(w, rate, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["dims"] = fs.dims();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HeadingFeatures)->ArgNames({"joints", "frames", "parts"})->ArgsProduct({{15}, {8, 31}, {1, 2}})->Unit(benchmark::kNanosecond);

}  // namespace
#endif
