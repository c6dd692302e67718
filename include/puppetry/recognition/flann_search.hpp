// puppetry — FlannSearch: FLANN kd-tree / linear k-nearest-neighbour search over per-window feature
// vectors (paper Sect. 4.4: "a nearest neighbor search [48]"; DESIGN item 5). Link puppetry::flann.
#pragma once

#include <puppetry/core/skeleton.hpp>
#include <puppetry/recognition/knn_search.hpp>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_index.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/algorithms/linear_index.h>
#include <flann/util/random.h>
#include <flann/util/result_set.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace puppetry {

/// Which FLANN index to build.
enum class FlannIndexKind {
  kKdTreeSingle,  ///< flann::KDTreeSingleIndex: one kd-tree, exact search (eps = 0)
  kKdTree,        ///< flann::KDTreeIndex: randomized kd-trees; exact with checks = -1 (1 tree), else approximate
  kLinear,        ///< flann::LinearIndex: linear scan inside FLANN
};

/// FLANN settings. exact(): KDTreeSingleIndex, eps 0 — returns the true k nearest neighbours.
/// approximate(trees, checks): `trees` randomized kd-trees, at most `checks` leaves visited.
struct FlannOptions {
  FlannIndexKind kind = FlannIndexKind::kKdTreeSingle;
  int leaf_max_size = 10;  ///< kKdTreeSingle
  int trees = 1;           ///< kKdTree
  int checks = flann::FLANN_CHECKS_UNLIMITED;  ///< kKdTree: -1 = unlimited (exact, needs trees = 1)
  float eps = 0.0f;        ///< kd-tree pruning slack (0 = exact)
  /// std::srand(seed) before building randomized trees (FLANN's rand_int). Not enough for
  /// reproducible trees: FLANN 1.9.2 also shuffles with std::random_device (kdtree_index.h:269),
  /// so approximate results (not exact ones) vary slightly from build to build.
  unsigned seed = 20170401u;

  static FlannOptions exact() { return {}; }
  static FlannOptions exact_linear() {
    FlannOptions o;
    o.kind = FlannIndexKind::kLinear;
    return o;
  }
  static FlannOptions approximate(int trees = 4, int checks = 64) {
    FlannOptions o;
    o.kind = FlannIndexKind::kKdTree;
    o.trees = trees;
    o.checks = checks;
    return o;
  }
  bool is_exact() const {
    return eps == 0.0f && (kind != FlannIndexKind::kKdTree || (checks == flann::FLANN_CHECKS_UNLIMITED && trees == 1));
  }
};

/// kNN over a fixed set of vectors (row-major n × dim, copied at construction) with FLANN, and
/// optionally one more index per partition (contiguous row ranges, e.g. the rows of each motion),
/// so knn(q, k, begin, end, ...) works for the whole set and for each partition. Implements the
/// kNN engine concept of knn_search.hpp. Policy-free: no voting, no thresholds.
///
/// Allocation: queries do not go through flann::Index::knnSearch (which builds a result set and
/// flann::Matrix wrappers per call); they call the index's findNeighbors with a result set that
/// writes straight into the caller's arrays. What FLANN 1.9.2 itself still allocates per query
/// (measured by tests/recognition/test_flann.cpp with a counting operator new):
///   kKdTreeSingle: 1 allocation (kdtree_single_index.h findNeighbors: std::vector<float>(dim));
///   kKdTree, checks = -1 (exact, getExactNeighbors): 0;
///   kKdTree, checks >= 0 (approximate, getNeighbors): 3 — a Heap (object + its vector reserved
///     to the index size) and a DynamicBitset of the index size, i.e. O(n) memory per query;
///   kLinear: 0.
/// For zero allocation with exact results use kKdTree with checks = -1 or kLinear, or BruteForceKnn.
/// Not thread-safe for concurrent queries only because FLANN's approximate search is not
/// documented as such; the exact paths are const.
template <class S = float>
class FlannSearch {
 public:
  using Scalar = S;
  using Distance = flann::L2<S>;
  using Index = flann::NNIndex<Distance>;

  /// `partition_bounds` (optional): ascending row indices b_0 = 0 < b_1 < ... < b_P = n; partition p
  /// is rows [b_p, b_{p+1}). Throws puppetry::Error on bad sizes, non-finite data, bad bounds or
  /// options (e.g. unlimited checks with several trees).
  FlannSearch(const S* data, int n, int dim, std::vector<WindowLabel> labels = {}, FlannOptions options = {},
              std::vector<int> partition_bounds = {})
      : dim_(dim), n_(n), options_(options), labels_(std::move(labels)), bounds_(std::move(partition_bounds)) {
    if (dim < 1 || n < 1) throw Error("FlannSearch: " + std::to_string(n) + " vectors of dimension " + std::to_string(dim) + " (need >= 1 of each)");
    if (!labels_.empty() && static_cast<int>(labels_.size()) != n)
      throw Error("FlannSearch: " + std::to_string(labels_.size()) + " labels for " + std::to_string(n) + " vectors");
    if (options_.kind == FlannIndexKind::kKdTree && options_.checks == flann::FLANN_CHECKS_UNLIMITED && options_.trees != 1)
      throw Error("FlannSearch: exact kd-tree search (checks = -1) uses one tree, not " + std::to_string(options_.trees));
    if (options_.trees < 1 || options_.leaf_max_size < 1 || options_.eps < 0.0f || (options_.checks < 1 && options_.checks != flann::FLANN_CHECKS_UNLIMITED))
      throw Error("FlannSearch: bad options (trees " + std::to_string(options_.trees) + ", leaf " + std::to_string(options_.leaf_max_size) + ", checks " +
                  std::to_string(options_.checks) + ")");
    data_.assign(data, data + static_cast<std::size_t>(n) * static_cast<std::size_t>(dim));
    for (std::size_t x = 0; x < data_.size(); ++x)
      if (!std::isfinite(data_[x]))
        throw Error("FlannSearch: vector " + std::to_string(x / dim) + " dimension " + std::to_string(x % dim) + " is not finite");
    if (!bounds_.empty()) {
      if (bounds_.front() != 0 || bounds_.back() != n) throw Error("FlannSearch: partition bounds must start at 0 and end at " + std::to_string(n));
      for (std::size_t p = 1; p < bounds_.size(); ++p)
        if (bounds_[p] <= bounds_[p - 1]) throw Error("FlannSearch: partition bounds not strictly ascending at " + std::to_string(p));
    }
    all_ = build(0, n);
    for (std::size_t p = 0; p + 1 < bounds_.size(); ++p) parts_.push_back(build(bounds_[p], bounds_[p + 1]));
    params_.checks = options_.checks;
    params_.eps = options_.eps;
    params_.sorted = true;
    params_.cores = 1;
  }

