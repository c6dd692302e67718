// puppetry — IntentionFilter: the stability layer over the per-frame intention (DESIGN.md item 7;
// "Real trackers": about 0.5 s of hysteresis on the DM / HC decision). A raw per-frame decision
// flickers; the filter holds the current (mode, motion, performer parts) until a different one
// has persisted for `confirm` seconds and the current one has lasted `min_dwell` seconds.
// One-shot motions (jumps) confirm faster (`confirm_one_shot`), since they are brief.
// Latency (issue 12 item 3; lags measured with scripts/lag-report.py, docs/latency.md):
//   motion evidence  a change of motion counts the time the raw output has shown the new motion
//                    in any mode (a window straddling two motions reads "HC of the new motion"
//                    before "MC of it"), once the candidate itself has held `confirm_fast`;
//   refinement       a change that keeps the motion (MC <-> HC, other performer parts) needs
//                    `refine_confirm` and `refine_dwell` instead of confirm / min_dwell.
// Within the held state, clip / clip_time / distance pass through from the raw intention.
// Disabled (options.enabled = false) it passes everything through. No allocation.
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>

#include <algorithm>
#include <cstdint>

namespace puppetry {

struct IntentionFilterOptions {
  bool enabled = true;
  double confirm = 0.2;           ///< s a new decision must persist before it is taken
  double confirm_one_shot = 0.08; ///< s, the same for one-shot motions (jumps)
  double min_dwell = 0.4;         ///< s the current decision is kept at least
  bool motion_evidence = true;    ///< the new motion's time in any mode counts toward `confirm`
  double confirm_fast = 0.067;    ///< s the candidate itself must hold when motion evidence confirms it
  double refine_confirm = 0.1;    ///< s, confirm of a change that keeps the motion (mode / parts only)
  double refine_dwell = 0.2;      ///< s, min_dwell before such a change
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
  }

  /// Filters one frame's raw intention (dt: seconds since the last call).
  const Intention& update(const Intention& raw, double dt) {
    if (!opt_.enabled || !started_) {
      current_ = raw;
      started_ = true;
      dwell_ = 0;
      cand_time_ = 0;
      has_cand_ = false;
      run_motion_ = raw.mode == Mode::DM ? -1 : raw.motion;
      run_time_ = 0;
      return current_;
    }
    dwell_ += dt;
    const int m = raw.mode == Mode::DM ? -1 : raw.motion;
    if (m == run_motion_) run_time_ += dt;
    else {
      run_motion_ = m;
      run_time_ = 0;
    }
    if (same(raw, current_)) {
      pass_through(raw);
      has_cand_ = false;
      cand_time_ = 0;
      return current_;
    }
    if (has_cand_ && same(raw, cand_)) cand_time_ += dt;
    else {
      cand_ = raw;
      has_cand_ = true;
      cand_time_ = 0;
    }
    const bool shot = raw.motion >= 0 && raw.motion < 64 && ((one_shot_ >> raw.motion) & 1u);
    const int cur_m = current_.mode == Mode::DM ? -1 : current_.motion;
    double need = shot ? opt_.confirm_one_shot : opt_.confirm, dwell = opt_.min_dwell, evidence = cand_time_;
    if (m >= 0 && m == cur_m) {  // refinement: same motion, other mode or parts
      need = std::min(need, opt_.refine_confirm);
      dwell = opt_.refine_dwell;
    } else if (opt_.motion_evidence && m >= 0 && cand_time_ + 1e-9 >= opt_.confirm_fast) {
      evidence = std::max(evidence, run_time_);
    }
    if (evidence + 1e-9 >= need && (dwell_ + 1e-9 >= dwell || shot)) {
      current_ = raw;
      dwell_ = 0;
      has_cand_ = false;
      cand_time_ = 0;
    }
    return current_;
  }

  const Intention& current() const { return current_; }

 private:
  static BodyPartMask parts(const Intention& i) {
    return i.mode == Mode::HC ? static_cast<BodyPartMask>(i.user_parts | body_parts_of(i.g_u)) : BodyPartMask(0);
  }
  static bool same(const Intention& a, const Intention& b) {
    return a.mode == b.mode && (a.mode == Mode::DM || a.motion == b.motion) && parts(a) == parts(b);
  }
  void pass_through(const Intention& raw) {
    current_.clip = raw.clip;
    current_.clip_time = raw.clip_time;
    current_.db_clip = raw.db_clip;
    current_.db_clip_time = raw.db_clip_time;
    current_.distance = raw.distance;
    current_.combination = raw.combination;
    current_.g_mc = raw.g_mc;
    current_.g_u = raw.g_u;
  }

  IntentionFilterOptions opt_;
  std::uint64_t one_shot_ = 0;
  Intention current_, cand_;
  bool started_ = false, has_cand_ = false;
  double dwell_ = 0, cand_time_ = 0;
  int run_motion_ = -1;   ///< the raw output's motion (-1 = DM) and how long it has lasted
  double run_time_ = 0;
};

}  // namespace puppetry
