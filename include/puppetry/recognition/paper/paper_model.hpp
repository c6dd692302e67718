// puppetry — what the paper's searches share (Sect. 4.4, Eq. 3-5, Algorithm 1): the model (labels,
// thresholds, CombinationTable), the per-query in-threshold test, the distance, and the result.
#pragma once

#include <puppetry/core/intention.hpp>
#include <puppetry/recognition/paper/combination_table.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>
#include <puppetry/recognition/paper/thresholds.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace puppetry {

/// What a search returns. index = CombinationTable index (0: DM). For a non-empty entry (i, S):
/// d_p = (1/|S|) Σ_{k∈S} (p̌_k − p̄_{i,k})² (Eq. 3), d_v likewise (Eq. 4),
/// distance = d_p/σp + d_v/σv; matched = |S|, active = |active(i)|. All distances 0 in DM.
struct SearchResult {
  int index = 0;
  int motion = -1;
  JointMask g_mc = 0;
  JointMask g_u = 0;
  int matched = 0;
  int active = 0;
  double d_p = 0.0;
  double d_v = 0.0;
  double distance = 0.0;
};

/// The model both paper searches read, and the semantics they share (DESIGN item 5). For a query
/// and a `still` mask, table entry (i, S) is
///   valid   ⇔  motion i's constrained joints are all in `still` (the gate), and every joint of S
///              is within both of its thresholds (|p̌−p̄| <= τp and |v̌−v̄| <= τv; NaN never is);
///   better  ⇔  larger |S|/|active(i)| (compared exactly as |S|·|A'| > |S'|·|A|), then smaller
///              d = d_p/σp + d_v/σv (combined()); on equal ratio and equal d the lower table index.
/// The search returns the best valid entry, or index 0 (DM) when none is valid. ExhaustiveSearch
/// finds it by visiting every entry (Algorithm 1), MaskSearch by one candidate per motion; both
/// sum d_p / d_v over S from the highest joint to the lowest, so they agree bit for bit.
///
/// Layout: per motion its active joints (compacted: the k-th active
/// joint of motion i sits at slot offset(i) + k, in ascending joint order), the means and
/// thresholds gathered in that order, the constrained masks, σp/σv, and the table. Queries are
/// in the thresholds' feature layout (PaperFeatures by default; any FeatureSet's layout through
/// paper_thresholds(layout, ...), a joint's group-0 / group-1 dimensions then being its
/// "position" / "velocity").
template <class S = float>
class PaperModel {
 public:
  using Scalar = S;

  /// From labels (validated) and thresholds computed over the same joints and motions.
  PaperModel(const MotionLabels& labels, PaperThresholds<S> thresholds)
      : PaperModel((labels.validate(), labels.active_masks()), labels.constrained_masks(), std::move(thresholds)) {
    for (int k = 0; k < labels.joint_count() && k < 32; ++k) {
      body_part_[static_cast<std::size_t>(k)] = -1;
      for (int j = 0; j < kTrackerJointCount; ++j)
        if (labels.joints[static_cast<std::size_t>(k)] == tracker_joint_name(j)) body_part_[static_cast<std::size_t>(k)] = body_part_of(j);
    }
    if (labels.joint_count() != thresholds_.joints)
      throw Error(labels.source + ": labels have " + std::to_string(labels.joint_count()) + " joints, thresholds " + std::to_string(thresholds_.joints));
  }

