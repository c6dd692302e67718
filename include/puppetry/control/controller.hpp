// puppetry — Controller: the one entry point an engine uses (paper Sects. 3-5, Fig. 2 runtime):
// tracker frame -> retarget -> recogniser -> stability filter -> clip player (MC) / performer (DM)
// / both (HC) -> action controller A = {C, E, B} -> CharacterState. Built offline from a motion
// library (clips + per-motion clip lists) and a recogniser; update() allocates nothing.
//
// The engine loop (docs/runtime.md): update(frame) when a tracker frame arrives (its dt from the
// frames' timestamps; the recogniser is pushed here, at tracker rate, and only here) and
// advance(dt) on every other render frame (the clip player and composer move on at render rate,
// the performer extrapolated from the last two frames for at most
// ControllerOptions::max_extrapolation, then held). update(frame, dt) is the older one-call form
// (recognise and advance by dt). Outputs: CharacterState (fixed-capacity, copies without
// allocating), write_transforms() into the caller's spans (float or double), the root-motion
// delta (CharacterState::root_delta; ControllerOptions::engine_owns_root) and the event stream
// (CharacterState::character_events, character_events.hpp).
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
#include <puppetry/control/character_events.hpp>
#include <puppetry/control/character_output.hpp>
#include <puppetry/control/character_state.hpp>
#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/composer.hpp>
#include <puppetry/control/environment.hpp>
#include <puppetry/control/joint_array.hpp>
#include <puppetry/control/object_behaviour.hpp>
#include <puppetry/control/retarget.hpp>
#include <puppetry/core/intention.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/detail/header_only.hpp>
#include <puppetry/input/tracker_filter.hpp>
#include <puppetry/input/tracker_normaliser.hpp>
#include <puppetry/recognition/intention_filter.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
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
  IntentionFilterOptions filter;   ///< hysteresis: confirm 0.1 s, dwell 0.2 s, HC from DM 0.4 s (enabled; docs/latency.md)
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
  /// update(frame): the tracker's nominal rate, Hz: the first frame's dt, and the dt of a frame
  /// whose timestamp does not advance.
  double tracker_rate = 30.0;
  /// advance(dt): seconds past the last tracker frame the performer is extrapolated (linearly,
  /// from the last two frames); later render frames hold that pose until the next frame.
  double max_extrapolation = 0.1;
  /// The engine owns the character's root transform: root motion (clip walks, turns, the
  /// re-anchoring when a mode change hands the root over) does not move the controller's root;
  /// it is reported in CharacterState::root_delta for the engine to apply, and the engine
  /// tells the controller where the root is with set_root(). write_transforms() then writes in
  /// root (model) space by default. Off: the controller moves its root (root_delta reports it).
  bool engine_owns_root = false;
  /// One Euro filter (tracker_filter.hpp) on the incoming tracker frames, before retargeting
  /// and recognition (off by default: see docs/runtime.md for the measured jitter and agreement).
  bool smooth_tracker = false;
  OneEuroParams smoothing;
  /// Foot contact where the performer drives a leg: in contact below `contact_lift` m above the
  /// calibrated floor (character scale), out of contact above 1.5 x that (hysteresis).
  double contact_lift = 0.04;
};

/// The recogniser-independent part of Controller<R>: retargeter, clip player, composer, action
/// controller, filter, events and outputs. Its functions do not depend on R, so they are compiled
/// once (block CONTROLLER: src/compiled/controller.cpp when puppetry::compiled is linked, inline otherwise)
/// rather than once per recogniser type; Controller<R> adds the recogniser and update().
class ControllerCore {
 public:
  /// Calibrates the retargeter from frames of a neutral stance (offline, see Retargeter::calibrate).
  void calibrate(const TrackerFrame* frames, int n);

  /// A render frame without a tracker frame: the clip player, composer, objects and events move
  /// on by dt seconds; the performer is extrapolated from the last two tracker frames (at most
  /// max_extrapolation past the last one, then held); the recogniser is not pushed. No allocation.
  const CharacterState& advance(double dt);

