// puppetry — CharacterState: what the Controller (controller.hpp) and the Character facade
// (character.hpp) return each call: the pose (paper Sect. 5, the action controller's output
// A = {C, E, B}), the mode and motion decided, contacts and events. A light header: what an
// engine's per-frame code includes to read the character.
#pragma once

#include <puppetry/control/character_events.hpp>
#include <puppetry/control/character_output.hpp>
#include <puppetry/control/joint_array.hpp>
#include <puppetry/control/object_behaviour.hpp>
#include <puppetry/core/body_parts.hpp>
#include <puppetry/core/intention.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

namespace puppetry {

/// Where write_transforms() puts the root: the world, or the character's root transform
/// (model space: the navigation root on the floor at the origin, facing +Z).
enum class OutputSpace : std::uint8_t { World, Root };

/// What update() / advance() return: the character for this call. Fixed-capacity storage
/// (kMaxCharacterJoints): copying a CharacterState never allocates.
struct CharacterState {
  double time = 0.0;                        ///< the controller's clock: the sum of the time advanced
  FixedPose pose;                           ///< world pose (root position + local rotations)
  JointArray<Eigen::Vector3d> positions;    ///< world joint positions (FK of pose)
  JointArray<Eigen::Quaterniond> orientations;  ///< world joint rotations (FK of pose)
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  ///< navigation root on the floor (the player's)
  double root_yaw = 0.0;                    ///< navigation heading, radians about +Y
  RootMotion<double> root_delta;            ///< change of the navigation root over this call (see RootMotion)
  Mode mode = Mode::DM;
  int motion = -1, clip = -1;
  double clip_time = 0.0;
  BodyPartMask performer_parts = kAllBodyParts;
  JointArray<double> weights;               ///< per joint: 1 = performer, 0 = clip
  EventBuffer events;                       ///< object events of this call
  CharacterEventBuffer character_events;    ///< every event of this call (character_events.hpp)
  bool contact[2] = {true, true};           ///< left, right foot on the floor
  bool airborne = false;                    ///< between a TakeOff and its Landing
  Intention raw, intention;                 ///< recogniser output, and after the stability filter
  double stoop = 0.0;                       ///< m the head was lowered for ceilings
  double extrapolated = 0.0;                ///< s the performer was extrapolated past the last tracker frame
  bool calibrated = false;
};

}  // namespace puppetry
