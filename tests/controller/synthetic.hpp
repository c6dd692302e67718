// Test support for the controller: a small CMU-like skeleton (the 31 CMU bone names, so cmu_map
// and cmu_retarget_rig work), procedural clips on it (idle, walk with optional turn, jump) and a
// performer made from a scaled copy of the skeleton, seen by a sensor facing it.
#pragma once

#include <puppetry/core/clip.hpp>
#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace synth {

using namespace puppetry;
using V = Eigen::Vector3d;
using Q = Eigen::Quaterniond;

inline Q rx(double a) { return Q(Eigen::AngleAxisd(a, V::UnitX())); }
inline Q ry(double a) { return Q(Eigen::AngleAxisd(a, V::UnitY())); }
inline Q rz(double a) { return Q(Eigen::AngleAxisd(a, V::UnitZ())); }

/// A CMU-like skeleton, T-pose rest facing +Z, left +X, sole at y = 0 when the root is at
/// (0, 0.98*scale, 0). Bone lengths multiplied by `scale` (a child at 0.6, a tall adult at 1.2).
inline Skeleton cmu_like(double scale = 1.0) {
  Skeleton s;
  auto add = [&](const char* n, const char* parent, V off, V tip) {
    s.add(n, parent ? s.at(parent) : -1, off * scale, tip * scale);
  };
  add("root", nullptr, V(0, 0.98, 0), V::Zero());
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l" : "r";
    s.add(p + "hipjoint", 0, V::Zero(), V(0.09 * x, -0.08, 0.02) * scale);
    s.add(p + "femur", s.at(p + "hipjoint"), V(0.09 * x, -0.08, 0.02) * scale, V(0, -0.42, 0) * scale);
    s.add(p + "tibia", s.at(p + "femur"), V(0, -0.42, 0) * scale, V(0, -0.42, 0) * scale);
    s.add(p + "foot", s.at(p + "tibia"), V(0, -0.42, 0) * scale, V(0, -0.06, 0.12) * scale);
    s.add(p + "toes", s.at(p + "foot"), V(0, -0.06, 0.12) * scale, V(0, 0, 0.06) * scale);
  }
  add("lowerback", "root", V::Zero(), V(0, 0.11, -0.01));
  add("upperback", "lowerback", V(0, 0.11, -0.01), V(0, 0.11, 0));
  add("thorax", "upperback", V(0, 0.11, 0), V(0, 0.11, 0.01));
  add("lowerneck", "thorax", V(0, 0.11, 0.01), V(0, 0.08, 0.01));
  add("upperneck", "lowerneck", V(0, 0.08, 0.01), V(0, 0.07, 0));
  add("head", "upperneck", V(0, 0.07, 0), V(0, 0.17, 0.01));
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;
    const std::string p = side == 0 ? "l" : "r";
    s.add(p + "clavicle", s.at("thorax"), V(0, 0.11, 0.01) * scale, V(0.17 * x, 0.03, 0) * scale);
    s.add(p + "humerus", s.at(p + "clavicle"), V(0.17 * x, 0.03, 0) * scale, V(0.28 * x, 0, 0) * scale);
    s.add(p + "radius", s.at(p + "humerus"), V(0.28 * x, 0, 0) * scale, V(0.22 * x, 0, 0) * scale);
    s.add(p + "wrist", s.at(p + "radius"), V(0.22 * x, 0, 0) * scale, V(0.08 * x, 0, 0) * scale);
    s.add(p + "hand", s.at(p + "wrist"), V(0.08 * x, 0, 0) * scale, V(0.07 * x, 0, 0) * scale);
    s.add(p + "fingers", s.at(p + "hand"), V(0.07 * x, 0, 0) * scale, V(0.04 * x, 0, 0) * scale);
    s.add(p + "thumb", s.at(p + "wrist"), V(0.08 * x, 0, 0) * scale, V(0.03 * x, 0, 0.02) * scale);
  }
  s.validate();
  return s;
}

/// Arms down (from the T-pose), a relaxed standing pose.
inline void arms_down(const Skeleton& s, Pose& p, double left_swing = 0, double right_swing = 0) {
  p.local[s.at("lhumerus")] = rx(-left_swing) * rz(-1.35);
  p.local[s.at("rhumerus")] = rx(-right_swing) * rz(1.35);
  p.local[s.at("lradius")] = ry(-0.25);
  p.local[s.at("rradius")] = ry(0.25);
}

