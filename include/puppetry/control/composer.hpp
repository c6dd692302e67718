// puppetry — the composer (paper Sect. 3 / 4.4 / 6.1, DESIGN.md "Composing the character"): one
// character pose per frame from the clip pose (MC), the retargeted performer (DM), or both
// (HC: g_U / user_parts expand to body-part chains the performer drives; the clip drives the
// rest, root motion included). Per-joint source weights (1 = performer, 0 = clip) ramp instead of
// snapping. Allocation-free per frame.
#pragma once

#include <puppetry/control/retarget.hpp>
#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/pose.hpp>
#include <puppetry/core/skeleton.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace puppetry {

/// Bitmask over character joints (bit j = joint j; skeletons up to 64 joints).
using CharacterMask = std::uint64_t;

/// A limb as a two-bone IK chain: upper (hip / shoulder), middle (knee / elbow), end (ankle / hand).
struct LimbChain {
  int upper = -1, middle = -1, end = -1;
};

/// The character side of composition: which character joints make each BodyPart, the legs and
/// arms as IK chains, the head (its bone tip is the top of the head), the spine (bent when
/// stooping needs more than the hips) and the hand points objects follow.
struct CharacterRig {
  std::array<CharacterMask, kBodyPartCount> parts{};
  LimbChain legs[2];  ///< left, right
  LimbChain arms[2];  ///< left, right
  int head = -1;
  std::vector<int> spine;
  int hands[2] = {-1, -1};  ///< joints whose start is the hand point (left, right)
};

/// The rig of a CMU ASF skeleton, by bone name: head -> lowerneck, upperneck, head; torso ->
/// lowerback, upperback, thorax; arm -> clavicle onward (humerus, radius, wrist, hand, fingers,
/// thumb); leg -> from the hip (femur, tibia, foot, toes). Throws puppetry::Error naming a missing bone.
inline CharacterRig cmu_character_rig(const Skeleton& s) {
  CharacterRig r;
  auto mask = [&](std::initializer_list<const char*> names) {
    CharacterMask m = 0;
    for (const char* n : names) m |= CharacterMask(1) << s.at(n);
    return m;
  };
  if (s.size() > 64) throw Error("cmu_character_rig: skeleton over 64 joints");
  r.parts[kBodyHead] = mask({"lowerneck", "upperneck", "head"});
  r.parts[kBodyTorso] = mask({"lowerback", "upperback", "thorax"});
  r.parts[kBodyLeftArm] = mask({"lclavicle", "lhumerus", "lradius", "lwrist", "lhand", "lfingers", "lthumb"});
  r.parts[kBodyRightArm] = mask({"rclavicle", "rhumerus", "rradius", "rwrist", "rhand", "rfingers", "rthumb"});
  r.parts[kBodyLeftLeg] = mask({"lfemur", "ltibia", "lfoot", "ltoes"});
  r.parts[kBodyRightLeg] = mask({"rfemur", "rtibia", "rfoot", "rtoes"});
  r.legs[0] = {s.at("lfemur"), s.at("ltibia"), s.at("lfoot")};
  r.legs[1] = {s.at("rfemur"), s.at("rtibia"), s.at("rfoot")};
  r.arms[0] = {s.at("lhumerus"), s.at("lradius"), s.at("lhand")};
  r.arms[1] = {s.at("rhumerus"), s.at("rradius"), s.at("rhand")};
  r.head = s.at("head");
  r.spine = {s.at("lowerback"), s.at("upperback"), s.at("thorax")};
  r.hands[0] = s.at("lhand");
  r.hands[1] = s.at("rhand");
  return r;
}

/// Which foot is constrained to the floor when the performer drives the lower body (paper
/// Sect. 5.2: F in {L, R}); Auto picks the lower one.
enum class Foot : std::uint8_t { Auto = 0, Left = 1, Right = 2 };

struct ComposerOptions {
  double ramp = 0.25;      ///< s for a joint's source weight to go from clip to performer (or back)
  bool ground_feet = true; ///< keep the constrained foot on the floor unless the performer jumps (DM, or
                           ///< HC with the constrained leg performer-driven)
  double jump_lift = 0.08; ///< m (character scale): both performer feet higher than this = jumping
};

/// Body parts a (filtered) intention gives to the performer: all in DM, none in MC, and in HC
/// user_parts plus the parts g_U's joints belong to (hand -> arm, foot -> leg, head -> neck).
inline BodyPartMask performer_parts(const Intention& in) {
  switch (in.mode) {
    case Mode::DM: return kAllBodyParts;
    case Mode::MC: return 0;
    case Mode::HC: return static_cast<BodyPartMask>((in.user_parts | body_parts_of(in.g_u)) & kAllBodyParts);
  }
  return kAllBodyParts;
}

