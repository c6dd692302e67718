// puppetry — the Azure Kinect Body Tracking (k4abt) 32-joint set and its map onto the 15
// TrackerJoints (paper Sect. 6.1: a tracker's skeleton in; joint order of k4abt_joint_id_t in the
// SDK's k4abttypes.h, v1.0+; Orbbec Femto cameras run the same SDK; DESIGN.md "Real trackers").
#pragma once

#include <puppetry/core/joint_map.hpp>

#include <string>
#include <vector>

namespace puppetry {

/// k4abt_joint_id_t (K4ABT_JOINT_PELVIS = 0 ... K4ABT_JOINT_EAR_RIGHT = 31).
enum K4abtJoint : int {
  kK4Pelvis = 0,
  kK4SpineNavel,
  kK4SpineChest,
  kK4Neck,
  kK4ClavicleLeft,
  kK4ShoulderLeft,
  kK4ElbowLeft,
  kK4WristLeft,
  kK4HandLeft,
  kK4HandTipLeft,
  kK4ThumbLeft,
  kK4ClavicleRight,
  kK4ShoulderRight,
  kK4ElbowRight,
  kK4WristRight,
  kK4HandRight,
  kK4HandTipRight,
  kK4ThumbRight,
  kK4HipLeft,
  kK4KneeLeft,
  kK4AnkleLeft,
  kK4FootLeft,
  kK4HipRight,
  kK4KneeRight,
  kK4AnkleRight,
  kK4FootRight,
  kK4Head,
  kK4Nose,
  kK4EyeLeft,
  kK4EarLeft,
  kK4EyeRight,
  kK4EarRight,
  kK4abtJointCount
};

/// The 32 joints as a JointSet ("k4abt"), with the SDK's joint hierarchy as parents.
inline JointSet k4abt_joint_set() {
  JointSet s;
  s.name = "k4abt";
  s.joints = {"PELVIS",      "SPINE_NAVEL",    "SPINE_CHEST", "NECK",        "CLAVICLE_LEFT", "SHOULDER_LEFT",
              "ELBOW_LEFT",  "WRIST_LEFT",     "HAND_LEFT",   "HANDTIP_LEFT", "THUMB_LEFT",   "CLAVICLE_RIGHT",
              "SHOULDER_RIGHT", "ELBOW_RIGHT", "WRIST_RIGHT", "HAND_RIGHT",  "HANDTIP_RIGHT", "THUMB_RIGHT",
              "HIP_LEFT",    "KNEE_LEFT",      "ANKLE_LEFT",  "FOOT_LEFT",   "HIP_RIGHT",     "KNEE_RIGHT",
              "ANKLE_RIGHT", "FOOT_RIGHT",     "HEAD",        "NOSE",        "EYE_LEFT",      "EAR_LEFT",
              "EYE_RIGHT",   "EAR_RIGHT"};
  s.parents = {-1,          kK4Pelvis,       kK4SpineNavel,  kK4SpineChest,  kK4SpineChest, kK4ClavicleLeft,
               kK4ShoulderLeft, kK4ElbowLeft, kK4WristLeft,   kK4HandLeft,    kK4WristLeft,  kK4SpineChest,
               kK4ClavicleRight, kK4ShoulderRight, kK4ElbowRight, kK4WristRight, kK4HandRight, kK4WristRight,
               kK4Pelvis,   kK4HipLeft,      kK4KneeLeft,    kK4AnkleLeft,   kK4Pelvis,     kK4HipRight,
               kK4KneeRight, kK4AnkleRight,  kK4Neck,        kK4Head,        kK4Head,       kK4Head,
               kK4Head,     kK4Head};
  return s;
}

/// k4abt's 32 joints onto the 15 TrackerJoints: head = HEAD, neck = NECK (the base of the neck,
/// Kinect v2's SpineShoulder), shoulders, elbows = SHOULDER_*, ELBOW_*, hand = HAND_* (the palm),
/// torso = midpoint of PELVIS and NECK (as Kinect v1/v2: hip centre to shoulder centre), hips,
/// knees = HIP_*, KNEE_*, foot = ANKLE_* (NiTE2's foot point sits at the ankle).
inline JointMap k4abt_map() {
  const JointSet s = k4abt_joint_set();
  return detail::make_map("k4abt", s.joints, s.parents,
                          {{kK4Head},     {kK4Neck},      {kK4ShoulderLeft}, {kK4ShoulderRight}, {kK4ElbowLeft},
                           {kK4ElbowRight}, {kK4HandLeft}, {kK4HandRight},    {kK4Pelvis, kK4Neck, 0.5},
                           {kK4HipLeft},  {kK4HipRight},  {kK4KneeLeft},     {kK4KneeRight},     {kK4AnkleLeft},
                           {kK4AnkleRight}});
}

}  // namespace puppetry
