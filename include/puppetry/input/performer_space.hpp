// puppetry — performer space: the input path between a body tracker and the recogniser, so that a
// performer mimicking on the spot is compared with the database in the database's terms (paper
// Sect. 6.2.2 "personalization"; DESIGN.md "Real trackers": sensor tilt, joint definitions that
// differ more than body sizes, yaw-rate noise of 0.18-0.46 rad/s at rest and a HipCenter that
// bobs 8-26 cm while the arms wave).
//
//   BodyProportions       a mean pose as bone vectors in the heading frame (x left, y up, z
//                         forward) plus bone lengths: of the performer standing, or of the
//                         database's idle windows.
//   PerformerCalibration  one call, calibrate(frames...), over ~2 s of the performer standing:
//                         the sensor tilt (the vertical from feet to head and neck, as
//                         StandingCalibration) and the mapping of the performer's standing pose
//                         onto the database's mean idle pose (trunk joints by offsets in the
//                         heading frame, limb and head segments by length ratios). apply() is
//                         per frame, allocation-free.
//   PerformerStabiliser   per frame, allocation-free: the heading (from the hip and shoulder
//                         lines, as HeadingFeatures takes it) filtered by a One Euro filter and
//                         the frame turned about the root onto the filtered heading; the root
//                         height filtered likewise and the frame shifted vertically onto it.
//                         Relative joint positions (the features) are unchanged by the shift;
//                         only the root's yaw rate and vertical velocity lose their noise.
//   PerformerInput        calibration + stabiliser in one object for the frame loop.
//
// Frames are the 15 TrackerJoints (map other trackers with their JointMap first: kinect_v1_map,
// kinect_v2_map, msr_action3d_map, nite2_map synthesise torso = mid(hip centre, shoulder centre)
// and take the ankle as the foot). Runtime parts never allocate.
#pragma once

#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/tracker_filter.hpp>
#include <puppetry/input/tracker_normaliser.hpp>
#include <puppetry/recognition/heading_features.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>

namespace puppetry {

namespace detail {
/// Chain order of the 15 TrackerJoints (every parent before its children, the root first).
inline const std::array<int, kTrackerJointCount>& tracker_chain_order() {
  static const std::array<int, kTrackerJointCount> o = {kTorso,     kNeck,      kHead,      kLeftShoulder, kRightShoulder,
                                                        kLeftElbow, kRightElbow, kLeftHand, kRightHand,    kLeftHip,
                                                        kRightHip,  kLeftKnee,  kRightKnee, kLeftFoot,     kRightFoot};
  return o;
}
/// Joints attached to the trunk (mapped by an offset in the heading frame, not a length ratio).
inline bool trunk_joint(int j) {
  return j == kNeck || j == kLeftShoulder || j == kRightShoulder || j == kLeftHip || j == kRightHip;
}
/// Rotates v about +Y by angle a.
inline Eigen::Vector3d yaw_rotate(const Eigen::Vector3d& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return Eigen::Vector3d(c * v.x() + s * v.z(), v.y(), -s * v.x() + c * v.z());
}
}  // namespace detail

/// A mean pose: per TrackerJoint the vector from its parent (tracker_joint_parent) in the
/// frame's heading frame (x = left, y = up, z = forward; the root's is zero) and the mean bone
/// length, over `frames` fully tracked frames.
struct BodyProportions {
  std::array<Eigen::Vector3d, kTrackerJointCount> offset;
  std::array<double, kTrackerJointCount> length;
  double height = 0.0;  ///< mean head height above the mean of the feet, m
  int frames = 0;

  BodyProportions() {
    offset.fill(Eigen::Vector3d::Zero());
    length.fill(0.0);
  }
  bool valid() const { return frames > 0; }

  /// Accumulates one frame (skipped unless all 15 joints are tracked). Call finish() after.
  void add(const TrackerFrame& f) {
    for (int j = 0; j < kTrackerJointCount; ++j)
      if (!f.tracked(j)) return;
    const double psi = HeadingFeatures::heading_yaw(f);
    for (int j = 0; j < kTrackerJointCount; ++j) {
      const int p = tracker_joint_parent(j);
      if (p < 0) continue;
      const Eigen::Vector3d v = f.position[j] - f.position[p];
      // world -> heading frame: rotate by -psi (heading_yaw takes +Z to forward)
      sum_offset_[j] += detail::yaw_rotate(v, -psi);
      sum_length_[j] += v.norm();
    }
    sum_height_ += f.position[kHead].y() - 0.5 * (f.position[kLeftFoot].y() + f.position[kRightFoot].y());
    ++n_;
  }
  /// Turns the sums into means; throws puppetry::Error when no frame was usable.
  BodyProportions& finish(const std::string& what = "BodyProportions") {
    if (n_ == 0) throw Error(what + ": no frame with all 15 joints tracked");
    for (int j = 0; j < kTrackerJointCount; ++j) {
      offset[j] = sum_offset_[j] / n_;
      length[j] = sum_length_[j] / n_;
    }
    height = sum_height_ / n_;
    frames = n_;
    return *this;
  }

