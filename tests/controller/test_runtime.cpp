// The engine-shaped runtime (issue 13 item 3): update(frame) on tracker frames + advance(dt) per
// render frame, the recogniser pushed only on tracker frames, the performer extrapolated (bounded)
// between frames; outputs into caller spans (float / double, world / root space), the root-motion
// delta and the engine owning the root; the event stream; the neutral standing pose; smoothing.
#include <puppetry/control/controller.hpp>

#include "scenario.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace puppetry;
using synth::V;
using S = ScriptedRecogniser;

namespace {

/// A ScriptedRecogniser that counts its pushes.
struct CountingRecogniser {
  ScriptedRecogniser script;
  long* pushes = nullptr;
  const Intention& push(const TrackerFrame& f) {
    ++*pushes;
    return script.push(f);
  }
};

ControllerOptions test_options() {
  ControllerOptions o;
  o.filter.enabled = false;  // the script is the decision
  o.auto_calibrate_frames = 10;
  return o;
}

/// The performer at time t: standing for the first 0.5 s, then waving (and, with `drift`, walking
/// sideways at that speed in sensor x).
TrackerFrame performer_frame(const Skeleton& performer, double t, double drift = 0.0) {
  TrackerFrame f = synth::sensor_frame(performer, t < 0.5 ? synth::standing(performer) : synth::waving(performer, t), t);
  const double x = t < 0.5 ? 0.0 : drift * (t - 0.5);
  for (int j = 0; j < f.joint_count; ++j) f.position[j].x() += x;
  return f;
}

double max_joint_distance(const CharacterState& a, const CharacterState& b) {
  double d = 0;
  for (int j = 0; j < a.positions.size(); ++j) d = std::max(d, (a.positions[j] - b.positions[j]).norm());
  return d;
}

}  // namespace

TEST_CASE("90 Hz advance + 30 Hz update: the same recognition and, at tracker frames, the same character as 30 Hz",
          "[controller][runtime]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  const std::vector<S::Step> steps = {{1.5, S::dm()}, {3.0, S::mc(synth::kWalk)}, {4.0, S::hc(synth::kWalkLeft, BodyPartMask(1u << kBodyRightArm))},
                                      {5.0, S::mc(synth::kJump)}, {1e300, S::dm()}};
  long pushes30 = 0, pushes90 = 0;
  Controller<CountingRecogniser> a(character, synth::library(character), CountingRecogniser{ScriptedRecogniser(steps), &pushes30}, test_options());
  Controller<CountingRecogniser> b(character, synth::library(character), CountingRecogniser{ScriptedRecogniser(steps), &pushes90}, test_options());
  const int frames = 7 * 30;
  double worst = 0, worst_root = 0;
  int modes = 0, motion_mismatch = 0;
  double worst_at = 0, worst_steady = 0, worst_weight = 0;
  for (int k = 0; k < frames; ++k) {
    const double t = k / 30.0;
    const TrackerFrame f = performer_frame(performer, t);
    const CharacterState& sa = a.update(f, 1.0 / 30);
    if (k > 0) {
      b.advance(1.0 / 90);
      const CharacterState& mid = b.advance(1.0 / 90);
      REQUIRE(mid.pose.valid());
    }
    const CharacterState& sb = b.update(f);
    REQUIRE(sb.time == Approx(sa.time).margin(1e-9));
    REQUIRE(sb.mode == sa.mode);  // the same decisions, on the same frames
    REQUIRE(sb.intention.motion == sa.intention.motion);
    // The clip player may switch a frame apart: at 30 Hz a frame's request plays from the start
    // of its 1/30 s step, at 90 Hz from the last render frame's (2/90 s later), so a motion
    // started at 90 Hz runs that much behind (and a one-shot ends that much later).
    motion_mismatch += sb.motion != sa.motion;
    modes |= 1 << static_cast<int>(sb.mode);
    const double d = max_joint_distance(sa, sb);
    if (d > worst) worst = d, worst_at = t;
    // Away from the script's changes (ramps 0.25 s, crossfades 0.2 s; the jump 4-5 s and its return).
    const bool steady = !(t >= 1.5 && t < 2.0) && !(t >= 3.0 && t < 3.5) && !(t >= 4.0 && t < 5.5);
    if (steady) worst_steady = std::max(worst_steady, d);
    for (int j = 0; j < sa.weights.size(); ++j) worst_weight = std::max(worst_weight, std::abs(sa.weights[j] - sb.weights[j]));
    worst_root = std::max(worst_root, (sa.root_position - sb.root_position).norm());
  }
  CHECK(modes == 7);  // DM, MC and HC ran
  CHECK(pushes30 == frames - 9);  // every frame from the one that completes the calibration (10 frames)
  CHECK(pushes90 == pushes30);   // the recogniser saw tracker frames only
  WARN("90 Hz vs 30 Hz at tracker frames: joints within " << worst * 100 << " cm (at " << worst_at << " s; "
                                                        << worst_steady * 100 << " cm away from changes), root within "
                                                        << worst_root * 100 << " cm, source weights within " << worst_weight
                                                        << "; player motion differs on " << motion_mismatch << " of " << frames << " frames");
  // A change reaches the 90 Hz character 2/90 s later (see above): the weight ramps lag by that
  // much, and the motions by that phase.
  CHECK(worst_weight <= (2.0 / 90) / ControllerOptions{}.composer.ramp + 1e-6);
  CHECK(motion_mismatch <= 3);
  CHECK(worst_steady < 0.1);  // the walk 2/90 s apart in phase: a swinging foot (up to ~4 m/s) is ~9 cm
  CHECK(worst_root < 0.05);
}

