// puppetry — MaskSearch: the index Algorithm 1 / ExhaustiveSearch returns (paper Sect. 4.4, Eq.
// 3-5), found in O(motions × joints): per motion the in-threshold joints are the best S.
#pragma once

#include <puppetry/recognition/paper/paper_model.hpp>

#include <cstring>
#include <memory>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace puppetry {

/// Returns the entry ExhaustiveSearch returns — validity, order and tie rule as PaperModel
/// states them (paper_model.hpp) — without walking the table. Why it is the same: within motion
/// i every valid S is a subset of in(i) (its active joints within both thresholds; none when the
/// gate fails), so motion i's largest |S|/|active(i)| is reached by S = in(i) alone. The
/// exhaustive optimum is therefore the best of these one-per-motion candidates under the same
/// order, a tie on ratio and d going to the lower motion (= the lower table index). Its index is
/// addressed directly: offset(i) + rank(in(i)) − 1, rank = the compacted mask.
///
/// Per query and motion: the gate first (failed: the motion is skipped); then one branch-free
/// pass over its active joints giving the compacted in-threshold mask and the sums of squared
/// differences over it, highest joint first, with the same arithmetic as PaperModel::prepare()
/// and the same addition order as ExhaustiveSearch's subset sums, so both searches compute
/// bit-identical distances and agree on every input, ties included. The pass reads the model's
/// per-slot arrays (PaperModel::scalar_slots(): query dimension, mean and thresholds side by
/// side), four joints at a time with SSE2 for floats; layouts with vector features (several
/// dimensions per joint and group) take prepare()'s general path. run() does not allocate; one
/// object per thread (it owns scratch for the general path).
template <class S = float>
class MaskSearch {
 public:
  using Scalar = S;

  explicit MaskSearch(std::shared_ptr<const PaperModel<S>> model) : model_(std::move(model)) {
    if (!model_) throw Error("MaskSearch: null model");
    const PaperModel<S>& m = *model_;
    if (!m.scalar()) {
      e_p_.resize(static_cast<std::size_t>(m.slots()));
      e_v_.resize(e_p_.size());
      in_.resize(static_cast<std::size_t>(m.motions()));
      return;
    }
    // Per motion its slots in packets of 4, in slot order; the lanes past its last slot read
    // query dimension 0 and have thresholds −1, so they are never within them.
    const typename PaperModel<S>::ScalarSlots sl = m.scalar_slots();
    for (int i = 0; i < m.motions(); ++i) {
      const int b = m.slot_offset(i), a = m.slot_offset(i + 1) - b;
      motions_.push_back({m.constrained(i), static_cast<int>(packets_.size()), (a + 3) / 4, a, m.table().offset(i)});
      for (int k = 0; k < a; k += 4) {
        Packet pk;
        for (int l = 0; l < 4; ++l) {
          const bool slot = k + l < a;
          const int s = b + k + l;
          pk.qp[l] = slot ? sl.qp[s] : 0;
          pk.qv[l] = slot ? sl.qv[s] : 0;
          pk.mp[l] = slot ? sl.mp[s] : S(0);
          pk.mv[l] = slot ? sl.mv[s] : S(0);
          pk.tp[l] = slot ? sl.tp[s] : S(-1);
          pk.tv[l] = slot ? sl.tv[s] : S(-1);
        }
        packets_.push_back(pk);
      }
    }
  }

  const PaperModel<S>& model() const { return *model_; }

