// puppetry — Controller: the one entry point an engine uses (paper Sects. 3-5, Fig. 2 runtime):
// tracker frame -> retarget -> recogniser -> stability filter -> clip player (MC) / performer (DM)
// / both (HC) -> action controller A = {C, E, B} -> CharacterState. Built offline from a motion
// library (clips + per-motion clip lists) and a recogniser; update() allocates nothing.
//
// The recogniser concept. A type R is a recogniser when, for `R r; TrackerFrame f;`,
//
//     r.push(f)   // returns something convertible to const Intention&
//
// adds one frame and returns the intention for the window ending at it (Intention's fields as in
// intention.hpp; `motion` indexes the controller's MotionLibrary::motions, `clip` / `clip_time`
// may name a clip of that motion and a time in it). push() is called once per update() with the
// performer in calibrated character space (the retargeter's calibration: tilt removed, facing
// +Z, scaled to the character's height, TrackerJoint order) unless ControllerOptions::
// recognise_calibrated is false, then with the frame as given. The default puppetry::Recogniser
// (recogniser.hpp) and ScriptedRecogniser below are recognisers. No virtual calls are involved:
// the Controller is templated on R.
//
// Stability: unless the recogniser is stable itself, keep options.filter.enabled (hysteresis
// and minimum dwell, intention_filter.hpp); crossfades (ClipPlayerOptions::crossfade) and
// source-weight ramps (ComposerOptions::ramp) smooth what remains.
#pragma once

#include <puppetry/control/action_controller.hpp>
#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/composer.hpp>
#include <puppetry/control/environment.hpp>
#include <puppetry/control/object_behaviour.hpp>
#include <puppetry/control/retarget.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/tracker_normaliser.hpp>
#include <puppetry/recognition/intention_filter.hpp>

#include <type_traits>
#include <utility>
#include <vector>

namespace puppetry {

template <class R, class = void>
struct is_recogniser : std::false_type {};
template <class R>
struct is_recogniser<R, std::void_t<decltype(std::declval<R&>().push(std::declval<const TrackerFrame&>()))>>
    : std::is_convertible<decltype(std::declval<R&>().push(std::declval<const TrackerFrame&>())), const Intention&> {};
template <class R>
constexpr bool is_recogniser_v = is_recogniser<R>::value;

/// A recogniser that plays a script: each step holds its Intention until the frame time reaches
/// `until` (the last step holds forever). For tests, demos, and engines that decide themselves.
class ScriptedRecogniser {
 public:
  struct Step {
    double until = 1e300;
    Intention intention;
  };
  ScriptedRecogniser() { steps_.push_back({}); }
  explicit ScriptedRecogniser(std::vector<Step> steps) : steps_(std::move(steps)) {
    if (steps_.empty()) steps_.push_back({});
  }
  const Intention& push(const TrackerFrame& f) {
    while (i_ + 1 < steps_.size() && f.time >= steps_[i_].until) ++i_;
    return steps_[i_].intention;
  }
  void reset() { i_ = 0; }
  std::vector<Step>& steps() { return steps_; }

  static Intention dm() { return Intention{}; }
  static Intention mc(int motion, int clip = -1, double clip_time = 0.0) {
    Intention i;
    i.mode = Mode::MC;
    i.motion = motion;
    i.user_parts = 0;
    i.clip = clip;
    i.clip_time = clip >= 0 ? clip_time : 0.0;
    return i;
  }
  static Intention hc(int motion, BodyPartMask performer_parts) {
    Intention i = mc(motion);
    i.mode = Mode::HC;
    i.user_parts = performer_parts;
    return i;
  }

 private:
  std::vector<Step> steps_;
  std::size_t i_ = 0;
};
static_assert(is_recogniser_v<ScriptedRecogniser>, "ScriptedRecogniser must satisfy the recogniser concept");

struct ControllerOptions {
  RetargetOptions retarget;
  ClipPlayerOptions player;        ///< crossfade 0.2 s, loop seams, contacts
  ComposerOptions composer;        ///< ramp 0.25 s, DM feet on the floor
  IntentionFilterOptions filter;   ///< hysteresis: confirm 0.2 s, dwell 0.4 s (enabled)
  bool recognise_calibrated = true;///< push the performer in calibrated character space
  int auto_calibrate_frames = 15;  ///< without calibrate(), the first frames (neutral stance) calibrate
  /// Follow one body (on by default): a frame whose tracked centroid is not the followed body's
  /// (BodyFollower::accept on the engine's clock, the sum of dt) is another person, or the
  /// tracker re-registering the performer metres away: update() ignores it and returns the last
  /// state (its dt is added to the next accepted frame). After `body.lost_after` seconds
  /// without the followed body the next body is taken. Off: every frame drives the character
  /// (with two people in view it alternates between them). Frames with no tracked joint pass.
  bool follow_body = true;
  BodyFollower::Config body = [] {
    BodyFollower::Config c;
    c.lost_after = 0.25;
    c.origin_untracked = true;  // as RetargetOptions::origin_untracked (default on)
    return c;
  }();
};

/// What update() returns: the character for this frame.
struct CharacterState {
  double time = 0.0;
  Pose pose;                                ///< world pose (root position + local rotations)
  std::vector<Eigen::Vector3d> positions;   ///< world joint positions (FK of pose)
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  ///< navigation root on the floor (the player's)
  double root_yaw = 0.0;                    ///< navigation heading, radians about +Y
  Mode mode = Mode::DM;
  int motion = -1, clip = -1;
  double clip_time = 0.0;
  BodyPartMask performer_parts = kAllBodyParts;
  std::vector<double> weights;              ///< per joint: 1 = performer, 0 = clip
  EventBuffer events;                       ///< object events of this frame
  Intention raw, intention;                 ///< recogniser output, and after the stability filter
  double stoop = 0.0;                       ///< m the head was lowered for ceilings
  bool calibrated = false;
};

template <class R>
class Controller {
  static_assert(is_recogniser_v<R>, "Controller<R>: R needs `const Intention& push(const TrackerFrame&)` (see controller.hpp)");

