// puppetry — analytical two-bone IK (paper Sect. 5.1 / 6.1: Kallmann's analytic solver keeps the
// feet planted when the hips go down and puts hands on targets): law of cosines for the middle
// joint, a pole (knee / elbow) direction for the bend plane. No iteration, no allocation.
#pragma once

#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace puppetry {

namespace detail {
/// v / |v|, or `fallback` when |v| is (nearly) zero or not finite.
inline Eigen::Vector3d safe_normalized(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return (n > 1e-12 && std::isfinite(n)) ? Eigen::Vector3d(v / n) : fallback;
}
/// Any unit vector perpendicular to unit u.
inline Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& u) {
  const Eigen::Vector3d a = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return safe_normalized(u.cross(a), Eigen::Vector3d::UnitZ());
}
/// Shortest rotation taking direction a to direction b (identity for zero vectors; a half turn
/// about a perpendicular axis for opposite directions).
inline Eigen::Quaterniond rotation_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (!(na > 1e-12) || !(nb > 1e-12) || !std::isfinite(na) || !std::isfinite(nb)) return Eigen::Quaterniond::Identity();
  const Eigen::Vector3d ua = a / na, ub = b / nb;
  const double c = ua.dot(ub);
  if (c < -1.0 + 1e-10) return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, any_perpendicular(ua)));
  Eigen::Quaterniond q;
  q.w() = 1.0 + c;  // (1 + cos, a x b) normalised is the half-angle quaternion
  q.vec() = ua.cross(ub);
  return q.normalized();
}
}  // namespace detail

/// Result of the positional solve: where the middle and end joints go.
struct TwoBoneSolution {
  Eigen::Vector3d mid;   ///< new middle joint (knee / elbow) position
  Eigen::Vector3d end;   ///< new end joint (ankle / hand) position
  bool reached = false;  ///< false when the target was out of reach (limb straight towards it)
};

/// Positional two-bone solve. a, b, c: current root (hip), middle (knee) and end (ankle)
/// positions; target: where c should go; pole: a direction the middle joint should bend towards
/// (the knee's forward). Bone lengths are |b-a| and |c-b|.
///   d = |t - a| clamped to [|l1-l2|, l1+l2];  cos(alpha) = (l1^2 + d^2 - l2^2) / (2 l1 d)
///   mid = a + l1 (cos(alpha) u + sin(alpha) w),  u = (t-a)/|t-a|,  w = pole without its u part.
/// Degenerate input (zero-length bones, target at the root, pole parallel to the limb) falls
/// back to the current bend plane, then to any perpendicular: never NaN.
inline TwoBoneSolution solve_two_bone(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                      const Eigen::Vector3d& target, const Eigen::Vector3d& pole) {
  using detail::safe_normalized;
  const double l1 = (b - a).norm(), l2 = (c - b).norm();
  TwoBoneSolution s;
  const Eigen::Vector3d cur_dir = safe_normalized(c - a, safe_normalized(b - a, Eigen::Vector3d(0, -1, 0)));
  const Eigen::Vector3d u = safe_normalized(target - a, cur_dir);
  const double dist = target.allFinite() ? (target - a).norm() : 0.0;
  const double dmax = l1 + l2, dmin = std::abs(l1 - l2);
  s.reached = dist <= dmax + 1e-9 && dist >= dmin - 1e-9;
  const double d = std::clamp(dist, dmin, dmax);
  // Bend direction: the pole without its component along u; else the current bend; else any.
  Eigen::Vector3d w = pole.allFinite() ? Eigen::Vector3d(pole - pole.dot(u) * u) : Eigen::Vector3d::Zero();
  if (w.norm() < 1e-6 * std::max(1.0, pole.norm())) {
    const Eigen::Vector3d bend = (b - a) - (b - a).dot(u) * u;
    w = bend.norm() > 1e-9 ? bend : detail::any_perpendicular(u);
  }
  w.normalize();
  double cos_a = 1.0;
  if (l1 > 1e-12 && d > 1e-12) cos_a = std::clamp((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0);
  const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
  s.mid = a + l1 * (cos_a * u + sin_a * w);
  const Eigen::Vector3d end_goal = a + d * u;
  s.end = s.mid + l2 * safe_normalized(end_goal - s.mid, u);
  return s;
}

/// Two-bone IK on a pose: rotates `upper` (hip / shoulder) and `middle` (knee / elbow) so that
/// joint `end` (a descendant of `middle`, e.g. the ankle) lands on `target`. `positions` and
/// `orientations` are FK results of `pose` (skeleton-sized caller storage); they are updated for
/// upper, middle and end only (call forward_kinematics again if you need the rest). `pole` is a
/// world direction for the bend (knee forward). With `keep_end_orientation` and `end` a child of
/// `middle`, the end joint keeps its world orientation (a planted foot stays flat). Returns
/// whether the target was reachable (else the limb is straight, pointing at the target).
inline bool two_bone_ik(const Skeleton& s, Pose& pose, int upper, int middle, int end, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& pole, Eigen::Vector3d* positions, Eigen::Quaterniond* orientations,
                        bool keep_end_orientation = false) {
  const Eigen::Vector3d a = positions[upper], b = positions[middle], c = positions[end];
  const TwoBoneSolution sol = solve_two_bone(a, b, c, target, pole);
  // Upper: rotate the upper bone onto the new middle position (about a).
  const Eigen::Quaterniond r1 = detail::rotation_between(b - a, sol.mid - a);
  const Eigen::Quaterniond g_upper = (r1 * orientations[upper]).normalized();
  const int pu = s.parents[upper];
  const Eigen::Quaterniond g_parent = pu >= 0 ? orientations[pu] : Eigen::Quaterniond::Identity();
  pose.local[upper] = (g_parent.conjugate() * g_upper).normalized();
  // Middle: after r1 the end sits at c1; rotate the lower bone onto the new end (about mid).
  const Eigen::Vector3d c1 = a + r1 * (c - a);
  const Eigen::Quaterniond r2 = detail::rotation_between(c1 - sol.mid, sol.end - sol.mid);
  const Eigen::Quaterniond g_mid = (r2 * r1 * orientations[middle]).normalized();
  pose.local[middle] = (g_upper.conjugate() * g_mid).normalized();
  Eigen::Quaterniond g_end = (r2 * r1 * orientations[end]).normalized();
  if (keep_end_orientation && s.parents[end] == middle) {
    g_end = orientations[end];
    pose.local[end] = (g_mid.conjugate() * g_end).normalized();
  }
  // Keep the FK buffers consistent for the three joints touched.
  orientations[upper] = g_upper;
  orientations[middle] = g_mid;
  orientations[end] = g_end;
  positions[middle] = sol.mid;
  positions[end] = sol.mid + r2 * (c1 - sol.mid);
  return sol.reached;
}

}  // namespace puppetry
