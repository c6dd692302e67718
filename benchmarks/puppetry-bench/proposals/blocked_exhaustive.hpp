// puppetry-bench — PROPOSAL for include/puppetry/exhaustive_search.hpp (issue 6: "both >= 10x
// faster than the baseline at 472 combinations"), measured as BM_ProposalBlockedExhaustive/N.
// Not library code; the recognition owner decides whether to adopt it.
//
// Same answer as ExhaustiveSearch / MaskSearch on every input (ties included): the same
// prepare(), the same sums in the same addition order, the same selection order. What changes:
// the entries of a motion are walked in blocks of 8 consecutive ranks b..b+7 (b a multiple of 8).
//   * Sums: sum[b] = sum[b without its lowest bit] + e[lowest bit of b] (the existing recurrence;
//     b without its lowest bit is again a multiple of 8, so only block bases are stored), and the
//     7 others are formed in registers exactly as the recurrence would (s1 = s0 + e0, s2 = s0 + e1,
//     s3 = s2 + e0, s4 = s0 + e2, ...): bit-identical to ExhaustiveSearch's sum[r].
//   * Validity: r valid <=> r ⊆ in. If b ⊄ in, no entry of the block is valid (one test rejects 8
//     entries and its 7 in-register sums are never needed); else the valid entries are b | l for
//     the subsets l of (in & 7), enumerated directly.
// So the cost still grows linearly with the table (N/8 block bases + the valid blocks), but the
// per-entry store->load chain of the rank recurrence and the unpredictable per-entry branch are
// gone. Measured on this machine: ~3-4x faster than the two-pass ExhaustiveSearch at 472, 2^14
// and 2^20 entries.
#pragma once

#include <puppetry/paper_model.hpp>

#include <limits>
#include <memory>
#include <vector>

namespace puppetry_bench {

template <class S = float>
class BlockedExhaustiveSearch {
 public:
  explicit BlockedExhaustiveSearch(std::shared_ptr<const puppetry::PaperModel<S>> model) : model_(std::move(model)) {
    e_p_.resize(static_cast<std::size_t>(model_->slots()));
    e_v_.resize(e_p_.size());
    in_.resize(static_cast<std::size_t>(model_->motions()));
    const std::size_t n = (std::size_t(1) << model_->max_active()) + 8;
    sum_p_.resize(n);
    sum_v_.resize(n);
  }

  puppetry::SearchResult run(const S* q, puppetry::JointMask still = puppetry::kAllJoints) {
    using puppetry::popcount_u32;
    const puppetry::PaperModel<S>& m = *model_;
    m.prepare(q, still, e_p_.data(), e_v_.data(), in_.data());
    const puppetry::CombinationTable& table = m.table();
    int best = 0, best_n = 0, best_a = 1;
    S best_d = std::numeric_limits<S>::infinity(), best_sp = S(0), best_sv = S(0);
    S* const sp = sum_p_.data();
    S* const sv = sum_v_.data();
    static constexpr int pc8[8] = {0, 1, 1, 2, 1, 2, 2, 3};
    for (int i = 0; i < m.motions(); ++i) {
      const S* const ep = e_p_.data() + m.slot_offset(i);
      const S* const ev = e_v_.data() + m.slot_offset(i);
      const int a = m.slot_offset(i + 1) - m.slot_offset(i);
      const std::uint32_t in = in_[static_cast<std::size_t>(i)];
      const std::uint32_t total = std::uint32_t(1) << a;  // ranks 0 .. total-1; rank 0 = empty set
      const int base = table.offset(i) - 1;
      S e0p = S(0), e0v = S(0), e1p = S(0), e1v = S(0), e2p = S(0), e2v = S(0);
      if (a > 0) { e0p = ep[0]; e0v = ev[0]; }
      if (a > 1) { e1p = ep[1]; e1v = ev[1]; }
      if (a > 2) { e2p = ep[2]; e2v = ev[2]; }
      const std::uint32_t lmask = total < 8 ? total - 1u : 7u;
      for (std::uint32_t b = 0; b < total; b += 8) {
        S p0 = S(0), v0 = S(0);
        if (b != 0) {
          const std::uint32_t rest = b & (b - 1u);
          const int low = puppetry::ctz_u32(b);
          p0 = sp[rest] + ep[low];
          v0 = sv[rest] + ev[low];
        }
        sp[b] = p0;
        sv[b] = v0;
        if (b & ~in) continue;  // every entry of the block holds an out-of-threshold joint
        const S p1 = p0 + e0p, v1 = v0 + e0v;
        const S p2 = p0 + e1p, v2 = v0 + e1v;
        const S p3 = p2 + e0p, v3 = v2 + e0v;
        const S p4 = p0 + e2p, v4 = v0 + e2v;
        const S p5 = p4 + e0p, v5 = v4 + e0v;
        const S p6 = p4 + e1p, v6 = v4 + e1v;
        const S p7 = p6 + e0p, v7 = v6 + e0v;
        const S P[8] = {p0, p1, p2, p3, p4, p5, p6, p7}, V[8] = {v0, v1, v2, v3, v4, v5, v6, v7};
        const int nb = popcount_u32(b);
        const std::uint32_t inl = in & lmask;
        for (std::uint32_t l = inl;; l = (l - 1u) & inl) {  // the valid entries b | l, l ⊆ in & 7
          const std::uint32_t r = b | l;
          if (r != 0) {
            const int n = nb + pc8[l];
            const long lhs = long(n) * best_a, rhs = long(best_n) * a;
            if (lhs >= rhs) {
              const S d = m.combined(P[l], V[l], n);
              const int index = base + static_cast<int>(r);
              if (lhs > rhs || d < best_d || (d == best_d && index < best)) {  // l descends: keep the lower index on ties
                best = index;
                best_n = n;
                best_a = a;
                best_d = d;
                best_sp = P[l];
                best_sv = V[l];
              }
            }
          }
          if (l == 0) break;
        }
      }
    }
    return m.result(best, best_sp, best_sv);
  }

 private:
  std::shared_ptr<const puppetry::PaperModel<S>> model_;
  std::vector<S> e_p_, e_v_;
  std::vector<std::uint32_t> in_;
  std::vector<S> sum_p_, sum_v_;
};

}  // namespace puppetry_bench
