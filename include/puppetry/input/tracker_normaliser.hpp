// puppetry — tracker normalisation: resampling a tracker's irregular frames to a fixed rate with a
// window reset after gaps, following one body among several, and sensor tilt correction
// (DESIGN.md "Real trackers": UTKinect stores 5-8 skeletons a second with gaps of 5-8 s, and a
// real walk was recognised 70 % of the time only after correcting the sensor's 6-11 degree tilt;
// paper Sect. 4.1: clips are resampled to the tracker rate, so the tracker must have one).
//
// All of it is runtime code: fixed-size state, no heap allocation after construction.
//
//   TrackerResampler   push() irregular frames, pop() frames on a fixed grid t = k / rate, by
//                      linear interpolation between the two input frames around each grid time;
//                      no interpolation across a gap longer than max_gap (default 0.5 s): the
//                      first output after a gap (and the very first) carries reset = true, the
//                      signal to clear feature windows and filters.
//   BodyFollower       picks, among the bodies seen at one instant, the one nearest to the body
//                      followed so far (by the centroid of tracked joints); FollowedBody<Source>
//                      does it on a skeleton source whose frames carry body ids.
//   TiltCorrection     a rigid transform levelling the sensor: from a floor plane (the floor
//                      becomes y = 0) or from StandingCalibration (the vertical is the direction
//                      from the mean of the feet to the mean of head and neck over a standing
//                      interval).
//   TrackerNormaliser  tilt + resampling in one object; NormalisedSource<Source> wraps a source.
#pragma once

#include <puppetry/core/rotation.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace puppetry {

/// Resamples irregular tracker frames to a fixed rate. Call push() for every input frame (times
/// non-decreasing), then pop() until it returns false. A frame with the same time as the previous
/// one replaces it; a frame earlier than the previous one is ignored (counted in dropped()).
class TrackerResampler {
 public:
  explicit TrackerResampler(double rate = 30.0, double max_gap = 0.5) : rate_(rate), max_gap_(max_gap) {
    if (!(rate > 0) || !std::isfinite(rate)) throw Error("TrackerResampler: rate must be positive");
    if (!(max_gap > 0)) throw Error("TrackerResampler: max_gap must be positive");
  }

  double rate() const { return rate_; }
  double max_gap() const { return max_gap_; }

  void push(const TrackerFrame& in) {
    if (!std::isfinite(in.time)) {
      ++dropped_;
      return;
    }
    if (!have_cur_) {
      start(in);
      return;
    }
    if (in.time < cur_.time) {
      ++dropped_;
      return;
    }
    if (in.time == cur_.time) {
      cur_ = in;
      return;
    }
    if (in.time - cur_.time > max_gap_) {
      ++gaps_;
      start(in);
      return;
    }
    prev_ = cur_;
    have_prev_ = true;
    cur_ = in;
  }

  /// The next output frame, at time k / rate. `reset` is true on the first frame after the start,
  /// a clear() or a gap. False when more input is needed.
  bool pop(TrackerFrame& out, bool& reset) {
    if (!have_cur_) return false;
    constexpr double eps = 1e-9;
    for (;;) {
      const double g = static_cast<double>(next_k_) / rate_;
      if (g > cur_.time + eps) return false;
      if (have_prev_ && g + eps < prev_.time) {  // the consumer skipped pops: jump ahead
        next_k_ = grid_index(prev_.time);
        continue;
      }
      if (!have_prev_ || g >= cur_.time - eps) {
        out = cur_;
      } else {
        const double w = (g - prev_.time) / (cur_.time - prev_.time);
        interpolate(prev_, cur_, w, out);
      }
      out.time = g;
      reset = pending_reset_;
      pending_reset_ = false;
      ++next_k_;
      return true;
    }
  }

  /// Forgets all input; the next output carries reset = true.
  void clear() {
    have_cur_ = have_prev_ = false;
    pending_reset_ = true;
  }

  int gaps() const { return gaps_; }
  int dropped() const { return dropped_; }

  /// Linear interpolation of two frames: positions lerp when the joint is tracked in both (the
  /// confidence is then the smaller one); otherwise the nearer frame's joint is taken as it is.
  static void interpolate(const TrackerFrame& a, const TrackerFrame& b, double w, TrackerFrame& out) {
    out.time = (1.0 - w) * a.time + w * b.time;
    out.joint_count = b.joint_count;
    for (int j = 0; j < b.joint_count; ++j) {
      const bool ta = a.tracked(j), tb = b.tracked(j);
      if (ta && tb) {
        out.position[j] = (1.0 - w) * a.position[j] + w * b.position[j];
        out.confidence[j] = std::min(a.confidence[j], b.confidence[j]);
      } else {
        const TrackerFrame& n = w < 0.5 ? a : b;
        out.position[j] = n.position[j];
        out.confidence[j] = n.confidence[j];
      }
    }
    for (int j = b.joint_count; j < TrackerFrame::kMaxJoints; ++j) {
      out.position[j] = Eigen::Vector3d::Zero();
      out.confidence[j] = 0.0f;
    }
  }

