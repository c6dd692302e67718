// puppetry — exact k-nearest-neighbour search over per-window feature vectors by linear scan: the
// reference for FlannSearch and the zero-allocation engine (paper Sect. 4.4: "a nearest neighbor search [48]").
#pragma once

#include <puppetry/core/skeleton.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace puppetry {

// The kNN engine concept (BruteForceKnn, FlannSearch; the recogniser is a template over it):
//   int dimension() const;  int size() const;  const WindowLabel& label(int i) const;
//   int knn(const S* q, int k, int* indices, S* dist_sq);                 // over all vectors
//   int knn(const S* q, int k, int begin, int end, int* indices, S* dist_sq);  // over rows [begin, end)
// Results are written to caller-provided arrays of k entries, nearest first (squared L2
// distances); the return value is how many were found (< k when the range holds fewer, 0 when the
// query is not finite: a NaN or infinite query never reaches the index, the caller decides — e.g. DM).
// Engines hold no policy: no voting, no thresholds.

/// Where a database vector came from: its motion (class), clip, and the time in that clip of the
/// window's last frame (seconds). Free for the caller to fill; the engines only carry it.
struct WindowLabel {
  int motion = -1;
  int clip = -1;
  double time = 0.0;
};

namespace knn_detail {
/// Squared L2 distance with FLANN's L2 accumulation order (4 at a time), stopping early once it
/// exceeds `worst` (> 0). Same arithmetic as flann::L2, so exact FLANN and the linear scan report
/// the same distances.
template <class S>
inline S l2_squared(const S* a, const S* b, int n, S worst) {
  S result = S(0);
  int i = 0;
  for (; i + 3 < n; i += 4) {
    const S d0 = a[i] - b[i], d1 = a[i + 1] - b[i + 1], d2 = a[i + 2] - b[i + 2], d3 = a[i + 3] - b[i + 3];
    result += d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
    if (worst > S(0) && result > worst) return result;
  }
  for (; i < n; ++i) {
    const S d0 = a[i] - b[i];
    result += d0 * d0;
  }
  return result;
}

/// Inserts (d, index) into the sorted first `found` entries of k-capacity arrays; equal distances
/// keep the earlier insertion first. Returns the new count.
template <class S>
inline int insert_sorted(S d, int index, int k, int found, int* idx, S* dist) {
  if (found == k && !(d < dist[k - 1])) return found;
  int p = found < k ? found++ : k - 1;
  while (p > 0 && dist[p - 1] > d) {
    dist[p] = dist[p - 1];
    idx[p] = idx[p - 1];
    --p;
  }
  dist[p] = d;
  idx[p] = index;
  return found;
}

template <class S>
inline bool all_finite(const S* q, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(q[i])) return false;
  return true;
}
}  // namespace knn_detail

/// Exact kNN by linear scan over contiguous rows (row-major n × dim), with partial-distance early
/// exit. Ties: the lower row index first. No allocation per query; const, so thread-safe.
template <class S = float>
class BruteForceKnn {
 public:
  using Scalar = S;

  BruteForceKnn() = default;
  /// Copies `n` rows of `dim` values from `data` (row i = data[i*dim .. i*dim+dim)); labels
  /// empty or n entries. Throws puppetry::Error on bad sizes or non-finite data.
  BruteForceKnn(const S* data, int n, int dim, std::vector<WindowLabel> labels = {}) : dim_(dim), n_(n), labels_(std::move(labels)) {
    if (dim < 1 || n < 0) throw Error("BruteForceKnn: " + std::to_string(n) + " vectors of dimension " + std::to_string(dim));
    if (!labels_.empty() && static_cast<int>(labels_.size()) != n)
      throw Error("BruteForceKnn: " + std::to_string(labels_.size()) + " labels for " + std::to_string(n) + " vectors");
    data_.assign(data, data + static_cast<std::size_t>(n) * static_cast<std::size_t>(dim));
    for (std::size_t x = 0; x < data_.size(); ++x)
      if (!std::isfinite(data_[x]))
        throw Error("BruteForceKnn: vector " + std::to_string(x / dim) + " dimension " + std::to_string(x % dim) + " is not finite");
  }

  int dimension() const { return dim_; }
  int size() const { return n_; }
  const S* row(int i) const { return data_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim_); }
  bool has_labels() const { return !labels_.empty(); }
  const WindowLabel& label(int i) const { return labels_.at(static_cast<std::size_t>(i)); }
  const std::vector<WindowLabel>& labels() const { return labels_; }

  /// k nearest rows in [begin, end) (indices are global rows). See the engine concept above.
  int knn(const S* q, int k, int begin, int end, int* idx, S* dist) const {
    if (k <= 0 || begin < 0 || end > n_ || begin >= end) {
      if (k < 0 || begin < 0 || end > n_)
        throw Error("BruteForceKnn: range [" + std::to_string(begin) + ", " + std::to_string(end) + ") of " + std::to_string(n_) +
                    " vectors, k " + std::to_string(k));
      return 0;
    }
    if (!knn_detail::all_finite(q, dim_)) return 0;
    int found = 0;
    for (int i = begin; i < end; ++i) {
      const S worst = found == k ? dist[k - 1] : S(-1);
      const S d = knn_detail::l2_squared(row(i), q, dim_, worst);
      found = knn_detail::insert_sorted(d, i, k, found, idx, dist);
    }
    return found;
  }
  int knn(const S* q, int k, int* idx, S* dist) const { return knn(q, k, 0, n_, idx, dist); }
  /// As knn(), checking the query length first (puppetry::Error when it is not dimension()).
  int knn_checked(const S* q, int size, int k, int* idx, S* dist) const {
    if (size != dim_) throw Error("BruteForceKnn: query of " + std::to_string(size) + " values, the database has dimension " + std::to_string(dim_));
    return knn(q, k, idx, dist);
  }

 private:
  int dim_ = 0;
  int n_ = 0;
  std::vector<S> data_;
  std::vector<WindowLabel> labels_;
};

}  // namespace puppetry

// --- compiled unit (packaging): extern templates when puppetry::compiled is linked ---
#define PUPPETRY_EXTERN_KNN
#include <puppetry/detail/compiled.hpp>
