// Reliability test support (issue 7): a stream wrapper that injects the faults real body
// trackers show (DESIGN.md "Real trackers"; Kinect/NiTE behaviour) into a skeleton stream, and
// a driver that runs a Controller over a stream, clean and faulted, and measures what happens.
//
// Faults (each over a time span [begin, end) of the underlying stream's clock):
//   kDropFrames      no frames at all (the engine gets none; the next update has a long dt)
//   kRepeatTime      timestamps stuck at the value at `begin` (positions move on)
//   kBackwardsTime   timestamps run backwards from `begin`
//   kNaN / kInf      the joints in `joints` get NaN / +-inf coordinates (confidence stays 1)
//   kOrigin          the joints in `joints` sit at (0,0,0) with confidence 1 (a Kinect's "not
//                    tracked" in files without confidences, e.g. UTKinect)
//   kZeroConfidence  every joint has confidence 0 (positions keep the last values)
//   kLimbLost        the joints in `joints` have confidence 0 and drift (a lost arm)
//   kPerformerLeaves every joint has confidence 0 and sits at the origin (no body); at `end`
//                    the performer comes back `shift` metres away
//   kSecondPerson    every other frame is a second person (the same stream shifted by `shift`
//                    and delayed by 0.7 s), at the same timestamp, another body id
//   kJump            the whole skeleton is displaced by `shift` (a tracker re-registration)
#pragma once

#include <puppetry/core/intention.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <deque>
#include <limits>
#include <string>
#include <vector>

namespace reliability {

using namespace puppetry;

enum class Fault {
  kNone,
  kDropFrames,
  kRepeatTime,
  kBackwardsTime,
  kNaN,
  kInf,
  kOrigin,
  kZeroConfidence,
  kLimbLost,
  kPerformerLeaves,
  kSecondPerson,
  kJump
};

inline const char* fault_name(Fault f) {
  switch (f) {
    case Fault::kNone: return "none";
    case Fault::kDropFrames: return "dropped frames";
    case Fault::kRepeatTime: return "repeated timestamps";
    case Fault::kBackwardsTime: return "backwards timestamps";
    case Fault::kNaN: return "NaN coordinates";
    case Fault::kInf: return "inf coordinates";
    case Fault::kOrigin: return "joints at the origin";
    case Fault::kZeroConfidence: return "zero confidence";
    case Fault::kLimbLost: return "limb lost";
    case Fault::kPerformerLeaves: return "performer leaves and returns";
    case Fault::kSecondPerson: return "second person";
    case Fault::kJump: return "skeleton jumps";
  }
  return "?";
}

struct FaultSpan {
  Fault fault = Fault::kNone;
  double begin = 0.0, end = 0.0;
  JointMask joints = 0;                       ///< for kNaN, kInf, kOrigin, kLimbLost
  Eigen::Vector3d shift = Eigen::Vector3d(1.5, 0.0, 1.0);  ///< kPerformerLeaves, kSecondPerson, kJump
};

/// Arm joints (right shoulder excluded) and a leg, as masks.
inline JointMask right_arm() { return (1u << kRightElbow) | (1u << kRightHand); }
inline JointMask left_leg() { return (1u << kLeftKnee) | (1u << kLeftFoot); }

/// Wraps a skeleton source; next() applies the spans active at the underlying frame's time.
/// `body()` tells which person a frame is (0 performer, 1 second person).
template <class Source>
class FaultInjector {
 public:
  FaultInjector(Source& s, std::vector<FaultSpan> spans) : src_(&s), spans_(std::move(spans)) {}

