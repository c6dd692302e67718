// puppetry — ExhaustiveSearch: Algorithm 1 (paper Sect. 4.4, Eq. 3-5) as DESIGN item 5 reads it,
// visiting every CombinationTable entry (cost ∝ table size, the paper's Fig. 8).
#pragma once

#include <puppetry/paper_model.hpp>

#include <memory>
#include <vector>

namespace puppetry {

/// Walks every entry (i, S) of the table and keeps the best valid one:
///   valid(i, S)  ⇔  motion i's constrained gate passes and every joint of S is within both of
///                   its thresholds (|p̌−p̄| <= τp and |v̌−v̄| <= τv);
///   better       ⇔  larger |S|/|active(i)| (compared exactly as |S|·|A'| > |S'|·|A|), then
///                   smaller d = d_p/σp + d_v/σv; on equal ratio and equal d the lower table
///                   index (motions are visited in ascending order; within a motion only one
///                   entry, its largest valid S, can reach the motion's best ratio).
/// No valid entry → index 0 (DM). Per motion, pass 1 computes the d_p and d_v sums of every
/// entry (subset sums by rank: sum[r] = sum[r without its lowest bit] + e[lowest bit], i.e. the
/// joints of S added from the highest to the lowest, exactly as MaskSearch adds them); pass 2
/// tests every entry's validity and ratio, highest rank first. So the cost grows with the table
/// as in the paper (Fig. 8); the scratch for one motion's 2^|active| sums is allocated at
/// construction. run() does not allocate; one object per thread (it owns scratch).
template <class S = float>
class ExhaustiveSearch {
 public:
  using Scalar = S;

  explicit ExhaustiveSearch(std::shared_ptr<const PaperModel<S>> model) : model_(std::move(model)) {
    if (!model_) throw Error("ExhaustiveSearch: null model");
    e_p_.resize(static_cast<std::size_t>(model_->slots()));
    e_v_.resize(e_p_.size());
    in_.resize(static_cast<std::size_t>(model_->motions()));
    const std::size_t n = std::size_t(1) << model_->max_active();
    sum_p_.resize(n);
    sum_v_.resize(n);
  }

  const PaperModel<S>& model() const { return *model_; }

  /// Searches query q (model().dimension() values, PaperFeatures layout). `still` = joints the
  /// gate found static (kAllJoints: gate off).
  SearchResult run(const S* q, JointMask still = kAllJoints) {
    const PaperModel<S>& m = *model_;
    m.prepare(q, still, e_p_.data(), e_v_.data(), in_.data());
    const CombinationTable& table = m.table();
    int best = 0, best_n = 0, best_a = 1;
    S best_d = std::numeric_limits<S>::infinity(), best_sp = S(0), best_sv = S(0);
    S* const sp = sum_p_.data();
    S* const sv = sum_v_.data();
    sp[0] = S(0);
    sv[0] = S(0);
    for (int i = 0; i < m.motions(); ++i) {
      const S* const ep = e_p_.data() + m.slot_offset(i);
      const S* const ev = e_v_.data() + m.slot_offset(i);
      const int a = m.slot_offset(i + 1) - m.slot_offset(i);
      const std::uint32_t in = in_[static_cast<std::size_t>(i)];
      const std::uint32_t count = (std::uint32_t(1) << a) - 1u;
      const int base = table.offset(i) - 1;
      // Pass 1: the d_p / d_v sums of every subset, by rank.
      for (std::uint32_t r = 1; r <= count; ++r) {
        const std::uint32_t rest = r & (r - 1u);
        const int low = ctz_u32(r);
        sp[r] = sp[rest] + ep[low];
        sv[r] = sv[rest] + ev[low];
      }
      // Pass 2: every entry, highest rank first (a motion's largest valid S comes before its
      // subsets, which then fail the cheap ratio test instead of computing d).
      for (std::uint32_t r = count; r >= 1; --r) {
        if (r & ~in) continue;  // a joint of S out of threshold, or the gate failed
        const int n = popcount_u32(r);
        const long lhs = long(n) * best_a, rhs = long(best_n) * a;
        if (lhs < rhs) continue;
        const S d = m.combined(sp[r], sv[r], n);
        if (lhs > rhs || d < best_d) {
          best = base + static_cast<int>(r);
          best_n = n;
          best_a = a;
          best_d = d;
          best_sp = sp[r];
          best_sv = sv[r];
        }
      }
    }
    return m.result(best, best_sp, best_sv);
  }

  /// As run(), and fills `out` (mode, motion, g_MC, g_U, user parts, distance).
  SearchResult run(const S* q, JointMask still, Intention& out) {
    const SearchResult r = run(q, still);
    model_->fill(r, out);
    return r;
  }

  /// As run(), checking the query length first (puppetry::Error when it is not dimension()).
  SearchResult run(const S* q, int size, JointMask still) {
    model_->check_dimension(size);
    return run(q, still);
  }

  /// Entries visited per run() (the table size minus the empty set).
  std::int64_t entries_per_query() const { return model_->table().size() - 1; }

 private:
  std::shared_ptr<const PaperModel<S>> model_;
  std::vector<S> e_p_, e_v_;
  std::vector<std::uint32_t> in_;
  std::vector<S> sum_p_, sum_v_;
};

}  // namespace puppetry