TEST_CASE("advance() extrapolates the performer from the last two frames, at most max_extrapolation, then holds",
          "[controller][runtime]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  ControllerOptions o = test_options();
  o.max_extrapolation = 0.1;
  Controller<ScriptedRecogniser> c(character, synth::library(character), ScriptedRecogniser(), o);
  const int hips = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero(), before_last = Eigen::Vector3d::Zero();
  double worst = 0;
  int checked = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = k / 30.0;
    if (k > 0) {
      for (int r = 1; r <= 2; ++r) {
        const CharacterState& s = c.advance(1.0 / 90);
        if (k > 20) {  // calibrated and moving: the hips go on at the last frames' velocity
          const Eigen::Vector3d expect = last + (last - before_last) * (r / 3.0);
          worst = std::max(worst, (s.positions[hips] - expect).norm());
          CHECK(s.extrapolated == Approx(r / 90.0));
          ++checked;
        }
      }
    }
    const CharacterState& s = c.update(performer_frame(performer, t, 0.6));
    CHECK(s.extrapolated == 0.0);
    before_last = last;
    last = s.positions[hips];
  }
  REQUIRE(checked > 50);
  const double speed = (last - before_last).norm() * 30;
  INFO("character hips speed " << speed << " m/s");
  CHECK(speed > 0.3);
  CHECK(worst < 0.1 * speed / 30);  // within a tenth of a frame's movement
  // No more frames: the pose moves for max_extrapolation, then holds.
  Eigen::Vector3d at_limit = Eigen::Vector3d::Zero();
  for (int r = 1; r <= 45; ++r) {
    const CharacterState& s = c.advance(1.0 / 90);
    CHECK(s.pose.valid());
    if (r == 9) {
      at_limit = s.positions[hips];
      CHECK(s.extrapolated == Approx(0.1));
      CHECK((at_limit - last).norm() == Approx(0.1 * speed).epsilon(0.1));
    }
    if (r > 9) CHECK((s.positions[hips] - at_limit).norm() < 1e-6);
  }
}

