// Test support: a CMU-named 31-bone skeleton with plausible proportions and two synthetic clips
// (a walk and a right-arm wave), for simulator tests that do not need the real data.
#pragma once

#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>

#include <cmath>

namespace synthetic {

inline puppetry::Skeleton cmu_skeleton(double size = 1.0) {
  using V = Eigen::Vector3d;
  const auto& n = puppetry::cmu_bone_names();
  // parent index and tip per bone, in cmu_bone_names() order (rest pose: T-pose facing +Z, left +X)
  const int parent[31] = {-1, 0, 1, 2, 3, 4, 0, 6, 7, 8, 9, 0, 11, 12, 13, 14, 15, 13, 17, 18, 19, 20, 21, 21, 13, 24, 25, 26, 27, 28, 28};
  const V tip[31] = {V(0, 0, 0),        V(0.09, -0.07, 0), V(0, -0.42, 0), V(0, -0.42, 0), V(0, -0.03, 0.14), V(0, 0, 0.05),
                     V(-0.09, -0.07, 0), V(0, -0.42, 0),    V(0, -0.42, 0), V(0, -0.03, 0.14), V(0, 0, 0.05),
                     V(0, 0.12, 0),     V(0, 0.12, 0),     V(0, 0.12, 0), V(0, 0.08, 0),  V(0, 0.08, 0), V(0, 0.18, 0),
                     V(0.17, 0.03, 0),  V(0.28, 0, 0),     V(0.2, 0, 0),  V(0.1, 0, 0),   V(0.08, 0, 0), V(0.05, 0, 0), V(0.03, 0, 0.03),
                     V(-0.17, 0.03, 0), V(-0.28, 0, 0),    V(-0.2, 0, 0), V(-0.1, 0, 0),  V(-0.08, 0, 0), V(-0.05, 0, 0), V(-0.03, 0, 0.03)};
  puppetry::Skeleton s;
  for (int j = 0; j < 31; ++j) {
    V off = V::Zero();
    if (parent[j] > 0) off = size * tip[parent[j]];
    s.add(n[j], parent[j], off, size * tip[j]);
  }
  s.validate();
  return s;
}

inline Eigen::Quaterniond rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// A 2 s walk at 120 fps along +Z (root yaw `yaw`), legs and arms swinging, arms down.
inline puppetry::Clip walk_clip(double size = 1.0, double yaw = 0.0, double seconds = 2.0) {
  puppetry::Clip c;
  c.name = "synthetic_walk";
  c.skeleton = cmu_skeleton(size);
  c.fps = 120;
  const auto& s = c.skeleton;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  const int frames = static_cast<int>(seconds * 120) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = k / 120.0, ph = 2 * M_PI * 0.9 * t;
    puppetry::Pose p(s.size());
    const Eigen::Quaterniond q = rot(yaw, Y);
    p.local[0] = q;
    p.root = Eigen::Vector3d(0.3, 0.95 * size + 0.02 * std::sin(2 * ph), -1.0) + q * Eigen::Vector3d(0, 0, 1.2 * t);
    p.local[s.at("lfemur")] = rot(0.4 * std::sin(ph), X);
    p.local[s.at("rfemur")] = rot(-0.4 * std::sin(ph), X);
    p.local[s.at("ltibia")] = rot(0.3 + 0.3 * std::sin(ph + 1), X);
    p.local[s.at("rtibia")] = rot(0.3 - 0.3 * std::sin(ph + 1), X);
    p.local[s.at("lhumerus")] = rot(-1.35, Z) * rot(-0.3 * std::sin(ph), X);
    p.local[s.at("rhumerus")] = rot(1.35, Z) * rot(0.3 * std::sin(ph), X);
    p.local[s.at("lradius")] = rot(-0.3, Y);
    p.local[s.at("rradius")] = rot(0.3, Y);
    c.frames.push_back(p);
  }
  c.validate();
  return c;
}

/// A 3 s right-arm wave at 120 fps (a different performer: size, place and heading differ).
inline puppetry::Clip wave_clip(double size = 0.9, double yaw = M_PI / 2) {
  puppetry::Clip c;
  c.name = "synthetic_wave";
  c.skeleton = cmu_skeleton(size);
  c.fps = 120;
  const auto& s = c.skeleton;
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
  for (int k = 0; k <= 360; ++k) {
    const double t = k / 120.0;
    puppetry::Pose p(s.size());
    p.local[0] = rot(yaw, Y) * rot(0.1, X);
    p.root = Eigen::Vector3d(1.5, 0.9 * size, -3.0);
    p.local[s.at("rhumerus")] = rot(-0.6 + 0.5 * std::sin(2 * M_PI * 1.5 * t), Z) * rot(0.2, Y);
    p.local[s.at("rradius")] = rot(-0.8 + 0.4 * std::sin(2 * M_PI * 1.5 * t + 0.5), Z);
    p.local[s.at("lhumerus")] = rot(-1.35, Z);
    c.frames.push_back(p);
  }
  c.validate();
  return c;
}

}  // namespace synthetic