  bool next(TrackerFrame& f) {
    if (pending_second_) {
      f = second_;
      pending_second_ = false;
      body_ = 1;
      return true;
    }
    for (;;) {
      if (!src_->next(f)) return false;
      const double t = f.time;
      true_time_ = t;
      history_.push_back(f);
      while (history_.size() > 64) history_.pop_front();
      bool drop = false;
      body_ = 0;
      for (const FaultSpan& s : spans_) {
        const bool on = t >= s.begin && t < s.end;
        if (s.fault == Fault::kPerformerLeaves && t >= s.end) shift(f, s.shift);
        if (!on) continue;
        switch (s.fault) {
          case Fault::kNone: break;
          case Fault::kDropFrames: drop = true; break;
          case Fault::kRepeatTime: f.time = s.begin; break;
          case Fault::kBackwardsTime: f.time = s.begin - (t - s.begin); break;
          case Fault::kNaN: set(f, s.joints, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()), 1.0f); break;
          case Fault::kInf: set(f, s.joints, Eigen::Vector3d(INFINITY, -INFINITY, INFINITY), 1.0f); break;
          case Fault::kOrigin: set(f, s.joints, Eigen::Vector3d::Zero(), 1.0f); break;
          case Fault::kZeroConfidence:
            for (int j = 0; j < f.joint_count; ++j) f.confidence[j] = 0.0f;
            break;
          case Fault::kLimbLost:
            for (int j = 0; j < f.joint_count; ++j)
              if (s.joints & (JointMask(1) << j)) {
                f.confidence[j] = 0.0f;
                f.position[j] += Eigen::Vector3d(0.3 * (t - s.begin), -0.1, 0.0);
              }
            break;
          case Fault::kPerformerLeaves: set(f, ~JointMask(0), Eigen::Vector3d::Zero(), 0.0f); break;
          case Fault::kSecondPerson: {
            // the performer's own stream 0.7 s earlier, displaced: another person nearby
            const std::size_t lag = std::min<std::size_t>(history_.size() - 1, 21);
            second_ = history_[history_.size() - 1 - lag];
            second_.time = f.time;
            shift(second_, s.shift);
            pending_second_ = true;
            break;
          }
          case Fault::kJump: shift(f, s.shift); break;
        }
      }
      if (!drop) return true;
      pending_second_ = false;
    }
  }
  const JointSet& joints() const { return src_->joints(); }
  double nominal_rate() const { return src_->nominal_rate(); }
  int body() const { return body_; }
  /// The underlying stream's time of the last frame (before timestamp faults).
  double true_time() const { return true_time_; }

 private:
  static void set(TrackerFrame& f, JointMask m, const Eigen::Vector3d& p, float c) {
    for (int j = 0; j < f.joint_count; ++j)
      if (m & (JointMask(1) << j)) {
        f.position[j] = p;
        f.confidence[j] = c;
      }
  }
  static void shift(TrackerFrame& f, const Eigen::Vector3d& d) {
    for (int j = 0; j < f.joint_count; ++j) f.position[j] += d;
  }

  Source* src_;
  std::vector<FaultSpan> spans_;
  std::deque<TrackerFrame> history_;
  TrackerFrame second_;
  bool pending_second_ = false;
  int body_ = 0;
  double true_time_ = 0.0;
};

/// What one run of a controller over a stream produced, per 1/rate tick of the true clock.
struct RunTrace {
  double rate = 30.0;
  std::vector<std::vector<Eigen::Vector3d>> rel;  ///< joint positions minus the pose root, per tick
  std::vector<Mode> mode;                          ///< per tick
  std::vector<int> motion;                         ///< per tick: the motion played (-1 none)
  std::vector<char> have;                          ///< tick got an update
  std::vector<double> step;                        ///< per tick: max joint move (root-relative) since the previous update, m
  std::vector<double> gap;                         ///< per tick: dt of its update, s
  long updates = 0, invalid = 0;                   ///< updates, updates with an invalid / non-finite result
  long other_updates = 0, other_moved = 0;         ///< updates with a frame of another body, and those that moved the pose
  double max_extent = 0.0;                         ///< max |joint - root| over all updates, m
};

