// Composition (paper Sect. 3 / 4.4 / 6.1): DM follows the retargeted performer, root included,
// feet on the floor unless jumping; HC walk + wave (Fig. 1 right / Fig. 3 left): legs and root
// from the walk clip, the waving arm from the performer, relative to the clip's torso.
#include <puppetry/control/controller.hpp>

#include "scenario.hpp"

#include <catch2/catch.hpp>

using namespace puppetry;
using synth::V;

namespace {

// A DM performance: wave, squat (feet stay on the floor), turn, lift a knee.
Pose dm_performance(const Skeleton& p, double t) {
  Pose q = synth::waving(p, t);
  const double squat = 0.5 * (1 - std::cos(std::min(t, 2.0) * M_PI));  // 0 -> 1 -> 0 over 2 s
  const double L = p.offsets[p.at("ltibia")].norm();
  const double drop = 0.15 * p.offsets[0].y() / 0.98 * squat;
  const double a = std::acos(1 - drop / (2 * L));
  q.root.y() -= drop;
  for (const char* f : {"lfemur", "rfemur"}) q.local[p.at(f)] = synth::rx(-a);
  for (const char* k : {"ltibia", "rtibia"}) q.local[p.at(k)] = synth::rx(2 * a);
  if (t > 2.0) q.local[0] = synth::ry(0.5 * std::min(1.0, t - 2.0));
  if (t > 3.0) {
    q.local[p.at("lfemur")] = synth::rx(-0.8);
    q.local[p.at("ltibia")] = synth::rx(1.0);
  }
  return q;
}

TrackerFrame char_points(const Skeleton& s, const Pose& p) { return synth::points(s, p); }

}  // namespace

TEST_CASE("DM: character joints follow the performer's within 5 cm (0.6x and 1.2x performers)",
          "[controller][composer][dm]") {
  const Skeleton character = synth::cmu_like();
  for (double scale : {0.6, 1.2}) {
    INFO("performer scale " << scale);
    const Skeleton performer = synth::cmu_like(scale);
    Controller<ScriptedRecogniser> ctl(character, synth::library(character), ScriptedRecogniser());
    const auto calib = synth::stance(performer, 10);
    ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
    double worst = 0, worst_foot = 0;
    const double dt = 1.0 / 30;
    for (int k = 0; k < 120; ++k) {
      const double t = k * dt;
      const CharacterState& st = ctl.update(synth::sensor_frame(performer, dm_performance(performer, t), t), dt);
      REQUIRE(st.mode == Mode::DM);
      const TrackerFrame c = char_points(character, st.pose);
      for (int j = 0; j < kTrackerJointCount; ++j)
        worst = std::max(worst, (c.position[j] - ctl.retargeter().point(j)).norm());
      // The lower foot stays on the floor.
      const double foot = std::min(c.position[kLeftFoot].y(), c.position[kRightFoot].y());
      worst_foot = std::max(worst_foot, std::abs(foot - ctl.retargeter().foot_rest_height()));
    }
    INFO("largest joint distance " << worst << " m, foot off the floor " << worst_foot << " m");
    CHECK(worst < 0.05);
    CHECK(worst_foot < 0.01);
  }
}

TEST_CASE("DM: the character jumps when the performer jumps", "[controller][composer][dm]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  Controller<ScriptedRecogniser> ctl(character, synth::library(character), ScriptedRecogniser());
  const auto calib = synth::stance(performer, 10);
  ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
  Pose q = synth::standing(performer);
  const double y0 = ctl.update(synth::sensor_frame(performer, q, 0), 1.0 / 30).pose.root.y();
  q.root.y() += 0.3 * 0.8;  // 30 cm in character scale
  const double y1 = ctl.update(synth::sensor_frame(performer, q, 1.0 / 30), 1.0 / 30).pose.root.y();
  CHECK(y1 - y0 == Approx(0.3).margin(0.01));
}

