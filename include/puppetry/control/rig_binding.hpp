// puppetry — RigBinding: the character's pose written onto an engine's humanoid rig (Mixamo, VRM
// humanoid, the Unreal mannequin, ...) whose joints have their own names, rest pose (T- or
// A-pose) and bone axes (paper Sect. 6.1 drives a CMU character; an engine's character is not
// one). Puppetry runs on a CMU-topology character Skeleton (rest frames world-aligned, see
// skeleton.hpp); the binding maps each frame's pose onto the rig by bone *direction*:
//
//   for a rig bone b bound to character joint j, with rest world rotation W_b,
//     R_b = S_b · R_j · Δ_b⁻¹ · W_b
//   where R_j is j's world rotation in the character's pose, Δ_b the rest-pose correction (the
//   rotation taking the character's rest bone direction onto the rig's, so a T-pose character
//   drives an A-pose rig), and S_b the swing that aims the rig bone at the character's next bound
//   joint from where the rig bone really starts (so differences of the rig's own bone lengths
//   do not accumulate down a chain). Unbound rig joints (fingers, twist bones, a floor `root`)
//   keep their rest rotation relative to their parent. The bound hips take the character root's
//   position, scaled by the ratio of the rigs' rest hip heights.
//
// Construction (offline) may allocate; apply() writes into caller spans and allocates nothing.
#pragma once

#include <puppetry/core/humanoid.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/rotation.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace puppetry {

/// An engine's skeleton as glTF, FBX or an engine's asset gives it: per joint a parent (earlier
/// joint, -1 for a root), a rest local translation (in the parent's frame, metres) and a rest
/// local rotation (the joint's bone axes). World +Y up, the character facing +Z.
struct EngineRig {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<Eigen::Vector3d> rest_translation;
  std::vector<Eigen::Quaterniond> rest_rotation;

  int size() const { return static_cast<int>(names.size()); }
  int find(const std::string& n) const {
    for (int j = 0; j < size(); ++j)
      if (names[j] == n) return j;
    return -1;
  }
  /// Appends a joint; returns its index.
  int add(const std::string& name, int parent, const Eigen::Vector3d& t,
          const Eigen::Quaterniond& r = Eigen::Quaterniond::Identity()) {
    if (parent >= size())
      throw Error("EngineRig::add: joint '" + name + "' has invalid parent " + std::to_string(parent));
    names.push_back(name);
    parents.push_back(parent);
    rest_translation.push_back(t);
    rest_rotation.push_back(r.normalized());
    return size() - 1;
  }
  /// Checks sizes, parent order, finiteness and unique names; throws puppetry::Error naming the joint.
  void validate() const {
    const std::size_t n = names.size();
    if (n == 0) throw Error("EngineRig: no joints");
    if (parents.size() != n || rest_translation.size() != n || rest_rotation.size() != n)
      throw Error("EngineRig: arrays have different sizes");
    for (std::size_t j = 0; j < n; ++j) {
      if (parents[j] >= static_cast<int>(j))
        throw Error("EngineRig: joint '" + names[j] + "' has parent " + std::to_string(parents[j]) + ", not an earlier joint");
      if (!rest_translation[j].allFinite() || !rest_rotation[j].coeffs().allFinite() ||
          std::abs(rest_rotation[j].norm() - 1.0) > 1e-6)
        throw Error("EngineRig: joint '" + names[j] + "' has a non-finite or non-unit rest transform");
      for (std::size_t k = j + 1; k < n; ++k)
        if (names[j] == names[k]) throw Error("EngineRig: joint name '" + names[j] + "' is repeated");
    }
  }
  /// Rest world positions and rotations (offline; allocates).
  void rest_world(std::vector<Eigen::Vector3d>& p, std::vector<Eigen::Quaterniond>& q) const {
    p.resize(names.size());
    q.resize(names.size());
    for (int j = 0; j < size(); ++j) {
      const int pa = parents[j];
      if (pa < 0) {
        q[j] = rest_rotation[j];
        p[j] = rest_translation[j];
      } else {
        q[j] = q[pa] * rest_rotation[j];
        p[j] = p[pa] + q[pa] * rest_translation[j];
      }
    }
  }
};