  /// Searches query q (model().dimension() values). `still`: joints the gate found static.
  SearchResult run(const S* q, JointMask still = kAllJoints) {
    const PaperModel<S>& m = *model_;
    if (!m.scalar()) return run_general(q, still);
    Best best;
    const Packet* const packets = packets_.data();
    for (const MotionPackets& mo : motions_) {
      if (mo.constrained & ~still) continue;  // the gate failed: no valid entry
      Pass r;
      pass(packets + mo.first, mo.count, q, r);
      take(m, mo.offset, r.in, r.n, mo.active, r.p, r.v, best);
    }
    return finish(m, best);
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
  /// Four consecutive slots of one motion: query dimensions, means and thresholds.
  struct Packet {
    std::int32_t qp[4], qv[4];
    S mp[4], mv[4], tp[4], tv[4];
  };
  struct MotionPackets {
    JointMask constrained;
    int first, count;  // its packets
    int active;        // |active(i)|
    int offset;        // table().offset(i)
  };

  /// One motion's joints against the query: in = the compacted in-threshold mask, n = |in|,
  /// p / v = Σ over in of the squared position / velocity differences.
  struct Pass {
    std::uint32_t in = 0;
    int n = 0;
    S p = S(0), v = S(0);
  };

  /// The pass over a motion's packets (portable): the highest joint first, as the subset sums
  /// add them. A joint outside adds +0, which leaves the sum as it is (it is never −0), so p and
  /// v are the sums over in alone, bit for bit; the deviations and the threshold test are
  /// PaperModel::prepare()'s arithmetic.
  static void pass(const Packet* pk, int count, const S* q, Pass& r) {
#if defined(__SSE2__)
    if constexpr (std::is_same<S, float>::value) {
      pass_sse2(pk, count, q, r);
      return;
    }
#endif
    for (int g = count - 1; g >= 0; --g)
      for (int l = 3; l >= 0; --l) {
        const Packet& x = pk[g];
        const S ap = q[x.qp[l]] - x.mp[l], av = q[x.qv[l]] - x.mv[l];
        const std::uint32_t inside = std::uint32_t(std::abs(ap) <= x.tp[l]) & std::uint32_t(std::abs(av) <= x.tv[l]);
        r.p = r.p + keep_if(inside, ap * ap);
        r.v = r.v + keep_if(inside, av * av);
        r.in |= inside << (4 * g + l);
        r.n += static_cast<int>(inside);
      }
  }

  /// x when c is 1, +0 when c is 0, without a branch (c is unpredictable).
  static S keep_if(std::uint32_t c, S x) {
    using U = std::conditional_t<sizeof(S) == 8, std::uint64_t, std::uint32_t>;
    static_assert(sizeof(S) == sizeof(U), "MaskSearch: float or double");
    U u;
    std::memcpy(&u, &x, sizeof u);
    u &= U(0) - U(c);
    std::memcpy(&x, &u, sizeof u);
    return x;
  }

#if defined(__SSE2__)
  /// pass() for floats, one packet (four joints) at a time: the packets from the highest down,
  /// each packet's lanes added to the sums from the highest down (the same additions in the same
  /// order).
  static void pass_sse2(const Packet* pk, int count, const float* q, Pass& r) {
    static constexpr unsigned char pop4[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
    __m128 pv = _mm_setzero_ps();  // lane 0: the position sum, lane 1: the velocity sum
    std::uint32_t in = 0;
    int n = 0;
    for (int g = count - 1; g >= 0; --g) {
      const Packet& x = pk[g];
      const __m128 ap = _mm_sub_ps(_mm_setr_ps(q[x.qp[0]], q[x.qp[1]], q[x.qp[2]], q[x.qp[3]]), _mm_loadu_ps(x.mp));
      const __m128 av = _mm_sub_ps(_mm_setr_ps(q[x.qv[0]], q[x.qv[1]], q[x.qv[2]], q[x.qv[3]]), _mm_loadu_ps(x.mv));
      // |a| <= τ is false for NaN, as in prepare().
      const __m128 inside = _mm_and_ps(_mm_cmple_ps(_mm_and_ps(ap, abs_mask), _mm_loadu_ps(x.tp)),
                                       _mm_cmple_ps(_mm_and_ps(av, abs_mask), _mm_loadu_ps(x.tv)));
      const __m128 ep = _mm_and_ps(_mm_mul_ps(ap, ap), inside);  // +0 outside, as keep_if
      const __m128 ev = _mm_and_ps(_mm_mul_ps(av, av), inside);
      // Each addps adds one joint to both sums (lanes 2 and 3 are not used).
      const __m128 lo = _mm_unpacklo_ps(ep, ev), hi = _mm_unpackhi_ps(ep, ev);  // (e0p e0v e1p e1v), (e2p e2v e3p e3v)
      pv = _mm_add_ps(pv, _mm_movehl_ps(hi, hi));
      pv = _mm_add_ps(pv, hi);
      pv = _mm_add_ps(pv, _mm_movehl_ps(lo, lo));
      pv = _mm_add_ps(pv, lo);
      const int bits = _mm_movemask_ps(inside);
      in |= std::uint32_t(bits) << (4 * g);
      n += pop4[bits];
    }
    r.in = in;
    r.n = n;
    r.p = _mm_cvtss_f32(pv);
    r.v = _mm_cvtss_f32(_mm_shuffle_ps(pv, pv, 1));
  }
#endif

  struct Best {
    int index = 0, n = 0, a = 1;
    S d = std::numeric_limits<S>::infinity(), dp = S(0), dv = S(0);
  };

  /// Motion i's candidate S = in (rank over its a active joints, n = |in|; ep / ev its squared
  /// differences in slot order, as prepare() leaves them) against the best so far.
  static void consider(const PaperModel<S>& m, int i, std::uint32_t in, int n, int a, const S* ep, const S* ev, Best& best) {
    if (n == 0 || long(n) * best.a < long(best.n) * a) return;  // empty, or not competitive
    S p = S(0), v = S(0);
    for (std::uint32_t rest = in; rest;) {  // highest joint first, like the subset sums
      const int hi = highest_bit_u32(rest);
      p = p + ep[hi];
      v = v + ev[hi];
      rest &= ~(std::uint32_t(1) << hi);
    }
    take(m, m.table().offset(i), in, n, a, p, v, best);
  }

  /// A motion's candidate (its entries start at table index `offset`) given the sums p, v over in: larger ratio |in|/a (compared exactly as
  /// n·a' > n'·a), then smaller d; on equal ratio and d the earlier (lower-index) motion stays.
  static void take(const PaperModel<S>& m, int offset, std::uint32_t in, int n, int a, S p, S v, Best& best) {
    if (n == 0) return;
    const long lhs = long(n) * best.a, rhs = long(best.n) * a;
    if (lhs < rhs) return;  // not competitive
    S dp, dv;
    const S d = m.combined(p, v, n, dp, dv);
    if (lhs > rhs || d < best.d) {
      best.index = offset + static_cast<int>(in) - 1;
      best.n = n;
      best.a = a;
      best.d = d;
      best.dp = dp;
      best.dv = dv;
    }
  }

  static SearchResult finish(const PaperModel<S>& m, const Best& best) {
    return best.index == 0 ? SearchResult() : m.result(best.index, best.n, best.a, best.dp, best.dv, best.d);
  }

  /// Any layout: PaperModel::prepare() for every motion, then the same candidates.
  SearchResult run_general(const S* q, JointMask still) {
    const PaperModel<S>& m = *model_;
    m.prepare(q, still, e_p_.data(), e_v_.data(), in_.data());
    Best best;
    for (int i = 0; i < m.motions(); ++i) {
      const std::uint32_t in = in_[static_cast<std::size_t>(i)];
      const int b = m.slot_offset(i);
      consider(m, i, in, popcount_u32(in), m.slot_offset(i + 1) - b, e_p_.data() + b, e_v_.data() + b, best);
    }
    return finish(m, best);
  }

  std::shared_ptr<const PaperModel<S>> model_;
  std::vector<Packet> packets_;        // scalar() models
  std::vector<MotionPackets> motions_;
  std::vector<S> e_p_, e_v_;           // the general path's scratch
  std::vector<std::uint32_t> in_;
};

}  // namespace puppetry

// --- compiled unit (packaging): extern templates when puppetry::compiled is linked ---
#define PUPPETRY_EXTERN_MASK_SEARCH
#include <puppetry/detail/compiled.hpp>
