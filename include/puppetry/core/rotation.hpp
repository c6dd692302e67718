// puppetry — rotation_between: the shortest rotation taking one direction onto another (bone
// aiming in the rig binding, floor-plane tilt correction). The same formula as Eigen's
// Quaternion::FromTwoVectors, written out: that one solves the antiparallel case with a JacobiSVD,
// which costs GCC seconds to compile in every translation unit that uses it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace puppetry {

/// The unit quaternion q with q * a parallel to b (a, b non-zero, any length): half-angle form
/// q = (cos θ/2, sin θ/2 · n) with n = a × b / |a × b|, i.e. w = s/2, v = (â × b̂) / s,
/// s = sqrt(2 (1 + â·b̂)). Antiparallel directions (â·b̂ ≈ -1): a half turn about an axis
/// perpendicular to a.
inline Eigen::Quaterniond rotation_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a.normalized(), v = b.normalized();
  const double c = u.dot(v);
  if (c < -1.0 + 1e-12) {
    Eigen::Vector3d n = u.cross(Eigen::Vector3d::UnitX());
    if (n.squaredNorm() < 1e-6) n = u.cross(Eigen::Vector3d::UnitY());
    n.normalize();
    return Eigen::Quaterniond(0.0, n.x(), n.y(), n.z());
  }
  const double s = std::sqrt(2.0 * (1.0 + c));
  const Eigen::Vector3d n = u.cross(v) * (1.0 / s);
  return Eigen::Quaterniond(0.5 * s, n.x(), n.y(), n.z());
}

}  // namespace puppetry