/// A rig pose: local rotation and translation per rig joint (what an engine's animation system
/// or a glTF channel takes). Sized by RigBinding::pose().
struct RigPose {
  std::vector<Eigen::Quaterniond> rotation;
  std::vector<Eigen::Vector3d> translation;
};

/// One bound bone: character joint (by name) -> rig joint (by name).
using BoneBinding = std::pair<std::string, std::string>;

/// The rig's joint names and hierarchy as a Skeleton (for the humanoid name tables; offsets are
/// the rest translations, in the parents' rest frames). Offline.
inline Skeleton names_of(const EngineRig& rig) {
  Skeleton s;
  for (int j = 0; j < rig.size(); ++j) {
    s.names.push_back(rig.names[static_cast<std::size_t>(j)]);
    s.parents.push_back(rig.parents[static_cast<std::size_t>(j)]);
    s.offsets.push_back(rig.rest_translation[static_cast<std::size_t>(j)]);
    s.tips.push_back(Eigen::Vector3d::Zero());
  }
  return s;
}

/// The bones binding a humanoid rig of naming convention `c` (humanoid.hpp: Mixamo, VRM,
/// Unreal mannequin, CMU) to a CMU-named character: every humanoid bone both have. A required
/// humanoid bone the rig lacks is a puppetry::Error naming it. Offline.
inline std::vector<BoneBinding> humanoid_bone_bindings(const Skeleton& character, const EngineRig& rig, HumanoidConvention c) {
  const HumanoidMap in_rig = humanoid_bones(names_of(rig), c);
  const HumanoidMap in_character = humanoid_bones(character, HumanoidConvention::cmu);
  std::vector<BoneBinding> out;
  for (int b = 0; b < kHumanoidBoneCount; ++b) {
    const int r = in_rig[static_cast<std::size_t>(b)], k = in_character[static_cast<std::size_t>(b)];
    if (r >= 0 && k >= 0) out.push_back({character.names[static_cast<std::size_t>(k)], rig.names[static_cast<std::size_t>(r)]});
  }
  return out;
}

/// humanoid_bone_bindings with the rig's convention detected from its joint names.
inline std::vector<BoneBinding> humanoid_bone_bindings(const Skeleton& character, const EngineRig& rig) {
  return humanoid_bone_bindings(character, rig, detect_humanoid_convention(names_of(rig)));
}

class RigBinding {
 public:
  /// Binds `rig` to `character` through `bones` (character joint name, rig joint name). The
  /// character's root joint must be bound (to the rig's hips). Throws puppetry::Error naming a
  /// joint that either skeleton lacks, or a rig joint bound twice.
  RigBinding(const Skeleton& character, const EngineRig& rig, const std::vector<BoneBinding>& bones)
      : skel_(character), rig_(rig) {
    init(bones);
  }
  /// Binds a humanoid rig by its naming convention (detected: humanoid_bone_bindings).
  RigBinding(const Skeleton& character, const EngineRig& rig) : skel_(character), rig_(rig) {
    init(humanoid_bone_bindings(character, rig));
  }