TEST_CASE("HC walk + wave: legs and root from the walk clip, the waving arm from the performer",
          "[controller][composer][hc]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.7);  // a child drives the adult character
  const BodyPartMask arm = BodyPartMask(1u << kBodyRightArm);
  Controller<ScriptedRecogniser> ctl(character, synth::library(character),
                                     ScriptedRecogniser({{1e300, ScriptedRecogniser::hc(synth::kWalk, arm)}}));
  const auto calib = synth::stance(performer, 10);
  ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
  const double dt = 1.0 / 30;
  double worst_hand = 0, worst_foot = 0, worst_root = 0, min_raise = 1e9;
  std::vector<V> clip_p(character.size()), p(character.size());
  std::vector<Eigen::Quaterniond> q(character.size());
  const int feet[2] = {character.at("lfoot"), character.at("rfoot")};
  const int thorax = character.at("thorax");
  for (int k = 0; k < 150; ++k) {
    const double t = k * dt;
    const CharacterState& st = ctl.update(synth::sensor_frame(performer, synth::waving(performer, t), t), dt);
    REQUIRE(st.mode == Mode::HC);
    if (t < 0.5) continue;  // weights ramped in
    CHECK(st.weights[character.at("rradius")] == 1.0);
    CHECK(st.weights[character.at("lfemur")] == 0.0);
    // Legs and root: the clip's.
    forward_kinematics(character, ctl.player().pose(), clip_p.data(), nullptr);
    forward_kinematics(character, st.pose, p.data(), q.data());
    for (int f : feet) worst_foot = std::max(worst_foot, (p[f] - clip_p[f]).norm());
    worst_root = std::max(worst_root, (st.pose.root - ctl.player().pose().root).norm());
    // Right hand: the performer's hand direction in the character's (clip) chest frame.
    const Retargeter& rt = ctl.retargeter();
    const Eigen::Quaterniond body = q[thorax] * rt.rest_body_frame(Anchor::Chest) * rt.body_frame(Anchor::Chest).conjugate();
    const TrackerFrame c = synth::points(character, st.pose);
    const V want = c.position[kNeck] + body * (rt.point(kRightHand) - rt.point(kNeck));
    worst_hand = std::max(worst_hand, (c.position[kRightHand] - want).norm());
    min_raise = std::min(min_raise, c.position[kRightHand].y() - c.position[kRightShoulder].y());
  }
  INFO("hand " << worst_hand << " m, feet " << worst_foot << " m, root " << worst_root << " m from their sources");
  CHECK(worst_hand < 0.05);
  CHECK(worst_foot < 1e-6);
  CHECK(worst_root < 1e-9);
  CHECK(min_raise > 0.15);  // the hand is up, waving
  CHECK(ctl.state().root_position.z() > 4 * 0.8);  // and the character walked
}

TEST_CASE("HC: source weights ramp over the configured time instead of snapping", "[controller][composer][hc]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(1.0);
  const BodyPartMask arm = BodyPartMask(1u << kBodyRightArm);
  ControllerOptions opt;
  opt.composer.ramp = 0.5;
  Controller<ScriptedRecogniser> ctl(
      character, synth::library(character),
      ScriptedRecogniser({{1.0, ScriptedRecogniser::mc(synth::kWalk)}, {1e300, ScriptedRecogniser::hc(synth::kWalk, arm)}}),
      opt);
  const auto calib = synth::stance(performer, 10);
  ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
  const int rr = character.at("rradius");
  const double dt = 1.0 / 30;
  double switched = -1, full = -1;
  for (int k = 0; k < 90; ++k) {
    const double t = k * dt;
    const CharacterState& st = ctl.update(synth::sensor_frame(performer, synth::waving(performer, t), t), dt);
    if (switched < 0 && st.mode == Mode::HC) switched = t;
    if (full < 0 && st.weights[rr] >= 1.0) full = t;
    if (st.mode == Mode::HC) CHECK(st.weights[character.at("head")] == 0.0);
  }
  REQUIRE(switched > 0);
  // MC -> HC of the same motion is a refinement: the filter confirms it after refine_confirm
  CHECK(switched == Approx(1.0 + opt.filter.refine_confirm).margin(0.04));
  CHECK(full - switched == Approx(0.5).margin(0.04));
}

TEST_CASE("HC lower body (Sect. 5.2): the constrained foot F stays on the floor", "[controller][composer][hc]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.9);
  const BodyPartMask legs = BodyPartMask((1u << kBodyLeftLeg) | (1u << kBodyRightLeg));
  for (Foot f : {Foot::Left, Foot::Right}) {
    Controller<ScriptedRecogniser> ctl(character, synth::library(character),
                                       ScriptedRecogniser({{1e300, ScriptedRecogniser::hc(synth::kIdle, legs)}}));
    const auto calib = synth::stance(performer, 10);
    ctl.calibrate(calib.data(), static_cast<int>(calib.size()));
    ctl.set_constrained_foot(f);
    const int foot = f == Foot::Left ? character.at("lfoot") : character.at("rfoot");
    const char* kick_hip = f == Foot::Left ? "rfemur" : "lfemur";
    const char* kick_knee = f == Foot::Left ? "rtibia" : "ltibia";
    double worst = 0, lowered = 0;
    for (int k = 0; k < 60; ++k) {
      const double t = k / 30.0;
      Pose q = synth::standing(performer);
      q.local[performer.at(kick_hip)] = synth::rx(-1.2 * std::sin(M_PI * t / 2));  // a kick
      q.local[performer.at(kick_knee)] = synth::rx(0.6);
      const char* stand_hip = f == Foot::Left ? "lfemur" : "rfemur";
      const char* stand_knee = f == Foot::Left ? "ltibia" : "rtibia";
      q.local[performer.at(stand_hip)] = synth::rx(-0.4);  // the standing leg bends: a crouch
      q.local[performer.at(stand_knee)] = synth::rx(0.8);
      const CharacterState& st = ctl.update(synth::sensor_frame(performer, q, t), 1.0 / 30);
      if (t > 0.5) worst = std::max(worst, std::abs(st.positions[foot].y() - ctl.retargeter().foot_rest_height()));
      lowered = std::max(lowered, ctl.player().pose().root.y() - st.pose.root.y());
    }
    INFO("constrained foot off the floor by up to " << worst << " m; hips lowered " << lowered << " m");
    CHECK(worst < 0.01);
    CHECK(lowered > 0.04);  // the clip's hips went down to keep the bent leg's foot on the floor
  }
}
