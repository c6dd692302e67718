// puppetry — the character's pose written into caller-provided spans (issue 13 item 3: what an
// engine copies into its skeleton each render frame), in float or double. Local transforms are
// per joint relative to the parent (the root's relative to the world, or to the character's
// root transform when the engine owns the root); world transforms are forward kinematics of them.
// No allocation.
#pragma once

#include <puppetry/control/joint_array.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

namespace puppetry {

/// A rigid transform: position and rotation (unit quaternion), Scalar float or double.
template <class Scalar>
struct JointTransform {
  Eigen::Matrix<Scalar, 3, 1> position = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Eigen::Quaternion<Scalar> rotation = Eigen::Quaternion<Scalar>::Identity();
};

/// The character's root transform on the floor (navigation root: position, heading yaw about +Y)
/// and its change over one update() / advance() call, expressed in the previous root's heading
/// frame: new root = old root * (Ry(yaw) , translation), i.e.
///   position_new = position_old + Ry(yaw_old) * translation,   yaw_new = yaw_old + yaw.
template <class Scalar>
struct RootMotion {
  Eigen::Matrix<Scalar, 3, 1> translation = Eigen::Matrix<Scalar, 3, 1>::Zero();
  Scalar yaw = 0;
  /// The delta's rotation as a quaternion (about +Y).
  Eigen::Quaternion<Scalar> rotation() const {
    return Eigen::Quaternion<Scalar>(Eigen::AngleAxis<Scalar>(yaw, Eigen::Matrix<Scalar, 3, 1>::UnitY()));
  }
};

namespace detail {
inline void check_span(int count, int joints, const char* what) {
  if (count < joints)
    throw Error(std::string("write_transforms: the ") + what + " span holds " + std::to_string(count) +
                " transforms, the character has " + std::to_string(joints) + " joints");
}
}  // namespace detail

/// Writes `pose` as local transforms (position = the joint's rest offset in its parent, the
/// root's = pose.root; rotation = its local rotation) and/or world transforms (forward kinematics)
/// into the caller's spans of `count` elements (either pointer may be null). Throws
/// puppetry::Error when a span is shorter than the skeleton. No allocation.
template <class Scalar>
void write_transforms(const Skeleton& s, const FixedPose& pose, JointTransform<Scalar>* local,
                      JointTransform<Scalar>* world, int count) {
  const int n = s.size();
  if (local) detail::check_span(count, n, "local");
  if (world) detail::check_span(count, n, "world");
  Eigen::Vector3d p[kMaxCharacterJoints];
  Eigen::Quaterniond q[kMaxCharacterJoints];
  if (world) forward_kinematics(s, pose, p, q);
  for (int j = 0; j < n; ++j) {
    if (local) {
      local[j].position = (s.parents[j] < 0 ? pose.root : s.offsets[j]).template cast<Scalar>();
      local[j].rotation = pose.local[j].template cast<Scalar>();
    }
    if (world) {
      world[j].position = p[j].template cast<Scalar>();
      world[j].rotation = q[j].template cast<Scalar>();
    }
  }
}

}  // namespace puppetry
