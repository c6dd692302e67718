// BruteForceSearch (the default recogniser's exact k-NN, issue 12 item 4 speed): block pruning
// and score reuse give exactly the k smallest squared distances of a full sort, ties in column
// order, over any column range, for repeated and changed queries, with duplicate columns.
#include <catch2/catch.hpp>

#include <puppetry/recognition/recogniser.hpp>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

using namespace puppetry;

TEST_CASE("BruteForceSearch equals a full sort of the squared distances (ties in column order)", "[search][speed]") {
  std::mt19937 rng(12);
  std::normal_distribution<float> g(0.0f, 1.0f);
  RecogniserModel M;
  const int n = 2000, dims = 16;
  M.Y.resize(dims, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < dims; ++r) M.Y(r, i) = g(rng);
  for (int i = 100; i < 140; ++i) M.Y.col(i) = M.Y.col(i + 700);  // duplicate columns: tied distances
  M.ynorm = M.Y.colwise().squaredNorm().transpose();
  M.label.assign(static_cast<std::size_t>(n), 0);
  BruteForceSearch search(M);
  std::vector<float> q(dims);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    if (trial % 4 == 0)
      for (int r = 0; r < dims; ++r) q[static_cast<std::size_t>(r)] = trial % 8 == 0 ? M.Y(r, 120) : g(rng);  // some queries on a duplicate
    const int begin = (trial % 3 == 0) ? 0 : static_cast<int>(rng() % 1500);
    const int end = (trial % 3 == 0) ? n : std::min(n, begin + 5 + static_cast<int>(rng() % 600));
    for (int k : {1, 9, 16, 32}) {
      std::vector<int> idx(static_cast<std::size_t>(k));
      std::vector<float> d(static_cast<std::size_t>(k));
      const int found = search.knn(q.data(), k, begin, end, idx.data(), d.data());
      // reference: the same score formula, a stable sort by (score, column)
      Eigen::Map<const Eigen::VectorXf> Q(q.data(), dims);
      std::vector<float> v(static_cast<std::size_t>(end - begin));
      for (int i = begin; i < end; ++i) {
        const float s = M.ynorm[i] - 2.0f * M.Y.col(i).dot(Q) + Q.squaredNorm();
        v[static_cast<std::size_t>(i - begin)] = s < 0 ? 0.0f : s;
      }
      std::vector<int> order(v.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[static_cast<std::size_t>(a)] < v[static_cast<std::size_t>(b)]; });
      REQUIRE(found == std::min(k, end - begin));
      for (int a = 0; a < found; ++a) {
        // the GEMV may round a score differently from the reference dot product: compare the
        // distances to rounding, and the columns where the reference has no near-tie
        CHECK(d[static_cast<std::size_t>(a)] == Approx(v[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])]).epsilon(1e-4).margin(1e-4));
        const bool tie_near = a + 1 < static_cast<int>(order.size()) &&
                              std::abs(v[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])] - v[static_cast<std::size_t>(order[static_cast<std::size_t>(a) + 1])]) < 1e-3f;
        const bool tie_prev = a > 0 && std::abs(v[static_cast<std::size_t>(order[static_cast<std::size_t>(a)])] - v[static_cast<std::size_t>(order[static_cast<std::size_t>(a) - 1])]) < 1e-3f;
        if (!tie_near && !tie_prev) {
          CHECK(idx[static_cast<std::size_t>(a)] == begin + order[static_cast<std::size_t>(a)]);
          ++checked;
        }
        if (a > 0) CHECK(d[static_cast<std::size_t>(a) - 1] <= d[static_cast<std::size_t>(a)]);
      }
      // exact ties (duplicate columns) come in column order
      for (int a = 1; a < found; ++a)
        if (d[static_cast<std::size_t>(a) - 1] == d[static_cast<std::size_t>(a)]) CHECK(idx[static_cast<std::size_t>(a) - 1] < idx[static_cast<std::size_t>(a)]);
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("RecogniserModel::part_distance_group gives part_distance's bits (any part length)", "[search][speed]") {
  // the interleaved reduction must repeat Eigen's squaredNorm arithmetic exactly: every part
  // length around the packet sizes (0 .. 41 dims), candidates with repeated columns
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  RecogniserModel M;
  const int lengths[kBodyPartCount] = {0, 1, 3, 17, 33, 41};
  M.part_begin[0] = 0;
  for (int p = 0; p < kBodyPartCount; ++p) M.part_begin[static_cast<std::size_t>(p) + 1] = M.part_begin[static_cast<std::size_t>(p)] + lengths[p];
  const int dims = M.part_begin[kBodyPartCount], n = 50;
  M.Zp.resize(dims, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < dims; ++r) M.Zp(r, i) = g(rng) * 3.0f;
  std::vector<float> zq(static_cast<std::size_t>(dims));
  int compared = 0, nonzero = 0;
  for (int trial = 0; trial < 20; ++trial) {
    for (auto& v : zq) v = g(rng) * 3.0f;
    for (int rep = 0; rep < 8; ++rep) {  // parts start at offsets 0, 0, 1, 4, 21, 54 of 95-float columns: unaligned
      int c[RecogniserModel::kPartGroup];
      for (int j = 0; j < RecogniserModel::kPartGroup; ++j) c[j] = static_cast<int>(rng() % n);
      c[RecogniserModel::kPartGroup - 1] = c[0];
      for (int p = 0; p < kBodyPartCount; ++p) {
        double out[RecogniserModel::kPartGroup];
        M.part_distance_group(p, zq.data(), c, out);
        for (int j = 0; j < RecogniserModel::kPartGroup; ++j) {
          const double ref = M.part_distance(p, zq.data(), c[j]);
          CHECK(out[j] == ref);  // bit-identical, not approximately
          ++compared;
          nonzero += ref > 0;
        }
      }
    }
  }
  CHECK(compared == 20 * 8 * kBodyPartCount * RecogniserModel::kPartGroup);
  CHECK(nonzero > compared / 2);
}
