// puppetry — Pose and forward kinematics: root translation plus per-joint local rotations
// (the character state the composer of paper Sect. 4.4 / 5 writes every frame).
#pragma once

#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace puppetry {

/// A skeleton pose: world position of the root joint and each joint's rotation relative to its
/// parent (the root's relative to the world). Identity rotations give the rest pose.
struct Pose {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> local;

  Pose() = default;
  explicit Pose(int joints) : local(static_cast<std::size_t>(joints), Eigen::Quaterniond::Identity()) {}

  int size() const { return static_cast<int>(local.size()); }

  /// Rest pose of `s` with its root at the skeleton's root offset.
  static Pose rest(const Skeleton& s) {
    Pose p(s.size());
    p.root = s.offsets.empty() ? Eigen::Vector3d::Zero() : s.offsets[0];
    return p;
  }

  /// True when every component is finite and every rotation is a unit quaternion (within tol).
  bool valid(double tol = 1e-3) const {
    if (!root.allFinite()) return false;
    for (const auto& q : local)
      if (!q.coeffs().allFinite() || std::abs(q.squaredNorm() - 1.0) > tol) return false;
    return true;
  }
};

/// Forward kinematics into caller-provided storage (no allocation): global joint positions and
/// orientations. `positions` and `orientations` must hold s.size() elements; either may be null.
inline void forward_kinematics(const Skeleton& s, const Pose& pose, Eigen::Vector3d* positions,
                               Eigen::Quaterniond* orientations) {
  const int n = s.size();
  // Orientations are needed to place children; use the caller's buffer when given, else a small
  // stack buffer for typical skeletons and the positions-only path.
  Eigen::Quaterniond stack_q[64];
  Eigen::Quaterniond* q = orientations ? orientations : stack_q;
  if (!orientations && n > 64) throw Error("forward_kinematics: pass orientations for skeletons over 64 joints");
  Eigen::Vector3d stack_p[64];
  Eigen::Vector3d* p = positions ? positions : (n <= 64 ? stack_p : nullptr);
  if (!p) throw Error("forward_kinematics: pass positions for skeletons over 64 joints");
  for (int j = 0; j < n; ++j) {
    const int parent = s.parents[j];
    if (parent < 0) {
      q[j] = pose.local[j];
      p[j] = pose.root;
    } else {
      q[j] = q[parent] * pose.local[j];
      p[j] = p[parent] + q[parent] * s.offsets[j];
    }
  }
}

/// Forward kinematics returning global positions (allocates; offline use).
inline std::vector<Eigen::Vector3d> global_positions(const Skeleton& s, const Pose& pose) {
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(s.size()));
  std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(s.size()));
  forward_kinematics(s, pose, p.data(), q.data());
  return p;
}

/// World position of the end of joint j's bone (its tip), given FK results.
inline Eigen::Vector3d tip_position(const Skeleton& s, int j, const Eigen::Vector3d* positions,
                                    const Eigen::Quaterniond* orientations) {
  return positions[j] + orientations[j] * s.tips[j];
}

}  // namespace puppetry
