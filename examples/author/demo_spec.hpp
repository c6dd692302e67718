// puppetry-author — BodySpec: a blendable, intuitive per-frame description of the demo body
// (root path, spine angles, foot targets, arm angles) and its solution into AMC dof values with
// analytical two-bone leg IK (the paper's Sect. 5 uses IK to keep feet planted; here it plants
// the authored feet).
#pragma once

#include "demo_body.hpp"

#include <algorithm>
#include <cmath>

namespace puppetry {
namespace author {

/// One foot: where the ball of the foot is (world, metres; y = height of the ball joint) and the
/// foot's pitch about the ball (degrees, + = heel up) and yaw (degrees, world heading of the foot).
struct LegSpec {
  Eigen::Vector3d ball = Eigen::Vector3d::Zero();
  double pitch = 0, yaw = 0;
};

/// One arm, degrees: swing (+ = hand forward), abduct (0 = hanging, 90 = T-pose), twist (about
/// the upper arm; -90 makes the elbow flex upward), elbow flexion, clavicle shrug / protraction.
struct ArmSpec {
  double swing = 0, abduct = 8, twist = 0, elbow = 12, shrug = 0, protract = 0, hand = 6, fingers = 12;
};

/// Everything the generators say about a frame. All fields blend linearly (blend()).
struct BodySpec {
  Eigen::Vector3d root = Eigen::Vector3d::Zero();  ///< pelvis (root joint) position, metres
  double yaw = 0, pitch = 0, roll = 0;             ///< root: R = Ry(yaw) Rx(pitch) Rz(roll), degrees
  Eigen::Vector3d lowerback = Eigen::Vector3d::Zero(), upperback = Eigen::Vector3d::Zero(),
                  thorax = Eigen::Vector3d::Zero();  ///< rx ry rz, degrees (+rx bends forward)
  Eigen::Vector3d lowerneck = Eigen::Vector3d::Zero(), upperneck = Eigen::Vector3d::Zero(),
                  head = Eigen::Vector3d::Zero();
  LegSpec leg[2];  ///< 0 = left, 1 = right
  ArmSpec arm[2];
};

inline double lerp(double a, double b, double w) { return a + (b - a) * w; }
inline double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

inline BodySpec blend(const BodySpec& a, const BodySpec& b, double w) {
  BodySpec r;
  r.root = a.root + (b.root - a.root) * w;
  r.yaw = lerp(a.yaw, b.yaw, w);
  r.pitch = lerp(a.pitch, b.pitch, w);
  r.roll = lerp(a.roll, b.roll, w);
  r.lowerback = a.lowerback + (b.lowerback - a.lowerback) * w;
  r.upperback = a.upperback + (b.upperback - a.upperback) * w;
  r.thorax = a.thorax + (b.thorax - a.thorax) * w;
  r.lowerneck = a.lowerneck + (b.lowerneck - a.lowerneck) * w;
  r.upperneck = a.upperneck + (b.upperneck - a.upperneck) * w;
  r.head = a.head + (b.head - a.head) * w;
  for (int s = 0; s < 2; ++s) {
    r.leg[s].ball = a.leg[s].ball + (b.leg[s].ball - a.leg[s].ball) * w;
    r.leg[s].pitch = lerp(a.leg[s].pitch, b.leg[s].pitch, w);
    r.leg[s].yaw = lerp(a.leg[s].yaw, b.leg[s].yaw, w);
    const ArmSpec &x = a.arm[s], &y = b.arm[s];
    ArmSpec& z = r.arm[s];
    z.swing = lerp(x.swing, y.swing, w);
    z.abduct = lerp(x.abduct, y.abduct, w);
    z.twist = lerp(x.twist, y.twist, w);
    z.elbow = lerp(x.elbow, y.elbow, w);
    z.shrug = lerp(x.shrug, y.shrug, w);
    z.protract = lerp(x.protract, y.protract, w);
    z.hand = lerp(x.hand, y.hand, w);
    z.fingers = lerp(x.fingers, y.fingers, w);
  }
  return r;
}

/// Geometry of a body that the generators need (rest heights, foot vector).
struct BodyGeometry {
  Eigen::Vector3d hip[2];     ///< hip joint (femur start) relative to the root, rest
  Eigen::Vector3d foot_vec;   ///< ankle -> ball, rest (world axes)
  double femur = 0, tibia = 0;
  double ankle_rest = 0;      ///< ankle height when standing straight with the root at pelvis_height
  double ball_rest = 0;       ///< ball height when the foot is flat on the floor
  double pelvis_height = 0;
};

inline BodyGeometry geometry_of(const Body& b) {
  BodyGeometry g;
  const Skeleton& s = b.skeleton;
  g.hip[0] = s.offsets[s.at("lfemur")];
  g.hip[1] = s.offsets[s.at("rfemur")];
  g.foot_vec = s.tips[s.at("lfoot")];
  g.femur = s.offsets[s.at("ltibia")].norm();
  g.tibia = s.offsets[s.at("lfoot")].norm();
  g.pelvis_height = b.shape.pelvis_height;
  g.ankle_rest = g.pelvis_height + g.hip[0].y() - g.femur - g.tibia;
  g.ball_rest = g.ankle_rest + g.foot_vec.y();
  // The floor is y = 0: the ball rests on it (the character's ball joint sits ball_rest above).
  return g;
}

/// Solves a BodySpec into AMC dof values for `body` (two-bone IK for each leg, arm angles into
/// the humerus' axis frame). Not rounded; call round_frame() before writing or posing.
inline DofFrame solve(const Body& body, const BodySpec& sp) {
  const Skeleton& s = body.skeleton;
  const BodyGeometry g = geometry_of(body);
  DofFrame f;
  f.angles.assign(static_cast<std::size_t>(s.size()), Eigen::Vector3d::Zero());
  f.root_pos = sp.root;
  const Eigen::Matrix3d R_root = rot_y(sp.yaw * kDeg) * rot_x(sp.pitch * kDeg) * rot_z(sp.roll * kDeg);
  f.angles[0] = euler_xyz_deg_of(R_root);
  f.angles[s.at("lowerback")] = sp.lowerback;
  f.angles[s.at("upperback")] = sp.upperback;
  f.angles[s.at("thorax")] = sp.thorax;
  f.angles[s.at("lowerneck")] = sp.lowerneck;
  f.angles[s.at("upperneck")] = sp.upperneck;
  f.angles[s.at("head")] = sp.head;

  // Legs: rest femur and tibia point straight down (make_bones), knee flexion is the tibia's rx.
  const double l1 = g.femur, l2 = g.tibia;
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "l" : "r";
    const LegSpec& leg = sp.leg[side];
    const Eigen::Matrix3d R_foot = rot_y(leg.yaw * kDeg) * rot_x(leg.pitch * kDeg);
    const Eigen::Vector3d ankle = leg.ball - R_foot * g.foot_vec;
    const Eigen::Vector3d hip = sp.root + R_root * g.hip[side];
    Eigen::Vector3d d = ankle - hip;
    double dist = std::clamp(d.norm(), 0.2 * (l1 + l2), 0.9995 * (l1 + l2));
    const double c = std::clamp((l1 * l1 + l2 * l2 - dist * dist) / (2 * l1 * l2), -1.0, 1.0);
    const double knee = kPi - std::acos(c);  // 0 = straight
    const Eigen::Vector3d v(0, -l1 - l2 * std::cos(knee), -l2 * std::sin(knee));  // hip->ankle, femur frame
    const Eigen::Vector3d a = v.normalized(), b = Eigen::Vector3d::UnitX(), cc = a.cross(b);
    const Eigen::Vector3d a2 = d.normalized();
    Eigen::Vector3d xh = rot_y(leg.yaw * kDeg) * Eigen::Vector3d::UnitX();
    Eigen::Vector3d b2 = xh - xh.dot(a2) * a2;
    if (b2.norm() < 1e-6) b2 = Eigen::Vector3d::UnitX();
    b2.normalize();
    const Eigen::Vector3d c2 = a2.cross(b2);
    Eigen::Matrix3d A, B;
    A << a, b, cc;
    B << a2, b2, c2;
    const Eigen::Matrix3d Q_femur = B * A.transpose();
    f.angles[s.at(p + "femur")] = euler_xyz_deg_of(R_root.transpose() * Q_femur);
    f.angles[s.at(p + "tibia")] = Eigen::Vector3d(knee / kDeg, 0, 0);
    const Eigen::Matrix3d Q_tibia = Q_femur * rot_x(knee);
    const Eigen::Vector3d fe = euler_xyz_deg_of(Q_tibia.transpose() * R_foot);
    f.angles[s.at(p + "foot")] = Eigen::Vector3d(fe.x(), 0, fe.z());
    // Toes stay on the floor while the heel rises on a planted foot.
    const double ground = std::clamp(1.0 - (leg.ball.y() - g.ball_rest) / 0.04, 0.0, 1.0);
    f.angles[s.at(p + "toes")] = Eigen::Vector3d(-std::clamp(leg.pitch, 0.0, 60.0) * ground, 0, 0);
  }

  // Arms.
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "l" : "r";
    const double sx = side == 0 ? 1.0 : -1.0;
    const ArmSpec& a = sp.arm[side];
    f.angles[s.at(p + "clavicle")] = Eigen::Vector3d(0, -sx * a.protract, sx * a.shrug);
    const Eigen::Matrix3d L = rot_x(-a.swing * kDeg) * rot_z(-sx * (90.0 - a.abduct) * kDeg) * rot_x(a.twist * kDeg);
    const int hj = s.at(p + "humerus");
    const Eigen::Matrix3d& C = body.axis[hj];
    f.angles[hj] = euler_xyz_deg_of(C.transpose() * L * C);
    f.angles[s.at(p + "radius")] = Eigen::Vector3d(a.elbow, 0, 0);
    f.angles[s.at(p + "hand")] = Eigen::Vector3d(a.hand, 0, 0);
    f.angles[s.at(p + "fingers")] = Eigen::Vector3d(a.fingers, 0, 0);
    f.angles[s.at(p + "thumb")] = Eigen::Vector3d(8, 0, 0);
  }
  return f;
}

}  // namespace author
}  // namespace puppetry
