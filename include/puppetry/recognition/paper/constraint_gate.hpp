// puppetry — the constrained-joint gate (paper Sect. 4.2: "a constrained joint denotes a joint that
// should stay static"; DESIGN item 2): which of the performer's joints stayed still over a window.
#pragma once

#include <puppetry/recognition/feature_window.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>

#include <string>
#include <vector>

namespace puppetry {

/// A joint is *still* over a window when it is tracked in at least one frame and, over the frames
/// in which it is tracked, max_t |p_j(t) − mean_t p_j| <= max_displacement (metres, in the
/// tracker's frame: the feet must not move in the room, whatever the root does; so stooping
/// with the feet planted passes and a real walk does not). A joint not tracked in any frame of
/// the window is not still. A search uses the mask: motion i is a candidate only when all of its
/// constrained joints are still. The gate never compares anything with the database clips.
///
/// Default 0.10 m: a planted foot under Kinect noise deviates by a few centimetres over 256 ms;
/// a stepping foot (swing speed 2–4 m/s) by 0.15–0.5 m. Switch the gate off (enabled = false:
/// every joint reported still) when the input is itself translated locomotion, e.g. when
/// evaluating on mocap clips, and say so in the evaluation.
struct StillnessGate {
  bool enabled = false;            ///< a default-constructed gate is off (watches no joints)
  double max_displacement = 0.10;  ///< metres
  std::vector<int> frame_joints;   ///< frame joint of recogniser joint k (FeatureSet::frame_joint)
  JointMask watch = kAllJoints;    ///< joints to test (MotionLabels::all_constrained()); others report still

  StillnessGate() = default;
  /// Over a feature set's joints (frame_joints from fs.frame_joint(k)); on unless `on` is false.
  template <class FeatureSet>
  StillnessGate(const FeatureSet& fs, JointMask watched, double max_disp = 0.10, bool on = true)
      : enabled(on), max_displacement(max_disp), watch(watched) {
    for (int k = 0; k < fs.joint_count(); ++k) frame_joints.push_back(fs.frame_joint(k));
    if (!(max_disp >= 0.0)) throw Error("StillnessGate: max_displacement " + std::to_string(max_disp) + " m is not >= 0");
  }

  /// Mask of recogniser joints that are still over w (kAllJoints when the gate is off). Joints
  /// not watched are reported still. No allocation.
  JointMask still(const FeatureWindow& w) const {
    if (!enabled) return kAllJoints;
    JointMask m = ~watch;
    const int K = static_cast<int>(frame_joints.size());
    for (int k = 0; k < K && k < 32; ++k) {
      if (!(watch & (JointMask(1) << k))) continue;
      const int j = frame_joints[static_cast<std::size_t>(k)];
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int n = 0;
      for (int t = 0; t < w.size(); ++t)
        if (w[t].tracked(j)) {
          sum += w[t].position[static_cast<std::size_t>(j)];
          ++n;
        }
      if (n == 0) continue;
      const Eigen::Vector3d mean = sum / double(n);
      double dev = 0.0;
      for (int t = 0; t < w.size(); ++t)
        if (w[t].tracked(j)) dev = std::max(dev, (w[t].position[static_cast<std::size_t>(j)] - mean).norm());
      if (dev <= max_displacement) m |= JointMask(1) << k;
    }
    // Bits at or beyond K that are watched stay clear: a labelled joint the frames lack is not still.
    return m;
  }
};

}  // namespace puppetry