 private:
  std::int64_t grid_index(double t) const { return static_cast<std::int64_t>(std::ceil(t * rate_ - 1e-6)); }
  void start(const TrackerFrame& in) {
    cur_ = in;
    have_cur_ = true;
    have_prev_ = false;
    next_k_ = grid_index(in.time);
    pending_reset_ = true;
  }

  double rate_, max_gap_;
  TrackerFrame prev_, cur_;
  bool have_prev_ = false, have_cur_ = false, pending_reset_ = true;
  std::int64_t next_k_ = 0;
  int gaps_ = 0, dropped_ = 0;
};

/// Centroid of a frame's tracked joints (NaN when none is tracked). With `origin_untracked`, a
/// joint exactly at (0,0,0) counts as untracked (a Kinect's "not tracked" in files without
/// confidences; RetargetOptions::origin_untracked).
inline Eigen::Vector3d tracked_centroid(const TrackerFrame& f, bool origin_untracked = false) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  int n = 0;
  for (int j = 0; j < f.joint_count; ++j)
    if (f.tracked(j) && !(origin_untracked && f.position[j].isZero(0.0))) {
      s += f.position[j];
      ++n;
    }
  return n ? Eigen::Vector3d(s / n) : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
}

/// Follows one body when a tracker reports several. choose() gets the candidate frames of one
/// instant and returns the index of the one whose centroid (of tracked joints) is nearest to the
/// followed body's last centroid, provided it lies within `max_jump + max_speed * dt` of it;
/// otherwise -1: the followed body is not among them (another person walked into view), and the
/// instant should be skipped. With no body followed yet, or when the followed one was last
/// chosen more than `lost_after` seconds before, it takes the most completely tracked candidate,
/// ties to the one nearest the sensor's axis (smallest |x|: in the world convention the sensor
/// looks along -Z from the origin).
///
/// accept() is the same rule for a stream that interleaves the bodies frame by frame without
/// ids (what a Controller sees: ControllerOptions::follow_body): one candidate at a time, on
/// the caller's clock.
class BodyFollower {
 public:
  struct Config {
    double lost_after = 1.0;  ///< s without the followed body before another one is taken
    double max_jump = 0.3;    ///< m a centroid may move between instants regardless of time
    double max_speed = 4.0;   ///< m/s a centroid may move on top of max_jump
    bool origin_untracked = false;  ///< joints exactly at (0,0,0) do not count (tracked_centroid)
  };
  BodyFollower() : BodyFollower(Config()) {}
  explicit BodyFollower(const Config& c) : cfg_(c) {}
  const Config& config() const { return cfg_; }

  /// Candidates of the instant candidates[0].time; the followed one's index, or -1.
  int choose(const TrackerFrame* candidates, int count) {
    if (count <= 0) return -1;
    return choose_at(candidates, count, candidates[0].time);
  }

  /// One frame at time `t` (seconds on the caller's clock, non-decreasing): true when it is the
  /// followed body (or, none being followed, it is taken), false when it is another body. A
  /// frame with no tracked joint carries no body: it is accepted and changes nothing (after
  /// `lost_after` of those the next body is taken wherever it is).
  bool accept(const TrackerFrame& f, double t) {
    if (!tracked_centroid(f, cfg_.origin_untracked).allFinite()) return true;
    return choose_at(&f, 1, t) == 0;
  }

  /// Candidates seen at time `t`; the followed one's index, or -1.
  int choose_at(const TrackerFrame* candidates, int count, double t) {
    if (count <= 0) return -1;
    const double dt = t - last_time_;
    const bool lost = !have_ || !(dt <= cfg_.lost_after);
    int best = -1;
    double best_score = std::numeric_limits<double>::infinity();
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector3d c = tracked_centroid(candidates[k], cfg_.origin_untracked);
      if (!c.allFinite()) continue;
      double score;
      if (lost) {
        int n = 0;
        for (int j = 0; j < candidates[k].joint_count; ++j) n += candidates[k].tracked(j);
        score = -1000.0 * n + std::abs(c.x());
      } else {
        score = (c - last_).norm();
        if (score > cfg_.max_jump + cfg_.max_speed * std::max(dt, 0.0)) continue;
      }
      if (score < best_score) {
        best_score = score;
        best = k;
      }
    }
    if (best < 0) return -1;
    last_ = tracked_centroid(candidates[best], cfg_.origin_untracked);
    last_time_ = t;
    have_ = true;
    return best;
  }

  void clear() { have_ = false; }
  bool following() const { return have_; }
  const Eigen::Vector3d& position() const { return last_; }

 private:
  Config cfg_;
  bool have_ = false;
  double last_time_ = 0.0;
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
};