TEST_CASE("until calibrated the character stands in a neutral pose on the floor", "[controller][runtime]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  ControllerOptions o = test_options();
  Controller<ScriptedRecogniser> c(character, synth::library(character), ScriptedRecogniser(), o);
  c.environment().floor = 0.25;
  auto lowest = [&](const CharacterState& s) {
    double lo = 1e9;
    for (int j = 0; j < character.size(); ++j)
      lo = std::min({lo, s.positions[j].y(), (s.positions[j] + s.orientations[j] * character.tips[j]).y()});
    return lo;
  };
  // Before any frame, while advancing, and while the calibration frames come in.
  CHECK(lowest(c.state()) == Approx(0.0).margin(1e-9));  // the environment's floor is applied per call
  CHECK(c.state().pose.root.y() > 0.5);
  const CharacterState& s0 = c.advance(1.0 / 90);
  CHECK_FALSE(s0.calibrated);
  CHECK(lowest(s0) == Approx(0.25).margin(1e-9));
  CHECK(s0.pose.root.y() - 0.25 == Approx(c.neutral().root.y()));
  CHECK(s0.pose.root.y() - 0.25 > 0.5);
  for (int k = 0; k < 5; ++k) {
    const CharacterState& s = c.update(performer_frame(performer, k / 30.0));
    CHECK_FALSE(s.calibrated);
    CHECK(lowest(s) == Approx(0.25).margin(1e-9));
    CHECK(s.character_events.size() == 0);
  }
}

TEST_CASE("the event stream: calibrated, mode and motion changes, foot contacts, take-off and landing, objects",
          "[controller][runtime][events]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  Controller<ScriptedRecogniser> c(character, synth::library(character),
                                   ScriptedRecogniser({{1.0, S::dm()}, {3.5, S::mc(synth::kWalk)}, {5.0, S::mc(synth::kJump)}, {1e300, S::dm()}}),
                                   test_options());
  c.objects().objects.reserve(4);
  int counts[8] = {};
  int begins[2] = {}, ends[2] = {};
  double take_off = -1, landing = -1;
  int motion_to_walk = 0, motion_to_jump = 0, grabbed = 0;
  std::vector<std::pair<int, int>> modes;
  bool placed_box = false;
  for (int k = 0; k < 7 * 30; ++k) {
    const double t = k / 30.0;
    for (int r = 0; r < 3; ++r) {
      const CharacterState& s = r == 0 ? c.update(performer_frame(performer, t)) : c.advance(1.0 / 90);
      REQUIRE_FALSE(s.character_events.overflow);
      for (const CharacterEvent& e : s.character_events) {
        ++counts[static_cast<int>(e.type)];
        CHECK(e.time == Approx(s.time));
        switch (e.type) {
          case CharacterEventType::ModeChanged: modes.push_back({e.from, e.to}); break;
          case CharacterEventType::MotionChanged:
            motion_to_walk += e.to == synth::kWalk;
            motion_to_jump += e.to == synth::kJump;
            break;
          case CharacterEventType::FootContactBegin: ++begins[e.foot]; break;
          case CharacterEventType::FootContactEnd: ++ends[e.foot]; break;
          case CharacterEventType::TakeOff: if (take_off < 0) take_off = s.time; break;
          case CharacterEventType::Landing: if (landing < 0 && take_off >= 0) landing = s.time; break;
          case CharacterEventType::Object: grabbed += e.object.type == ObjectEventType::Grabbed; break;
          default: break;
        }
      }
      // Once calibrated, a box at the right hand: the next call grabs it.
      if (s.calibrated && !placed_box) {
        placed_box = true;
        SceneObject box;
        box.position = s.positions[character.at("rhand")];
        c.objects().objects.push_back(box);
      }
    }
  }
  CHECK(counts[static_cast<int>(CharacterEventType::Calibrated)] == 1);
  REQUIRE(modes.size() == 2);  // DM -> MC (walk, then jump: same mode), MC -> DM
  CHECK(modes[0] == std::make_pair(int(Mode::DM), int(Mode::MC)));
  CHECK(modes[1] == std::make_pair(int(Mode::MC), int(Mode::DM)));
  CHECK(motion_to_walk == 2);  // the walk, and back to it when the jump ends (the script still asks for the jump)
  CHECK(motion_to_jump == 1);
  CHECK(grabbed == 1);
  for (int s = 0; s < 2; ++s) {
    INFO("foot " << s);
    CHECK(begins[s] >= 2);  // the walk's steps
    CHECK(ends[s] >= 2);
    CHECK(std::abs(begins[s] - ends[s]) <= 1);
  }
  INFO("take-off " << take_off << " s, landing " << landing << " s");
  CHECK(take_off > 3.5);
  CHECK(take_off < 4.5);
  CHECK(landing > take_off);
  CHECK(landing < take_off + 0.6);
  CHECK(counts[static_cast<int>(CharacterEventType::TakeOff)] == counts[static_cast<int>(CharacterEventType::Landing)]);
}