  /// Writes the character's local and/or world transforms (either pointer may be null) into the
  /// caller's spans of `count` elements (at least skeleton().size()), float or double. In
  /// OutputSpace::Root the root joint is relative to the navigation root (root_position,
  /// root_yaw); the default is Root when the engine owns the root, else World. Throws
  /// puppetry::Error for a short span. No allocation.
  template <class Scalar>
  void write_transforms(JointTransform<Scalar>* local, JointTransform<Scalar>* world, int count) const {
    write_transforms(local, world, count, opt_.engine_owns_root ? OutputSpace::Root : OutputSpace::World);
  }
  template <class Scalar>
  void write_transforms(JointTransform<Scalar>* local, JointTransform<Scalar>* world, int count, OutputSpace space) const {
    if (space == OutputSpace::World) {
      puppetry::write_transforms(skel_, state_.pose, local, world, count);
      return;
    }
    FixedPose p = state_.pose;
    const Eigen::Quaterniond inv = detail::yaw_rotation(-state_.root_yaw);
    p.root = inv * (state_.pose.root - state_.root_position);
    if (p.size() > 0) p.local[0] = (inv * state_.pose.local[0]).normalized();
    puppetry::write_transforms(skel_, p, local, world, count);
  }

  /// Moves the character's root transform (the engine's: after it applied root_delta, resolved
  /// collisions, teleported). The player's root, the performer's anchor (DM) and the shown pose
  /// move rigidly with it.
  void set_root(const Eigen::Vector3d& position, double yaw);

  /// E and B, owned by the controller; edit them between frames (reserve capacity up front if
  /// you add during the frame loop).
  Environment& environment() { return environment_; }
  ObjectBehaviours& objects() { return objects_; }
  /// F of Sect. 5.2: which foot stays on the floor when the performer drives the lower body.
  void set_constrained_foot(Foot f) { foot_ = f; }

  Retargeter& retargeter() { return retargeter_; }
  ClipPlayer& player() { return player_; }
  Composer& composer() { return composer_; }
  IntentionFilter& filter() { return filter_; }
  TrackerFilter& smoother() { return smoother_; }
  const ActionController& action() const { return action_; }
  const MotionLibrary& library() const { return library_; }
  const Skeleton& skeleton() const { return skel_; }
  const CharacterState& state() const { return state_; }
  const ControllerOptions& options() const { return opt_; }
  /// The pose shown until calibrated: the idle clip's first frame (the rest pose without an idle
  /// motion), its lowest point on the floor (y = 0; the environment's floor is added).
  const FixedPose& neutral() const { return neutral_; }
  /// Frames update() ignored as another body (ControllerOptions::follow_body), and the follower.
  long ignored_frames() const { return ignored_frames_; }
  BodyFollower& body_follower() { return body_; }

 protected:
  ControllerCore(const Skeleton& character, MotionLibrary library, const ControllerOptions& opt,
                 RetargetRig retarget_rig, const CharacterRig& rig);

  /// The two halves of an update around the recogniser's push (Controller<R>::update): the
  /// first takes the tracker frame (the (frame, dt) form, or dt from the timestamps) and returns
  /// the frame to push, or nullptr when the call is complete (another body, not yet calibrated);
  /// the second takes the recogniser's raw intention and finishes the call.
  const TrackerFrame* begin_update(const TrackerFrame& f, double dt);
  const TrackerFrame* begin_update(const TrackerFrame& f);
  const CharacterState& finish_update(const Intention& raw);

 private:
  static ControllerOptions checked(const ControllerOptions& o, const Skeleton& s);

  static std::uint64_t one_shots(const MotionLibrary& lib);

  /// The neutral standing pose (offline): idle clip frame 0 in its heading frame, or the rest
  /// pose; lifted so that its lowest joint or bone tip is at y = 0.
  FixedPose neutral_pose() const;