/// Runs `ctl` over `src` (a FaultInjector or any source with true_time()), the engine calling
/// update() once per frame with dt = the true time since the previous update (1/rate normally,
/// longer after dropped frames, 0 for a second frame at one instant).
template <class Ctl, class Source>
RunTrace drive(Ctl& ctl, Source& src, double rate, int ticks) {
  RunTrace r;
  r.rate = rate;
  r.rel.assign(static_cast<std::size_t>(ticks), {});
  r.mode.assign(static_cast<std::size_t>(ticks), Mode::DM);
  r.motion.assign(static_cast<std::size_t>(ticks), -1);
  r.have.assign(static_cast<std::size_t>(ticks), 0);
  r.step.assign(static_cast<std::size_t>(ticks), 0.0);
  r.gap.assign(static_cast<std::size_t>(ticks), 0.0);
  TrackerFrame f;
  double last = 0.0;
  bool first = true;
  std::vector<Eigen::Vector3d> rel, prev;
  Eigen::Vector3d prev_root = Eigen::Vector3d::Zero();
  while (src.next(f)) {
    const double t = src.true_time();
    const double dt = first ? 1.0 / rate : std::max(0.0, t - last);
    first = false;
    last = t;
    const auto& st = ctl.update(f, dt);
    ++r.updates;
    bool ok = st.pose.valid() && st.root_position.allFinite() && std::isfinite(st.root_yaw);
    for (const auto& p : st.positions) ok = ok && p.allFinite();
    if (!ok) ++r.invalid;
    // In the root's heading frame: a character that faces another way after a mode change
    // (mode changes keep the character where it stands) still has the same pose.
    const Eigen::Vector3d fwd = st.pose.local.empty() ? Eigen::Vector3d::UnitZ() : st.pose.local[0] * Eigen::Vector3d::UnitZ();
    const double yaw = std::atan2(fwd.x(), fwd.z());
    const Eigen::Matrix3d unyaw = Eigen::AngleAxisd(-(std::isfinite(yaw) ? yaw : 0.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
    rel.resize(st.positions.size());
    double step = 0.0;
    for (std::size_t j = 0; j < st.positions.size(); ++j) {
      rel[j] = unyaw * (st.positions[j] - st.pose.root);
      if (ok) r.max_extent = std::max(r.max_extent, rel[j].norm());
      if (prev.size() == rel.size()) step = std::max(step, (rel[j] - prev[j]).norm());
    }
    // the whole state, not only the root-relative pose, tells whether another body moved it
    const bool moved = step > 0.0 || (prev.size() == rel.size() && st.pose.root != prev_root);
    if (source_body(src) != 0) {
      ++r.other_updates;
      if (moved) ++r.other_moved;
    }
    prev_root = st.pose.root;
    prev = rel;
    const long k = std::lround(t * rate);
    if (k < 0 || k >= ticks) continue;
    const auto kk = static_cast<std::size_t>(k);
    r.rel[kk] = rel;
    r.step[kk] = std::max(r.step[kk], step);
    r.gap[kk] = std::max(r.gap[kk], dt);
    r.mode[kk] = st.mode;
    r.motion[kk] = st.motion;
    r.have[kk] = 1;
  }
  return r;
}

/// Max joint distance (root-relative) between two traces at tick k (0 when either lacks it).
inline double tick_error(const RunTrace& a, const RunTrace& b, std::size_t k) {
  if (!a.have[k] || !b.have[k] || a.rel[k].size() != b.rel[k].size()) return 0.0;
  double e = 0.0;
  for (std::size_t j = 0; j < a.rel[k].size(); ++j) e = std::max(e, (a.rel[k][j] - b.rel[k][j]).norm());
  return e;
}

/// Seconds after `from` until the faulted trace agrees with the clean one for `hold` seconds;
/// +inf when it never does. A tick agrees when both runs are in the same mode and
///   * MC (the character plays a clip): they play the same motion. The clip's phase is not
///     compared: it is the player's own clock, which a fault may legitimately shift (after
///     dropped frames the decision can pass through another motion and restart the clip), and
///     nothing the performer does shows in it. Continuity is checked separately (max_step).
///   * DM / HC (the performer drives all or part of the body): the pose (joint positions relative
///     to the root, in the root's heading frame) is within `tol` metres of the clean run's.
inline double recovery_time(const RunTrace& clean, const RunTrace& faulted, double from, double tol, double hold = 2.0) {
  const long k0 = std::lround(from * clean.rate), n = static_cast<long>(clean.rel.size());
  const long need = std::lround(hold * clean.rate);
  long run = 0;
  for (long k = k0; k < n; ++k) {
    bool good = true;
    if (clean.have[k] && faulted.have[k]) {
      good = clean.mode[k] == faulted.mode[k];
      if (good && clean.mode[k] == Mode::MC) good = clean.motion[k] == faulted.motion[k];
      else if (good) good = tick_error(clean, faulted, static_cast<std::size_t>(k)) <= tol;
    }
    run = good ? run + 1 : 0;
    if (run >= need) return static_cast<double>(k - need + 1 - k0) / clean.rate;
  }
  return std::numeric_limits<double>::infinity();
}

/// Largest per-update pose move (root-relative joints, m) of a trace over ticks [from, to),
/// leaving out updates that come after a gap longer than `max_gap` s (the first frame after
/// dropped frames: the engine drew nothing meanwhile, so the change is not a jump on screen).
inline double max_step(const RunTrace& r, double from, double to, double max_gap = 0.1) {
  double m = 0.0;
  const long n = static_cast<long>(r.step.size());
  for (long k = std::max(0L, std::lround(from * r.rate)); k < std::min(n, std::lround(to * r.rate)); ++k)
    if (r.have[k] && r.gap[k] <= max_gap) m = std::max(m, r.step[k]);
  return m;
}

}  // namespace reliability