/// A skeleton source that follows one body of a multi-body source: consecutive frames with
/// equal time are the bodies of one instant (up to kMaxBodies; Kinect v1 tracks 6, v2 6); it
/// yields the chosen body's frame and skips instants where the followed body is absent (see
/// BodyFollower). body() is the chosen frame's body id.
template <class Source>
class FollowedBody {
  PUPPETRY_ASSERT_SKELETON_SOURCE(Source);

 public:
  static constexpr int kMaxBodies = 8;
  explicit FollowedBody(Source& s, const BodyFollower::Config& c = {}) : src_(&s), follower_(c) {}

  bool next(TrackerFrame& out) {
    for (;;) {
      const int r = next_group();
      if (r == -2) return false;
      if (r >= 0) {
        out = group_[r];
        body_ = ids_[r];
        return true;
      }
    }
  }
  const JointSet& joints() const { return src_->joints(); }
  double nominal_rate() const { return src_->nominal_rate(); }
  int body() const { return body_; }

 private:
  // Reads the bodies of one instant; the chosen index, -1 when none is the followed body, -2 at
  // the end of the stream.
  int next_group() {
    int n = 0;
    if (!have_look_) {
      if (!src_->next(look_)) return -2;
      look_body_ = source_body(*src_);
    }
    have_look_ = false;
    group_[n] = look_;
    ids_[n++] = look_body_;
    while (src_->next(look_)) {
      look_body_ = source_body(*src_);
      if (look_.time == group_[0].time && n < kMaxBodies) {
        group_[n] = look_;
        ids_[n++] = look_body_;
      } else if (look_.time == group_[0].time) {
        continue;  // more bodies than kMaxBodies at one instant: ignore the rest
      } else {
        have_look_ = true;
        break;
      }
    }
    return follower_.choose(group_.data(), n);
  }

  Source* src_;
  BodyFollower follower_;
  std::array<TrackerFrame, kMaxBodies> group_;
  std::array<int, kMaxBodies> ids_{};
  TrackerFrame look_;
  int look_body_ = 0, body_ = 0;
  bool have_look_ = false;
};

/// A rigid transform p' = R p + t that levels a tilted sensor: the measured up direction becomes
/// +Y (by the smallest rotation, so the heading is kept) and the floor y = 0.
struct TiltCorrection {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  /// From a floor plane a*x + b*y + c*z + d = 0 in sensor coordinates (the normal (a,b,c)
  /// pointing up, as Kinect SDK / NiTE2 give it; a downward normal is flipped). The floor
  /// becomes y = 0 and its normal +Y. Throws puppetry::Error for a degenerate plane.
  static TiltCorrection from_floor(const Eigen::Vector4d& plane) {
    Eigen::Vector3d n = plane.head<3>();
    double d = plane[3];
    const double len = n.norm();
    if (!(len > 1e-9) || !plane.allFinite()) throw Error("TiltCorrection: degenerate floor plane");
    n /= len;
    d /= len;
    if (n.y() < 0) {
      n = -n;
      d = -d;
    }
    TiltCorrection c;
    c.rotation = rotation_between(n, Eigen::Vector3d::UnitY()).toRotationMatrix();
    c.translation = Eigen::Vector3d(0, d, 0);  // y' = n.p, height above floor = n.p + d
    return c;
  }

  /// From a measured up direction; `point` (e.g. the feet) is placed at height `height`.
  static TiltCorrection from_up(const Eigen::Vector3d& up, const Eigen::Vector3d& point, double height) {
    if (!(up.norm() > 1e-9) || !up.allFinite()) throw Error("TiltCorrection: degenerate up direction");
    TiltCorrection c;
    c.rotation = rotation_between(up.normalized(), Eigen::Vector3d::UnitY()).toRotationMatrix();
    c.translation = Eigen::Vector3d(0, height - (c.rotation * point).y(), 0);
    return c;
  }

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  /// In place, every used joint (untracked ones too, so they stay in the same frame).
  void apply(TrackerFrame& f) const {
    for (int j = 0; j < f.joint_count; ++j) f.position[j] = rotation * f.position[j] + translation;
  }
  /// Angle (radians) between the sensor's up direction and the true vertical.
  double tilt() const { return std::acos(std::clamp(rotation(1, 1), -1.0, 1.0)); }
};

