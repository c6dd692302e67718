// puppetry — IntentionFilter: the stability layer over the per-frame intention (DESIGN.md item 7;
// "Real trackers": about 0.5 s of hysteresis on the DM / HC decision). A raw per-frame decision
// flickers; the filter holds the current (mode, motion, performer parts) until a different one
// has persisted for `confirm` seconds and the current one has lasted `min_dwell` seconds.
// One-shot motions (jumps) confirm faster (`confirm_one_shot`), since they are brief.
// Within the held state, clip / clip_time / distance pass through from the raw intention.
// Disabled (options.enabled = false) it passes everything through. No allocation.
#pragma once

#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>

#include <cstdint>

namespace puppetry {

struct IntentionFilterOptions {
  bool enabled = true;
  double confirm = 0.2;           ///< s a new decision must persist before it is taken
  double confirm_one_shot = 0.08; ///< s, the same for one-shot motions (jumps)
  double min_dwell = 0.4;         ///< s the current decision is kept at least
};

class IntentionFilter {
 public:
  /// `one_shot_motions`: bit i set when motion i plays once (see MotionInfo::one_shot).
  explicit IntentionFilter(IntentionFilterOptions opt = {}, std::uint64_t one_shot_motions = 0)
      : opt_(opt), one_shot_(one_shot_motions) {}

  IntentionFilterOptions& options() { return opt_; }
  void reset() { started_ = false; }

  /// Filters one frame's raw intention (dt: seconds since the last call).
  const Intention& update(const Intention& raw, double dt) {
    if (!opt_.enabled || !started_) {
      current_ = raw;
      started_ = true;
      dwell_ = 0;
      cand_time_ = 0;
      has_cand_ = false;
      return current_;
    }
    dwell_ += dt;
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
    const double need = shot ? opt_.confirm_one_shot : opt_.confirm;
    if (cand_time_ + 1e-9 >= need && (dwell_ + 1e-9 >= opt_.min_dwell || shot)) {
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
};

}  // namespace puppetry