/// Procedural walk: `speed` m/s along the heading, `turn` rad/s of yaw (+ = left), gait period
/// `period` s, `cycles` cycles (loops seamlessly when turn == 0), rate fps.
inline Clip walk(const Skeleton& s, double speed = 1.3, double turn = 0.0, double period = 1.1, int cycles = 2,
                 double fps = 60.0, const std::string& name = "walk") {
  Clip c;
  c.name = name;
  c.skeleton = s;
  c.fps = fps;
  const int n = static_cast<int>(std::lround(cycles * period * fps));
  const double hip_y = s.offsets[0].y();
  for (int k = 0; k < n; ++k) {
    const double t = k / fps, ph = 2 * M_PI * t / period;
    Pose p(s.size());
    const double yaw = turn * t;
    // Position: integrate the heading (closed form for a constant turn rate).
    V pos(0, hip_y - 0.03 + 0.02 * std::cos(2 * ph), 0);
    if (std::abs(turn) < 1e-9) pos.z() = speed * t;
    else {
      pos.x() = speed / turn * (1 - std::cos(yaw));
      pos.z() = speed / turn * std::sin(yaw);
    }
    p.root = pos;
    p.local[0] = ry(yaw);
    const double swing = 0.45 * std::sin(ph);
    p.local[s.at("lfemur")] = rx(-swing);
    p.local[s.at("rfemur")] = rx(swing);
    p.local[s.at("ltibia")] = rx(0.5 * std::max(0.0, std::sin(ph + 1.2)) + 0.05);
    p.local[s.at("rtibia")] = rx(0.5 * std::max(0.0, std::sin(ph + 1.2 + M_PI)) + 0.05);
    arms_down(s, p, -0.4 * std::sin(ph), 0.4 * std::sin(ph));
    c.frames.push_back(p);
  }
  return c;
}

/// Idle: standing, arms down, slight breathing.
inline Clip idle(const Skeleton& s, double duration = 2.0, double fps = 60.0) {
  Clip c;
  c.name = "idle";
  c.skeleton = s;
  c.fps = fps;
  const int n = static_cast<int>(duration * fps);
  for (int k = 0; k < n; ++k) {
    Pose p(s.size());
    p.root = V(0, s.offsets[0].y() - 0.01 + 0.005 * std::sin(2 * M_PI * k / n), 0);
    arms_down(s, p);
    c.frames.push_back(p);
  }
  return c;
}

/// Jump in place: crouch, 0.3 m up, land (one second).
inline Clip jump(const Skeleton& s, double height = 0.3, double fps = 60.0) {
  Clip c;
  c.name = "jump";
  c.skeleton = s;
  c.fps = fps;
  const int n = static_cast<int>(fps);
  for (int k = 0; k < n; ++k) {
    const double u = static_cast<double>(k) / (n - 1);
    Pose p(s.size());
    const double air = (u > 0.3 && u < 0.7) ? std::sin(M_PI * (u - 0.3) / 0.4) : 0.0;
    p.root = V(0, s.offsets[0].y() - 0.01 + height * air, 0);
    arms_down(s, p, 0.8 * air, 0.8 * air);
    c.frames.push_back(p);
  }
  return c;
}

/// A performer: a pose of the (scaled) skeleton seen through cmu_map, then placed in front of a
/// sensor: the performer stands `distance` m away facing it (yawed 180 deg), sensor tilted by
/// `tilt` rad about X.
inline TrackerFrame sensor_frame(const Skeleton& performer, const Pose& pose, double time, double distance = 2.5,
                                 double tilt = 0.0) {
  TrackerFrame f;
  pose_to_tracker(performer, pose, cmu_map(performer), time, f);
  const Q to_sensor = rx(tilt) * ry(M_PI);
  for (int j = 0; j < f.joint_count; ++j) {
    f.position[j] = to_sensor * f.position[j] + V(0, 0, distance);
    f.confidence[j] = 1.0f;
  }
  return f;
}

/// Performer standing in the neutral stance (arms down), `n` frames for calibration.
inline std::vector<TrackerFrame> stance(const Skeleton& performer, int n = 10, double distance = 2.5, double tilt = 0.0) {
  std::vector<TrackerFrame> out;
  Pose p = Pose::rest(performer);
  arms_down(performer, p);
  for (int k = 0; k < n; ++k) out.push_back(sensor_frame(performer, p, k / 30.0, distance, tilt));
  return out;
}

/// Tracker points (15) of a character pose, world.
inline TrackerFrame points(const Skeleton& s, const Pose& p) {
  TrackerFrame f;
  pose_to_tracker(s, p, cmu_map(s), 0.0, f);
  return f;
}

}  // namespace synth