  bool auto_calibrate(const TrackerFrame& f);

  void push_event(CharacterEventType t, int from = -1, int to = -1, int foot = -1);

  void begin_call();

  const CharacterState& end_call();

  /// A tracker frame (accepted): smoothing, calibration, retargeting; returns the frame for the
  /// recogniser (nullptr until calibrated). Then decide(): the stability filter (frame_dt), mode
  /// changes and the player's request for the recogniser's raw intention.
  const TrackerFrame* observe(const TrackerFrame& raw_frame, double frame_dt);
  void decide(const Intention& raw, double frame_dt);

  /// Between tracker frames: the performer extrapolated, then a step (the neutral pose until calibrated).
  void between(double dt);

  /// The retargeter reads the performer predicted ahead_ s past the last frame (bounded).
  void extrapolate_performer();

  /// C, compose, A = {C, E, B} over dt: the player and composer advance; the outputs, contacts
  /// and root motion of this call.
  void step(double dt);

  /// Foot contacts (the clip's where the clip drives the leg, the performer's foot height where
  /// the performer does) and jumps.
  void update_contacts();

  /// Until calibrated: the neutral standing pose at the player's root, on the floor.
  void show_neutral();

  void finish_state(const Pose& pose, const Intention& intent);

  ControllerOptions opt_;
  MotionLibrary library_;
  Retargeter retargeter_;
  ClipPlayer player_;
  Composer composer_;
  ActionController action_;
  IntentionFilter filter_;
  BodyFollower body_;
  Skeleton skel_;
  TrackerFilter smoother_;
  Environment environment_;
  ObjectBehaviours objects_;
  CharacterState state_;
  FixedPose neutral_;
  TrackerFrame rec_frame_, smoothed_, last_frame_, prev_frame_, predicted_;
  std::vector<TrackerFrame> calib_frames_;
  Intention intent_;
  Eigen::Vector3d dm_anchor_ = Eigen::Vector3d::Zero();
  double dm_yaw_ = 0.0;
  double skipped_dt_ = 0.0;  // dt of ignored frames, added to the next accepted one
  double ahead_ = 0.0;       // s advanced since the last tracker frame
  double last_frame_time_ = 0.0, last_dt_ = 0.0;
  double pending_frame_dt_ = 0.0, pending_step_dt_ = 0.0;  // between begin_update and finish_update
  Eigen::Vector3d call_root_ = Eigen::Vector3d::Zero();
  double call_yaw_ = 0.0;
  int call_motion_ = -1;
  long ignored_frames_ = 0;
  Mode mode_ = Mode::DM;
  Foot foot_ = Foot::Auto;
  bool calibrated_ = false, first_ = true, calibrated_event_ = false;
  bool have_frame_time_ = false, have_last_ = false, have_prev_ = false;
};

/// The controller over recogniser R (the concept above): ControllerCore plus R, pushed once per
/// update() with the retargeted performer.
template <class R>
class Controller : public ControllerCore {
  static_assert(is_recogniser_v<R>, "Controller<R>: R needs `const Intention& push(const TrackerFrame&)` (see controller.hpp)");

 public:
  /// Offline: character skeleton, its clips, the recogniser; CMU rigs by default.
  Controller(const Skeleton& character, MotionLibrary library, R recogniser, ControllerOptions opt = {})
      : Controller(character, std::move(library), std::move(recogniser), opt, cmu_retarget_rig(character),
                   cmu_character_rig(character)) {}

  Controller(const Skeleton& character, MotionLibrary library, R recogniser, ControllerOptions opt,
             RetargetRig retarget_rig, CharacterRig rig)
      : ControllerCore(character, std::move(library), opt, std::move(retarget_rig), rig),
        recogniser_(std::move(recogniser)) {}