/// Composes the character pose from the clip pose and the retargeted performer.
class Composer {
 public:
  Composer(const Skeleton& character, CharacterRig rig, ComposerOptions opt = {})
      : skel_(character), rig_(std::move(rig)), opt_(opt) {
    skel_.validate();
    if (skel_.size() > 64) throw Error("Composer: skeleton over 64 joints");
    const int n = skel_.size();
    weights_.assign(n, 0.0);
    target_.assign(n, 0.0);
    pose_ = Pose::rest(skel_);
    pos_.resize(n);
    rot_.resize(n);
  }

  const CharacterRig& rig() const { return rig_; }
  ComposerOptions& options() { return opt_; }
  const ComposerOptions& options() const { return opt_; }

  /// Target weight of every joint for a mode and performer parts: DM 1 everywhere (root
  /// included), MC 0, HC 1 on the parts' joints.
  void set_targets(Mode mode, BodyPartMask parts) {
    CharacterMask m = 0;
    for (int p = 0; p < kBodyPartCount; ++p)
      if (parts & (1u << p)) m |= rig_.parts[p];
    for (int j = 0; j < skel_.size(); ++j)
      target_[j] = mode == Mode::DM ? 1.0 : (mode == Mode::MC ? 0.0 : ((m >> j) & 1u ? 1.0 : 0.0));
  }
  /// Jumps the weights to their targets (no ramp), e.g. at start-up.
  void snap() { weights_ = target_; }

  /// One frame. `clip` is the clip pose in the world (the player's); `rt` was updated with this
  /// frame's performer; the performer's root is placed at (dm_anchor, dm_yaw); `floor` is the
  /// floor height. Writes pose() and weights(). No allocation.
  void update(const Pose& clip, Retargeter& rt, double dt, const Eigen::Vector3d& dm_anchor, double dm_yaw,
              double floor = 0.0, Foot constrained = Foot::Auto) {
    const double step = opt_.ramp > 0 ? std::max(0.0, dt) / opt_.ramp : 1.0;
    for (int j = 0; j < skel_.size(); ++j) weights_[j] += std::clamp(target_[j] - weights_[j], -step, step);
    const Eigen::Quaterniond yaw(Eigen::AngleAxisd(dm_yaw, Eigen::Vector3d::UnitY()));
    rt.solve(clip, weights_.data(), pose_, dm_anchor, yaw);
    // Grounding weight: DM (the performer's root), or a performer-driven constrained leg (F of
    // Sect. 5.2; with Auto, both legs performer-driven).
    double w_ground = weights_[0];
    const double wl = weights_[rig_.legs[0].upper], wr = weights_[rig_.legs[1].upper];
    if (constrained == Foot::Left) w_ground = std::max(w_ground, wl);
    else if (constrained == Foot::Right) w_ground = std::max(w_ground, wr);
    else w_ground = std::max(w_ground, std::min(wl, wr));
    grounded_ = false;
    if (opt_.ground_feet && w_ground > 0.0) {
      // Feet on the floor unless the performer jumps (both feet lifted), smoothly in between.
      const double lift = std::min(rt.foot_lift(kLeftFoot), rt.foot_lift(kRightFoot));
      const double u = std::clamp((lift - opt_.jump_lift) / std::max(1e-6, opt_.jump_lift), 0.0, 1.0);
      const double jumping = u * u * (3 - 2 * u);
      forward_kinematics(skel_, pose_, pos_.data(), rot_.data());
      const double yl = pos_[rig_.legs[0].end].y(), yr = pos_[rig_.legs[1].end].y();
      const double y = constrained == Foot::Left ? yl : constrained == Foot::Right ? yr : std::min(yl, yr);
      pose_.root.y() += w_ground * (1.0 - jumping) * (floor + rt.foot_rest_height() - y);
      grounded_ = jumping < 0.5;
    }
  }

  const Pose& pose() const { return pose_; }
  Pose& pose() { return pose_; }
  /// Per character joint: 1 = performer, 0 = clip (ramped).
  const std::vector<double>& weights() const { return weights_; }
  const std::vector<double>& targets() const { return target_; }
  /// Whether the DM feet were held on the floor this frame.
  bool grounded() const { return grounded_; }

 private:
  Skeleton skel_;
  CharacterRig rig_;
  ComposerOptions opt_;
  std::vector<double> weights_, target_;
  Pose pose_;
  std::vector<Eigen::Vector3d> pos_;
  std::vector<Eigen::Quaterniond> rot_;
  bool grounded_ = false;
};

}  // namespace puppetry