/// Estimates the vertical from a standing interval: the direction from the mean of the feet to
/// the mean of head and neck. Feed it frames of the performer standing (about 2 s); frames
/// where any of those joints is untracked are skipped. Joint indices default to the 15
/// TrackerJoints; pass others for raw joint sets (Kinect v1: head 3, neck 2, ankles 14, 18).
class StandingCalibration {
 public:
  StandingCalibration(int head = kHead, int neck = kNeck, int left_foot = kLeftFoot, int right_foot = kRightFoot)
      : head_(head), neck_(neck), lf_(left_foot), rf_(right_foot) {}

  void add(const TrackerFrame& f) {
    if (!f.tracked(head_) || !f.tracked(neck_) || !f.tracked(lf_) || !f.tracked(rf_)) return;
    top_ += 0.5 * (f.position[head_] + f.position[neck_]);
    feet_ += 0.5 * (f.position[lf_] + f.position[rf_]);
    ++n_;
  }
  int frames() const { return n_; }
  void clear() {
    top_.setZero();
    feet_.setZero();
    n_ = 0;
  }
  /// The estimated up direction (unit); throws puppetry::Error with no frames.
  Eigen::Vector3d up() const {
    if (n_ == 0) throw Error("StandingCalibration: no standing frame with head, neck and feet tracked");
    return (top_ - feet_).normalized();
  }
  Eigen::Vector3d feet() const { return feet_ / std::max(n_, 1); }
  /// The levelling transform; the mean of the feet lands at `foot_height` (tracker feet points sit
  /// at the ankles, about 0.08 m above the floor).
  TiltCorrection correction(double foot_height = 0.08) const { return TiltCorrection::from_up(up(), feet(), foot_height); }

 private:
  int head_, neck_, lf_, rf_;
  Eigen::Vector3d top_ = Eigen::Vector3d::Zero(), feet_ = Eigen::Vector3d::Zero();
  int n_ = 0;
};

/// Tilt correction and resampling in one object (body following, when needed, goes before it:
/// FollowedBody). push() raw frames, pop() levelled frames at the fixed rate.
class TrackerNormaliser {
 public:
  struct Config {
    double rate = 30.0;     ///< output frames per second
    double max_gap = 0.5;   ///< seconds without input after which the windows reset
  };
  TrackerNormaliser() : TrackerNormaliser(Config()) {}
  explicit TrackerNormaliser(const Config& c) : resampler_(c.rate, c.max_gap) {}

  void set_tilt(const TiltCorrection& t) {
    tilt_ = t;
    have_tilt_ = true;
  }
  void clear_tilt() { have_tilt_ = false; }
  const TiltCorrection& tilt() const { return tilt_; }

  void push(const TrackerFrame& in) {
    if (have_tilt_) {
      work_ = in;
      tilt_.apply(work_);
      resampler_.push(work_);
    } else {
      resampler_.push(in);
    }
  }
  bool pop(TrackerFrame& out, bool& reset) { return resampler_.pop(out, reset); }
  void clear() { resampler_.clear(); }
  const TrackerResampler& resampler() const { return resampler_; }

 private:
  TrackerResampler resampler_;
  TiltCorrection tilt_;
  bool have_tilt_ = false;
  TrackerFrame work_;
};

/// A skeleton source delivering another source's frames levelled and resampled to a fixed rate.
/// window_reset() is true for the frame just returned when it starts a new stretch.
template <class Source>
class NormalisedSource {
  PUPPETRY_ASSERT_SKELETON_SOURCE(Source);

 public:
  NormalisedSource(Source& s, const TrackerNormaliser::Config& c = {}) : src_(&s), norm_(c), rate_(c.rate) {}
  TrackerNormaliser& normaliser() { return norm_; }

  bool next(TrackerFrame& out) {
    for (;;) {
      if (norm_.pop(out, reset_)) return true;
      if (!src_->next(in_)) return false;
      norm_.push(in_);
    }
  }
  const JointSet& joints() const { return src_->joints(); }
  double nominal_rate() const { return rate_; }
  bool window_reset() const { return reset_; }

 private:
  Source* src_;
  TrackerNormaliser norm_;
  double rate_;
  TrackerFrame in_;
  bool reset_ = false;
};

}  // namespace puppetry