TEST_CASE("root motion: the delta integrates to the controller's root walk, the engine can own the root",
          "[controller][runtime][root]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  const std::vector<S::Step> steps = {{0.0, S::mc(synth::kWalkLeft)}, {1e300, S::mc(synth::kWalkLeft)}};
  ControllerOptions owned = test_options();
  owned.engine_owns_root = true;
  Controller<ScriptedRecogniser> a(character, synth::library(character), ScriptedRecogniser(steps), test_options());
  Controller<ScriptedRecogniser> b(character, synth::library(character), ScriptedRecogniser(steps), owned);
  Eigen::Vector3d integ = Eigen::Vector3d::Zero();
  double integ_yaw = 0;
  double worst_model = 0;
  std::vector<JointTransform<double>> wa(character.size()), wb(character.size());
  for (int k = 0; k < 4 * 30; ++k) {
    for (int r = 0; r < 3; ++r) {
      const TrackerFrame f = performer_frame(performer, k / 30.0);
      if (r == 0) a.update(f);
      else a.advance(1.0 / 90);
      const CharacterState& sb = r == 0 ? b.update(f) : b.advance(1.0 / 90);
      // Not owned: root_delta is what the controller's root moved.
      // Owned: the root stays where the engine put it (the origin); the engine integrates.
      REQUIRE(sb.root_position.norm() < 1e-12);
      REQUIRE(sb.root_yaw == 0.0);
      integ += detail::yaw_rotation(integ_yaw) * sb.root_delta.translation;
      integ_yaw += sb.root_delta.yaw;
      JointTransform<double>* none = nullptr;
      a.write_transforms(none, wa.data(), character.size(), OutputSpace::Root);
      b.write_transforms(none, wb.data(), character.size());  // Root space: the engine owns the root
      for (int j = 0; j < character.size(); ++j) worst_model = std::max(worst_model, (wa[j].position - wb[j].position).norm());
    }
  }
  const CharacterState& sa = a.state();
  INFO("walked " << sa.root_position.norm() << " m, turned " << sa.root_yaw << " rad");
  CHECK(sa.root_position.norm() > 2.0);
  CHECK(std::abs(sa.root_yaw) > 0.5);
  CHECK((integ - sa.root_position).norm() < 0.01);
  CHECK(std::abs(detail::wrap_angle(integ_yaw - sa.root_yaw)) < 0.01);
  CHECK(worst_model < 0.01);
  // The engine moves the root (applies the delta itself, or teleports): the character follows.
  const Eigen::Vector3d where(3.0, 0.0, -2.0);
  b.set_root(where, 1.0);
  CHECK(b.state().root_position.isApprox(where));
  const CharacterState& s = b.advance(1.0 / 90);
  CHECK((s.root_position - where).norm() < 1e-12);
  CHECK((Eigen::Vector2d(s.pose.root.x(), s.pose.root.z()) - Eigen::Vector2d(where.x(), where.z())).norm() < 0.3);
}