  /// From raw masks (one per motion). Throws puppetry::Error on mismatched sizes or bad values.
  PaperModel(std::vector<JointMask> active, std::vector<JointMask> constrained, PaperThresholds<S> thresholds)
      : thresholds_(std::move(thresholds)), constrained_(std::move(constrained)) {
    thresholds_.validate();
    if (active.size() != static_cast<std::size_t>(thresholds_.motions) || constrained_.size() != active.size())
      throw Error("PaperModel: " + std::to_string(active.size()) + " active and " + std::to_string(constrained_.size()) +
                  " constrained masks for thresholds of " + std::to_string(thresholds_.motions) + " motions");
    const int J = thresholds_.joints;
    const JointMask all = J == 32 ? ~JointMask(0) : (JointMask(1) << J) - 1u;
    for (std::size_t i = 0; i < active.size(); ++i)
      if ((active[i] | constrained_[i]) & ~all)
        throw Error("PaperModel: motion " + std::to_string(i) + " labels a joint beyond the " + std::to_string(J) + " joints");
    table_ = CombinationTable(active);
    // The dimensions each (joint, group) reads: the thresholds' layout, or PaperFeatures'.
    const FeatureLayout L = thresholds_.layout.dimension > 0 ? thresholds_.layout : paper_layout(J);
    const bool generic = thresholds_.layout.dimension > 0;
    auto mean_of = [&](int i, int d) {
      if (generic) return thresholds_.mean[static_cast<std::size_t>(i) * static_cast<std::size_t>(L.dimension) + static_cast<std::size_t>(d)];
      return d < J ? thresholds_.mean_p[thresholds_.at(i, d)] : thresholds_.mean_v[thresholds_.at(i, d - J)];
    };
    for (int i = 0; i < motions(); ++i) {
      slot_offset_.push_back(static_cast<int>(slot_joint_.size()));
      for (int k = 0; k < J; ++k) {
        if (!(active[static_cast<std::size_t>(i)] & (JointMask(1) << k))) continue;
        const std::size_t x = thresholds_.at(i, k);
        slot_joint_.push_back(k);
        int count[2] = {0, 0};
        for (int g = 0; g < 2; ++g) {
          (g == 0 ? slot_pd_ : slot_vd_).push_back(static_cast<int>(dim_.size()));
          for (int d = 0; d < L.dimension; ++d)
            if (L.joint[static_cast<std::size_t>(d)] == k && L.group[static_cast<std::size_t>(d)] == g) {
              dim_.push_back(d);
              dim_mean_.push_back(mean_of(i, d));
              ++count[g];
            }
          (g == 0 ? slot_pn_ : slot_vn_).push_back(count[g]);
        }
        if (count[0] + count[1] == 0)
          throw Error("PaperModel: active joint " + std::to_string(k) + " of motion " + std::to_string(i) + " has no position or velocity feature");
        tau_p_.push_back(thresholds_.tau_p[x]);
        tau_v_.push_back(thresholds_.tau_v[x]);
      }
    }
    slot_offset_.push_back(static_cast<int>(slot_joint_.size()));
    scalar_ = true;
    for (std::size_t x = 0; x < slot_pn_.size(); ++x) scalar_ = scalar_ && slot_pn_[x] == 1 && slot_vn_[x] == 1;
    if (scalar_)  // the one position / velocity dimension of each slot and its mean, side by side
      for (std::size_t x = 0; x < slot_pd_.size(); ++x) {
        const std::size_t pb = static_cast<std::size_t>(slot_pd_[x]), vb = static_cast<std::size_t>(slot_vd_[x]);
        qp_.push_back(dim_[pb]);
        qv_.push_back(dim_[vb]);
        mp_.push_back(dim_mean_[pb]);
        mv_.push_back(dim_mean_[vb]);
      }
    for (int k = 0; k < 32; ++k) body_part_[static_cast<std::size_t>(k)] = k < kTrackerJointCount ? body_part_of(k) : -1;
  }

  int motions() const { return thresholds_.motions; }
  int joints() const { return thresholds_.joints; }
  /// Query length: the thresholds' layout dimension (PaperFeatures: J positions then J velocities).
  int dimension() const { return thresholds_.dimension(); }
  const CombinationTable& table() const { return table_; }
  const PaperThresholds<S>& thresholds() const { return thresholds_; }
  JointMask constrained(int motion) const { return constrained_[static_cast<std::size_t>(motion)]; }
  /// Total active joints over all motions (number of slots).
  int slots() const { return static_cast<int>(slot_joint_.size()); }
  int slot_offset(int motion) const { return slot_offset_[static_cast<std::size_t>(motion)]; }
  int max_active() const {
    int m = 0;
    for (int i = 0; i < motions(); ++i) m = std::max(m, slot_offset(i + 1) - slot_offset(i));
    return m;
  }
  /// Body part of recogniser joint k (for Intention::user_parts), -1 when unknown.
  int body_part(int k) const { return body_part_[static_cast<std::size_t>(k)]; }
  void set_body_part(int k, int part) { body_part_.at(static_cast<std::size_t>(k)) = part; }

  /// The per-query step both searches share (identical arithmetic, so they agree exactly).
  /// For every motion i: e_p[slot], e_v[slot] = squared differences of its active joints (in slot
  /// order; for vector features, squared norms over the joint's group), and in_rank[i] = the
  /// compacted mask (bit k = k-th active joint) of the joints with |p̌ − p̄| <= τp and
  /// |v̌ − v̄| <= τv (group_deviation); 0 when motion i's constrained joints are not all in
  /// `still` (the gate failed). A NaN feature is never within a threshold. No allocation.
  void prepare(const S* q, JointMask still, S* e_p, S* e_v, std::uint32_t* in_rank) const {
    for (int i = 0; i < motions(); ++i) {
      const int b = slot_offset_[static_cast<std::size_t>(i)], e = slot_offset_[static_cast<std::size_t>(i) + 1];
      std::uint32_t in = 0;
      if (scalar_) {  // one dimension per joint and group (PaperFeatures): the same arithmetic, unrolled
        for (int s = b; s < e; ++s) {
          const std::size_t x = static_cast<std::size_t>(s);
          const S ap = q[qp_[x]] - mp_[x], av = q[qv_[x]] - mv_[x];
          e_p[x] = ap * ap;
          e_v[x] = av * av;
          in |= std::uint32_t(std::abs(ap) <= tau_p_[x] && std::abs(av) <= tau_v_[x]) << (s - b);
        }
        const bool gate = (constrained_[static_cast<std::size_t>(i)] & ~still) == 0;
        in_rank[i] = gate ? in : 0u;
        continue;
      }
      for (int s = b; s < e; ++s) {
        const std::size_t x = static_cast<std::size_t>(s);
        const int pb = slot_pd_[x], vb = slot_vd_[x];
        const S ap = group_deviation(q, dim_.data() + pb, dim_mean_.data() + pb, slot_pn_[x], e_p + x);
        const S av = group_deviation(q, dim_.data() + vb, dim_mean_.data() + vb, slot_vn_[x], e_v + x);
        if (ap <= tau_p_[x] && av <= tau_v_[x]) in |= std::uint32_t(1) << (s - b);
      }
      const bool gate = (constrained_[static_cast<std::size_t>(i)] & ~still) == 0;
      in_rank[i] = gate ? in : 0u;
    }
  }

