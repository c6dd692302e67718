// puppetry-bench — the motion clips of the per-frame cases (recogniser, controller update), loaded
// once through the ASF/AMC adapter: the real CMU clips (../shared/data/cmu, PUPPETRY_DATA) when
// present, else the project's own demo material (data/demo, same INDEX.tsv format, procedurally
// authored, not CMU data). Null when neither is there. `source` says which was used.
#pragma once

#include "bench_data.hpp"

#include <puppetry/core/clip.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#if __has_include(<adapters/asf/clip_index.hpp>)
#include <adapters/asf/clip_index.hpp>
#define PUPPETRY_BENCH_HAVE_ASF 1

namespace puppetry_bench {

struct CmuData {
  std::string source;  ///< "CMU (47 clips)" or "data/demo (27 clips, project-authored)"
  std::vector<puppetry::asf::IndexRow> rows;
  std::vector<puppetry::Clip> clips;  ///< one per row, at the row's fps (120 Hz)
};

inline const CmuData* cmu_data() {
  static const std::unique_ptr<CmuData> d = []() -> std::unique_ptr<CmuData> {
    const std::filesystem::path demo = std::filesystem::path(PUPPETRY_SOURCE_DIR) / "data" / "demo";
    const bool cmu = !cmu_dir().empty();
    if (!cmu && !std::filesystem::exists(demo / "INDEX.tsv")) return nullptr;
    auto r = std::make_unique<CmuData>();
    r->rows = puppetry::asf::read_clip_index(((cmu ? cmu_dir() : demo) / "INDEX.tsv").string());
    r->source = cmu ? "CMU (" + std::to_string(r->rows.size()) + " clips)"
                    : "data/demo (" + std::to_string(r->rows.size()) + " clips, project-authored)";
    puppetry::asf::ClipLoader loader;
    for (const auto& row : r->rows) r->clips.push_back(loader.load(row));
    if (r->rows.empty()) return nullptr;
    return r;
  }();
  return d.get();
}

}  // namespace puppetry_bench
#endif