  /// One tracker frame and the time since the last call: recognise, then advance by dt (the
  /// one-call form; an engine rendering faster than the tracker uses update(frame) + advance(dt)).
  /// No allocation.
  const CharacterState& update(const TrackerFrame& f, double dt) {
    if (const TrackerFrame* in = begin_update(f, dt)) return finish_update(recogniser_.push(*in));
    return state();
  }

  /// A tracker frame arrived: its dt is taken from the frame timestamps (the first frame's, and
  /// a non-advancing timestamp's, is 1 / tracker_rate); the recogniser is pushed with it; the
  /// character advances by what advance() has not already covered since the last frame
  /// (dt - the advanced time, at least 0), with the real performer. No allocation.
  const CharacterState& update(const TrackerFrame& f) {
    if (const TrackerFrame* in = begin_update(f)) return finish_update(recogniser_.push(*in));
    return state();
  }

  R& recogniser() { return recogniser_; }

 private:
  R recogniser_;
};


}  // namespace puppetry

// The core's definitions (compiled once in src/compiled/controller.cpp when puppetry::compiled is linked).
#if PUPPETRY_DEFINE(CONTROLLER)
namespace puppetry {

PUPPETRY_FUNC ControllerCore::ControllerCore(const Skeleton& character, MotionLibrary library, const ControllerOptions& opt,
                                            RetargetRig retarget_rig, const CharacterRig& rig)
    : opt_(checked(opt, character)),
      library_(std::move(library)),
      retargeter_(character, std::move(retarget_rig), opt.retarget),
      player_(character, library_, opt.player),
      composer_(character, rig, opt.composer),
      action_(character, rig),
      filter_(opt.filter, one_shots(library_)),
      body_(opt.body),
      skel_(character),
      smoother_(opt.smoothing) {
  const int n = skel_.size();
  neutral_ = neutral_pose();
  state_.pose = neutral_;
  state_.positions.resize(n);
  state_.orientations.resize(n);
  state_.weights.assign(n, 1.0);
  forward_kinematics(skel_, state_.pose, state_.positions.data(), state_.orientations.data());
  calib_frames_.reserve(static_cast<std::size_t>(std::max(1, opt_.auto_calibrate_frames)));
  environment_.ceilings.reserve(16);
}

PUPPETRY_FUNC const TrackerFrame* ControllerCore::begin_update(const TrackerFrame& f, double dt) {
  begin_call();
  ahead_ = 0.0;
  state_.time += dt;
  if (opt_.follow_body && !body_.accept(f, state_.time)) {
    skipped_dt_ += dt;  // another body: this frame does not drive the character
    ++ignored_frames_;
    end_call();
    return nullptr;
  }
  dt += skipped_dt_;
  skipped_dt_ = 0.0;
  pending_frame_dt_ = pending_step_dt_ = dt;
  const TrackerFrame* in = observe(f, dt);
  if (!in) {
    show_neutral();
    end_call();
  }
  return in;
}

PUPPETRY_FUNC const TrackerFrame* ControllerCore::begin_update(const TrackerFrame& f) {
  const double nominal = 1.0 / opt_.tracker_rate;
  double dt = nominal;
  if (have_frame_time_) {
    const double d = f.time - last_frame_time_;
    if (d > 0 && std::isfinite(d)) dt = d;
  }
  const double step_dt = std::max(0.0, dt - ahead_);
  begin_call();
  state_.time += step_dt;
  if (opt_.follow_body && !body_.accept(f, state_.time)) {
    ++ignored_frames_;  // another body: the character moves on as between frames
    ahead_ += step_dt;
    between(step_dt);
    end_call();
    return nullptr;
  }
  have_frame_time_ = true;
  last_frame_time_ = f.time;
  ahead_ = 0.0;
  pending_frame_dt_ = dt;
  pending_step_dt_ = step_dt;
  const TrackerFrame* in = observe(f, dt);
  if (!in) {
    show_neutral();
    end_call();
  }
  return in;
}

PUPPETRY_FUNC const CharacterState& ControllerCore::finish_update(const Intention& raw) {
  decide(raw, pending_frame_dt_);
  step(pending_step_dt_);
  return end_call();
}

PUPPETRY_FUNC void ControllerCore::calibrate(const TrackerFrame* frames, int n) {
  retargeter_.calibrate(frames, n);
  calibrated_ = true;
}

PUPPETRY_FUNC const CharacterState& ControllerCore::advance(double dt) {
  if (!(dt >= 0) || !std::isfinite(dt)) dt = 0;
  begin_call();
  state_.time += dt;
  ahead_ += dt;
  between(dt);
  return end_call();
}

PUPPETRY_FUNC void ControllerCore::set_root(const Eigen::Vector3d& position, double yaw) {
  const Eigen::Vector3d old_p = player_.root_position();
  const double dyaw = detail::wrap_angle(yaw - player_.root_yaw());
  const Eigen::Quaterniond turn = detail::yaw_rotation(dyaw);
  auto move = [&](const Eigen::Vector3d& x) { return Eigen::Vector3d(position + turn * (x - old_p)); };
  dm_anchor_ = move(dm_anchor_);
  dm_anchor_.y() = environment_.floor;
  dm_yaw_ += dyaw;
  state_.pose.root = move(state_.pose.root);
  if (state_.pose.size() > 0) state_.pose.local[0] = (turn * state_.pose.local[0]).normalized();
  forward_kinematics(skel_, state_.pose, state_.positions.data(), state_.orientations.data());
  player_.set_root(position, yaw);
  state_.root_position = player_.root_position();
  state_.root_yaw = player_.root_yaw();
}

PUPPETRY_FUNC ControllerOptions ControllerCore::checked(const ControllerOptions& o, const Skeleton& s) {
  check_joint_capacity(s, "Controller");
  if (!(o.tracker_rate > 0) || !std::isfinite(o.tracker_rate))
    throw Error("ControllerOptions::tracker_rate must be a positive number of Hz");
  if (!(o.max_extrapolation >= 0) || !std::isfinite(o.max_extrapolation))
    throw Error("ControllerOptions::max_extrapolation must be >= 0 seconds");
  return o;
}

PUPPETRY_FUNC std::uint64_t ControllerCore::one_shots(const MotionLibrary& lib) {
  std::uint64_t m = 0;
  for (std::size_t i = 0; i < lib.motions.size() && i < 64; ++i)
    if (lib.motions[i].one_shot) m |= std::uint64_t(1) << i;
  return m;
}

PUPPETRY_FUNC FixedPose ControllerCore::neutral_pose() const {
  Pose p = Pose::rest(skel_);
  p.root = Eigen::Vector3d::Zero();
  if (library_.idle >= 0 && !library_.motions[library_.idle].clips.empty()) {
    const Pose& f = player_.track(library_.motions[library_.idle].clips[0]).local.frames[0];
    p = f;
    p.root.x() = p.root.z() = 0.0;
  }
  std::vector<Eigen::Vector3d> pos(skel_.size());
  std::vector<Eigen::Quaterniond> rot(skel_.size());
  forward_kinematics(skel_, p, pos.data(), rot.data());
  double lo = pos[0].y();
  for (int j = 0; j < skel_.size(); ++j) lo = std::min({lo, pos[j].y(), tip_position(skel_, j, pos.data(), rot.data()).y()});
  p.root.y() -= lo;
  return FixedPose(p);
}

PUPPETRY_FUNC bool ControllerCore::auto_calibrate(const TrackerFrame& f) {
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

PUPPETRY_FUNC void ControllerCore::push_event(CharacterEventType t, int from, int to, int foot) {
  CharacterEvent e;
  e.type = t;
  e.time = state_.time;
  e.from = from;
  e.to = to;
  e.foot = foot;
  state_.character_events.push(e);
}

PUPPETRY_FUNC void ControllerCore::begin_call() {
  state_.events.clear();
  state_.character_events.clear();
  state_.root_delta = RootMotion<double>{};  // set by step(); none when the call does not step
  action_.E = &environment_;  // (re)pointed here so a moved Controller stays valid
  action_.B = &objects_;
  call_motion_ = player_.motion();
  call_root_ = player_.root_position();
  call_yaw_ = player_.root_yaw();
}

PUPPETRY_FUNC const CharacterState& ControllerCore::end_call() {
  const int m = player_.motion();
  if (m != call_motion_) push_event(CharacterEventType::MotionChanged, call_motion_, m);
  for (const ObjectEvent& o : state_.events) {
    CharacterEvent e;
    e.type = CharacterEventType::Object;
    e.time = o.time;
    e.object = o;
    state_.character_events.push(e);
  }
  return state_;
}

PUPPETRY_FUNC const TrackerFrame* ControllerCore::observe(const TrackerFrame& raw_frame, double frame_dt) {
  const TrackerFrame* fp = &raw_frame;
  if (opt_.smooth_tracker) {
    smoothed_ = raw_frame;
    smoother_.apply(smoothed_);
    fp = &smoothed_;
  }
  const TrackerFrame& f = *fp;
  prev_frame_ = last_frame_;  // kept for extrapolation between frames
  last_frame_ = f;
  have_prev_ = have_last_;
  have_last_ = true;
  last_dt_ = frame_dt;
  if (!calibrated_ && !auto_calibrate(f)) return nullptr;
  if (!calibrated_event_) {
    calibrated_event_ = true;
    push_event(CharacterEventType::Calibrated);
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
  return in;
}

PUPPETRY_FUNC void ControllerCore::decide(const Intention& raw, double frame_dt) {
  state_.raw = raw;
  Intention intent = opt_.filter.enabled ? filter_.update(raw, frame_dt) : raw;
  if (intent.mode != Mode::DM && (intent.motion < 0 || intent.motion >= static_cast<int>(library_.motions.size())))
    intent.mode = Mode::DM;  // nothing to play: the performer drives
  const Mode prev = mode_;
  mode_ = intent.mode;
  if (!first_ && prev != mode_) push_event(CharacterEventType::ModeChanged, static_cast<int>(prev), static_cast<int>(mode_));
  // Mode changes keep the character where it stands.
  const FixedPose& shown = state_.pose;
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
  intent_ = intent;
  state_.extrapolated = 0.0;
}

PUPPETRY_FUNC void ControllerCore::between(double dt) {
  if (!calibrated_ || first_) {
    show_neutral();
    return;
  }
  extrapolate_performer();
  step(dt);
}

PUPPETRY_FUNC void ControllerCore::extrapolate_performer() {
  const double tau = std::min(ahead_, opt_.max_extrapolation);
  state_.extrapolated = tau;
  if (!have_prev_ || !(tau > 0) || !(last_dt_ > 0)) return;  // hold the last frame
  const double u = tau / last_dt_;
  predicted_ = last_frame_;
  for (int j = 0; j < last_frame_.joint_count; ++j)
    if (last_frame_.tracked(j) && prev_frame_.tracked(j) && j < prev_frame_.joint_count)
      predicted_.position[j] = last_frame_.position[j] + u * (last_frame_.position[j] - prev_frame_.position[j]);
  retargeter_.update(predicted_);
}

PUPPETRY_FUNC void ControllerCore::step(double dt) {
  const Eigen::Vector3d before = player_.root_position();
  player_.update(dt, 1.0 - composer_.weights()[0]);
  if (!environment_.walls.empty() || !environment_.planes.empty()) {
    const Eigen::Vector2d to = environment_.constrain_move({before.x(), before.z()},
                                                           {player_.root_position().x(), player_.root_position().z()});
    player_.set_root(Eigen::Vector3d(to.x(), player_.root_position().y(), to.y()), player_.root_yaw());
  }
  // Root motion of this call (re-anchoring included); the engine may own it.
  const Eigen::Quaterniond inv = detail::yaw_rotation(-call_yaw_);
  state_.root_delta.translation = inv * (player_.root_position() - call_root_);
  state_.root_delta.yaw = detail::wrap_angle(player_.root_yaw() - call_yaw_);
  if (opt_.engine_owns_root) player_.set_root(call_root_, call_yaw_);
  // Compose, then A = {C, E, B}.
  const BodyPartMask parts = performer_parts(intent_);
  composer_.set_targets(mode_, parts);
  if (first_) composer_.snap();
  composer_.update(player_.pose(), retargeter_, dt, dm_anchor_, dm_yaw_, environment_.floor, foot_);
  action_.C = {mode_, intent_.motion, parts, foot_};
  const Eigen::Vector3d prev_root = first_ ? composer_.pose().root : state_.pose.root;
  action_.apply(composer_.pose(), prev_root, state_.time, state_.events);
  first_ = false;
  finish_state(composer_.pose(), intent_);
  update_contacts();
}

PUPPETRY_FUNC void ControllerCore::update_contacts() {
  const CharacterRig& rig = composer_.rig();
  const auto& w = composer_.weights();
  bool performer_legs = true;
  double lift[2];
  bool c[2];
  for (int s = 0; s < 2; ++s) {
    const bool performer = w[rig.legs[s].upper] >= 0.5;
    performer_legs = performer_legs && performer;
    lift[s] = retargeter_.foot_lift(s == 0 ? kLeftFoot : kRightFoot);
    if (performer) c[s] = state_.contact[s] ? lift[s] < 1.5 * opt_.contact_lift : lift[s] < opt_.contact_lift;
    else c[s] = player_.contact(s);
  }
  const int m = player_.motion();
  const bool jump_clip = m >= 0 && library_.motions[m].one_shot;
  const bool air = performer_legs ? std::min(lift[0], lift[1]) > composer_.options().jump_lift
                                  : (jump_clip && !c[0] && !c[1]);
  for (int s = 0; s < 2; ++s)
    if (c[s] != state_.contact[s])
      push_event(c[s] ? CharacterEventType::FootContactBegin : CharacterEventType::FootContactEnd, -1, -1, s);
  state_.contact[0] = c[0];
  state_.contact[1] = c[1];
  if (air && !state_.airborne) {
    state_.airborne = true;
    push_event(CharacterEventType::TakeOff);
  } else if (state_.airborne && !air && (c[0] || c[1])) {
    state_.airborne = false;
    push_event(CharacterEventType::Landing);
  }
}

PUPPETRY_FUNC void ControllerCore::show_neutral() {
  const Eigen::Quaterniond W = detail::yaw_rotation(player_.root_yaw());
  state_.pose = neutral_;
  state_.pose.root = player_.root_position() + W * neutral_.root;
  state_.pose.root.y() = neutral_.root.y() + environment_.floor;
  if (state_.pose.size() > 0) state_.pose.local[0] = (W * neutral_.local[0]).normalized();
  forward_kinematics(skel_, state_.pose, state_.positions.data(), state_.orientations.data());
  state_.root_position = player_.root_position();
  state_.root_yaw = player_.root_yaw();
  state_.root_delta = RootMotion<double>{};
  state_.mode = Mode::DM;
  state_.intention = Intention{};
  state_.calibrated = calibrated_;
}

PUPPETRY_FUNC void ControllerCore::finish_state(const Pose& pose, const Intention& intent) {
  const int n = skel_.size();
  state_.pose.root = pose.root;
  for (int j = 0; j < n; ++j) state_.pose.local[j] = pose.local[j];
  forward_kinematics(skel_, state_.pose, state_.positions.data(), state_.orientations.data());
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

}  // namespace puppetry
#endif  // PUPPETRY_DEFINE(CONTROLLER)