TEST_CASE("write_transforms: local and world, float and double, world and root space, short spans are an error",
          "[controller][runtime][output]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  Controller<ScriptedRecogniser> c(character, synth::library(character),
                                   ScriptedRecogniser({{0.8, S::dm()}, {1e300, S::mc(synth::kWalkRight)}}), test_options());
  for (int k = 0; k < 60; ++k) c.update(performer_frame(performer, k / 30.0));
  const CharacterState& s = c.state();
  const int n = character.size();
  std::vector<JointTransform<double>> ld(n), wd(n);
  std::vector<JointTransform<float>> lf(n), wf(n);
  c.write_transforms(ld.data(), wd.data(), n);
  c.write_transforms(lf.data(), wf.data(), n);
  for (int j = 0; j < n; ++j) {
    CHECK((wd[j].position - s.positions[j]).norm() < 1e-12);
    CHECK(wd[j].rotation.angularDistance(s.orientations[j]) < 1e-9);
    CHECK((wf[j].position.cast<double>() - wd[j].position).norm() < 1e-5);
    CHECK(wf[j].rotation.cast<double>().angularDistance(wd[j].rotation) < 1e-5);
    CHECK(ld[j].rotation.angularDistance(s.pose.local[j]) < 1e-12);
    const int p = character.parents[j];
    if (p < 0) {
      CHECK((ld[j].position - s.pose.root).norm() < 1e-12);
      continue;
    }
    // World from local: the parent's world transform times the local one.
    const Eigen::Vector3d pos = wd[p].position + wd[p].rotation * ld[j].position;
    CHECK((pos - wd[j].position).norm() < 1e-9);
  }
  // Root space: the root joint relative to the navigation root (on the floor, facing +Z).
  std::vector<JointTransform<float>> lr(n);
  c.write_transforms(lr.data(), static_cast<JointTransform<float>*>(nullptr), n, OutputSpace::Root);
  const Eigen::Vector3d back = detail::yaw_rotation(-s.root_yaw) * (s.pose.root - s.root_position);
  CHECK((lr[0].position.cast<double>() - back).norm() < 1e-5);
  CHECK(std::abs(lr[0].position.y() - s.pose.root.y()) < 1e-5);
  CHECK_THROWS_AS(c.write_transforms(ld.data(), wd.data(), n - 1), Error);
  CHECK_THROWS_WITH(c.write_transforms(lf.data(), static_cast<JointTransform<float>*>(nullptr), 3),
                    Catch::Contains("local span holds 3") && Catch::Contains(std::to_string(n) + " joints"));
  // CharacterState copies by value (fixed capacity).
  const CharacterState copy = s;
  CHECK(copy.positions.size() == n);
  CHECK(max_joint_distance(copy, s) == 0.0);
  CHECK_THROWS_WITH(check_joint_capacity([] {
                      Skeleton big;
                      big.add("root", -1, V(0, 1, 0));
                      for (int j = 1; j < 70; ++j) big.add("j" + std::to_string(j), j - 1, V(0, 0.01, 0));
                      return big;
                    }(), "Controller"),
                    Catch::Contains("70 joints") && Catch::Contains("at most 64"));
}

TEST_CASE("ControllerOptions::smooth_tracker: the One Euro filter takes jitter out of a still performer",
          "[controller][runtime][smoothing]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.8);
  auto jitter = [&](bool smooth) {
    ControllerOptions o = test_options();
    o.smooth_tracker = smooth;
    Controller<ScriptedRecogniser> c(character, synth::library(character), ScriptedRecogniser(), o);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.01);
    const int hand = character.at("rhand");
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), p1 = Eigen::Vector3d::Zero();
    double acc = 0;
    int n = 0;
    for (int k = 0; k < 150; ++k) {
      TrackerFrame f = synth::sensor_frame(performer, synth::standing(performer), k / 30.0);
      if (k >= 10)
        for (int j = 0; j < f.joint_count; ++j) f.position[j] += V(noise(rng), noise(rng), noise(rng));
      const Eigen::Vector3d p = c.update(f).positions[hand];
      if (k > 40) {
        acc += (p - 2 * p1 + p0).norm();
        ++n;
      }
      p0 = p1;
      p1 = p;
    }
    return acc / n;
  };
  const double raw = jitter(false), smooth = jitter(true);
  WARN("hand jitter (mean |second difference|): raw " << raw * 1000 << " mm, smoothed " << smooth * 1000 << " mm");
  CHECK(raw > 0.005);
  CHECK(smooth < 0.5 * raw);
}
