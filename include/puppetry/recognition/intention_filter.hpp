// puppetry — IntentionFilter: the stability layer over the per-frame intention (DESIGN.md item 7;
// "Real trackers": about 0.5 s of hysteresis on the DM / HC decision). A raw per-frame decision
// flickers; the filter holds the current (mode, motion, performer parts) until a different one
// has persisted for `confirm` seconds and the current one has lasted `min_dwell` seconds.
// Latency (issue 12 item 3; lags measured with scripts/lag-report.py, docs/latency.md):
//   motion evidence  a change of motion counts the time the raw output has shown the new motion
//                    in any mode (a window straddling two motions reads "HC of the new motion"
//                    before "MC of it"), once the candidate itself has held `confirm_fast`;
//   motion first     such a change is taken as the new motion with only the performer parts
//                    the held state already has (MC from MC; `motion_first`); parts newly out
//                    follow as a refinement, so the transitional HC states (parts out because
//                    the window is half old) do not block the MC for a dwell;
//   refinement       a change that keeps the motion (MC <-> HC, other performer parts) needs
//                    `refine_confirm` and `refine_dwell` instead of confirm / min_dwell;
//   HC from DM       leaving DM for a hybrid needs that exact hybrid for `hc_from_dm` (free
//                    movement reads as brief HC of changing motions);
//   one-shots        (jumps) a one-shot is taken once the raw output has shown any one-shot
//                    motion for `confirm_one_shot` within the last `one_shot_span`, as the
//                    one-shot motion shown longest there (a window on a jump flickers between
//                    the jumps); a held one-shot is replaced by another only after min_dwell.
//                    It is taken as MC (`one_shot_mc`): a jump is the clip's whole body, and the
//                    parts a transitional state had out (a crouch reads "HC idle, four limbs")
//                    would otherwise be kept through the jump (motion first).
// Within the held state, clip / clip_time / distance pass through from the raw intention while
// the raw motion is the held one. Disabled (options.enabled = false) it passes everything through.
// No allocation.
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>

#include <algorithm>
#include <array>
#include <cstdint>

namespace puppetry {

struct IntentionFilterOptions {
  bool enabled = true;
  double confirm = 0.1;           ///< s a new decision must persist before it is taken
  double confirm_one_shot = 0.08; ///< s of one-shot evidence (any one-shot motion) before a one-shot is taken
  double one_shot_span = 0.3;     ///< s, the recent raw output the one-shot evidence is counted over
  double min_dwell = 0.2;         ///< s the current decision is kept at least
  bool motion_evidence = true;    ///< the new motion's time in any mode counts toward `confirm`
  double confirm_fast = 0.067;    ///< s the candidate itself must hold when motion evidence confirms it
  bool motion_first = true;       ///< a change of motion read as HC keeps only the held performer parts
  double refine_confirm = 0.1;    ///< s, confirm of a change that keeps the motion (mode / parts only)
  double refine_dwell = 0.2;      ///< s, min_dwell before such a change
  double hc_from_dm = 0.4;        ///< s an exact HC must persist to be taken from DM
  bool one_shot_mc = true;        ///< a one-shot is taken as MC (else with the held performer parts, as motion first)
};

class IntentionFilter {
 public:
  /// `one_shot_motions`: bit i set when motion i plays once (see MotionInfo::one_shot).
  explicit IntentionFilter(IntentionFilterOptions opt = {}, std::uint64_t one_shot_motions = 0)
      : opt_(opt), one_shot_(one_shot_motions) {}

  IntentionFilterOptions& options() { return opt_; }
  void reset() {
    started_ = false;
    run_motion_ = -1;
    run_time_ = 0;
    hist_n_ = 0;
  }

  /// Filters one frame's raw intention (dt: seconds since the last call).
  const Intention& update(const Intention& raw, double dt) {
    const int m = raw.mode == Mode::DM ? -1 : raw.motion;
    remember(m, dt);
    if (!opt_.enabled || !started_) {
      current_ = raw;
      started_ = true;
      dwell_ = 0;
      cand_time_ = 0;
      has_cand_ = false;
      run_motion_ = m;
      run_time_ = 0;
      return current_;
    }
    dwell_ += dt;
    if (m == run_motion_) run_time_ += dt;
    else {
      run_motion_ = m;
      run_time_ = 0;
    }
    const int cur_m = current_.mode == Mode::DM ? -1 : current_.motion;
    const bool shot = is_shot(m), cur_shot = is_shot(cur_m);
    Intention r = raw;
    if (shot && !cur_shot && current_.mode != Mode::DM) {
      // one-shot evidence: any one-shot motion in the recent raw output
      double total = 0;
      const int best = best_shot(m, total);
      if (best != r.motion) {
        r.motion = best;
        r.clip = -1;
        r.db_clip = -1;
      }
      if (opt_.one_shot_mc) as_mc(r);
      else as_new_motion(r);
      if (total - dt + 1e-9 >= opt_.confirm_one_shot) return take(r);
    } else if (opt_.motion_first && raw.mode == Mode::HC && m != cur_m && current_.mode != Mode::DM) {
      as_new_motion(r);
    }
    if (same(r, current_)) {
      pass_through(raw);
      has_cand_ = false;
      cand_time_ = 0;
      return current_;
    }
    if (m == cur_m && m >= 0) pass_clip(raw);
    if (has_cand_ && same(r, cand_)) cand_time_ += dt;
    else {
      cand_ = r;
      has_cand_ = true;
      cand_time_ = 0;
    }
    double need = shot ? opt_.confirm_one_shot : opt_.confirm, dwell = opt_.min_dwell, evidence = cand_time_;
    const bool bypass_dwell = shot && !cur_shot;
    if (current_.mode == Mode::DM && r.mode == Mode::HC) {
      need = opt_.hc_from_dm;
    } else if (m >= 0 && m == cur_m) {  // refinement: same motion, other mode or parts
      need = std::min(need, opt_.refine_confirm);
      dwell = opt_.refine_dwell;
    } else if (opt_.motion_evidence && m >= 0 && cand_time_ + 1e-9 >= opt_.confirm_fast) {
      evidence = std::max(evidence, run_time_);
    }
    if (evidence + 1e-9 >= need && (dwell_ + 1e-9 >= dwell || bypass_dwell)) return take(r);
    return current_;
  }

