// puppetry-bench — the table sizes of the search benchmarks (paper Fig. 8) and a cache of
// databases, tables and queries per size, shared by the baseline and the library's searches.
#pragma once

#include "baseline_search.hpp"

#include <benchmark/benchmark.h>
#include "synthetic_db.hpp"

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace puppetry_bench {

enum class Sweep { Joints, Motions };

/// The Fig. 8 sweep (names BM_<Search>/N): the paper's 472-entry configuration, then one motion
/// with mu = 5..20 active joints on the 31-joint CMU skeleton (N = 2^mu: 32 ... 1048576, which
/// holds the paper's 8192 = 2^13 and 16384 = 2^14 points).
/// The motions sweep (names BM_<Search>_Motions/N): 8 active joints per motion on 31 joints,
/// 1 ... 4096 motions (N = 255 * motions + 1).
inline std::vector<TableShape> sweep_shapes(Sweep s) {
  std::vector<TableShape> out;
  if (s == Sweep::Joints) {
    out.push_back(paper_shape());
    for (int mu = 5; mu <= 20; ++mu) out.push_back(uniform_shape(1, mu, 31));
  } else {
    for (int motions : {1, 4, 16, 64, 256, 1024, 4096}) out.push_back(uniform_shape(motions, 8, 31));
  }
  return out;
}

inline const TableShape& shape_for(Sweep s, long long n) {
  static const std::vector<TableShape> joints = sweep_shapes(Sweep::Joints);
  static const std::vector<TableShape> motions = sweep_shapes(Sweep::Motions);
  for (const TableShape& t : s == Sweep::Joints ? joints : motions)
    if (t.size() == n) return t;
  throw std::runtime_error("puppetry-bench: no table shape with " + std::to_string(n) + " combinations");
}

/// Per size: the synthetic database and 64 queries (cycled by every search).
struct SearchCase {
  TableShape shape;
  SyntheticDb db;
  std::vector<SyntheticQuery> queries;
  std::unique_ptr<BaselineTable> baseline;  // built on first use (2^20 entries take a while)
};

inline SearchCase& search_case(Sweep s, long long n) {
  static std::map<std::pair<int, long long>, std::unique_ptr<SearchCase>> cache;
  auto& slot = cache[{static_cast<int>(s), n}];
  if (!slot) {
    slot = std::make_unique<SearchCase>();
    slot->shape = shape_for(s, n);
    slot->db = make_db(slot->shape);
    slot->queries = make_queries(slot->db, 64);
  }
  return *slot;
}

inline const BaselineTable& baseline_for(SearchCase& c) {
  if (!c.baseline) c.baseline = std::make_unique<BaselineTable>(baseline_table(c.shape));
  return *c.baseline;
}

/// Registers `fn` once per size of the sweep.
template <class F>
void register_sweep(const std::string& name, Sweep s, F fn) {
  auto* b = benchmark::RegisterBenchmark(name.c_str(), fn);
  for (const TableShape& t : sweep_shapes(s)) b->Arg(t.size());
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace puppetry_bench