 public:
  /// Offline: character skeleton, its clips, the recogniser; CMU rigs by default.
  Controller(const Skeleton& character, MotionLibrary library, R recogniser, ControllerOptions opt = {})
      : Controller(character, std::move(library), std::move(recogniser), opt, cmu_retarget_rig(character),
                   cmu_character_rig(character)) {}

  Controller(const Skeleton& character, MotionLibrary library, R recogniser, ControllerOptions opt,
             RetargetRig retarget_rig, CharacterRig rig)
      : opt_(opt),
        library_(std::move(library)),
        recogniser_(std::move(recogniser)),
        retargeter_(character, std::move(retarget_rig), opt.retarget),
        player_(character, library_, opt.player),
        composer_(character, rig, opt.composer),
        action_(character, rig),
        filter_(opt.filter, one_shots(library_)),
        body_(opt.body),
        skel_(character) {
    const int n = skel_.size();
    state_.pose = Pose::rest(skel_);
    state_.positions.resize(n);
    state_.weights.assign(n, 1.0);
    calib_frames_.reserve(static_cast<std::size_t>(std::max(1, opt_.auto_calibrate_frames)));
    environment_.ceilings.reserve(16);
  }

  /// Calibrates the retargeter from frames of a neutral stance (offline, see Retargeter::calibrate).
  void calibrate(const TrackerFrame* frames, int n) {
    retargeter_.calibrate(frames, n);
    calibrated_ = true;
  }

  /// One frame: the tracker frame and the time since the last one. No allocation.
  const CharacterState& update(const TrackerFrame& f, double dt) {
    state_.events.clear();
    state_.time += dt;
    if (opt_.follow_body && !body_.accept(f, state_.time)) {
      skipped_dt_ += dt;  // another body: this frame does not drive the character
      ++ignored_frames_;
      return state_;
    }
    dt += skipped_dt_;
    skipped_dt_ = 0.0;
    action_.E = &environment_;  // (re)pointed here so a moved Controller stays valid
    action_.B = &objects_;
    if (!calibrated_ && !auto_calibrate(f)) {
      finish_state(player_.pose(), Intention{});
      return state_;
    }
    retargeter_.update(f);
    // Recognise, then stabilise.
    const TrackerFrame* in = &f;
    if (opt_.recognise_calibrated) {
      rec_frame_.time = f.time;
      rec_frame_.joint_count = kTrackerJointCount;
      for (int j = 0; j < kTrackerJointCount; ++j) {
        rec_frame_.position[j] = retargeter_.point(j);
        rec_frame_.confidence[j] = retargeter_.joint_tracked(j) ? 1.0f : 0.0f;
      }
      in = &rec_frame_;
    }
    const Intention& raw = recogniser_.push(*in);
    state_.raw = raw;
    Intention intent = opt_.filter.enabled ? filter_.update(raw, dt) : raw;
    if (intent.mode != Mode::DM && (intent.motion < 0 || intent.motion >= static_cast<int>(library_.motions.size())))
      intent.mode = Mode::DM;  // nothing to play: the performer drives
    const Mode prev = mode_;
    mode_ = intent.mode;
    // Mode changes keep the character where it stands.
    const Pose& shown = state_.pose;
    if (first_) {
      dm_anchor_ = player_.root_position();
      dm_yaw_ = -retargeter_.heading();
    } else if (prev == Mode::DM && mode_ != Mode::DM) {
      player_.set_root(Eigen::Vector3d(shown.root.x(), environment_.floor, shown.root.z()), detail::heading_of(shown.local[0]));
    } else if (prev != Mode::DM && mode_ == Mode::DM) {
      dm_yaw_ = detail::heading_of(shown.local[0]) - retargeter_.heading();
      const Eigen::Vector3d hips = 0.5 * (retargeter_.point(kLeftHip) + retargeter_.point(kRightHip));
      const Eigen::Vector3d p = detail::yaw_rotation(dm_yaw_) * hips;
      dm_anchor_ = Eigen::Vector3d(shown.root.x() - p.x(), environment_.floor, shown.root.z() - p.z());
    }
    dm_anchor_.y() = environment_.floor;
    // C: the motion controller plays the recognised motion (idle while the performer drives).
    if (mode_ != Mode::DM) player_.request(intent.motion, intent.clip, intent.clip < 0 ? -1.0 : intent.clip_time);
    else if (library_.idle >= 0) player_.request(library_.idle);
    const Eigen::Vector3d before = player_.root_position();
    player_.update(dt, 1.0 - composer_.weights()[0]);
    if (!environment_.walls.empty() || !environment_.planes.empty()) {
      const Eigen::Vector2d to = environment_.constrain_move({before.x(), before.z()},
                                                             {player_.root_position().x(), player_.root_position().z()});
      player_.set_root(Eigen::Vector3d(to.x(), player_.root_position().y(), to.y()), player_.root_yaw());
    }
    // Compose, then A = {C, E, B}.
    const BodyPartMask parts = performer_parts(intent);
    composer_.set_targets(mode_, parts);
    if (first_) composer_.snap();
    composer_.update(player_.pose(), retargeter_, dt, dm_anchor_, dm_yaw_, environment_.floor, foot_);
    action_.C = {mode_, intent.motion, parts, foot_};
    const Eigen::Vector3d prev_root = first_ ? composer_.pose().root : state_.pose.root;
    action_.apply(composer_.pose(), prev_root, state_.time, state_.events);
    first_ = false;
    finish_state(composer_.pose(), intent);
    return state_;
  }

