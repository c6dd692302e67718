// puppetry — MaskSearch: the index Algorithm 1 / ExhaustiveSearch returns (paper Sect. 4.4, Eq.
// 3-5), found in O(motions × joints): per motion the in-threshold joints are the best S.
#pragma once

#include <puppetry/paper_model.hpp>

#include <memory>
#include <vector>

namespace puppetry {

/// Why it is the same: within motion i every valid S is a subset of in(i) (the active joints
/// within both thresholds, empty when the gate fails), so the largest |S|/|active(i)| of motion
/// i is reached by S = in(i) alone. The exhaustive optimum is therefore the best of these I
/// candidates under the same order (larger ratio, then smaller d, then lower table index —
/// which, the candidates being one per motion, is the lower motion index). Its table index is
/// addressed directly: offset(i) + pext(in(i), active(i)) − 1. d is summed over the joints of S
/// from the highest to the lowest, as ExhaustiveSearch's subset sums do, so both searches
/// compute bit-identical distances and agree on every input, ties included.
template <class S = float>
class MaskSearch {
 public:
  using Scalar = S;

  explicit MaskSearch(std::shared_ptr<const PaperModel<S>> model) : model_(std::move(model)) {
    if (!model_) throw Error("MaskSearch: null model");
    e_p_.resize(static_cast<std::size_t>(model_->slots()));
    e_v_.resize(e_p_.size());
    in_.resize(static_cast<std::size_t>(model_->motions()));
  }

  const PaperModel<S>& model() const { return *model_; }

  /// Searches query q (model().dimension() values). `still`: joints the gate found static.
  SearchResult run(const S* q, JointMask still = kAllJoints) {
    const PaperModel<S>& m = *model_;
    m.prepare(q, still, e_p_.data(), e_v_.data(), in_.data());
    int best = 0, best_n = 0, best_a = 1;
    S best_d = std::numeric_limits<S>::infinity(), best_sp = S(0), best_sv = S(0);
    for (int i = 0; i < m.motions(); ++i) {
      const std::uint32_t in = in_[static_cast<std::size_t>(i)];
      if (in == 0) continue;
      const int a = m.slot_offset(i + 1) - m.slot_offset(i);
      const int n = popcount_u32(in);
      const long lhs = long(n) * best_a, rhs = long(best_n) * a;
      if (lhs < rhs) continue;
      const S* const ep = e_p_.data() + m.slot_offset(i);
      const S* const ev = e_v_.data() + m.slot_offset(i);
      S p = S(0), v = S(0);
      for (std::uint32_t rest = in; rest;) {  // highest joint first, like the subset sums
        const int hi = highest_bit_u32(rest);
        p = p + ep[hi];
        v = v + ev[hi];
        rest &= ~(std::uint32_t(1) << hi);
      }
      const S d = m.combined(p, v, n);
      if (lhs > rhs || d < best_d) {
        best = m.table().offset(i) + static_cast<int>(in) - 1;
        best_n = n;
        best_a = a;
        best_d = d;
        best_sp = p;
        best_sv = v;
      }
    }
    return m.result(best, best_sp, best_sv);
  }

  /// As run(), and fills `out`.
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

 private:
  std::shared_ptr<const PaperModel<S>> model_;
  std::vector<S> e_p_, e_v_;
  std::vector<std::uint32_t> in_;
};

}  // namespace puppetry
