// Motion controller player (paper Sect. 3 MC, 5.1): root motion at the clip's speed, turning
// variants turn, phase-continuous loops, one-shot jumps return, crossfades, requested clip time.
#include <puppetry/control/clip_player.hpp>

#include "scenario.hpp"

#include <catch2/catch.hpp>

using namespace puppetry;
using synth::V;

namespace {
double max_rot_change(const Pose& a, const Pose& b) {
  double m = 0;
  for (int j = 1; j < a.size(); ++j) m = std::max(m, a.local[j].angularDistance(b.local[j]));
  return m;
}
}  // namespace

TEST_CASE("clip player: the root travels at the clip's speed within 10 %", "[controller][player]") {
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  ClipPlayer player(s, lib);
  const int clip = lib.motions[synth::kWalk].clips[0];
  const double speed = player.track(clip).speed;
  CHECK(speed == Approx(1.3).epsilon(0.05));
  player.request(synth::kWalk);
  const double dt = 1.0 / 30;
  V last = player.root_position();
  double path = 0;
  double worst_step = 0;
  Pose prev = player.pose();
  for (int k = 0; k < 300; ++k) {  // 10 s: several loop seams
    player.update(dt);
    path += (player.root_position() - last).norm();
    last = player.root_position();
    if (k > 0) worst_step = std::max(worst_step, max_rot_change(prev, player.pose()));
    prev = player.pose();
  }
  const double travelled = player.root_position().norm();
  INFO("path " << path << " m, straight " << travelled << " m in 10 s; clip speed " << speed);
  CHECK(path / 10.0 == Approx(speed).epsilon(0.10));
  CHECK(travelled / 10.0 == Approx(speed).epsilon(0.10));
  CHECK(player.root_position().z() > 12.0);  // facing +Z, walking forward
  CHECK(worst_step < 0.25);                   // loop seams crossfade: no pops
}

TEST_CASE("clip player: walk left / right turn the character", "[controller][player]") {
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  for (int m : {synth::kWalkLeft, synth::kWalkRight}) {
    ClipPlayer player(s, lib);
    player.request(m);
    for (int k = 0; k < 60; ++k) player.update(1.0 / 30);  // 2 s at 0.5 rad/s
    const double expect = m == synth::kWalkLeft ? 1.0 : -1.0;
    CHECK(player.root_yaw() == Approx(expect).margin(0.1));
    const V fwd = player.pose().local[0] * V::UnitZ();
    CHECK(std::atan2(fwd.x(), fwd.z()) == Approx(expect).margin(0.1));
  }
}

TEST_CASE("clip player: a jump plays once and returns to the motion before it", "[controller][player]") {
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  ClipPlayer player(s, lib);
  player.request(synth::kWalk);
  for (int k = 0; k < 30; ++k) player.update(1.0 / 30);
  int jump_frames = 0, starts = 0, prev_motion = player.motion();
  for (int k = 0; k < 120; ++k) {  // the recogniser keeps saying "jump" for 4 s
    player.request(synth::kJump);
    player.update(1.0 / 30);
    if (player.motion() == synth::kJump) ++jump_frames;
    if (player.motion() == synth::kJump && prev_motion != synth::kJump) ++starts;
    prev_motion = player.motion();
  }
  CHECK(starts == 1);
  CHECK(jump_frames == Approx(30 - 6).margin(3));  // one second, minus the fade back
  CHECK(player.motion() == synth::kWalk);
  // Asking for something else, then jump again, jumps again.
  player.request(synth::kIdle);
  player.update(1.0 / 30);
  player.request(synth::kJump);
  player.update(1.0 / 30);
  CHECK(player.motion() == synth::kJump);
}

TEST_CASE("clip player: motion changes crossfade over the configured time", "[controller][player]") {
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  for (double fade : {0.2, 0.5}) {
    ClipPlayerOptions o;
    o.crossfade = fade;
    ClipPlayer player(s, lib, o);
    player.request(synth::kIdle);
    for (int k = 0; k < 20; ++k) player.update(1.0 / 60);
    player.request(synth::kWalk);
    int fading = 0;
    Pose prev = player.pose();
    double worst = 0;
    for (int k = 0; k < 60; ++k) {
      player.update(1.0 / 60);
      if (player.fading()) ++fading;
      worst = std::max(worst, max_rot_change(prev, player.pose()));
      prev = player.pose();
    }
    CHECK(fading == Approx(fade * 60).margin(2));
    CHECK(worst < 0.1);
  }
}

TEST_CASE("clip player: starts from a requested clip time (motion matching)", "[controller][player]") {
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  ClipPlayer player(s, lib);
  player.request(synth::kIdle);
  player.update(1.0 / 30);
  const int clip = lib.motions[synth::kWalk].clips[0];
  player.request(synth::kWalk, clip, 0.7);
  player.update(1.0 / 30);
  CHECK(player.clip() == clip);
  CHECK(player.clip_time() == Approx(0.7 + 1.0 / 30).margin(1e-9));
  // The same motion asked again with another time keeps its phase.
  player.request(synth::kWalk, clip, 0.1);
  player.update(1.0 / 30);
  CHECK(player.clip_time() == Approx(0.7 + 2.0 / 30).margin(1e-9));
}

TEST_CASE("clip player: contacts and gait phase carry over between walk variants", "[controller][player]") {
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  ClipPlayer player(s, lib);
  const auto& tr = player.track(lib.motions[synth::kWalk].clips[0]);
  CHECK(tr.strikes.size() >= 2);
  int contacts = 0;
  for (const auto& c : tr.contact) contacts += c[0] + c[1];
  CHECK(contacts > 0);
  player.request(synth::kWalk);
  for (int k = 0; k < 20; ++k) player.update(1.0 / 30);
  const double t = player.clip_time();
  player.request(synth::kWalkLeft);
  player.update(0.0);
  const auto& tl = player.track(lib.motions[synth::kWalkLeft].clips[0]);
  // The same fraction of the stride (both clips share the gait period here).
  const double period = tr.strikes[1] - tr.strikes[0];
  CHECK(std::fmod(player.clip_time() - tl.strikes[0] + 10 * period, period) ==
        Approx(std::fmod(t - tr.strikes[0] + 10 * period, period)).margin(0.03));
}