  /// d = (sp/n)/σp + (sv/n)/σv from the sums of squared differences over n joints (Eq. 3-4).
  S combined(S sp, S sv, int n) const {
    S dp, dv;
    return combined(sp, sv, n, dp, dv);
  }
  /// As combined(sp, sv, n), also giving dp = sp/n and dv = sv/n.
  S combined(S sp, S sv, int n, S& dp, S& dv) const {
    dp = sp / S(n);
    dv = sv / S(n);
    return dp / thresholds_.sigma_p + dv / thresholds_.sigma_v;
  }

  /// true when every slot reads one position and one velocity dimension (PaperFeatures, or a
  /// layout like it): then scalar_slots() describes the model.
  bool scalar() const { return scalar_; }
  /// Per slot s (scalar() models only): the query dimension of its position (qp[s]) and
  /// velocity (qv[s]), the motion's means there (mp, mv), the thresholds (tp, tv) and the joint.
  /// prepare() computes a_p = q[qp[s]] − mp[s], a_v likewise, from exactly these values.
  struct ScalarSlots {
    const int* qp;
    const int* qv;
    const S* mp;
    const S* mv;
    const S* tp;
    const S* tv;
    const int* joint;
  };
  ScalarSlots scalar_slots() const { return {qp_.data(), qv_.data(), mp_.data(), mv_.data(), tau_p_.data(), tau_v_.data(), slot_joint_.data()}; }

  /// The result for table entry `index` given its sums (index 0: the DM result).
  SearchResult result(int index, S sp, S sv) const {
    if (index <= 0) return SearchResult();
    const Combination& c = table_[index];
    const int n = popcount_u32(c.g_mc);
    S dp, dv;
    const S d = combined(sp, sv, n, dp, dv);
    return result(index, n, popcount_u32(table_.active(c.motion)), dp, dv, d);
  }

  /// The same result from what a search already holds for entry `index` (> 0): n = |S|,
  /// a = |active(motion)|, dp = sp / n, dv = sv / n and d = combined(sp, sv, n), all as computed
  /// by combined(); nothing is recomputed.
  SearchResult result(int index, int n, int a, S dp, S dv, S d) const {
    SearchResult r;
    const Combination& c = table_[index];
    r.index = index;
    r.motion = c.motion;
    r.g_mc = c.g_mc;
    r.g_u = c.g_u;
    r.matched = n;
    r.active = a;
    r.d_p = double(dp);
    r.d_v = double(dv);
    r.distance = double(d);
    return r;
  }

  /// Fills an Intention from a result (Eq. 5): index 0 → DM (all body parts to the performer),
  /// g_U empty → MC, else HC; user_parts = the body parts of g_U.
  void fill(const SearchResult& r, Intention& out) const {
    out.combination = r.index;
    out.motion = r.motion;
    out.g_mc = r.g_mc;
    out.g_u = r.g_u;
    out.distance = r.distance;
    out.clip = -1;
    out.clip_time = 0.0;
    if (r.index == 0) {
      out.mode = Mode::DM;
      out.user_parts = kAllBodyParts;
      return;
    }
    out.mode = r.g_u == 0 ? Mode::MC : Mode::HC;
    BodyPartMask parts = 0;
    for (int k = 0; k < 32; ++k)
      if ((r.g_u & (JointMask(1) << k)) && body_part_[static_cast<std::size_t>(k)] >= 0)
        parts = BodyPartMask(parts | (1u << body_part_[static_cast<std::size_t>(k)]));
    out.user_parts = parts;
  }

  /// Throws puppetry::Error unless `size` equals dimension().
  void check_dimension(int size) const {
    if (size != dimension())
      throw Error("paper search: query has " + std::to_string(size) + " features, the model expects " + std::to_string(dimension()));
  }

 private:
  PaperThresholds<S> thresholds_;
  std::vector<JointMask> constrained_;
  CombinationTable table_;
  std::vector<int> slot_offset_;  // motions()+1
  std::vector<int> slot_joint_;
  std::vector<int> slot_pd_, slot_pn_, slot_vd_, slot_vn_;  // per slot: first entry in dim_ and count, position / velocity
  std::vector<int> dim_;                                    // query dimensions read by the slots
  std::vector<S> dim_mean_;                                 // the motion's mean of each
  std::vector<S> tau_p_, tau_v_;
  std::vector<int> qp_, qv_;  // scalar_ models, per slot: the query dimension of its position / velocity
  std::vector<S> mp_, mv_;    // and the motion's mean there
  bool scalar_ = true;  // every slot has exactly one position and one velocity dimension
  std::array<int, 32> body_part_{};
};

}  // namespace puppetry
