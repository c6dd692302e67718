// puppetry — the action controller A = {C, E, B} (paper Sect. 5, Eq. 6): C the controller state
// (mode, motion, performer parts, and F, the foot constrained when the performer drives the lower
// body, Sect. 5.2), E the environment constraints, B the object behaviours. Any part may be
// "empty" (null). apply() enforces E on a composed pose (walls on the root; ceilings by lowering
// the hips with the feet held by two-bone IK, Fig. 4, and bending the spine for what the hips
// cannot take) and runs B on the hands. Allocation-free per frame.
#pragma once

#include <puppetry/control/composer.hpp>
#include <puppetry/control/environment.hpp>
#include <puppetry/control/object_behaviour.hpp>
#include <puppetry/control/two_bone_ik.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/pose.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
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
    spine_bend_ = 0.0;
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
  /// Forward bend of the spine (radians, summed over the spine joints) when the hips were not enough.
  double spine_bend() const { return spine_bend_; }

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
    // What the hips cannot take, the spine takes by bending forward, spread evenly over the
    // spine joints: Newton steps on the bend angle a, d(head height)/da ~ -(head's lever arm).
    if (need - drop > 1e-6 && !rig_.spine.empty()) {
      const int ns = std::min<int>(static_cast<int>(rig_.spine.size()), kMaxSpine);
      for (int k = 0; k < ns; ++k) spine_base_[k] = pose.local[rig_.spine[k]];
      const Eigen::Vector3d fwd = pose.local[0] * Eigen::Vector3d::UnitZ();
      double a = 0.0;
      for (int it = 0; it < 8; ++it) {
        forward_kinematics(skel_, pose, pos_.data(), rot_.data());
        const Eigen::Vector3d top = tip_position(skel_, rig_.head, pos_.data(), rot_.data());
        const double rest = E->stoop_needed(top);
        if (rest <= 1e-5 || a >= kMaxBend) break;
        const double lever = std::max(0.15, (top - pos_[rig_.spine.front()]).dot(fwd));
        a = std::min(kMaxBend, a + rest / lever * 1.05);
        const Eigen::Quaterniond bend(Eigen::AngleAxisd(a / ns, Eigen::Vector3d::UnitX()));
        for (int k = 0; k < ns; ++k) pose.local[rig_.spine[k]] = (bend * spine_base_[k]).normalized();
      }
      spine_bend_ = a;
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
  static constexpr int kMaxSpine = 8;
  static constexpr double kMaxBend = 1.4;
  std::array<Eigen::Quaterniond, kMaxSpine> spine_base_;
  double stoop_ = 0.0, hip_drop_ = 0.0, spine_bend_ = 0.0;
};

}  // namespace puppetry
