// puppetry-author — the demo body: a CMU-style 31-bone ASF skeleton the project authors itself
// (paper Sect. 6.1 uses a CMU ASF character), its dof layout, a blendable per-frame body
// description (BodySpec) and its conversion into AMC dof values and puppetry Poses.
//
// Conventions are CMU's: `:units length 0.45` (1 ASF unit = 0.0254/0.45 m), `angle deg`,
// `:root order TX TY TZ RX RY RZ axis XYZ`, per bone `axis ax ay az XYZ` (C = Rz*Ry*Rx) and
// the CMU dof set per bone; a bone's local rotation is C * M * C^-1 with M = Rz*Ry*Rx of its
// dof values. The values (lengths, directions, axes) are the project's own, not CMU's.
#pragma once

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace puppetry {
namespace author {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
/// Metres per ASF length unit with `:units length 0.45` (inches / 0.45), as CMU.
constexpr double kAsfUnit = 0.0254 / 0.45;

/// Fixed-point text of v with `decimals` digits, trailing zeros removed, never "-0".
inline std::string fmt(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

/// v rounded exactly as fmt() prints it (so in-memory data equals what a reader gets back).
inline double rounded(double v, int decimals) { return std::strtod(fmt(v, decimals).c_str(), nullptr); }

inline Eigen::Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
inline Eigen::Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
/// ASF Euler convention: x applied first, matrix Rz*Ry*Rx (angles in degrees).
inline Eigen::Matrix3d euler_xyz_deg(const Eigen::Vector3d& d) {
  return rot_z(d.z() * kDeg) * rot_y(d.y() * kDeg) * rot_x(d.x() * kDeg);
}
/// Inverse of euler_xyz_deg with the middle (y) angle in [-90, 90] degrees.
inline Eigen::Vector3d euler_xyz_deg_of(const Eigen::Matrix3d& m) {
  const double sy = std::clamp(-m(2, 0), -1.0, 1.0);
  const double y = std::asin(sy);
  const double x = std::atan2(m(2, 1), m(2, 2));
  const double z = std::atan2(m(1, 0), m(0, 0));
  return Eigen::Vector3d(x, y, z) / kDeg;
}

/// One ASF bone as the author writes it.
struct BoneDef {
  std::string name;
  std::string parent;        ///< "root" or an earlier bone
  Eigen::Vector3d direction; ///< unit, rest pose, world axes
  double length = 0;         ///< metres
  Eigen::Vector3d axis;      ///< ASF `axis` (degrees, XYZ)
  std::string dofs;          ///< e.g. "rx ry rz" (CMU's dof set for this bone), "" for none
};

/// Body proportions (metres). The character and the performer are two instances.
struct BodyShape {
  double pelvis_height = 0.98;  ///< root height when standing (used by the motion generators)
  double hip_lateral = 0.09, hip_down = 0.09, hip_forward = 0.03;
  double femur = 0.42, tibia = 0.40, foot = 0.14, toes = 0.05;
  double spine = 0.13;         ///< each of lowerback, upperback, thorax
  double neck = 0.08;          ///< each of lowerneck, upperneck
  double head = 0.16;
  double clavicle = 0.18, humerus = 0.29, radius = 0.20, wrist = 0.10, hand = 0.04, fingers = 0.05, thumb = 0.04;

  /// A uniformly scaled copy (a smaller or taller person).
  BodyShape scaled(double s) const {
    BodyShape b = *this;
    for (double* v : {&b.pelvis_height, &b.hip_lateral, &b.hip_down, &b.hip_forward, &b.femur, &b.tibia, &b.foot,
                      &b.toes, &b.spine, &b.neck, &b.head, &b.clavicle, &b.humerus, &b.radius, &b.wrist, &b.hand,
                      &b.fingers, &b.thumb})
      *v *= s;
    return b;
  }
};

/// The 30 bones of a body (ASF :bonedata order, which is cmu_bone_names() without the root).
inline std::vector<BoneDef> make_bones(const BodyShape& b) {
  using V = Eigen::Vector3d;
  std::vector<BoneDef> v;
  auto add = [&](const char* n, const char* p, V dir, double len, V axis, const char* dofs) {
    v.push_back({n, p, dir.normalized(), len, axis, dofs});
  };
  const V hip(b.hip_lateral, -b.hip_down, b.hip_forward);
  const V down(0, -1, 0), foot_dir(0, -0.42, 0.91), fwd(0, 0, 1);
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;  // left is +X
    const std::string s = side == 0 ? "l" : "r";
    const V h(sx * hip.x(), hip.y(), hip.z());
    add((s + "hipjoint").c_str(), "root", h, h.norm(), V(0, 0, 0), "");
    add((s + "femur").c_str(), (s + "hipjoint").c_str(), down, b.femur, V(0, 0, 0), "rx ry rz");
    add((s + "tibia").c_str(), (s + "femur").c_str(), down, b.tibia, V(0, 0, 0), "rx");
    add((s + "foot").c_str(), (s + "tibia").c_str(), foot_dir, b.foot, V(0, 0, 0), "rx rz");
    add((s + "toes").c_str(), (s + "foot").c_str(), fwd, b.toes, V(0, 0, 0), "rx");
  }
  add("lowerback", "root", V(0, 1, -0.06), b.spine, V(0, 0, 0), "rx ry rz");
  add("upperback", "lowerback", V(0, 1, -0.02), b.spine, V(0, 0, 0), "rx ry rz");
  add("thorax", "upperback", V(0, 1, 0.05), b.spine, V(0, 0, 0), "rx ry rz");
  add("lowerneck", "thorax", V(0, 1, 0.12), b.neck, V(0, 0, 0), "rx ry rz");
  add("upperneck", "lowerneck", V(0, 1, -0.05), b.neck, V(0, 0, 0), "rx ry rz");
  add("head", "upperneck", V(0, 1, 0.02), b.head, V(0, 0, 0), "rx ry rz");
  for (int side = 0; side < 2; ++side) {
    const double sx = side == 0 ? 1.0 : -1.0;
    const std::string s = side == 0 ? "l" : "r";
    // Arm frames: C = Rz(-90) (left) / Rz(+90) (right) so that the radius' rx is elbow flexion.
    const V arm_axis(0, 0, -90 * sx), hand_axis(0, 0, -90 * sx);
    add((s + "clavicle").c_str(), "thorax", V(sx * 0.95, 0.22, -0.12), b.clavicle, V(0, 0, 0), "ry rz");
    add((s + "humerus").c_str(), (s + "clavicle").c_str(), V(sx, 0, 0), b.humerus, arm_axis, "rx ry rz");
    add((s + "radius").c_str(), (s + "humerus").c_str(), V(sx, 0, 0), b.radius, arm_axis, "rx");
    add((s + "wrist").c_str(), (s + "radius").c_str(), V(sx, 0, 0), b.wrist, hand_axis, "ry");
    add((s + "hand").c_str(), (s + "wrist").c_str(), V(sx, 0, 0), b.hand, hand_axis, "rx rz");
    add((s + "fingers").c_str(), (s + "hand").c_str(), V(sx, 0, 0), b.fingers, hand_axis, "rx");
    add((s + "thumb").c_str(), (s + "wrist").c_str(), V(sx * 0.7071, 0, 0.7071), b.thumb, hand_axis, "rx rz");
  }
  return v;
}

/// A body ready for posing: bone definitions with the values rounded as the ASF prints them, the
/// matching puppetry Skeleton (joints in cmu_bone_names() order) and each joint's axis matrix C.
struct Body {
  std::vector<BoneDef> bones;          ///< ASF :bonedata order
  Skeleton skeleton;                   ///< joint 0 = root, then cmu_bone_names() order
  std::vector<Eigen::Matrix3d> axis;   ///< per skeleton joint (identity for the root)
  std::vector<int> dof_mask;           ///< per skeleton joint: bit 0 rx, 1 ry, 2 rz
  std::vector<int> bone_of_joint;      ///< skeleton joint -> index in bones (-1 for the root)
  BodyShape shape;

  int joint(const std::string& n) const { return skeleton.at(n); }
};

inline int dof_mask_of(const std::string& dofs) {
  int m = 0;
  if (dofs.find("rx") != std::string::npos) m |= 1;
  if (dofs.find("ry") != std::string::npos) m |= 2;
  if (dofs.find("rz") != std::string::npos) m |= 4;
  return m;
}

/// Digits used in the ASF file (so Body equals what an ASF reader builds from it).
constexpr int kDirDigits = 6, kLenDigits = 5, kAxisDigits = 4;

inline Body make_body(const BodyShape& shape) {
  Body body;
  body.shape = shape;
  body.bones = make_bones(shape);
  for (auto& b : body.bones) {
    for (int k = 0; k < 3; ++k) b.direction[k] = rounded(b.direction[k], kDirDigits);
    b.length = rounded(b.length / kAsfUnit, kLenDigits) * kAsfUnit;
    for (int k = 0; k < 3; ++k) b.axis[k] = rounded(b.axis[k], kAxisDigits);
  }
  const auto& names = cmu_bone_names();
  body.skeleton.add("root", -1, Eigen::Vector3d::Zero());
  body.axis.push_back(Eigen::Matrix3d::Identity());
  body.dof_mask.push_back(7);
  body.bone_of_joint.push_back(-1);
  for (std::size_t j = 1; j < names.size(); ++j) {
    int bi = -1;
    for (std::size_t k = 0; k < body.bones.size(); ++k)
      if (body.bones[k].name == names[j]) bi = static_cast<int>(k);
    if (bi < 0) throw Error("make_body: no bone '" + names[j] + "'");
    const BoneDef& b = body.bones[bi];
    const int parent = body.skeleton.at(b.parent);
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (parent > 0) {
      const BoneDef& pb = body.bones[body.bone_of_joint[parent]];
      offset = pb.direction * pb.length;
    }
    body.skeleton.add(b.name, parent, offset, b.direction * b.length);
    body.axis.push_back(euler_xyz_deg(b.axis));
    body.dof_mask.push_back(dof_mask_of(b.dofs));
    body.bone_of_joint.push_back(bi);
  }
  body.skeleton.validate();
  return body;
}

/// The demo character (an adult of about 1.76 m).
inline const Body& demo_character() {
  static const Body b = make_body(BodyShape{});
  return b;
}

/// ASF text of a body (CMU layout: :version, :name, :units, :documentation, :root, :bonedata,
/// :hierarchy). Deterministic.
inline std::string asf_text(const Body& body, const std::string& name, const std::string& doc) {
  std::string s;
  s += "# ASF skeleton authored by puppetry-author (examples/author); project-made, not CMU data\n";
  s += ":version 1.10\n:name " + name + "\n:units\n  mass 1.0\n  length 0.45\n  angle deg\n";
  s += ":documentation\n   " + doc + "\n";
  s += ":root\n   order TX TY TZ RX RY RZ\n   axis XYZ\n   position 0 0 0\n   orientation 0 0 0\n";
  s += ":bonedata\n";
  int id = 1;
  for (const auto& b : body.bones) {
    s += "  begin\n     id " + std::to_string(id++) + "\n     name " + b.name + "\n";
    s += "     direction " + fmt(b.direction.x(), kDirDigits) + " " + fmt(b.direction.y(), kDirDigits) + " " +
         fmt(b.direction.z(), kDirDigits) + "\n";
    s += "     length " + fmt(b.length / kAsfUnit, kLenDigits) + "\n";
    s += "     axis " + fmt(b.axis.x(), kAxisDigits) + " " + fmt(b.axis.y(), kAxisDigits) + " " +
         fmt(b.axis.z(), kAxisDigits) + " XYZ\n";
    if (!b.dofs.empty()) {
      s += "    dof " + b.dofs + "\n";
      const int m = dof_mask_of(b.dofs);
      const char* limit_lines[3] = {"(-180.0 180.0)", "(-180.0 180.0)", "(-180.0 180.0)"};
      bool first = true;
      for (int k = 0; k < 3; ++k)
        if (m & (1 << k)) {
          s += first ? "    limits " : "           ";
          s += limit_lines[k];
          s += "\n";
          first = false;
        }
    }
    s += "  end\n";
  }
  s += ":hierarchy\n  begin\n";
  const auto& names = cmu_bone_names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    std::string line;
    for (const auto& b : body.bones)
      if (b.parent == names[j]) line += " " + b.name;
    if (!line.empty()) s += "    " + names[j] + line + "\n";
  }
  s += "  end\n";
  return s;
}

/// One frame as AMC values: root translation (metres) and per joint the three Euler angles
/// (degrees; only the bone's dofs are written).
struct DofFrame {
  Eigen::Vector3d root_pos = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> angles;  ///< per skeleton joint, degrees (rx, ry, rz)
};

constexpr int kAngleDigits = 1;   ///< 0.1 degree (0.7 mm at 0.4 m)
constexpr int kRootDigits = 2;    ///< 0.01 ASF units (0.6 mm)

/// Rounds a frame to what the AMC file holds (so Poses built from it equal a reader's).
inline void round_frame(const Body& body, DofFrame& f) {
  for (int k = 0; k < 3; ++k) f.root_pos[k] = rounded(f.root_pos[k] / kAsfUnit, kRootDigits) * kAsfUnit;
  for (int j = 0; j < body.skeleton.size(); ++j)
    for (int k = 0; k < 3; ++k)
      f.angles[j][k] = (body.dof_mask[j] & (1 << k)) ? rounded(f.angles[j][k], kAngleDigits) : 0.0;
}

/// Pose of a DofFrame: local rotation C * M * C^-1 per joint, root translation in metres.
inline Pose pose_of(const Body& body, const DofFrame& f) {
  Pose p(body.skeleton.size());
  p.root = f.root_pos;
  for (int j = 0; j < body.skeleton.size(); ++j) {
    const Eigen::Matrix3d& C = body.axis[j];
    Eigen::Quaterniond q(C * euler_xyz_deg(f.angles[j]) * C.transpose());
    q.normalize();
    p.local[j] = q;
  }
  return p;
}

/// AMC lines of one frame (1-based number), bones in CMU's AMC order.
inline void append_amc_frame(const Body& body, const DofFrame& f, int number, std::string& out) {
  static const char* const order[] = {"root",     "lowerback", "upperback", "thorax",   "lowerneck", "upperneck",
                                      "head",     "rclavicle", "rhumerus",  "rradius",  "rwrist",    "rhand",
                                      "rfingers", "rthumb",    "lclavicle", "lhumerus", "lradius",   "lwrist",
                                      "lhand",    "lfingers",  "lthumb",    "rfemur",   "rtibia",    "rfoot",
                                      "rtoes",    "lfemur",    "ltibia",    "lfoot",    "ltoes"};
  out += std::to_string(number) + "\n";
  for (const char* n : order) {
    const int j = body.skeleton.at(n);
    out += n;
    if (j == 0)
      for (int k = 0; k < 3; ++k) out += " " + fmt(f.root_pos[k] / kAsfUnit, kRootDigits);
    for (int k = 0; k < 3; ++k)
      if (body.dof_mask[j] & (1 << k)) out += " " + fmt(f.angles[j][k], kAngleDigits);
    out += "\n";
  }
}

}  // namespace author
}  // namespace puppetry