 private:
  std::array<Eigen::Vector3d, kTrackerJointCount> sum_offset_ = [] {
    std::array<Eigen::Vector3d, kTrackerJointCount> a;
    a.fill(Eigen::Vector3d::Zero());
    return a;
  }();
  std::array<double, kTrackerJointCount> sum_length_{};
  double sum_height_ = 0.0;
  int n_ = 0;
};

/// Proportions of frames[0..n) (offline).
inline BodyProportions proportions_of(const TrackerFrame* frames, int n, const std::string& what = "proportions_of") {
  BodyProportions b;
  for (int k = 0; k < n; ++k) b.add(frames[k]);
  return b.finish(what);
}

/// Options of calibrate().
struct CalibrationOptions {
  bool tilt = true;          ///< estimate and remove the sensor tilt (StandingCalibration)
  bool proportions = true;   ///< map the standing pose onto the database's idle pose
  double foot_height = 0.08; ///< the feet (ankles) land this high above the floor
  int min_frames = 10;       ///< fewer usable frames: puppetry::Error
};

/// The result of a standing calibration, applied to every later frame (allocation-free).
struct PerformerCalibration {
  bool has_tilt = false;
  TiltCorrection tilt;
  bool has_proportions = false;
  BodyProportions performer;  ///< the performer standing (after tilt correction)
  BodyProportions database;   ///< the database's idle pose
  std::array<double, kTrackerJointCount> ratio{};        ///< database / performer bone length (limb and head segments)
  std::array<Eigen::Vector3d, kTrackerJointCount> delta;  ///< database - performer offset (trunk joints), heading frame

  PerformerCalibration() { delta.fill(Eigen::Vector3d::Zero()); ratio.fill(1.0); }

  /// The tilt in degrees (0 without one).
  double tilt_degrees() const { return has_tilt ? tilt.tilt() * 180.0 / 3.14159265358979323846 : 0.0; }
  /// Performer height / database height (head above feet), 1 without proportions.
  double size_ratio() const { return has_proportions && database.height > 0 ? performer.height / database.height : 1.0; }

