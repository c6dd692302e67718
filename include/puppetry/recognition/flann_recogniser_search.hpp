// puppetry — FLANN-backed search for the default Recogniser (DESIGN.md item 5: "a FLANN-backed
// search (kd-tree over per-window feature vectors of the whole clip database)"): FlannSearch over
// the model's projected windows, one partition per motion. Link puppetry::flann.
#pragma once

#include <puppetry/recognition/flann_search.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <memory>
#include <vector>

namespace puppetry {

/// Recogniser<FlannRecogniserSearch>: same results as BruteForceSearch with the default exact
/// options (kd-tree, checks = -1); approximate options trade recall for speed.
struct FlannRecogniserSearch {
  std::shared_ptr<FlannSearch<float>> index;

  /// FlannSearch's defaults (a value: no shared mutable state).
  static FlannOptions default_options() { return FlannOptions{}; }

  FlannRecogniserSearch() = default;
  explicit FlannRecogniserSearch(const RecogniserModel& m, FlannOptions options = default_options()) {
    std::vector<int> bounds = {0};
    for (int c = 0; c < m.motion_count(); ++c)
      if (m.class_end[c] > m.class_begin[c] && m.class_end[c] > bounds.back()) bounds.push_back(m.class_end[c]);
    // Y is out_dims x n column-major: each window's vector is contiguous, i.e. row-major n x dims.
    index = std::make_shared<FlannSearch<float>>(m.Y.data(), m.size(), static_cast<int>(m.Y.rows()), std::vector<WindowLabel>{},
                                                 options, bounds);
  }

  static const char* name() { return "flann"; }

  int knn(const float* q, int k, int begin, int end, int* idx, float* d) { return index->knn(q, k, begin, end, idx, d); }
};

}  // namespace puppetry
