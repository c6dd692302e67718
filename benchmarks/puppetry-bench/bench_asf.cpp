// puppetry-bench — ASF/AMC parsing throughput (MB/s) on a real CMU clip (the offline loader of
// paper Sect. 6.1: "represented in acclaim skeleton file (ASF) format"), from memory so the
// disk is not measured. Skips with a message when ../shared/data/cmu (PUPPETRY_DATA) is absent.
#include "bench_data.hpp"

#include <benchmark/benchmark.h>

#if __has_include(<adapters/asf/asf.hpp>)
#include <adapters/asf/asf.hpp>

#include <fstream>
#include <sstream>

namespace {

namespace pb = puppetry_bench;
namespace asf = puppetry::asf;

struct AsfData {
  std::string asf_path, amc_path, asf_text, amc_text;
  std::unique_ptr<asf::Asf> skeleton;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Subject 16's ASF and its walk 16_15 (471 frames at 120 Hz), else the first AMC of subject 16.
const AsfData* asf_data() {
  static const std::unique_ptr<AsfData> d = []() -> std::unique_ptr<AsfData> {
    const auto cmu = pb::cmu_dir();
    if (cmu.empty()) return nullptr;
    auto r = std::make_unique<AsfData>();
    const auto asf_path = cmu / "16" / "16.asf";
    auto amc_path = cmu / "16" / "16_15.amc";
    if (!std::filesystem::exists(asf_path)) return nullptr;
    if (!std::filesystem::exists(amc_path)) {
      for (const auto& e : std::filesystem::directory_iterator(cmu / "16"))
        if (e.path().extension() == ".amc") { amc_path = e.path(); break; }
    }
    r->asf_path = asf_path.string();
    r->amc_path = amc_path.string();
    r->asf_text = slurp(asf_path);
    r->amc_text = slurp(amc_path);
    r->skeleton = std::make_unique<asf::Asf>(asf::parse_asf_text(r->asf_text, r->asf_path));
    return r;
  }();
  return d.get();
}

void BM_AsfParse(benchmark::State& state) {
  const AsfData* d = asf_data();
  if (!d) { state.SkipWithError(pb::no_data_message("CMU ASF/AMC data").c_str()); return; }
  for (auto _ : state) {
    asf::Asf a = asf::parse_asf_text(d->asf_text, d->asf_path);
    benchmark::DoNotOptimize(a.channel_count);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(d->asf_text.size()));
  state.SetLabel(std::filesystem::path(d->asf_path).filename().string());
}
BENCHMARK(BM_AsfParse)->Unit(benchmark::kMicrosecond);

/// AMC text -> numbers (parse_amc_values).
void BM_AmcParseValues(benchmark::State& state) {
  const AsfData* d = asf_data();
  if (!d) { state.SkipWithError(pb::no_data_message("CMU ASF/AMC data").c_str()); return; }
  std::size_t frames = 0;
  for (auto _ : state) {
    asf::AmcMotion m = asf::parse_amc_values(*d->skeleton, d->amc_text, d->amc_path);
    frames = m.frames.size();
    benchmark::DoNotOptimize(m.frames.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(d->amc_text.size()));
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["file_kB"] = d->amc_text.size() / 1024.0;
  state.SetLabel(std::filesystem::path(d->amc_path).filename().string());
}
BENCHMARK(BM_AmcParseValues)->Unit(benchmark::kMicrosecond);

/// AMC text -> Clip (parse + poses: what read_amc does after reading the file).
void BM_AmcToClip(benchmark::State& state) {
  const AsfData* d = asf_data();
  if (!d) { state.SkipWithError(pb::no_data_message("CMU ASF/AMC data").c_str()); return; }
  for (auto _ : state) {
    const asf::AmcMotion m = asf::parse_amc_values(*d->skeleton, d->amc_text, d->amc_path);
    puppetry::Clip c = asf::to_clip(*d->skeleton, m, 120.0, "clip");
    benchmark::DoNotOptimize(c.frames.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(d->amc_text.size()));
  state.SetLabel(std::filesystem::path(d->amc_path).filename().string());
}
BENCHMARK(BM_AmcToClip)->Unit(benchmark::kMicrosecond);

}  // namespace
#endif