  /// In place, the 15 TrackerJoints: tilt, then the standing-pose mapping (the root stays put,
  /// every other joint is rebuilt from its parent along the chain). Untracked joints are carried
  /// along with their parent's displacement. No allocation.
  void apply(TrackerFrame& f) const {
    if (has_tilt) tilt.apply(f);
    if (!has_proportions || f.joint_count < kTrackerJointCount) return;
    const double psi = HeadingFeatures::heading_yaw(f);
    std::array<Eigen::Vector3d, kTrackerJointCount> in;
    for (int j = 0; j < kTrackerJointCount; ++j) in[j] = f.position[j];
    for (int j : detail::tracker_chain_order()) {
      const int p = tracker_joint_parent(j);
      if (p < 0) continue;
      const Eigen::Vector3d v = in[j] - in[p];
      const Eigen::Vector3d w = detail::trunk_joint(j) ? Eigen::Vector3d(v + detail::yaw_rotate(delta[j], psi)) : Eigen::Vector3d(v * ratio[j]);
      f.position[j] = f.position[p] + w;
    }
  }
};

/// Calibrates from ~2 s of the performer standing still, facing the sensor (frames: 15
/// TrackerJoints, sensor coordinates with +Y roughly up). `database_idle`: the database's idle
/// proportions (database_idle_proportions() in performer_examples.hpp); null skips the pose
/// mapping. Throws puppetry::Error with fewer than options.min_frames usable frames. Offline.
inline PerformerCalibration calibrate(const TrackerFrame* frames, int n, const BodyProportions* database_idle,
                                      const CalibrationOptions& options = {}) {
  PerformerCalibration c;
  if (options.tilt) {
    StandingCalibration sc;
    for (int k = 0; k < n; ++k) sc.add(frames[k]);
    if (sc.frames() < options.min_frames)
      throw Error("calibrate: " + std::to_string(sc.frames()) + " standing frames with head, neck and feet tracked (need " +
                  std::to_string(options.min_frames) + ")");
    c.tilt = sc.correction(options.foot_height);
    c.has_tilt = true;
  }
  if (options.proportions && database_idle && database_idle->valid()) {
    BodyProportions b;
    for (int k = 0; k < n; ++k) {
      TrackerFrame f = frames[k];
      if (c.has_tilt) c.tilt.apply(f);
      b.add(f);
    }
    c.performer = b.finish("calibrate");
    if (c.performer.frames < options.min_frames)
      throw Error("calibrate: " + std::to_string(c.performer.frames) + " standing frames with every joint tracked (need " +
                  std::to_string(options.min_frames) + ")");
    c.database = *database_idle;
    for (int j = 0; j < kTrackerJointCount; ++j) {
      if (tracker_joint_parent(j) < 0) continue;
      if (detail::trunk_joint(j)) c.delta[j] = c.database.offset[j] - c.performer.offset[j];
      else c.ratio[j] = c.performer.length[j] > 1e-6 ? c.database.length[j] / c.performer.length[j] : 1.0;
    }
    c.has_proportions = true;
  }
  return c;
}

/// Options of PerformerStabiliser. The heading and the root height get One Euro filters
/// (tracker_filter.hpp); units rad and m.
struct StabiliserOptions {
  bool heading = true;
  OneEuroParams heading_filter{0.5, 0.3, 1.0, 0.5};  ///< min cutoff 0.5 Hz, beta 0.3 Hz per rad/s
  bool root_height = true;
  OneEuroParams height_filter{0.5, 2.0, 1.0, 0.5};   ///< min cutoff 0.5 Hz, beta 2 Hz per m/s
};

/// Heading and root-height stabiliser (runtime, allocation-free). Call reset() on a window reset.
class PerformerStabiliser {
 public:
  explicit PerformerStabiliser(const StabiliserOptions& o = {}) : opt_(o), yaw_(o.heading_filter), height_(o.height_filter) {}
  const StabiliserOptions& options() const { return opt_; }
  void reset() {
    yaw_.reset();
    height_.reset();
    started_ = false;
  }

  /// In place, the 15 TrackerJoints (untracked root: passed through and the filters restart).
  void apply(TrackerFrame& f) {
    if (!f.tracked(kTorso)) {
      reset();
      return;
    }
    const double dt = started_ ? f.time - last_time_ : 0.0;
    started_ = true;
    last_time_ = f.time;
    const Eigen::Vector3d root = f.position[kTorso];
    if (opt_.heading) {
      double raw = HeadingFeatures::heading_yaw(f, last_raw_);
      // unwrap next to the last filtered value
      raw = last_yaw_ + HeadingFeatures::wrap_angle(raw - last_yaw_);
      const double filtered = yaw_.filter(raw, dt);
      const double d = filtered - raw;
      last_raw_ = HeadingFeatures::wrap_angle(raw);
      last_yaw_ = filtered;
      if (d != 0.0)
        for (int j = 0; j < f.joint_count; ++j) f.position[j] = root + detail::yaw_rotate(f.position[j] - root, d);
    }
    if (opt_.root_height) {
      const double y = height_.filter(root.y(), dt);
      const double dy = y - root.y();
      for (int j = 0; j < f.joint_count; ++j) f.position[j].y() += dy;
    }
  }

 private:
  StabiliserOptions opt_;
  OneEuroFilter yaw_, height_;
  bool started_ = false;
  double last_time_ = 0.0, last_yaw_ = 0.0, last_raw_ = 0.0;
};

/// Calibration and stabiliser in one object: process() every 15-joint frame (after the
/// JointMap and the resampler). No allocation.
class PerformerInput {
 public:
  PerformerInput() = default;
  explicit PerformerInput(const PerformerCalibration& c, const StabiliserOptions& s = {}) : cal_(c), stab_(s) {}
  void set_calibration(const PerformerCalibration& c) { cal_ = c; }
  const PerformerCalibration& calibration() const { return cal_; }
  PerformerStabiliser& stabiliser() { return stab_; }
  void set_stabilise(bool on) { stabilise_ = on; }

  /// `reset`: the frame starts a new stretch (the resampler's reset flag).
  void process(TrackerFrame& f, bool reset) {
    cal_.apply(f);
    if (!stabilise_) return;
    if (reset) stab_.reset();
    stab_.apply(f);
  }
  void reset() { stab_.reset(); }

 private:
  PerformerCalibration cal_;
  PerformerStabiliser stab_;
  bool stabilise_ = true;
};

}  // namespace puppetry
