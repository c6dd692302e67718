// puppetry — TrackerFrame: one skeleton sample from a body tracker (paper Sect. 4.4: "the motion
// capture device captures the user's motion"), fixed size so the frame loop never allocates.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>

namespace puppetry {

/// The performer joint set the recogniser works on: NiTE2's 15 joints, in NiTE2's order.
/// Every tracker (Kinect v1 SDK 20, Kinect v2 25, MSR Action3D 20, CMU mocap through forward
/// kinematics) is mapped onto it by a JointMap (joint_map.hpp).
enum TrackerJoint : int {
  kHead = 0,
  kNeck,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftHand,
  kRightHand,
  kTorso,
  kLeftHip,
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftFoot,
  kRightFoot,
  kTrackerJointCount
};

/// Names of the TrackerJoint values, in order.
inline const char* tracker_joint_name(int j) {
  static const char* const names[kTrackerJointCount] = {
      "head",      "neck",      "left_shoulder", "right_shoulder", "left_elbow",
      "right_elbow", "left_hand", "right_hand",  "torso",          "left_hip",
      "right_hip", "left_knee", "right_knee",    "left_foot",      "right_foot"};
  return (j >= 0 && j < kTrackerJointCount) ? names[j] : "?";
}

/// Parent of each TrackerJoint for drawing and bone directions (-1: the torso is the root).
inline int tracker_joint_parent(int j) {
  static const int parents[kTrackerJointCount] = {kNeck,       kTorso,         kNeck,     kNeck,
                                                  kLeftShoulder, kRightShoulder, kLeftElbow, kRightElbow,
                                                  -1,          kTorso,         kTorso,    kLeftHip,
                                                  kRightHip,   kLeftKnee,      kRightKnee};
  return (j >= 0 && j < kTrackerJointCount) ? parents[j] : -1;
}

/// One tracker sample. Positions are in metres in the tracker's (or, after normalisation, the
/// world's) frame, +Y up. confidence is in [0, 1]; 0 means "not tracked" (the position is then
/// meaningless, whatever it holds). joint_count says how many entries are used (15 for the
/// TrackerJoint set; up to kMaxJoints for raw or full-skeleton frames).
struct TrackerFrame {
  static constexpr int kMaxJoints = 32;

  double time = 0.0;  ///< seconds, the source's own clock
  int joint_count = kTrackerJointCount;
  std::array<Eigen::Vector3d, kMaxJoints> position;
  std::array<float, kMaxJoints> confidence;

  TrackerFrame() {
    position.fill(Eigen::Vector3d::Zero());
    confidence.fill(0.0f);
  }

  /// True when joint j is tracked: confidence > 0 and a finite position.
  bool tracked(int j) const {
    return j >= 0 && j < joint_count && confidence[j] > 0.0f && position[j].allFinite();
  }

  /// True when every used joint is tracked.
  bool all_tracked() const {
    for (int j = 0; j < joint_count; ++j)
      if (!tracked(j)) return false;
    return true;
  }
};

/// Bitmask over joints (bit j = joint j), used for g_MC / g_U (paper Sect. 4.4) and labels.
using JointMask = std::uint32_t;

}  // namespace puppetry