  /// E and B, owned by the controller; edit them between frames (reserve capacity up front if
  /// you add during the frame loop).
  Environment& environment() { return environment_; }
  ObjectBehaviours& objects() { return objects_; }
  /// F of Sect. 5.2: which foot stays on the floor when the performer drives the lower body.
  void set_constrained_foot(Foot f) { foot_ = f; }

  R& recogniser() { return recogniser_; }
  Retargeter& retargeter() { return retargeter_; }
  ClipPlayer& player() { return player_; }
  Composer& composer() { return composer_; }
  IntentionFilter& filter() { return filter_; }
  const ActionController& action() const { return action_; }
  const MotionLibrary& library() const { return library_; }
  const Skeleton& skeleton() const { return skel_; }
  const CharacterState& state() const { return state_; }
  /// Frames update() ignored as another body (ControllerOptions::follow_body), and the follower.
  long ignored_frames() const { return ignored_frames_; }
  BodyFollower& body_follower() { return body_; }

 private:
  static std::uint64_t one_shots(const MotionLibrary& lib) {
    std::uint64_t m = 0;
    for (std::size_t i = 0; i < lib.motions.size() && i < 64; ++i)
      if (lib.motions[i].one_shot) m |= std::uint64_t(1) << i;
    return m;
  }

  bool auto_calibrate(const TrackerFrame& f) {
    if (opt_.auto_calibrate_frames <= 0) {
      calibrated_ = true;
      return true;
    }
    if (f.all_tracked()) calib_frames_.push_back(f);  // reserved: no allocation
    if (static_cast<int>(calib_frames_.size()) < opt_.auto_calibrate_frames) return false;
    retargeter_.calibrate(calib_frames_.data(), static_cast<int>(calib_frames_.size()));
    calibrated_ = true;
    return true;
  }

  void finish_state(const Pose& pose, const Intention& intent) {
    const int n = skel_.size();
    state_.pose.root = pose.root;
    for (int j = 0; j < n; ++j) state_.pose.local[j] = pose.local[j];
    forward_kinematics(skel_, state_.pose, state_.positions.data(), nullptr);
    state_.root_position = player_.root_position();
    state_.root_yaw = player_.root_yaw();
    state_.mode = intent.mode;
    state_.intention = intent;
    state_.motion = player_.motion();
    state_.clip = player_.clip();
    state_.clip_time = player_.clip_time();
    state_.performer_parts = performer_parts(intent);
    for (int j = 0; j < n; ++j) state_.weights[j] = composer_.weights()[j];
    state_.stoop = action_.stoop_amount();
    state_.calibrated = calibrated_;
  }

  ControllerOptions opt_;
  MotionLibrary library_;
  R recogniser_;
  Retargeter retargeter_;
  ClipPlayer player_;
  Composer composer_;
  ActionController action_;
  IntentionFilter filter_;
  BodyFollower body_;
  Skeleton skel_;
  Environment environment_;
  ObjectBehaviours objects_;
  CharacterState state_;
  TrackerFrame rec_frame_;
  std::vector<TrackerFrame> calib_frames_;
  Eigen::Vector3d dm_anchor_ = Eigen::Vector3d::Zero();
  double dm_yaw_ = 0.0;
  double skipped_dt_ = 0.0;  // dt of ignored frames, added to the next accepted one
  long ignored_frames_ = 0;
  Mode mode_ = Mode::DM;
  Foot foot_ = Foot::Auto;
  bool calibrated_ = false, first_ = true;
};

}  // namespace puppetry

// --- compiled unit (packaging): extern templates when puppetry::compiled is linked ---
#define PUPPETRY_EXTERN_CONTROLLER
#include <puppetry/detail/compiled.hpp>
