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

#if __has_include(<puppetry/recognition/paper/paper_model.hpp>)
#include <puppetry/recognition/paper/paper_model.hpp>

namespace puppetry_bench {

/// The library's model (thresholds + CombinationTable) for a synthetic database.
inline std::shared_ptr<const puppetry::PaperModel<float>> paper_model_for(const SyntheticDb& db) {
  const int I = db.shape.motions(), J = db.shape.joints;
  puppetry::PaperThresholds<float> t;
  t.motions = I;
  t.joints = J;
  for (int i = 0; i < I; ++i)
    for (int k = 0; k < J; ++k) {
      t.mean_p.push_back(static_cast<float>(db.p_mean[i][k]));
      t.mean_v.push_back(static_cast<float>(db.v_mean[i][k]));
      t.max_dev_p.push_back(static_cast<float>(db.p_thres[i][k]));
      t.max_dev_v.push_back(static_cast<float>(db.v_thres[i][k]));
    }
  t.tau_p = t.max_dev_p;
  t.tau_v = t.max_dev_v;
  t.sigma_p = static_cast<float>(db.sigma_p);
  t.sigma_v = static_cast<float>(db.sigma_v);
  std::vector<puppetry::JointMask> active, constrained;
  for (int i = 0; i < I; ++i) {
    puppetry::JointMask a = 0, c = 0;
    for (int k : db.shape.active[i]) a |= puppetry::JointMask(1) << k;
    for (int k : db.shape.constrained[i]) c |= puppetry::JointMask(1) << k;
    active.push_back(a);
    constrained.push_back(c);
  }
  return std::make_shared<const puppetry::PaperModel<float>>(active, constrained, std::move(t));
}

/// A query in the PaperFeatures layout (J positions, J velocities) and its `still` mask.
struct PaperQuery {
  std::vector<float> q;
  puppetry::JointMask still = 0;
};

inline std::vector<PaperQuery> paper_queries(const std::vector<SyntheticQuery>& qs) {
  std::vector<PaperQuery> out;
  for (const SyntheticQuery& s : qs) {
    PaperQuery p;
    const int J = static_cast<int>(s.p.size());
    p.q.resize(2 * static_cast<std::size_t>(J));
    for (int k = 0; k < J; ++k) {
      p.q[k] = static_cast<float>(s.p[k]);
      p.q[J + k] = static_cast<float>(s.v[k]);
      if (s.is_static[k]) p.still |= puppetry::JointMask(1) << k;
    }
    out.push_back(std::move(p));
  }
  return out;
}

struct PaperCase {
  std::shared_ptr<const puppetry::PaperModel<float>> model;
  std::vector<PaperQuery> queries;
};

inline PaperCase& paper_case(Sweep s, long long n) {
  static std::map<std::pair<int, long long>, std::unique_ptr<PaperCase>> cache;
  auto& slot = cache[{static_cast<int>(s), n}];
  if (!slot) {
    SearchCase& c = search_case(s, n);
    slot = std::make_unique<PaperCase>();
    slot->model = paper_model_for(c.db);
    slot->queries = paper_queries(c.queries);
    if (slot->model->table().size() != n)
      throw std::runtime_error("puppetry-bench: library table has " + std::to_string(slot->model->table().size()) +
                               " entries, expected " + std::to_string(n));
  }
  return *slot;
}

}  // namespace puppetry_bench
#endif
