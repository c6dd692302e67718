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

#if __has_include(<puppetry/recognition/paper/exhaustive_search.hpp>) && __has_include(<puppetry/recognition/paper/mask_search.hpp>)
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>

#endif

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

#if __has_include(<puppetry/recognition/paper/exhaustive_search.hpp>) && __has_include(<puppetry/recognition/paper/mask_search.hpp>)
/// The library's searches, on the same database and queries as the baseline. `agree` = share of
/// the 64 queries on which the search returns the baseline's index (1 = all).
template <class Search, pb::Sweep S>
void BM_Library(benchmark::State& state) {
  pb::SearchCase& c = pb::search_case(S, state.range(0));
  pb::PaperCase& pc = pb::paper_case(S, state.range(0));
  Search search(pc.model);
  std::size_t q = 0;
  long long index_sum = 0;
  for (auto _ : state) {
    const pb::PaperQuery& query = pc.queries[q];
    q = (q + 1) % pc.queries.size();
    const puppetry::SearchResult r = search.run(query.q.data(), query.still);
    benchmark::DoNotOptimize(r.index);
    index_sum += r.index;
  }
  // Agreement with the baseline (outside the timed loop; the baseline table only for <= 2^16).
  if (c.shape.size() <= (1 << 16)) {
    pb::BaselineSearch base(c.db, pb::baseline_for(c));
    int agree = 0;
    for (std::size_t k = 0; k < c.queries.size(); ++k)
      agree += base.search(c.queries[k].p, c.queries[k].v, c.queries[k].is_static) ==
               search.run(pc.queries[k].q.data(), pc.queries[k].still).index;
    state.counters["agree"] = static_cast<double>(agree) / static_cast<double>(c.queries.size());
  }
  state.counters["combinations"] = static_cast<double>(c.shape.size());
  state.counters["index_sum"] = static_cast<double>(index_sum);
  state.SetItemsProcessed(state.iterations() * c.shape.size());
  state.SetLabel(c.shape.name);
}
#define PUPPETRY_BENCH_LIBRARY_SEARCHES 1
#endif

const bool search_benchmarks_registered = [] {
  pb::register_sweep("BM_BaselineSearch", pb::Sweep::Joints, BM_Baseline<pb::Sweep::Joints>);
  pb::register_sweep("BM_BaselineSearch_Motions", pb::Sweep::Motions, BM_Baseline<pb::Sweep::Motions>);
#if PUPPETRY_BENCH_LIBRARY_SEARCHES
  using Ex = puppetry::ExhaustiveSearch<float>;
  using Mk = puppetry::MaskSearch<float>;
  pb::register_sweep("BM_ExhaustiveSearch", pb::Sweep::Joints, BM_Library<Ex, pb::Sweep::Joints>);
  pb::register_sweep("BM_MaskSearch", pb::Sweep::Joints, BM_Library<Mk, pb::Sweep::Joints>);
  pb::register_sweep("BM_ExhaustiveSearch_Motions", pb::Sweep::Motions, BM_Library<Ex, pb::Sweep::Motions>);
  pb::register_sweep("BM_MaskSearch_Motions", pb::Sweep::Motions, BM_Library<Mk, pb::Sweep::Motions>);
#endif
  return true;
}();

}  // namespace
