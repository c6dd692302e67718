// puppetry — the action controller A = {C, E, B} (paper Sect. 5, Eq. 6): C the controller state
// (mode, motion, performer parts, and F, the foot constrained when the performer drives the lower
// body, Sect. 5.2), E the environment constraints, B the object behaviours. Any part may be
// "empty" (null). apply() enforces E on a composed pose (walls on the root; ceilings by lowering
// the hips with the feet held by two-bone IK, Fig. 4, and bending the spine for what the hips
// cannot take) and runs B on the hands. Allocation-free per frame.
#pragma once

#include <puppetry/composer.hpp>
#include <puppetry/environment.hpp>
#include <puppetry/intention.hpp>
#include <puppetry/object_behaviour.hpp>
#include <puppetry/pose.hpp>
#include <puppetry/two_bone_ik.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace puppetry {

/// C: the controller state the action controller acts on.
struct ControllerState {
  Mode mode = Mode::DM;
  int motion = -1;
  BodyPartMask user_parts = kAllBodyParts;
  Foot constrained_foot = Foot::Auto;  ///< F of Sect. 5.2
};

/// A = {C, E, B}. E and B are borrowed (owned by the caller, e.g. the Controller or the engine).
class ActionController {
 public:
  ControllerState C;
  const Environment* E = nullptr;  ///< empty: no environment constraints
  ObjectBehaviours* B = nullptr;   ///< empty: no interactive objects

  ActionController(const Skeleton& character, CharacterRig rig) : skel_(character), rig_(std::move(rig)) {
    pos_.resize(skel_.size());
    rot_.resize(skel_.size());
  }

  /// Enforces E and runs B on `pose` (in place). `prev_root` is last frame's root (walls);
  /// `time` stamps events. Feet are held where the pose had them before the hips went down.
  void apply(Pose& pose, const Eigen::Vector3d& prev_root, double time, EventBuffer& events) {
    stoop_ = 0.0;
    hip_drop_ = 0.0;
    if (E) {
      // Walls: the root may not cross (slide along / stop).
      const Eigen::Vector2d to = E->constrain_move({prev_root.x(), prev_root.z()}, {pose.root.x(), pose.root.z()});
      pose.root.x() = to.x();
      pose.root.z() = to.y();
      if (!E->ceilings.empty()) stoop(pose);
    }
    if (B) {
      forward_kinematics(skel_, pose, pos_.data(), rot_.data());
      B->update(pos_[rig_.hands[0]], pos_[rig_.hands[1]], time, events);
    }
  }

  /// How far the head had to go down this frame, and how much of it the hips took.
  double stoop_amount() const { return stoop_; }
  double hip_drop() const { return hip_drop_; }

 private:
  void stoop(Pose& pose) {
    forward_kinematics(skel_, pose, pos_.data(), rot_.data());
    const Eigen::Vector3d head_top = tip_position(skel_, rig_.head, pos_.data(), rot_.data());
    const double need = E->stoop_needed(head_top);
    if (need <= 0.0) return;
    stoop_ = need;
    const Eigen::Vector3d feet[2] = {pos_[rig_.legs[0].end], pos_[rig_.legs[1].end]};
    const double drop = std::min(need, E->options.max_hip_drop);
    hip_drop_ = drop;
    pose.root.y() -= drop;
    // What the hips cannot take, the spine takes by bending forward: head drop L (1 - cos a).
    const double rest = need - drop;
    if (rest > 1e-6 && !rig_.spine.empty()) {
      const double L = std::max(1e-3, (head_top - pos_[rig_.spine.front()]).norm());
      const double a = std::acos(std::clamp(1.0 - rest / L, -1.0, 1.0)) * 1.08;  // a little margin for the chain's curve
      const Eigen::Quaterniond bend(Eigen::AngleAxisd(a / rig_.spine.size(), Eigen::Vector3d::UnitX()));
      for (int j : rig_.spine) pose.local[j] = (bend * pose.local[j]).normalized();
    }
    forward_kinematics(skel_, pose, pos_.data(), rot_.data());
    const Eigen::Vector3d fwd = pose.local[0] * Eigen::Vector3d::UnitZ();
    for (int s = 0; s < 2; ++s) {
      const LimbChain& l = rig_.legs[s];
      two_bone_ik(skel_, pose, l.upper, l.middle, l.end, feet[s], fwd, pos_.data(), rot_.data(), true);
    }
  }

  Skeleton skel_;
  CharacterRig rig_;
  std::vector<Eigen::Vector3d> pos_;
  std::vector<Eigen::Quaterniond> rot_;
  double stoop_ = 0.0, hip_drop_ = 0.0;
};

}  // namespace puppetry