 private:
  void init(const std::vector<BoneBinding>& bones) {
    skel_.validate();
    rig_.validate();
    const int nr = rig_.size(), nc = skel_.size();
    bound_.assign(static_cast<std::size_t>(nr), -1);
    for (const auto& [cj, rj] : bones) {
      const int c = skel_.find(cj), r = rig_.find(rj);
      if (c < 0) throw Error("RigBinding: character has no joint '" + cj + "' (bound to rig joint '" + rj + "')");
      if (r < 0) throw Error("RigBinding: rig has no joint '" + rj + "' (bound to character joint '" + cj + "')");
      if (bound_[static_cast<std::size_t>(r)] >= 0) throw Error("RigBinding: rig joint '" + rj + "' is bound twice");
      bound_[static_cast<std::size_t>(r)] = c;
    }
    hips_ = -1;
    for (int r = 0; r < nr; ++r)
      if (bound_[static_cast<std::size_t>(r)] == 0) hips_ = r;
    if (hips_ < 0) throw Error("RigBinding: the character's root '" + skel_.names[0] + "' is not bound to a rig joint (the hips)");
    // Rest: character world positions (rest rotations are identity by convention), rig world.
    std::vector<Eigen::Vector3d> pc(static_cast<std::size_t>(nc));
    forward_kinematics_all(skel_, Pose::rest(skel_), pc);
    std::vector<Eigen::Vector3d> pr;
    std::vector<Eigen::Quaterniond> qr;
    rig_.rest_world(pr, qr);
    rest_world_rot_ = qr;
    // For each bound rig joint: its next bound descendant along the first chain (the aim), the
    // rest-pose correction Δ from the two rest chords, or its bound ancestor's Δ for a leaf.
    aim_.assign(static_cast<std::size_t>(nr), -1);
    delta_inv_.assign(static_cast<std::size_t>(nr), Eigen::Quaterniond::Identity());
    for (int r = 0; r < nr; ++r) {
      const int c = bound_[static_cast<std::size_t>(r)];
      if (c < 0) continue;
      const int d = first_bound_descendant(r);
      Eigen::Quaterniond delta = Eigen::Quaterniond::Identity();
      if (d >= 0 && r != hips_) {
        const int cd = bound_[static_cast<std::size_t>(d)];
        const Eigen::Vector3d dc = pc[static_cast<std::size_t>(cd)] - pc[static_cast<std::size_t>(c)];
        const Eigen::Vector3d dr = pr[static_cast<std::size_t>(d)] - pr[static_cast<std::size_t>(r)];
        if (dc.norm() > 1e-6 && dr.norm() > 1e-6) {
          delta = rotation_between(dc, dr);
          aim_[static_cast<std::size_t>(r)] = d;
        }
      } else if (r != hips_) {
        for (int a = rig_.parents[r]; a >= 0; a = rig_.parents[a])
          if (bound_[static_cast<std::size_t>(a)] >= 0) {
            delta = delta_inv_[static_cast<std::size_t>(a)].conjugate();
            break;
          }
      }
      delta_inv_[static_cast<std::size_t>(r)] = delta.conjugate();
    }
    // The rig's feet (the joints bound to the character's humanoid leftFoot / rightFoot, the
    // controller's foot 0 / 1) and their rest heights (a rig's rest pose stands on its floor).
    feet_[0] = feet_[1] = toes_[0] = toes_[1] = -1;
    HumanoidMap character_bones{};
    character_bones.fill(-1);
    if (detect_humanoid_convention_or_none(skel_, character_bones))
      for (int side = 0; side < 2; ++side) {
        const int cf = character_bones[static_cast<std::size_t>(side == 0 ? HumanoidBone::leftFoot : HumanoidBone::rightFoot)];
        const int ct = character_bones[static_cast<std::size_t>(side == 0 ? HumanoidBone::leftToes : HumanoidBone::rightToes)];
        for (int r = 0; r < nr; ++r) {
          if (cf >= 0 && bound_[static_cast<std::size_t>(r)] == cf) feet_[side] = r;
          if (ct >= 0 && bound_[static_cast<std::size_t>(r)] == ct) toes_[side] = r;
        }
        foot_rest_height_[side] = feet_[side] >= 0 ? pr[static_cast<std::size_t>(feet_[side])].y() : 0.0;
        toes_rest_height_[side] = toes_[side] >= 0 ? pr[static_cast<std::size_t>(toes_[side])].y() : 0.0;
      }
    // Hip height above the lowest rest joint, on each (a rest root at the origin, as an ASF
    // character's, must not make the scale 1 by default).
    double lc = pc[0].y(), lr = pr[static_cast<std::size_t>(hips_)].y();
    for (const auto& p : pc) lc = std::min(lc, p.y());
    for (const auto& p : pr) lr = std::min(lr, p.y());
    const double hc = pc[0].y() - lc, hr = pr[static_cast<std::size_t>(hips_)].y() - lr;
    scale_ = hc > 1e-6 && hr > 1e-6 ? hr / hc : 1.0;
    cp_.resize(static_cast<std::size_t>(nc));
    cq_.resize(static_cast<std::size_t>(nc));
    rp_.resize(static_cast<std::size_t>(nr));
    rq_.resize(static_cast<std::size_t>(nr));
  }

