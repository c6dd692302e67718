// Tests: FlannSearch (exact settings) returns BruteForceKnn's nearest neighbours; the approximate
// setting's recall; allocation per query; errors (paper Sect. 4.4 nearest-neighbour search).
#include <puppetry/recognition/flann_search.hpp>
#include <puppetry/recognition/knn_search.hpp>

#include <alloc_count.hpp>  // tests/support; the hook is alloc_hook.cpp

#include <catch2/catch.hpp>

#include <chrono>
#include <random>
#include <set>

using namespace puppetry;

namespace {
struct Data {
  int n, dim;
  std::vector<float> rows;
  std::vector<WindowLabel> labels;
  std::vector<int> bounds;
};
// Clustered data (like per-window features of a few motions), rows sorted by cluster.
Data clustered(std::mt19937& rng, int n, int dim, int clusters) {
  Data d{n, dim, {}, {}, {0}};
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> centres(std::size_t(clusters * dim));
  for (float& c : centres) c = 3.0f * g(rng);
  for (int i = 0; i < n; ++i) {
    const int c = i * clusters / n;
    if (i > 0 && c != d.labels.back().motion) d.bounds.push_back(i);
    for (int k = 0; k < dim; ++k) d.rows.push_back(centres[std::size_t(c * dim + k)] + 0.5f * g(rng));
    d.labels.push_back({c, i % 7, 0.01 * i});
  }
  d.bounds.push_back(n);
  return d;
}
std::vector<float> query(std::mt19937& rng, const Data& d, int q) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::vector<float> v(std::size_t(d.dim));
  const int r = std::uniform_int_distribution<int>(0, d.n - 1)(rng);
  for (int k = 0; k < d.dim; ++k) v[std::size_t(k)] = q % 2 ? d.rows[std::size_t(r * d.dim + k)] + 0.3f * g(rng) : 4.0f * g(rng);
  return v;
}
// Same neighbours: equal distances (they use the same arithmetic), indices equal except where
// two distances tie exactly (then the sets of tied indices match).
void require_same(int k, int fa, const int* ia, const float* da, int fb, const int* ib, const float* db) {
  REQUIRE(fa == fb);
  for (int j = 0; j < fa; ++j) {
    REQUIRE(da[j] == Approx(db[j]).epsilon(1e-6));
    if (ia[j] != ib[j]) {
      const bool tie = (j > 0 && da[j] == da[j - 1]) || (j + 1 < fa && da[j] == da[j + 1]) || (j + 1 == k);
      REQUIRE(tie);
    }
  }
}
}  // namespace

TEST_CASE("FlannSearch exact settings return the brute-force nearest neighbours (10 000+ queries)", "[recognition][flann][property]") {
  std::mt19937 rng(5u);
  const Data d = clustered(rng, 3000, 16, 9);
  const BruteForceKnn<float> bf(d.rows.data(), d.n, d.dim, d.labels);
  FlannOptions tree1 = FlannOptions::approximate(1, flann::FLANN_CHECKS_UNLIMITED);
  REQUIRE(tree1.is_exact());
  const FlannSearch<float> single(d.rows.data(), d.n, d.dim, d.labels, FlannOptions::exact(), d.bounds);
  const FlannSearch<float> kd1(d.rows.data(), d.n, d.dim, d.labels, tree1);
  const FlannSearch<float> linear(d.rows.data(), d.n, d.dim, d.labels, FlannOptions::exact_linear());
  REQUIRE(single.partitions() == 9);
  const int k = 5;
  int ib[k], ia[k];
  float db[k], da[k];
  int queries = 0;
  for (int q = 0; q < 4000; ++q) {
    const auto v = query(rng, d, q);
    const int fb = bf.knn(v.data(), k, ib, db);
    REQUIRE(fb == k);
    for (int j = 1; j < fb; ++j) REQUIRE(db[j - 1] <= db[j]);
    for (const FlannSearch<float>* s : {&single, &kd1, &linear}) {
      const int fa = s->knn(v.data(), k, ia, da);
      require_same(k, fa, ia, da, fb, ib, db);
      ++queries;
    }
    // Per-partition search (the rows of one motion) against the brute-force range scan.
    const int p = q % 9;
    const int fpb = bf.knn(v.data(), k, d.bounds[std::size_t(p)], d.bounds[std::size_t(p) + 1], ib, db);
    const int fpa = single.knn(v.data(), k, d.bounds[std::size_t(p)], d.bounds[std::size_t(p) + 1], ia, da);
    require_same(k, fpa, ia, da, fpb, ib, db);
    for (int j = 0; j < fpa; ++j) REQUIRE(single.label(ia[j]).motion == p);
  }
  CHECK(queries >= 10000);
  // k larger than the set, k = 1.
  std::vector<int> big(4000);
  std::vector<float> bigd(4000);
  const auto v = query(rng, d, 1);
  CHECK(single.knn(v.data(), 4000, big.data(), bigd.data()) == 3000);
  CHECK(bf.knn(v.data(), 1, ib, db) == 1);
  CHECK(single.knn(v.data(), 1, ia, da) == 1);
  CHECK(ia[0] == ib[0]);
}

