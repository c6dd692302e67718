// puppetry — ExhaustiveSearch: Algorithm 1 (paper Sect. 4.4, Eq. 3-5) as DESIGN item 5 reads it,
// visiting every CombinationTable entry (cost ∝ table size, the paper's Fig. 8).
#pragma once

#include <puppetry/recognition/paper/paper_model.hpp>

#include <memory>
#include <vector>

namespace puppetry {

/// Walks every entry (i, S) of the table and keeps the best valid one (validity, order and tie
/// rule: PaperModel, paper_model.hpp; motions are visited in ascending order, and within a motion
/// only one entry, its largest valid S, can reach the motion's best ratio). A motion's entries
/// (ranks 0 .. 2^|active|−1, rank 0 the empty set) are walked in blocks of 8 consecutive ranks
/// b..b+7 (b a multiple of 8). Per block:
///   * the block base's d_p / d_v sums by the rank recurrence sum[b] = sum[b without its lowest
///     bit] + e[lowest bit of b] (b without its lowest bit is again a block base, so only bases are
///     stored: the scratch holds 2^|active| / 8 + 1 pairs for the largest motion, allocated at
///     construction);
///   * one mask test: an entry is valid iff its rank ⊆ in(i), so if b ⊄ in(i) none of the 8 is
///     and the block is rejected there;
///   * otherwise the block's other 7 sums are formed in registers exactly as the recurrence
///     would (s1 = s0 + e0, s2 = s0 + e1, s3 = s2 + e0, s4 = s0 + e2, ...), and only its valid
///     entries b | l, l ⊆ in(i) & 7, get the ratio test and, if still competitive, d.
/// The joints of S are thus always added from the highest to the lowest, exactly as MaskSearch
/// adds them (bit-identical distances). Every block of every motion is visited, so the cost
/// still grows linearly with the table as in the paper (Fig. 8), about one base sum and one mask
/// test per 8 entries, plus the valid blocks' in-register sums. run() does not allocate; one
/// object per thread (it owns scratch).
template <class S = float>
class ExhaustiveSearch {
 public:
  using Scalar = S;

  explicit ExhaustiveSearch(std::shared_ptr<const PaperModel<S>> model) : model_(std::move(model)) {
    if (!model_) throw Error("ExhaustiveSearch: null model");
    e_p_.resize(static_cast<std::size_t>(model_->slots()));
    e_v_.resize(e_p_.size());
    in_.resize(static_cast<std::size_t>(model_->motions()));
    const std::size_t n = (std::size_t(1) << model_->max_active()) / 8 + 1;  // block bases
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
    S* const sp = sum_p_.data();  // sp[b / 8]: the sums of block base b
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
      const std::uint32_t inl = in & lmask;
      for (std::uint32_t b = 0; b < total; b += 8) {
        S p0 = S(0), v0 = S(0);
        if (b != 0) {
          const std::uint32_t rest = b & (b - 1u);  // again a multiple of 8
          const int low = ctz_u32(b);
          p0 = sp[rest >> 3] + ep[low];
          v0 = sv[rest >> 3] + ev[low];
        }
        sp[b >> 3] = p0;
        sv[b >> 3] = v0;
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
        for (std::uint32_t l = inl;; l = (l - 1u) & inl) {  // the valid entries b | l, l ⊆ in & 7
          const std::uint32_t r = b | l;
          if (r != 0) {
            const int n = nb + pc8[l];
            const long lhs = long(n) * best_a, rhs = long(best_n) * a;
            if (lhs >= rhs) {
              const S d = m.combined(P[l], V[l], n);
              const int index = base + static_cast<int>(r);
              // Equal ratio and equal d: the lower index (within a motion only S = in(i) reaches
              // its best ratio, so this only keeps an earlier motion's entry).
              if (lhs > rhs || d < best_d || (d == best_d && index < best)) {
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

// --- compiled unit (packaging): extern templates when puppetry::compiled is linked ---
#define PUPPETRY_EXTERN_EXHAUSTIVE_SEARCH
#include <puppetry/detail/compiled.hpp>