 public:
  const Skeleton& character() const { return skel_; }
  const EngineRig& rig() const { return rig_; }
  /// Rig joint bound to the character's root (the hips).
  int hips() const { return hips_; }
  /// Character joint bound to rig joint r, or -1.
  int bound(int r) const { return bound_[static_cast<std::size_t>(r)]; }
  /// Root translation scale: rig hip height / character hip height at rest (each above its lowest rest joint).
  double scale() const { return scale_; }

  /// Rig joint bound to character joint c, or -1.
  int rig_joint(int c) const {
    for (int r = 0; r < rig_.size(); ++r)
      if (bound_[static_cast<std::size_t>(r)] == c) return r;
    return -1;
  }
  /// The rig's foot bone for foot `side` (0 left, 1 right: CharacterEvent::foot): the rig joint
  /// bound to the character's humanoid leftFoot / rightFoot, -1 when unbound.
  int foot(int side) const { return side == 0 || side == 1 ? feet_[side] : -1; }
  /// The rig's toes bone for foot `side` (bound to the character's leftToes / rightToes), or -1.
  int toes(int side) const { return side == 0 || side == 1 ? toes_[side] : -1; }
  /// Rig-space contact query after apply(): how far the rig's foot is above where it stands at
  /// rest on the floor (metres, the rig's world +Y): the lower of its foot bone's two ends, the
  /// ankle (foot joint) and the ball (toes joint, when bound), each against its rest height — a
  /// foot on its heel or on its ball is down. 0 when the foot is unbound.
  double foot_lift(int side) const {
    const int f = foot(side), t = toes(side);
    if (f < 0) return 0.0;
    const double ankle = rp_[static_cast<std::size_t>(f)].y() - foot_rest_height_[side];
    return t < 0 ? ankle : std::min(ankle, rp_[static_cast<std::size_t>(t)].y() - toes_rest_height_[side]);
  }

  /// A RigPose sized for the rig (offline: allocates), holding the rest pose.
  RigPose pose() const {
    RigPose p;
    p.rotation = rig_.rest_rotation;
    p.translation = rig_.rest_translation;
    return p;
  }

