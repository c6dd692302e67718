// puppetry-author — engine-style humanoid rigs authored from a CMU-topology skeleton: a
// Mixamo-style rig (mixamorig:* names, T-pose, each joint's +Y along its bone), a VRM-humanoid
// rig (VRM 1.0 bone names, T-pose, no rest rotation: VRM's own rule) and an Unreal-mannequin-
// style rig (pelvis / spine_01 / upperarm_l ..., arms in the mannequin's A-pose, +X along each
// bone with a roll, a floor-level `root` turned -90° about X as Z-up exports have it, an
// unbound twist bone). Each rig stands on its floor (y = 0) at rest. Each joint sits at the CMU skeleton's corresponding joint (so the rigs
// have the character's proportions), none is a renamed copy: names, hierarchy, rest pose and
// bone axes are the convention's. Used by the rig tests and written out by puppetry-author.
#pragma once

#include <puppetry/control/rig_binding.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/rotation.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace puppetry {
namespace author {

/// An authored rig with the bones it binds to the CMU character (character joint, rig joint).
struct AuthoredRig {
  std::string convention;  ///< "mixamo", "vrm", "unreal"
  EngineRig rig;
  std::vector<BoneBinding> bones;
};

namespace detail {

/// One joint of a rig table: name, parent (rig name, "" for a root), where it sits (a CMU joint,
/// "tip:<joint>" its bone's end, "mid:<a>:<b>" halfway, "floor" the origin) and the CMU joint it
/// binds to ("" unbound).
struct RigRow {
  std::string name, parent, at, binds;
};

enum class Axes { None, YAlongBone, XAlongBoneRolled };

inline Eigen::Vector3d place(const Skeleton& s, const std::vector<Eigen::Vector3d>& p,
                             const std::vector<Eigen::Quaterniond>& q, const std::string& at) {
  if (at == "floor") return Eigen::Vector3d::Zero();
  if (at.rfind("tip:", 0) == 0) {
    const int j = s.at(at.substr(4));
    return tip_position(s, j, p.data(), q.data());
  }
  if (at.rfind("mid:", 0) == 0) {
    const std::size_t c = at.find(':', 4);
    return 0.5 * (p[static_cast<std::size_t>(s.at(at.substr(4, c - 4)))] + p[static_cast<std::size_t>(s.at(at.substr(c + 1)))]);
  }
  return p[static_cast<std::size_t>(s.at(at))];
}

/// Builds a rig from rows: rest world positions from the CMU skeleton (optionally posed, e.g. the
/// A-pose), world rest rotations from the axis convention, local transforms from those.
inline AuthoredRig build(const std::string& convention, const Skeleton& cmu, const Pose& posed, const std::vector<RigRow>& rows,
                         Axes axes, const Eigen::Quaterniond& root_rotation = Eigen::Quaterniond::Identity()) {
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(cmu.size()));
  std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(cmu.size()));
  forward_kinematics(cmu, posed, p.data(), q.data());
  const int n = static_cast<int>(rows.size());
  std::vector<Eigen::Vector3d> wp(static_cast<std::size_t>(n));
  std::vector<int> parent(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    wp[static_cast<std::size_t>(i)] = place(cmu, p, q, rows[static_cast<std::size_t>(i)].at);
    const std::string pn = rows[static_cast<std::size_t>(i)].parent;
    for (int k = 0; k < i; ++k)
      if (pn == rows[static_cast<std::size_t>(k)].name) parent[static_cast<std::size_t>(i)] = k;
    if (!pn.empty() && parent[static_cast<std::size_t>(i)] < 0)
      throw Error("engine rig '" + convention + "': parent '" + pn + "' of '" + rows[static_cast<std::size_t>(i)].name + "' not defined before it");
  }
  // The rig stands on its floor (y = 0) at rest, as engine characters do: lifted so the lowest
  // joint or bone tip of the (posed) CMU skeleton is at y = 0; a "floor" joint stays at the origin.
  double lowest = 0;
  for (int j = 0; j < cmu.size(); ++j)
    lowest = std::min({lowest, p[static_cast<std::size_t>(j)].y(), tip_position(cmu, j, p.data(), q.data()).y()});
  for (int i = 0; i < n; ++i)
    if (rows[static_cast<std::size_t>(i)].at != "floor") wp[static_cast<std::size_t>(i)].y() -= lowest;
  // World rest rotation of each joint: its bone direction is towards its first child (a leaf keeps
  // its parent's direction).
  std::vector<Eigen::Quaterniond> wq(static_cast<std::size_t>(n), Eigen::Quaterniond::Identity());
  for (int i = 0; i < n; ++i) {
    if (parent[static_cast<std::size_t>(i)] < 0 && i == 0) {
      wq[0] = root_rotation;
      continue;
    }
    if (axes == Axes::None) continue;
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    for (int k = i + 1; k < n; ++k)
      if (parent[static_cast<std::size_t>(k)] == i && (wp[static_cast<std::size_t>(k)] - wp[static_cast<std::size_t>(i)]).norm() > 1e-4) {
        dir = wp[static_cast<std::size_t>(k)] - wp[static_cast<std::size_t>(i)];
        break;
      }
    const int pa = parent[static_cast<std::size_t>(i)];
    if (dir.norm() < 1e-6) {
      wq[static_cast<std::size_t>(i)] = pa >= 0 ? wq[static_cast<std::size_t>(pa)] : Eigen::Quaterniond::Identity();
      continue;
    }
    dir.normalize();
    if (axes == Axes::YAlongBone) {
      wq[static_cast<std::size_t>(i)] = rotation_between(Eigen::Vector3d::UnitY(), dir);
    } else {
      const Eigen::Quaterniond swing = rotation_between(Eigen::Vector3d::UnitX(), dir);
      wq[static_cast<std::size_t>(i)] = swing * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX()));
    }
  }
  AuthoredRig out;
  out.convention = convention;
  for (int i = 0; i < n; ++i) {
    const int pa = parent[static_cast<std::size_t>(i)];
    const auto& r = rows[static_cast<std::size_t>(i)];
    const Eigen::Quaterniond pq = pa >= 0 ? wq[static_cast<std::size_t>(pa)] : Eigen::Quaterniond::Identity();
    const Eigen::Vector3d pp = pa >= 0 ? wp[static_cast<std::size_t>(pa)] : Eigen::Vector3d::Zero();
    out.rig.add(r.name, pa, pq.conjugate() * (wp[static_cast<std::size_t>(i)] - pp), pq.conjugate() * wq[static_cast<std::size_t>(i)]);
    if (!r.binds.empty()) out.bones.push_back({r.binds, r.name});
  }
  out.rig.validate();
  return out;
}

}  // namespace detail