TEST_CASE("FlannSearch approximate setting: recall measured", "[recognition][flann]") {
  std::mt19937 rng(6u);
  const Data d = clustered(rng, 5000, 24, 9);
  const BruteForceKnn<float> bf(d.rows.data(), d.n, d.dim);
  const int k = 5, nq = 500;
  std::vector<std::vector<float>> qs;
  for (int q = 0; q < nq; ++q) qs.push_back(query(rng, d, 1));  // near the data, as real queries are
  for (const auto& [trees, checks, floor] : std::vector<std::tuple<int, int, double>>{{4, 32, 0.3}, {4, 128, 0.6}, {8, 512, 0.85}}) {
    const FlannSearch<float> ap(d.rows.data(), d.n, d.dim, {}, FlannOptions::approximate(trees, checks));
    REQUIRE_FALSE(ap.options().is_exact());
    long hit = 0;
    int ib[k], ia[k];
    float db[k], da[k];
    for (const auto& v : qs) {
      bf.knn(v.data(), k, ib, db);
      const int fa = ap.knn(v.data(), k, ia, da);
      const std::set<int> truth(ib, ib + k);
      for (int j = 0; j < fa; ++j) hit += truth.count(ia[j]);
    }
    const double recall = double(hit) / (double(k) * nq);
    WARN("FLANN approximate kd-tree, " << trees << " trees, checks " << checks << ": recall@" << k << " = " << recall
                                        << " (5000 x 24-dim clustered vectors, 500 queries near the data)");
    CHECK(recall >= floor);
  }
}

TEST_CASE("kNN engines: allocation per query, NaN queries, errors", "[recognition][flann][alloc]") {
  std::mt19937 rng(8u);
  const Data d = clustered(rng, 2000, 12, 4);
  const BruteForceKnn<float> bf(d.rows.data(), d.n, d.dim);
  const FlannSearch<float> single(d.rows.data(), d.n, d.dim, {}, FlannOptions::exact());
  const FlannSearch<float> kd1(d.rows.data(), d.n, d.dim, {}, FlannOptions::approximate(1, flann::FLANN_CHECKS_UNLIMITED));
  const FlannSearch<float> linear(d.rows.data(), d.n, d.dim, {}, FlannOptions::exact_linear());
  const FlannSearch<float> approx(d.rows.data(), d.n, d.dim, {}, FlannOptions::approximate(4, 64));
  const auto v = query(rng, d, 1);
  int idx[5];
  float dist[5];
  auto allocs = [](auto&& f) { return alloc_hook::allocations_per_call(f); };
  const double a_bf = allocs([&] { bf.knn(v.data(), 5, idx, dist); });
  const double a_single = allocs([&] { single.knn(v.data(), 5, idx, dist); });
  const double a_kd1 = allocs([&] { kd1.knn(v.data(), 5, idx, dist); });
  const double a_lin = allocs([&] { linear.knn(v.data(), 5, idx, dist); });
  const double a_ap = allocs([&] { approx.knn(v.data(), 5, idx, dist); });
  WARN("allocations per query: brute force " << a_bf << ", KDTreeSingleIndex " << a_single << ", KDTreeIndex exact (1 tree, checks -1) " << a_kd1
                                             << ", LinearIndex " << a_lin << ", KDTreeIndex approximate (4 trees, 64 checks) " << a_ap);
  CHECK(a_bf == 0.0);
  CHECK(a_single == 1.0);  // FLANN 1.9.2 kdtree_single_index.h: std::vector<DistanceType> dists(veclen_)
  CHECK(a_kd1 == 0.0);
  CHECK(a_lin == 0.0);
  CHECK(a_ap == 3.0);      // new Heap (+ its vector of the index size) + DynamicBitset of the index size
  // Non-finite queries: no neighbours, never UB.
  std::vector<float> bad = v;
  bad[3] = std::nanf("");
  CHECK(bf.knn(bad.data(), 5, idx, dist) == 0);
  CHECK(single.knn(bad.data(), 5, idx, dist) == 0);
  bad[3] = std::numeric_limits<float>::infinity();
  CHECK(approx.knn(bad.data(), 5, idx, dist) == 0);
  // Dimension / size errors.
  CHECK_THROWS_AS(single.knn_checked(v.data(), 11, 5, idx, dist), Error);
  CHECK_THROWS_AS(bf.knn_checked(v.data(), 13, 5, idx, dist), Error);
  CHECK(single.knn_checked(v.data(), 12, 5, idx, dist) == 5);
  CHECK_THROWS_AS(single.knn(v.data(), 5, 0, 10, idx, dist), Error);  // not a partition
  CHECK_THROWS_AS(bf.knn(v.data(), 5, 0, 3000, idx, dist), Error);
  CHECK_THROWS_AS(FlannSearch<float>(d.rows.data(), d.n, d.dim, std::vector<WindowLabel>(3)), Error);
  CHECK_THROWS_AS(FlannSearch<float>(d.rows.data(), d.n, d.dim, {}, FlannOptions::approximate(4, flann::FLANN_CHECKS_UNLIMITED)), Error);
  CHECK_THROWS_AS(FlannSearch<float>(d.rows.data(), d.n, d.dim, {}, FlannOptions::exact(), {0, 5, 5, d.n}), Error);
  std::vector<float> nanrows = d.rows;
  nanrows[100] = std::nanf("");
  CHECK_THROWS_AS(FlannSearch<float>(nanrows.data(), d.n, d.dim), Error);
  CHECK_THROWS_AS(BruteForceKnn<float>(nanrows.data(), d.n, d.dim), Error);
  // Moving keeps the indices valid (they point into the moved row buffer).
  FlannSearch<float> a(d.rows.data(), d.n, d.dim, {}, FlannOptions::approximate(2, 32));
  FlannSearch<float> b = std::move(a);
  CHECK(b.knn(v.data(), 5, idx, dist) == 5);
}
