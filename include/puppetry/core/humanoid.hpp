// puppetry — humanoid bone map: the VRM 1.0 humanoid bones (VRMC_vrm-1.0 humanoid.md, body bones
// without fingers, eyes and jaw) as the canonical set, with name tables for the CMU ASF, Mixamo,
// VRM and Unreal-mannequin rig conventions, convention detection and bone -> joint lookup.
#pragma once

#include <puppetry/core/skeleton.hpp>

#include <array>
#include <cstddef>
#include <string>

namespace puppetry {

/// The body bones of the VRM 1.0 humanoid, in the specification's order (torso, head, legs, arms).
enum class HumanoidBone : int {
  hips, spine, chest, upperChest, neck, head,
  leftUpperLeg, leftLowerLeg, leftFoot, leftToes,
  rightUpperLeg, rightLowerLeg, rightFoot, rightToes,
  leftShoulder, leftUpperArm, leftLowerArm, leftHand,
  rightShoulder, rightUpperArm, rightLowerArm, rightHand,
};
inline constexpr int kHumanoidBoneCount = 22;

/// A rig naming convention with a ready name table.
enum class HumanoidConvention : int { cmu, mixamo, vrm, unreal };
inline constexpr int kHumanoidConventionCount = 4;

/// Joint index per HumanoidBone (-1: the skeleton has no joint for that optional bone).
using HumanoidMap = std::array<int, kHumanoidBoneCount>;

namespace humanoid_detail {

struct BoneRow {
  const char* vrm;      // VRM humanoid name (also the VRM convention's joint name)
  bool required;        // required by VRM 1.0
  const char* cmu;      // CMU ASF bone whose joint sits where the VRM bone starts ("" = none)
  const char* mixamo;   // Mixamo name without its "mixamorig:" namespace
  const char* unreal;   // Unreal Engine 4/5 mannequin
};

// CMU: the ASF joint of bone b sits at the end of its parent bone, so `lhumerus` is the shoulder
// joint (VRM leftUpperArm), `lwrist` the wrist (leftHand), `lfoot` the ankle (leftFoot).
inline constexpr BoneRow kRows[kHumanoidBoneCount] = {
    {"hips", true, "root", "Hips", "pelvis"},
    {"spine", true, "lowerback", "Spine", "spine_01"},
    {"chest", false, "upperback", "Spine1", "spine_02"},
    {"upperChest", false, "thorax", "Spine2", "spine_03"},
    {"neck", false, "lowerneck", "Neck", "neck_01"},
    {"head", true, "head", "Head", "head"},
    {"leftUpperLeg", true, "lfemur", "LeftUpLeg", "thigh_l"},
    {"leftLowerLeg", true, "ltibia", "LeftLeg", "calf_l"},
    {"leftFoot", true, "lfoot", "LeftFoot", "foot_l"},
    {"leftToes", false, "ltoes", "LeftToeBase", "ball_l"},
    {"rightUpperLeg", true, "rfemur", "RightUpLeg", "thigh_r"},
    {"rightLowerLeg", true, "rtibia", "RightLeg", "calf_r"},
    {"rightFoot", true, "rfoot", "RightFoot", "foot_r"},
    {"rightToes", false, "rtoes", "RightToeBase", "ball_r"},
    {"leftShoulder", false, "lclavicle", "LeftShoulder", "clavicle_l"},
    {"leftUpperArm", true, "lhumerus", "LeftArm", "upperarm_l"},
    {"leftLowerArm", true, "lradius", "LeftForeArm", "lowerarm_l"},
    {"leftHand", true, "lwrist", "LeftHand", "hand_l"},
    {"rightShoulder", false, "rclavicle", "RightShoulder", "clavicle_r"},
    {"rightUpperArm", true, "rhumerus", "RightArm", "upperarm_r"},
    {"rightLowerArm", true, "rradius", "RightForeArm", "lowerarm_r"},
    {"rightHand", true, "rwrist", "RightHand", "hand_r"},
};

inline const BoneRow& row(HumanoidBone b) {
  const int i = static_cast<int>(b);
  if (i < 0 || i >= kHumanoidBoneCount) throw Error("humanoid bone " + std::to_string(i) + " out of range");
  return kRows[i];
}

/// Mixamo names carry a namespace ("mixamorig:Hips", "mixamorig1:Hips", or none when exported bare).
inline bool mixamo_matches(const std::string& joint, const char* bare) {
  const std::string b = bare;
  if (joint == b) return true;
  const std::size_t colon = joint.rfind(':');
  return colon != std::string::npos && joint.compare(0, 9, "mixamorig") == 0 && joint.substr(colon + 1) == b;
}

}  // namespace humanoid_detail

/// VRM humanoid name of a bone ("hips", "leftUpperArm", ...).
inline const char* humanoid_bone_name(HumanoidBone b) { return humanoid_detail::row(b).vrm; }

/// True for the 15 bones VRM 1.0 requires (hips, spine, head, upper/lower legs, feet, upper/lower arms, hands).
inline bool humanoid_bone_required(HumanoidBone b) { return humanoid_detail::row(b).required; }

/// "cmu", "mixamo", "vrm", "unreal".
inline const char* humanoid_convention_name(HumanoidConvention c) {
  switch (c) {
    case HumanoidConvention::cmu: return "cmu";
    case HumanoidConvention::mixamo: return "mixamo";
    case HumanoidConvention::vrm: return "vrm";
    case HumanoidConvention::unreal: return "unreal";
  }
  return "?";
}

/// The joint name a convention gives a bone (Mixamo with the usual "mixamorig:" namespace).
inline std::string humanoid_joint_name(HumanoidConvention c, HumanoidBone b) {
  const auto& r = humanoid_detail::row(b);
  switch (c) {
    case HumanoidConvention::cmu: return r.cmu;
    case HumanoidConvention::mixamo: return std::string("mixamorig:") + r.mixamo;
    case HumanoidConvention::vrm: return r.vrm;
    case HumanoidConvention::unreal: return r.unreal;
  }
  return {};
}

/// Index of the joint of `s` that plays bone `b` under convention `c`, or -1.
inline int find_humanoid_joint(const Skeleton& s, HumanoidConvention c, HumanoidBone b) {
  const auto& r = humanoid_detail::row(b);
  if (c == HumanoidConvention::mixamo) {
    for (int j = 0; j < s.size(); ++j)
      if (humanoid_detail::mixamo_matches(s.names[static_cast<std::size_t>(j)], r.mixamo)) return j;
    return -1;
  }
  return s.find(humanoid_joint_name(c, b));
}

/// Number of the 15 required bones of convention `c` that `s` has.
inline int humanoid_required_found(const Skeleton& s, HumanoidConvention c) {
  int n = 0;
  for (int i = 0; i < kHumanoidBoneCount; ++i) {
    const auto b = static_cast<HumanoidBone>(i);
    if (humanoid_bone_required(b) && find_humanoid_joint(s, c, b) >= 0) ++n;
  }
  return n;
}

/// The convention whose names `s` uses: the one with the most required bones present (ties: the
/// most bones overall). Throws puppetry::Error when no convention has a single required bone.
inline HumanoidConvention detect_humanoid_convention(const Skeleton& s) {
  int best = -1, best_req = 0, best_all = 0;
  for (int c = 0; c < kHumanoidConventionCount; ++c) {
    const auto conv = static_cast<HumanoidConvention>(c);
    int all = 0;
    for (int i = 0; i < kHumanoidBoneCount; ++i)
      if (find_humanoid_joint(s, conv, static_cast<HumanoidBone>(i)) >= 0) ++all;
    const int req = humanoid_required_found(s, conv);
    if (req > best_req || (req == best_req && req > 0 && all > best_all)) {
      best = c;
      best_req = req;
      best_all = all;
    }
  }
  if (best < 0)
    throw Error("skeleton (root '" + (s.size() ? s.names[0] : std::string()) +
                "') uses none of the humanoid conventions cmu, mixamo, vrm, unreal");
  return static_cast<HumanoidConvention>(best);
}

/// Joint index per humanoid bone under convention `c`; -1 for a missing optional bone. A missing
/// required bone throws puppetry::Error naming the bone, the joint name looked for and the convention.
inline HumanoidMap humanoid_bones(const Skeleton& s, HumanoidConvention c) {
  HumanoidMap m{};
  for (int i = 0; i < kHumanoidBoneCount; ++i) {
    const auto b = static_cast<HumanoidBone>(i);
    m[static_cast<std::size_t>(i)] = find_humanoid_joint(s, c, b);
    if (m[static_cast<std::size_t>(i)] < 0 && humanoid_bone_required(b))
      throw Error(std::string("skeleton has no joint '") + humanoid_joint_name(c, b) + "' for the required humanoid bone '" +
                  humanoid_bone_name(b) + "' (" + humanoid_convention_name(c) + " convention)");
  }
  return m;
}

/// humanoid_bones with the detected convention.
inline HumanoidMap humanoid_bones(const Skeleton& s) { return humanoid_bones(s, detect_humanoid_convention(s)); }

}  // namespace puppetry
