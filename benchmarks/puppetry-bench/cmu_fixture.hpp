// puppetry-bench — the real CMU clips (../shared/data/cmu, PUPPETRY_DATA) loaded once through the
// ASF/AMC adapter, for the per-frame cases (recogniser, controller update). Null when absent.
#pragma once

#include "bench_data.hpp"

#include <puppetry/clip.hpp>

#include <memory>
#include <string>
#include <vector>

#if __has_include(<adapters/asf/clip_index.hpp>)
#include <adapters/asf/clip_index.hpp>
#define PUPPETRY_BENCH_HAVE_ASF 1

namespace puppetry_bench {

struct CmuData {
  std::vector<puppetry::asf::IndexRow> rows;
  std::vector<puppetry::Clip> clips;  ///< one per row, at the row's fps (120 Hz)
};

inline const CmuData* cmu_data() {
  static const std::unique_ptr<CmuData> d = []() -> std::unique_ptr<CmuData> {
    if (cmu_dir().empty()) return nullptr;
    auto r = std::make_unique<CmuData>();
    r->rows = puppetry::asf::read_clip_index((cmu_dir() / "INDEX.tsv").string());
    puppetry::asf::ClipLoader loader;
    for (const auto& row : r->rows) r->clips.push_back(loader.load(row));
    if (r->rows.empty()) return nullptr;
    return r;
  }();
  return d.get();
}

}  // namespace puppetry_bench
#endif
