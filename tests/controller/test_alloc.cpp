// Controller::update / advance allocate nothing after construction and warm-up (DESIGN.md:
// runtime jobs do not allocate), nor does copying their outputs: the counting allocator of
// tests/support/alloc_hook.hpp (operator new and, on glibc, malloc) in this test executable.
#include <alloc_hook.hpp>  // tests/support: the one counting allocator (this TU only)

#include <puppetry/control/controller.hpp>

#include "scenario.hpp"

#include <alloc_hook.hpp>
#include <catch2/catch.hpp>

#include <vector>

using namespace puppetry;
using synth::V;

TEST_CASE("Controller::update allocates nothing after construction (all modes, E and B on)", "[controller][alloc]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.75);
  const BodyPartMask arms = BodyPartMask((1u << kBodyLeftArm) | (1u << kBodyRightArm));
  const BodyPartMask leg = BodyPartMask(1u << kBodyLeftLeg);
  using S = ScriptedRecogniser;
  ScriptedRecogniser script({{1.0, S::dm()},
                             {3.0, S::mc(synth::kWalk)},
                             {5.0, S::hc(synth::kWalk, arms)},
                             {6.0, S::mc(synth::kJump)},
                             {8.0, S::mc(synth::kWalkLeft, synth::kWalkLeft, 0.5)},  // library clip 2 = walk_left's
                             {9.0, S::hc(synth::kIdle, leg)},
                             {10.0, S::dm()},
                             {1e300, S::mc(synth::kWalkRight)}});
  ControllerOptions opt;
  opt.auto_calibrate_frames = 10;  // exercise the auto-calibration path too
  Controller<ScriptedRecogniser> ctl(character, synth::library(character), script, opt);
  ctl.environment().ceilings.push_back({Eigen::Vector2d(-3, 2), Eigen::Vector2d(3, 4), 1.55});
  ctl.environment().walls.push_back({Eigen::Vector2d(-10, 9), Eigen::Vector2d(10, 9)});
  SceneObject box;
  box.position = V(0.3, 1.0, 3.0);
  ctl.objects().objects.push_back(box);
  ctl.objects().goals.push_back({V(-1, 0, 5), V(1, 2, 6)});
  ctl.set_constrained_foot(Foot::Right);
  // Performer frames are made before measuring.
  std::vector<TrackerFrame> frames;
  const double dt = 1.0 / 30;
  for (int k = 0; k < 360; ++k) {
    const double t = k * dt;
    Pose q = k < 10 ? synth::standing(performer) : (k % 60 < 30 ? synth::waving(performer, t) : synth::reaching(performer));
    TrackerFrame f = synth::sensor_frame(performer, q, t);
    if (k % 17 == 0) f.confidence[kLeftHand] = 0.0f;  // dropouts
    frames.push_back(f);
  }
  for (int k = 0; k < 12; ++k) ctl.update(frames[k], dt);  // warm-up (calibration happens here)
  int modes = 0;
  int seven = 0;
  const long long probe = allocations_during([&] {
    ::operator delete(::operator new(16));  // the hook counts (a direct call cannot be elided)
    std::vector<int> v(8, 1);
    seven = v[7];
  });
  REQUIRE(seven == 1);
  REQUIRE(probe == 2);
  const long long n = allocations_during([&] {
    for (std::size_t k = 12; k < frames.size(); ++k) {
      const CharacterState& st = ctl.update(frames[k], dt);
      modes |= 1 << static_cast<int>(st.mode);
    }
  });
  CHECK(n == 0);
  CHECK(modes == 7);  // DM, MC and HC all ran
  CHECK(ctl.state().pose.valid());
}

TEST_CASE("update(frame) + advance(dt) at 90 Hz, smoothing, write_transforms and copying the state allocate nothing",
          "[controller][alloc][runtime]") {
  const Skeleton character = synth::cmu_like();
  const Skeleton performer = synth::cmu_like(0.75);
  const BodyPartMask arms = BodyPartMask((1u << kBodyLeftArm) | (1u << kBodyRightArm));
  using S = ScriptedRecogniser;
  ScriptedRecogniser script({{1.0, S::dm()},
                             {3.0, S::mc(synth::kWalk)},
                             {5.0, S::hc(synth::kWalkLeft, arms)},
                             {6.0, S::mc(synth::kJump)},
                             {1e300, S::dm()}});
  ControllerOptions opt;
  opt.auto_calibrate_frames = 10;
  opt.smooth_tracker = true;
  opt.engine_owns_root = true;
  Controller<ScriptedRecogniser> ctl(character, synth::library(character), script, opt);
  SceneObject box;
  box.position = V(0.3, 1.0, 3.0);
  ctl.objects().objects.push_back(box);
  std::vector<TrackerFrame> frames;
  for (int k = 0; k < 240; ++k) {
    const double t = k / 30.0;
    Pose q = k < 10 ? synth::standing(performer) : (k % 60 < 30 ? synth::waving(performer, t) : synth::reaching(performer));
    TrackerFrame f = synth::sensor_frame(performer, q, t);
    if (k % 13 == 0) f.confidence[kRightHand] = 0.0f;  // dropouts
    frames.push_back(f);
  }
  const int n = character.size();
  std::vector<JointTransform<float>> local(n), world(n);
  std::vector<JointTransform<double>> world_d(n);
  CharacterState copy;
  for (int k = 0; k < 12; ++k) {  // warm-up (calibration happens here)
    ctl.advance(1.0 / 90);
    ctl.update(frames[k]);
  }
  int modes = 0, events = 0;
  const long long count = allocations_during([&] {
    for (std::size_t k = 12; k < frames.size(); ++k) {
      ctl.advance(1.0 / 90);
      ctl.advance(1.0 / 90);
      const CharacterState& st = ctl.update(frames[k]);
      modes |= 1 << static_cast<int>(st.mode);
      events += st.character_events.size();
      ctl.write_transforms(local.data(), world.data(), n);
      ctl.write_transforms(static_cast<JointTransform<double>*>(nullptr), world_d.data(), n, OutputSpace::World);
      copy = st;  // fixed-capacity state: a copy, no allocation
      const CharacterState again = st;
      events += again.positions.size() == n ? 0 : 1000;
    }
    for (int r = 0; r < 30; ++r) ctl.advance(1.0 / 90);  // the tracker stops: extrapolate, then hold
  });
  CHECK(count == 0);
  CHECK(modes == 7);
  CHECK(events > 5);
  CHECK(events < 1000);
  CHECK(copy.pose.valid());
  CHECK(ctl.state().pose.valid());
}