/// Mixamo-style: mixamorig:* names, T-pose (the CMU rest), +Y along every bone.
inline AuthoredRig mixamo_style_rig(const Skeleton& cmu) {
  std::vector<detail::RigRow> rows = {
      {"mixamorig:Hips", "", "root", "root"},
      {"mixamorig:Spine", "mixamorig:Hips", "lowerback", "lowerback"},
      {"mixamorig:Spine1", "mixamorig:Spine", "upperback", "upperback"},
      {"mixamorig:Spine2", "mixamorig:Spine1", "thorax", "thorax"},
      {"mixamorig:Neck", "mixamorig:Spine2", "lowerneck", "lowerneck"},
      {"mixamorig:Head", "mixamorig:Neck", "head", "head"},
      {"mixamorig:HeadTop_End", "mixamorig:Head", "tip:head", ""},
  };
  for (const std::string side : {"Left", "Right"}) {
    const std::string c = side == "Left" ? "l" : "r", m = "mixamorig:" + side;
    rows.push_back({m + "Shoulder", "mixamorig:Spine2", c + "clavicle", c + "clavicle"});
    rows.push_back({m + "Arm", m + "Shoulder", c + "humerus", c + "humerus"});
    rows.push_back({m + "ForeArm", m + "Arm", c + "radius", c + "radius"});
    rows.push_back({m + "Hand", m + "ForeArm", c + "wrist", c + "wrist"});
    rows.push_back({m + "HandIndex1", m + "Hand", c + "fingers", c + "fingers"});
    rows.push_back({m + "UpLeg", "mixamorig:Hips", c + "femur", c + "femur"});
    rows.push_back({m + "Leg", m + "UpLeg", c + "tibia", c + "tibia"});
    rows.push_back({m + "Foot", m + "Leg", c + "foot", c + "foot"});
    rows.push_back({m + "ToeBase", m + "Foot", c + "toes", c + "toes"});
    rows.push_back({m + "Toe_End", m + "ToeBase", "tip:" + c + "toes", ""});
  }
  return detail::build("mixamo", cmu, Pose::rest(cmu), rows, detail::Axes::YAlongBone);
}

