// puppetry — the MediaPipe Pose (BlazePose) 33-landmark set and its map onto the 15 TrackerJoints
// (paper Sect. 6.1: a tracker's skeleton in; landmark order of the MediaPipe Pose Landmarker
// documentation, "pose landmark model"; DESIGN.md "Real trackers": the torso point is synthesised).
#pragma once

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace puppetry {

/// MediaPipe Pose landmark indices (BlazePose order; left/right are the person's).
enum MediaPipeLandmark : int {
  kMpNose = 0,
  kMpLeftEyeInner,
  kMpLeftEye,
  kMpLeftEyeOuter,
  kMpRightEyeInner,
  kMpRightEye,
  kMpRightEyeOuter,
  kMpLeftEar,
  kMpRightEar,
  kMpMouthLeft,
  kMpMouthRight,
  kMpLeftShoulder,
  kMpRightShoulder,
  kMpLeftElbow,
  kMpRightElbow,
  kMpLeftWrist,
  kMpRightWrist,
  kMpLeftPinky,
  kMpRightPinky,
  kMpLeftIndex,
  kMpRightIndex,
  kMpLeftThumb,
  kMpRightThumb,
  kMpLeftHip,
  kMpRightHip,
  kMpLeftKnee,
  kMpRightKnee,
  kMpLeftAnkle,
  kMpRightAnkle,
  kMpLeftHeel,
  kMpRightHeel,
  kMpLeftFootIndex,
  kMpRightFootIndex,
  kMediaPipeLandmarkCount
};

/// The 33 landmarks as a JointSet ("mediapipe_pose"); parents follow MediaPipe's drawing
/// connections, rooted at the left hip (MediaPipe has no pelvis landmark; the hips centre is the
/// origin of its world landmarks).
inline JointSet mediapipe_pose_joint_set() {
  JointSet s;
  s.name = "mediapipe_pose";
  s.joints = {"nose",           "left_eye_inner", "left_eye",        "left_eye_outer",  "right_eye_inner",
              "right_eye",      "right_eye_outer", "left_ear",       "right_ear",       "mouth_left",
              "mouth_right",    "left_shoulder",  "right_shoulder",  "left_elbow",      "right_elbow",
              "left_wrist",     "right_wrist",    "left_pinky",      "right_pinky",     "left_index",
              "right_index",    "left_thumb",     "right_thumb",     "left_hip",        "right_hip",
              "left_knee",      "right_knee",     "left_ankle",      "right_ankle",     "left_heel",
              "right_heel",     "left_foot_index", "right_foot_index"};
  s.parents = {kMpLeftShoulder, kMpNose,          kMpLeftEyeInner, kMpLeftEye,       kMpNose,
               kMpRightEyeInner, kMpRightEye,     kMpLeftEyeOuter, kMpRightEyeOuter, kMpNose,
               kMpNose,          kMpLeftHip,      kMpLeftShoulder, kMpLeftShoulder,  kMpRightShoulder,
               kMpLeftElbow,     kMpRightElbow,   kMpLeftWrist,    kMpRightWrist,    kMpLeftWrist,
               kMpRightWrist,    kMpLeftWrist,    kMpRightWrist,   -1,               kMpLeftHip,
               kMpLeftHip,       kMpRightHip,     kMpLeftKnee,     kMpRightKnee,     kMpLeftAnkle,
               kMpRightAnkle,    kMpLeftAnkle,    kMpRightAnkle};
  return s;
}

/// One TrackerJoint as the mean of up to four landmarks (MediaPipe has no head centre, neck,
/// pelvis or torso landmark: they are means of the ears, shoulders, hips).
struct LandmarkMean {
  std::array<int, 4> from{{-1, -1, -1, -1}};
  int count = 0;
};

/// MediaPipe's 33 landmarks onto the 15 TrackerJoints:
///   head = middle of the ears (the head's centre; NiTE2's head point), neck = shoulders centre,
///   shoulders, elbows as they are, hand = middle of wrist and index finger (the palm, where a
///   Kinect's hand sits), torso = middle of hips centre and shoulders centre (mean of the four),
///   hips, knees as they are, foot = ankle (NiTE2's foot point sits at the ankle).
/// The confidence of a target joint is the smallest of its landmarks'. A JointMap cannot hold
/// it (a JointSource mixes two joints, the torso needs four), hence this small map of its own
/// with JointMap's apply() signature; `source` and `target` are the two joint sets.
struct MediaPipePoseMap {
  JointSet source = mediapipe_pose_joint_set();
  JointSet target = tracker_joint_set();
  std::array<LandmarkMean, kTrackerJointCount> entries;

  /// Target positions (15) from 33 landmark positions; no allocation.
  void apply(const Eigen::Vector3d* landmarks, const float* conf_in, Eigen::Vector3d* out, float* conf_out) const {
    for (int k = 0; k < kTrackerJointCount; ++k) {
      const LandmarkMean& e = entries[static_cast<std::size_t>(k)];
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      float c = 1.0f;
      for (int i = 0; i < e.count; ++i) {
        p += landmarks[e.from[static_cast<std::size_t>(i)]];
        if (conf_in && conf_in[e.from[static_cast<std::size_t>(i)]] < c) c = conf_in[e.from[static_cast<std::size_t>(i)]];
      }
      out[k] = p / e.count;
      if (conf_out) conf_out[k] = c;
    }
  }

  /// A TrackerFrame of the 15 joints at `time` from 33 landmarks (confidences may be null).
  void apply(const Eigen::Vector3d* landmarks, const float* conf_in, double time, TrackerFrame& out) const {
    out.time = time;
    out.joint_count = kTrackerJointCount;
    apply(landmarks, conf_in, out.position.data(), out.confidence.data());
  }
};

/// The map described at MediaPipePoseMap.
inline MediaPipePoseMap mediapipe_pose_map() {
  MediaPipePoseMap m;
  auto set = [&](int target, std::initializer_list<int> from) {
    LandmarkMean& e = m.entries[static_cast<std::size_t>(target)];
    for (int f : from) e.from[static_cast<std::size_t>(e.count++)] = f;
  };
  set(kHead, {kMpLeftEar, kMpRightEar});
  set(kNeck, {kMpLeftShoulder, kMpRightShoulder});
  set(kLeftShoulder, {kMpLeftShoulder});
  set(kRightShoulder, {kMpRightShoulder});
  set(kLeftElbow, {kMpLeftElbow});
  set(kRightElbow, {kMpRightElbow});
  set(kLeftHand, {kMpLeftWrist, kMpLeftIndex});
  set(kRightHand, {kMpRightWrist, kMpRightIndex});
  set(kTorso, {kMpLeftHip, kMpRightHip, kMpLeftShoulder, kMpRightShoulder});
  set(kLeftHip, {kMpLeftHip});
  set(kRightHip, {kMpRightHip});
  set(kLeftKnee, {kMpLeftKnee});
  set(kRightKnee, {kMpRightKnee});
  set(kLeftFoot, {kMpLeftAnkle});
  set(kRightFoot, {kMpRightAnkle});
  return m;
}

}  // namespace puppetry
