// puppetry-bench — k-NN over per-window feature vectors (paper Sect. 4.4 "nearest neighbor
// search [48]"; DESIGN.md items 5-6): FlannSearch (FLANN 1.9.2 kd-trees, linear) vs the brute
// force BruteForceKnn, over 10^3 ... 10^6 database windows, k = 9 (the recogniser's default).
//
// Data: SYNTHETIC and clustered (64 Gaussian clusters, centres N(0, 1), spread 0.15 per dim) --
// the CMU database has only ~10^3-10^4 windows, and what the cost depends on is the count, the
// dimension and how clustered the vectors are. Dimensions: 16 (the default recogniser's PCA
// space) for every size; 92 (a full heading-feature vector) up to 10^5. The index is built once
// per size (outside the timed loop; `build_s` reports its time): the 10^6 x 16 single kd-tree
// takes a few seconds, approximate multi-tree builds are limited to <= 10^5 windows.
// Counters: build_s, recall (share of the exact 9 nearest found; 1 for exact searches).
#include <benchmark/benchmark.h>

#if defined(PUPPETRY_BENCH_HAVE_FLANN) && __has_include(<puppetry/recognition/flann_search.hpp>) && __has_include(<puppetry/recognition/knn_search.hpp>)
#include <puppetry/recognition/flann_search.hpp>
#include <puppetry/recognition/knn_search.hpp>

#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace {

constexpr int kK = 9;
constexpr int kQueries = 256;

struct KnnData {
  int n = 0, dim = 0;
  std::vector<float> rows;     // n x dim
  std::vector<float> queries;  // kQueries x dim
  std::unique_ptr<puppetry::BruteForceKnn<float>> brute;
  std::vector<int> truth;      // kQueries x kK exact neighbours
};

KnnData& knn_data(int n, int dim) {
  static std::map<std::pair<int, int>, std::unique_ptr<KnnData>> cache;
  auto& slot = cache[{n, dim}];
  if (!slot) {
    slot = std::make_unique<KnnData>();
    KnnData& d = *slot;
    d.n = n;
    d.dim = dim;
    std::mt19937 rng(11);
    std::normal_distribution<float> unit(0.0f, 1.0f), spread(0.0f, 0.15f);
    std::vector<float> centres(64 * static_cast<std::size_t>(dim));
    for (float& c : centres) c = unit(rng);
    auto sample = [&](float* out) {
      const std::size_t c = rng() % 64;
      for (int j = 0; j < dim; ++j) out[j] = centres[c * dim + j] + spread(rng);
    };
    d.rows.resize(static_cast<std::size_t>(n) * dim);
    for (int i = 0; i < n; ++i) sample(d.rows.data() + static_cast<std::size_t>(i) * dim);
    d.queries.resize(static_cast<std::size_t>(kQueries) * dim);
    for (int q = 0; q < kQueries; ++q) sample(d.queries.data() + static_cast<std::size_t>(q) * dim);
    d.brute = std::make_unique<puppetry::BruteForceKnn<float>>(d.rows.data(), n, dim);
    d.truth.resize(static_cast<std::size_t>(kQueries) * kK);
    std::vector<float> dist(kK);
    for (int q = 0; q < kQueries; ++q) d.brute->knn(d.queries.data() + static_cast<std::size_t>(q) * dim, kK, d.truth.data() + q * kK, dist.data());
  }
  return *slot;
}

/// Share of the exact k nearest that `search` finds over the queries.
template <class Search>
double recall(const KnnData& d, const Search& s) {
  int idx[kK];
  float dist[kK];
  long hit = 0;
  for (int q = 0; q < kQueries; ++q) {
    const int f = s.knn(d.queries.data() + static_cast<std::size_t>(q) * d.dim, kK, idx, dist);
    for (int a = 0; a < f; ++a)
      for (int b = 0; b < kK; ++b) hit += idx[a] == d.truth[static_cast<std::size_t>(q * kK + b)];
  }
  return static_cast<double>(hit) / (kQueries * kK);
}

template <class Search>
void run_queries(benchmark::State& state, const KnnData& d, const Search& s) {
  int idx[kK];
  float dist[kK];
  int q = 0;
  for (auto _ : state) {
    const int f = s.knn(d.queries.data() + static_cast<std::size_t>(q) * d.dim, kK, idx, dist);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(idx[0]);
    q = (q + 1) % kQueries;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["windows"] = d.n;
  state.counters["dims"] = d.dim;
}

void BM_BruteForceKnn(benchmark::State& state) {
  const KnnData& d = knn_data(static_cast<int>(state.range(1)), static_cast<int>(state.range(0)));
  run_queries(state, d, *d.brute);
  state.counters["recall"] = recall(d, *d.brute);
}

struct FlannCase {
  std::unique_ptr<puppetry::FlannSearch<float>> search;
  double build_s = 0.0, recall = 0.0;
};

template <int Kind>
void BM_Flann(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0)), n = static_cast<int>(state.range(1));
  const KnnData& d = knn_data(n, dim);
  static std::map<std::pair<int, int>, FlannCase> cache;
  FlannCase& c = cache[{n, dim}];
  if (!c.search) {
    puppetry::FlannOptions o = Kind == 0   ? puppetry::FlannOptions::exact()
                               : Kind == 1 ? puppetry::FlannOptions{}
                               : Kind == 2 ? puppetry::FlannOptions::approximate(4, 64)
                                           : puppetry::FlannOptions::exact_linear();
    if (Kind == 1) o.kind = puppetry::FlannIndexKind::kKdTree;  // one randomized tree, checks -1: exact, allocation-free
    const auto t0 = std::chrono::steady_clock::now();
    c.search = std::make_unique<puppetry::FlannSearch<float>>(d.rows.data(), n, dim, std::vector<puppetry::WindowLabel>{}, o);
    c.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.recall = recall(d, *c.search);
  }
  run_queries(state, d, *c.search);
  state.counters["build_s"] = c.build_s;
  state.counters["recall"] = c.recall;
}

void sizes(benchmark::internal::Benchmark* b, bool big_index_ok) {
  b->ArgNames({"dims", "n"});
  for (int n : {1000, 10000, 100000, 1000000}) {
    b->Args({16, n});
    if (n <= 100000) b->Args({92, n});
  }
  (void)big_index_ok;
  b->Unit(benchmark::kMicrosecond);
}

void sizes_small(benchmark::internal::Benchmark* b) {
  b->ArgNames({"dims", "n"});
  for (int n : {1000, 10000, 100000}) {
    b->Args({16, n});
    b->Args({92, n});
  }
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_BruteForceKnn)->Apply([](benchmark::internal::Benchmark* b) { sizes(b, true); });
/// Exact single kd-tree (FlannOptions::exact(); FLANN allocates one small vector per query).
BENCHMARK(BM_Flann<0>)->Name("BM_FlannKdTreeSingle")->Apply([](benchmark::internal::Benchmark* b) { sizes(b, true); });
/// Exact randomized kd-tree (1 tree, checks -1): the allocation-free exact FLANN path.
BENCHMARK(BM_Flann<1>)->Name("BM_FlannKdTreeExact")->Apply([](benchmark::internal::Benchmark* b) { sizes(b, true); });
/// Approximate: 4 randomized trees, 64 checks (see `recall`).
BENCHMARK(BM_Flann<2>)->Name("BM_FlannKdTreeApprox")->Apply(sizes_small);
/// FLANN's own linear scan.
BENCHMARK(BM_Flann<3>)->Name("BM_FlannLinear")->Apply(sizes_small);

}  // namespace
#endif
