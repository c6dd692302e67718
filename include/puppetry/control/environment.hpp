// puppetry — environment constraints E of the action controller (paper Sect. 5, Eq. 6, and 5.1 /
// Fig. 4): the floor, ceilings the character stoops under (hips down, feet planted by two-bone
// IK), and walls its root must not cross. Plain data plus geometric queries; the action
// controller (action_controller.hpp) applies them to the composed pose.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace puppetry {

/// A ceiling: an axis-aligned region of the floor plane (x, z) with the height of its underside.
struct Ceiling {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  ///< (x, z) corner
  Eigen::Vector2d max = Eigen::Vector2d::Zero();  ///< (x, z) corner
  double height = 2.0;                            ///< metres above world y = 0
};

/// A wall as a segment on the floor plane, from a to b (x, z); blocks both sides.
struct WallSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
};

/// A wall as a vertical plane: points p with normal . (p - point) >= 0 are free (x, z).
struct WallPlane {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d(0, 1);
};

/// What root motion does at a wall.
enum class WallResponse { Slide, Stop };

struct EnvironmentOptions {
  double body_radius = 0.3;     ///< m: the root keeps this far from walls
  double head_clearance = 0.03; ///< m kept between the top of the head and a ceiling
  double head_radius = 0.12;    ///< m: ceiling regions count from this far around the head point
  double stoop_approach = 0.6;  ///< m: stooping ramps in over this distance before a ceiling
  double max_hip_drop = 0.45;   ///< m: the hips go down at most this much; the spine bends for the rest
  WallResponse wall_response = WallResponse::Slide;
};

/// E: the environment as data. Empty vectors mean "no such constraint".
struct Environment {
  double floor = 0.0;  ///< floor height (world y)
  std::vector<Ceiling> ceilings;
  std::vector<WallSegment> walls;
  std::vector<WallPlane> planes;
  EnvironmentOptions options;

  /// How far the head must go down so that its top (at `head_top`, world) clears every ceiling:
  /// max over ceilings of ramp(distance) * (head_top.y + clearance - height), where ramp is 1
  /// within head_radius of the region and falls to 0 at head_radius + stoop_approach. >= 0.
  double stoop_needed(const Eigen::Vector3d& head_top) const {
    double need = 0.0;
    const Eigen::Vector2d h(head_top.x(), head_top.z());
    for (const Ceiling& c : ceilings) {
      const Eigen::Vector2d lo = c.min.cwiseMin(c.max), hi = c.min.cwiseMax(c.max);
      const Eigen::Vector2d d = (lo - h).cwiseMax(h - hi).cwiseMax(0.0);
      const double dist = d.norm();
      const double ramp = std::clamp(1.0 - (dist - options.head_radius) / std::max(1e-9, options.stoop_approach), 0.0, 1.0);
      need = std::max(need, ramp * (head_top.y() + options.head_clearance - c.height));
    }
    return need;
  }

  /// Constrains a root move on the floor plane from `from` to `to` (x, z): with Slide the part
  /// of the move into a wall is removed (the root slides along it, body_radius away); with Stop
  /// the root stays at `from` when the move would enter a wall. No allocation.
  Eigen::Vector2d constrain_move(const Eigen::Vector2d& from, Eigen::Vector2d to) const {
    const double r = options.body_radius;
    for (int pass = 0; pass < 3; ++pass) {
      bool touched = false;
      for (const WallSegment& w : walls) {
        // Crossing the segment itself (tunnelling): stop at the crossing first.
        const Eigen::Vector2d e = w.b - w.a, m = to - from;
        const double den = cross(m, e);
        if (std::abs(den) > 1e-12) {
          const double s = cross(w.a - from, e) / den, u = cross(w.a - from, m) / den;
          if (s >= 0 && s <= 1 && u >= 0 && u <= 1) {
            if (options.wall_response == WallResponse::Stop) return from;
            to = from + s * m;
            touched = true;
          }
        }
        const Eigen::Vector2d c = closest_on_segment(w.a, w.b, to);
        Eigen::Vector2d n = to - c;
        const double d = n.norm();
        if (d >= r) continue;
        if (options.wall_response == WallResponse::Stop) return from;
        if (d > 1e-9) n /= d;
        else {  // on the wall: push back to the side we came from
          const Eigen::Vector2d cf = from - closest_on_segment(w.a, w.b, from);
          n = cf.norm() > 1e-9 ? Eigen::Vector2d(cf.normalized()) : Eigen::Vector2d(-e.y(), e.x()).normalized();
        }
        to = c + r * n;
        touched = true;
      }
      for (const WallPlane& p : planes) {
        const Eigen::Vector2d n = p.normal.normalized();
        const double s = n.dot(to - p.point);
        if (s >= r) continue;
        if (options.wall_response == WallResponse::Stop) return from;
        to += (r - s) * n;
        touched = true;
      }
      if (!touched) break;
    }
    return to;
  }

  /// Whether the root at (x, z) keeps body_radius from every wall (a test helper).
  bool clear_of_walls(const Eigen::Vector2d& p, double tol = 1e-6) const {
    for (const WallSegment& w : walls)
      if ((p - closest_on_segment(w.a, w.b, p)).norm() < options.body_radius - tol) return false;
    for (const WallPlane& q : planes)
      if (q.normal.normalized().dot(p - q.point) < options.body_radius - tol) return false;
    return true;
  }

  static double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
  static Eigen::Vector2d closest_on_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
    const Eigen::Vector2d e = b - a;
    const double l2 = e.squaredNorm();
    const double t = l2 > 1e-18 ? std::clamp((p - a).dot(e) / l2, 0.0, 1.0) : 0.0;
    return a + t * e;
  }
};

}  // namespace puppetry