  /// The character pose `in` onto the rig: local rotations and translations (rig.size() each).
  /// No allocation.
  void apply(const Pose& in, Eigen::Quaterniond* rotation, Eigen::Vector3d* translation) {
    if (in.size() != skel_.size()) throw Error("RigBinding::apply: pose has " + std::to_string(in.size()) +
                                               " joints, the character " + std::to_string(skel_.size()));
    forward_kinematics(skel_, in, cp_.data(), cq_.data());
    const int nr = rig_.size();
    for (int r = 0; r < nr; ++r) {
      const int pa = rig_.parents[r];
      const Eigen::Quaterniond parent_q = pa < 0 ? Eigen::Quaterniond::Identity() : rq_[static_cast<std::size_t>(pa)];
      const Eigen::Vector3d parent_p = pa < 0 ? Eigen::Vector3d::Zero() : rp_[static_cast<std::size_t>(pa)];
      const int c = bound_[static_cast<std::size_t>(r)];
      Eigen::Vector3d p = parent_p + parent_q * rig_.rest_translation[static_cast<std::size_t>(r)];
      if (r == hips_) p = scale_ * cp_[0];
      Eigen::Quaterniond q;
      if (c < 0) {
        q = parent_q * rig_.rest_rotation[static_cast<std::size_t>(r)];
      } else {
        q = cq_[static_cast<std::size_t>(c)] * delta_inv_[static_cast<std::size_t>(r)] * rest_world_rot_[static_cast<std::size_t>(r)];
        const int d = aim_[static_cast<std::size_t>(r)];
        if (d >= 0) {
          // Swing the rig bone onto the character's chord, from where the rig bone starts.
          const int cd = bound_[static_cast<std::size_t>(d)];
          const Eigen::Vector3d want = scale_ * cp_[static_cast<std::size_t>(cd)] - p;
          const Eigen::Vector3d have = q * (rest_world_rot_[static_cast<std::size_t>(r)].conjugate() *
                                            rest_chord(r, d));
          if (want.squaredNorm() > 1e-12 && have.squaredNorm() > 1e-12)
            q = rotation_between(have, want) * q;
        }
      }
      q.normalize();
      rp_[static_cast<std::size_t>(r)] = p;
      rq_[static_cast<std::size_t>(r)] = q;
      rotation[r] = parent_q.conjugate() * q;
      translation[r] = r == hips_ || pa < 0 ? parent_q.conjugate() * (p - parent_p)
                                           : rig_.rest_translation[static_cast<std::size_t>(r)];
    }
  }
  void apply(const Pose& in, RigPose& out) { apply(in, out.rotation.data(), out.translation.data()); }

  /// World positions of the rig's joints after the last apply() (rig.size() entries).
  const std::vector<Eigen::Vector3d>& world_positions() const { return rp_; }

 private:
  /// The character's humanoid bones when its names follow a known convention (false otherwise).
  static bool detect_humanoid_convention_or_none(const Skeleton& s, HumanoidMap& out) {
    try {
      out = humanoid_bones(s);
      return true;
    } catch (const Error&) {
      return false;
    }
  }

  static void forward_kinematics_all(const Skeleton& s, const Pose& p, std::vector<Eigen::Vector3d>& out) {
    std::vector<Eigen::Quaterniond> q(static_cast<std::size_t>(s.size()));
    forward_kinematics(s, p, out.data(), q.data());
  }

  int first_bound_descendant(int r) const {
    // Depth-first over children in index order: the first bound joint below r.
    for (int k = r + 1; k < rig_.size(); ++k) {
      int a = rig_.parents[k];
      bool below = false;
      while (a >= 0) {
        if (a == r) {
          below = true;
          break;
        }
        a = rig_.parents[a];
      }
      if (!below || bound_[static_cast<std::size_t>(k)] < 0) continue;
      // nearest: no bound joint strictly between r and k
      bool direct = true;
      for (a = rig_.parents[k]; a != r; a = rig_.parents[a])
        if (bound_[static_cast<std::size_t>(a)] >= 0) direct = false;
      if (direct) return k;
    }
    return -1;
  }

  /// The rest chord from rig joint r to its descendant d in world coordinates (rest pose).
  Eigen::Vector3d rest_chord(int r, int d) const {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    // Sum of rest translations from r down to d, in r's rest world frame, rotated to world.
    int k = d;
    while (k != r) {
      const int pa = rig_.parents[k];
      v += rest_world_rot_[static_cast<std::size_t>(pa)] * rig_.rest_translation[static_cast<std::size_t>(k)];
      k = pa;
    }
    return v;
  }

  Skeleton skel_;
  EngineRig rig_;
  std::vector<int> bound_, aim_;
  std::vector<Eigen::Quaterniond> delta_inv_, rest_world_rot_;
  int hips_ = -1;
  int feet_[2] = {-1, -1}, toes_[2] = {-1, -1};
  double foot_rest_height_[2] = {0.0, 0.0}, toes_rest_height_[2] = {0.0, 0.0};
  double scale_ = 1.0;
  std::vector<Eigen::Vector3d> cp_, rp_;
  std::vector<Eigen::Quaterniond> cq_, rq_;
};

}  // namespace puppetry