  const Intention& current() const { return current_; }

 private:
  static constexpr int kHistory = 64;  ///< frames of raw motions kept for the one-shot evidence

  static BodyPartMask parts(const Intention& i) {
    return i.mode == Mode::HC ? static_cast<BodyPartMask>(i.user_parts | body_parts_of(i.g_u)) : BodyPartMask(0);
  }
  static bool same(const Intention& a, const Intention& b) {
    return a.mode == b.mode && (a.mode == Mode::DM || a.motion == b.motion) && parts(a) == parts(b);
  }
  /// The new motion with only the performer parts the held state already has (and the raw
  /// output still shows): MC when none.
  void as_new_motion(Intention& r) const {
    const BodyPartMask keep = static_cast<BodyPartMask>(parts(r) & parts(current_));
    JointMask joints = 0;
    for (int p = 0; p < kBodyPartCount; ++p)
      if (keep & (1u << p)) joints |= body_part_joints(p);
    r.mode = keep ? Mode::HC : Mode::MC;
    r.user_parts = keep;
    r.g_mc = static_cast<JointMask>(r.g_mc | (r.g_u & ~joints));
    r.g_u = static_cast<JointMask>(r.g_u & joints);
  }
  /// The raw motion as MC (every joint the clip's).
  static void as_mc(Intention& r) {
    r.mode = Mode::MC;
    r.user_parts = 0;
    r.g_mc = static_cast<JointMask>(r.g_mc | r.g_u);
    r.g_u = 0;
  }
  bool is_shot(int m) const { return m >= 0 && m < 64 && ((one_shot_ >> m) & 1u); }
  void remember(int m, double dt) {
    hist_[static_cast<std::size_t>(hist_head_)] = {m, dt};
    hist_head_ = (hist_head_ + 1) % kHistory;
    hist_n_ = std::min(hist_n_ + 1, kHistory);
  }
  /// The one-shot motion shown longest in the last one_shot_span s (ties: `prefer`), and the
  /// time any one-shot motion was shown there (`total`).
  int best_shot(int prefer, double& total) const {
    std::array<double, 64> t{};
    double span = 0;
    total = 0;
    for (int k = 0; k < hist_n_ && span + 1e-9 < opt_.one_shot_span; ++k) {
      const Seen& s = hist_[static_cast<std::size_t>((hist_head_ - 1 - k + 2 * kHistory) % kHistory)];
      span += s.dt;
      if (is_shot(s.motion)) {
        t[static_cast<std::size_t>(s.motion)] += s.dt;
        total += s.dt;
      }
    }
    int best = prefer;
    for (int i = 0; i < 64; ++i)
      if (t[static_cast<std::size_t>(i)] > t[static_cast<std::size_t>(best)] + 1e-9) best = i;
    return best;
  }
  const Intention& take(const Intention& r) {
    current_ = r;
    dwell_ = 0;
    has_cand_ = false;
    cand_time_ = 0;
    return current_;
  }
  void pass_clip(const Intention& raw) {
    current_.clip = raw.clip;
    current_.clip_time = raw.clip_time;
    current_.db_clip = raw.db_clip;
    current_.db_clip_time = raw.db_clip_time;
    current_.distance = raw.distance;
  }
  void pass_through(const Intention& raw) {
    pass_clip(raw);
    current_.combination = raw.combination;
    current_.g_mc = raw.g_mc;
    current_.g_u = raw.g_u;
  }

  struct Seen {
    int motion = -1;
    double dt = 0;
  };
  IntentionFilterOptions opt_;
  std::uint64_t one_shot_ = 0;
  Intention current_, cand_;
  bool started_ = false, has_cand_ = false;
  double dwell_ = 0, cand_time_ = 0;
  int run_motion_ = -1;   ///< the raw output's motion (-1 = DM) and how long it has lasted
  double run_time_ = 0;
  std::array<Seen, kHistory> hist_{};
  int hist_head_ = 0, hist_n_ = 0;
};

}  // namespace puppetry
