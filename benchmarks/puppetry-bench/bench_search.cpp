// puppetry-bench — the Fig. 8 cases (paper Sect. 6.2.1): time per query of the intention search
// vs the number of combinations in the table, for the straightforward baseline (Algorithm 1 as
// the paper describes it, baseline_search.hpp), ExhaustiveSearch (every entry, as the paper
// does) and MaskSearch (O(I*J), the table addressed by bitmask).
//
// Counters: `combinations` = table size N; items_per_second = table entries per second a full
// walk would visit (N per query), so for the exhaustive searches it is "combinations visited per
// second"; `index_sum` guards against the optimiser dropping the work.
#include "search_fixtures.hpp"

#include <benchmark/benchmark.h>

namespace pb = puppetry_bench;

namespace {

template <pb::Sweep S>
void BM_Baseline(benchmark::State& state) {
  pb::SearchCase& c = pb::search_case(S, state.range(0));
  const pb::BaselineTable& table = pb::baseline_for(c);
  pb::BaselineSearch search(c.db, table);
  std::size_t q = 0;
  long long index_sum = 0;
  for (auto _ : state) {
    const pb::SyntheticQuery& query = c.queries[q];
    q = (q + 1) % c.queries.size();
    const int index = search.search(query.p, query.v, query.is_static);
    benchmark::DoNotOptimize(index);
    index_sum += index;
  }
  state.counters["combinations"] = static_cast<double>(c.shape.size());
  state.counters["index_sum"] = static_cast<double>(index_sum);
  state.SetItemsProcessed(state.iterations() * c.shape.size());
  state.SetLabel(c.shape.name);
}

const bool registered = [] {
  pb::register_sweep("BM_BaselineSearch", pb::Sweep::Joints, BM_Baseline<pb::Sweep::Joints>);
  pb::register_sweep("BM_BaselineSearch_Motions", pb::Sweep::Motions, BM_Baseline<pb::Sweep::Motions>);
  return true;
}();

}  // namespace
