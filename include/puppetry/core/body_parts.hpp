// puppetry — body parts: the chains g_U joints expand to (DESIGN.md "Composing the character":
// right hand -> right shoulder, elbow, wrist, hand), named as the paper's figures show them.
#pragma once

#include <puppetry/core/tracker_frame.hpp>

#include <cstdint>
#include <string>

namespace puppetry {

enum BodyPart : int { kBodyHead = 0, kBodyTorso, kBodyLeftArm, kBodyRightArm, kBodyLeftLeg, kBodyRightLeg, kBodyPartCount };

/// Bitmask over BodyPart values.
using BodyPartMask = std::uint8_t;
constexpr BodyPartMask kAllBodyParts = (1u << kBodyPartCount) - 1u;

inline const char* body_part_name(int p) {
  static const char* const names[kBodyPartCount] = {"head", "torso", "left_arm", "right_arm", "left_leg", "right_leg"};
  return (p >= 0 && p < kBodyPartCount) ? names[p] : "?";
}

/// BodyPart by name ("right_arm"), or -1.
inline int body_part_from_name(const std::string& n) {
  for (int p = 0; p < kBodyPartCount; ++p)
    if (n == body_part_name(p)) return p;
  return -1;
}

/// The body part a TrackerJoint belongs to.
inline int body_part_of(int tracker_joint) {
  switch (tracker_joint) {
    case kHead: case kNeck: return kBodyHead;
    case kTorso: return kBodyTorso;
    case kLeftShoulder: case kLeftElbow: case kLeftHand: return kBodyLeftArm;
    case kRightShoulder: case kRightElbow: case kRightHand: return kBodyRightArm;
    case kLeftHip: case kLeftKnee: case kLeftFoot: return kBodyLeftLeg;
    case kRightHip: case kRightKnee: case kRightFoot: return kBodyRightLeg;
    default: return -1;
  }
}

/// TrackerJoints of a body part as a JointMask.
inline JointMask body_part_joints(int part) {
  JointMask m = 0;
  for (int j = 0; j < kTrackerJointCount; ++j)
    if (body_part_of(j) == part) m |= JointMask(1) << j;
  return m;
}

/// Body parts touched by a mask of TrackerJoints (g_U expanded to parts).
inline BodyPartMask body_parts_of(JointMask tracker_joints) {
  BodyPartMask parts = 0;
  for (int j = 0; j < kTrackerJointCount; ++j)
    if (tracker_joints & (JointMask(1) << j)) parts |= BodyPartMask(1u << body_part_of(j));
  return parts;
}

}  // namespace puppetry