  FlannSearch(const FlannSearch&) = delete;
  FlannSearch& operator=(const FlannSearch&) = delete;
  FlannSearch(FlannSearch&&) = default;  // the row buffer moves with its indices
  FlannSearch& operator=(FlannSearch&&) = default;

  int dimension() const { return dim_; }
  int size() const { return n_; }
  int partitions() const { return static_cast<int>(parts_.size()); }
  const FlannOptions& options() const { return options_; }
  bool has_labels() const { return !labels_.empty(); }
  const WindowLabel& label(int i) const { return labels_.at(static_cast<std::size_t>(i)); }
  const S* row(int i) const { return data_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(dim_); }

  /// k nearest over all vectors (nearest first, squared L2). Returns the count found; 0 for a
  /// non-finite query. No allocation in this wrapper (see the class comment for FLANN's own).
  int knn(const S* q, int k, int* idx, S* dist) const { return knn(q, k, 0, n_, idx, dist); }

  /// k nearest in rows [begin, end), which must be the whole set or one partition (else
  /// puppetry::Error). Indices are global rows.
  int knn(const S* q, int k, int begin, int end, int* idx, S* dist) const {
    if (k < 0) throw Error("FlannSearch: k = " + std::to_string(k));
    const Index* index = nullptr;
    if (begin == 0 && end == n_) {
      index = all_.get();
    } else {
      for (std::size_t p = 0; p + 1 < bounds_.size(); ++p)
        if (bounds_[p] == begin && bounds_[p + 1] == end) index = parts_[p].get();
      if (!index)
        throw Error("FlannSearch: rows [" + std::to_string(begin) + ", " + std::to_string(end) + ") are neither the whole set nor a partition");
    }
    if (k == 0 || !knn_detail::all_finite(q, dim_)) return 0;
    Results rs(k, begin, idx, dist);
    index->findNeighbors(rs, q, params_);
    return rs.found;
  }

  /// As knn(), checking the query length first (puppetry::Error when it is not dimension()).
  int knn_checked(const S* q, int size, int k, int* idx, S* dist) const {
    if (size != dim_) throw Error("FlannSearch: query of " + std::to_string(size) + " values, the index has dimension " + std::to_string(dim_));
    return knn(q, k, idx, dist);
  }

 private:
  /// A FLANN result set over caller storage (same acceptance rule as flann::KNNSimpleResultSet).
  struct Results : flann::ResultSet<S> {
    int k, offset, found = 0;
    int* idx;
    S* dist;
    Results(int k_, int offset_, int* i, S* d) : k(k_), offset(offset_), idx(i), dist(d) {}
    bool full() const override { return found == k; }
    S worstDist() const override { return found == k ? dist[k - 1] : std::numeric_limits<S>::max(); }
    void addPoint(S d, size_t index) override { found = knn_detail::insert_sorted(d, static_cast<int>(index) + offset, k, found, idx, dist); }
  };

  std::unique_ptr<Index> build(int begin, int end) {
    flann::Matrix<S> m(data_.data() + static_cast<std::size_t>(begin) * static_cast<std::size_t>(dim_), static_cast<std::size_t>(end - begin),
                       static_cast<std::size_t>(dim_));
    std::unique_ptr<Index> index;
    switch (options_.kind) {
      case FlannIndexKind::kKdTreeSingle:
        index = std::make_unique<flann::KDTreeSingleIndex<Distance>>(m, flann::KDTreeSingleIndexParams(options_.leaf_max_size, true));
        break;
      case FlannIndexKind::kKdTree:
        flann::seed_random(options_.seed);
        index = std::make_unique<flann::KDTreeIndex<Distance>>(m, flann::KDTreeIndexParams(options_.trees));
        break;
      case FlannIndexKind::kLinear:
        index = std::make_unique<flann::LinearIndex<Distance>>(m, flann::LinearIndexParams());
        break;
    }
    index->buildIndex();
    return index;
  }

  int dim_ = 0;
  int n_ = 0;
  FlannOptions options_;
  std::vector<WindowLabel> labels_;
  std::vector<int> bounds_;
  std::vector<S> data_;
  std::unique_ptr<Index> all_;
  std::vector<std::unique_ptr<Index>> parts_;
  flann::SearchParams params_;
};

}  // namespace puppetry
