// puppetry-bench — the default recogniser's per-frame call (DESIGN.md item 6: HeadingFeatures,
// standardised + PCA space, k-NN over all training windows, per-part thresholds): push() of one
// tracker frame = features + projection + k-NN + voting + per-part distances.
#include <benchmark/benchmark.h>

#if __has_include(<puppetry/recognition/recogniser.hpp>) && __has_include(<puppetry/recognition/motion_database.hpp>)
#include "recogniser_fixture.hpp"

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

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

/// Bit-identity check of the default recogniser's decisions (issue 12 item 4: kernels must not
/// change a decision): trains as above (all windows) and on the even clips only, replays every
/// database clip's tracker frames clean, with 3 mm joint noise and with the right arm taken from
/// another clip, and hashes (FNV-1a) every Intention field and the six part distances of every
/// frame. The label gives the hash: equal before and after a change = the same decisions, bit
/// for bit. One iteration (`--benchmark_filter=BM_RecogniserReplayHash`); not a timing.
void BM_RecogniserReplayHash(benchmark::State& state) {
  using namespace puppetry;
  const pb::TrainedRecogniser& t = pb::trained_recogniser();
  const auto& db = *t.db;
  std::vector<int> half;
  for (std::size_t w = 0; w < db.windows.size(); ++w)
    if (db.windows[w].clip % 2 == 0) half.push_back(static_cast<int>(w));
  const auto half_model = std::make_shared<const RecogniserModel>(train_recogniser(db, half, RecogniserConfig()));
  std::vector<TrackerFrame> replay;
  for (const auto& c : db.clips)
    for (const auto& f : c.frames) {
      replay.push_back(f);
      replay.back().time = static_cast<double>(replay.size() - 1) / db.rate;
    }
  const int n = static_cast<int>(replay.size());
  auto fnv = [](std::uint64_t h, const void* p, std::size_t len) {
    const unsigned char* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < len; ++i) h = (h ^ c[i]) * 1099511628211ull;
    return h;
  };
  std::uint64_t total = 1469598103934665603ull;
  long long modes[3] = {0, 0, 0};
  for (auto _ : state) {
    total = 1469598103934665603ull;
    modes[0] = modes[1] = modes[2] = 0;
    for (int mi = 0; mi < 2; ++mi)
      for (int variant = 0; variant < 3; ++variant) {
        Recogniser<BruteForceSearch> rec(mi == 0 ? t.model : half_model);
        std::uint64_t h = 1469598103934665603ull;
        std::uint32_t lcg = 12345u;
        for (int i = 0; i < n; ++i) {
          TrackerFrame f = replay[static_cast<std::size_t>(i)];
          if (variant == 1)
            for (int j = 0; j < kTrackerJointCount; ++j)
              for (int a = 0; a < 3; ++a) {
                lcg = lcg * 1664525u + 1013904223u;
                f.position[j][a] += 0.003 * ((lcg >> 8) / double(1u << 24) - 0.5) * 2.0;
              }
          if (variant == 2) {
            const TrackerFrame& g = replay[static_cast<std::size_t>((i + n / 3) % n)];
            for (int j : {kRightShoulder, kRightElbow, kRightHand}) f.position[j] = g.position[j] - g.position[kTorso] + f.position[kTorso];
          }
          const Intention& o = rec.push(f);
          ++modes[static_cast<int>(o.mode)];
          h = fnv(h, &o.mode, sizeof o.mode);
          h = fnv(h, &o.motion, sizeof o.motion);
          h = fnv(h, &o.combination, sizeof o.combination);
          h = fnv(h, &o.g_mc, sizeof o.g_mc);
          h = fnv(h, &o.g_u, sizeof o.g_u);
          h = fnv(h, &o.user_parts, sizeof o.user_parts);
          h = fnv(h, &o.clip, sizeof o.clip);
          h = fnv(h, &o.clip_time, sizeof o.clip_time);
          h = fnv(h, &o.db_clip, sizeof o.db_clip);
          h = fnv(h, &o.db_clip_time, sizeof o.db_clip_time);
          h = fnv(h, &o.distance, sizeof o.distance);
          h = fnv(h, rec.part_distances(), sizeof(double) * kBodyPartCount);
        }
        total = fnv(total, &h, sizeof h);
      }
  }
  char label[160];
  std::snprintf(label, sizeof label, "hash %016llx over %d frames (DM %lld MC %lld HC %lld), %s", static_cast<unsigned long long>(total), 6 * n,
                modes[0], modes[1], modes[2], t.source.c_str());
  state.SetLabel(label);
}
BENCHMARK(BM_RecogniserReplayHash)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
#endif