/// VRM humanoid: VRM 1.0 bone names, T-pose, no rest rotation on any node (VRM 1.0's rule).
inline AuthoredRig vrm_style_rig(const Skeleton& cmu) {
  std::vector<detail::RigRow> rows = {
      {"hips", "", "root", "root"},
      {"spine", "hips", "lowerback", "lowerback"},
      {"chest", "spine", "upperback", "upperback"},
      {"upperChest", "chest", "thorax", "thorax"},
      {"neck", "upperChest", "lowerneck", "lowerneck"},
      {"head", "neck", "head", "head"},
  };
  for (const std::string side : {"left", "right"}) {
    const std::string c = side == "left" ? "l" : "r";
    rows.push_back({side + "Shoulder", "upperChest", c + "clavicle", c + "clavicle"});
    rows.push_back({side + "UpperArm", side + "Shoulder", c + "humerus", c + "humerus"});
    rows.push_back({side + "LowerArm", side + "UpperArm", c + "radius", c + "radius"});
    rows.push_back({side + "Hand", side + "LowerArm", c + "wrist", c + "wrist"});
    rows.push_back({side + "IndexProximal", side + "Hand", c + "fingers", c + "fingers"});
    rows.push_back({side + "UpperLeg", "hips", c + "femur", c + "femur"});
    rows.push_back({side + "LowerLeg", side + "UpperLeg", c + "tibia", c + "tibia"});
    rows.push_back({side + "Foot", side + "LowerLeg", c + "foot", c + "foot"});
    rows.push_back({side + "Toes", side + "Foot", c + "toes", c + "toes"});
  }
  return detail::build("vrm", cmu, Pose::rest(cmu), rows, detail::Axes::None);
}

/// Unreal-mannequin-style: pelvis / spine_01..03 / neck_01 / head, clavicle_l / upperarm_l /
/// lowerarm_l / hand_l, thigh_l / calf_l / foot_l / ball_l, a floor-level `root` turned -90°
/// about X (as a Z-up export has it), an unbound upperarm_twist_01 bone, the arms in an A-pose
/// (45° down from the shoulder), +X along every bone rolled 90° about it.
inline AuthoredRig unreal_style_rig(const Skeleton& cmu) {
  std::vector<detail::RigRow> rows = {
      {"root", "", "floor", ""},
      {"pelvis", "root", "root", "root"},
      {"spine_01", "pelvis", "lowerback", "lowerback"},
      {"spine_02", "spine_01", "upperback", "upperback"},
      {"spine_03", "spine_02", "thorax", "thorax"},
      {"neck_01", "spine_03", "lowerneck", "lowerneck"},
      {"head", "neck_01", "head", "head"},
  };
  for (const std::string side : {"l", "r"}) {
    const std::string& c = side;
    rows.push_back({"clavicle_" + side, "spine_03", c + "clavicle", c + "clavicle"});
    rows.push_back({"upperarm_" + side, "clavicle_" + side, c + "humerus", c + "humerus"});
    rows.push_back({"upperarm_twist_01_" + side, "upperarm_" + side, "mid:" + c + "humerus:" + c + "radius", ""});
    rows.push_back({"lowerarm_" + side, "upperarm_" + side, c + "radius", c + "radius"});
    rows.push_back({"hand_" + side, "lowerarm_" + side, c + "wrist", c + "wrist"});
    rows.push_back({"index_01_" + side, "hand_" + side, c + "fingers", c + "fingers"});
    rows.push_back({"thigh_" + side, "pelvis", c + "femur", c + "femur"});
    rows.push_back({"calf_" + side, "thigh_" + side, c + "tibia", c + "tibia"});
    rows.push_back({"foot_" + side, "calf_" + side, c + "foot", c + "foot"});
    rows.push_back({"ball_" + side, "foot_" + side, c + "toes", c + "toes"});
  }
  Pose a_pose = Pose::rest(cmu);
  a_pose.local[static_cast<std::size_t>(cmu.at("lhumerus"))] = Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ());
  a_pose.local[static_cast<std::size_t>(cmu.at("rhumerus"))] = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ());
  return detail::build("unreal", cmu, a_pose, rows, detail::Axes::XAlongBoneRolled,
                       Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())));
}

}  // namespace author
}  // namespace puppetry
