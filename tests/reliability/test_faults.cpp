// Tracker faults (issue 7): for each fault real trackers show, the controller keeps producing
// finite, valid poses, falls back as documented (docs/reliability.md) and, once the
// input is good again, returns to what a fault-free run of the same stream gives within a stated
// time. The performer is the PerformerSimulator over real CMU clips (synthetic when the data
// folder is absent), walking in place with 4 mm tracker noise; each fault lasts 3 s.
#include <catch2/catch.hpp>

#include "faults.hpp"
#include "rig.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <vector>

using namespace reliability;

namespace {

const Rig& rig() {
  static const Rig r = make_rig();
  return r;
}

constexpr double kRate = 30.0, kLength = 20.0, kBegin = 6.0, kEnd = 9.0;

SimulatorOptions performer_options(int clip, bool in_place = true) {
  SimulatorOptions o;
  o.rate = kRate;
  o.duration = kLength;
  o.loop = true;
  o.in_place = in_place;
  o.noise = 0.004;
  o.seed = 3 + clip;
  return o;
}

struct Outcome {
  RunTrace clean, faulted;
  std::map<Mode, int> modes_during;  ///< faulted run's modes during the fault
  std::map<Mode, int> modes_clean;   ///< clean run's modes over the whole run
  double err_during = 0.0;           ///< median root-relative error vs clean during the fault, m
  double recovery = 0.0;
  double step_clean = 0.0, step_after = 0.0;  ///< largest per-frame pose move after the fault: clean / faulted run, m
};

Outcome run_fault(FaultSpan span, int clip = 1, ControllerOptions opt = {}, bool in_place = true, double tol = 0.10) {
  const Rig& R = rig();
  Outcome o;
  const int ticks = static_cast<int>(kLength * kRate) + 1;
  {
    PerformerSimulator sim(R.performer[clip], performer_options(clip, in_place));
    FaultInjector<PerformerSimulator> in(sim, {});
    auto ctl = R.controller(opt);
    o.clean = drive(*ctl, in, kRate, ticks);
  }
  {
    PerformerSimulator sim(R.performer[clip], performer_options(clip, in_place));
    FaultInjector<PerformerSimulator> in(sim, {span});
    auto ctl = R.controller(opt);
    o.faulted = drive(*ctl, in, kRate, ticks);
  }
  std::vector<double> errs;
  for (long k = std::lround(span.begin * kRate); k < std::lround(span.end * kRate); ++k)
    if (o.faulted.have[k]) {
      ++o.modes_during[o.faulted.mode[k]];
      errs.push_back(tick_error(o.clean, o.faulted, k));
    }
  for (std::size_t k = 0; k < o.clean.mode.size(); ++k) ++o.modes_clean[o.clean.mode[k]];
  if (!errs.empty()) {
    std::nth_element(errs.begin(), errs.begin() + errs.size() / 2, errs.end());
    o.err_during = errs[errs.size() / 2];
  }
  o.recovery = recovery_time(o.clean, o.faulted, span.end, tol);
  o.step_clean = max_step(o.clean, span.end, kLength);
  o.step_after = max_step(o.faulted, span.end, kLength);
  if (std::getenv("PUPPETRY_FAULT_TRACE"))
    for (std::size_t k = 0; k < o.clean.rel.size(); k += 5)
      std::printf("  t %5.2f clean %d faulted %d err %.3f\n", k / kRate, int(o.clean.mode[k]), int(o.faulted.mode[k]),
                  tick_error(o.clean, o.faulted, k));
  std::printf("clip %d%s %-28s clean DM/MC/HC %3d/%3d/%3d  during %3d/%3d/%3d  err %.3f m  recovery %.2f s  extent %.2f m  invalid %ld  step after %.3f (clean %.3f) m  other body %ld/%ld moved\n",
              clip, in_place ? "" : "t", fault_name(span.fault), o.modes_clean[Mode::DM], o.modes_clean[Mode::MC], o.modes_clean[Mode::HC],
              o.modes_during[Mode::DM], o.modes_during[Mode::MC], o.modes_during[Mode::HC], o.err_during,
              o.recovery, o.faulted.max_extent, o.faulted.invalid, o.step_after, o.step_clean, o.faulted.other_moved,
              o.faulted.other_updates);
  return o;
}

FaultSpan span(Fault f, JointMask joints = 0) {
  FaultSpan s;
  s.fault = f;
  s.begin = kBegin;
  s.end = kEnd;
  s.joints = joints;
  return s;
}

// Every fault: no invalid frame, the body stays a body (no joint over 2.5 m from the root),
// recovery within `bound` seconds of the input becoming good again (recovery_time: same mode,
// same motion in MC, the same pose within 10 cm in DM/HC, for 2 s), and continuous poses after
// the fault: no per-frame move larger than the clean run's largest over the same stretch by
// more than kStepMargin (the first frame after dropped frames excepted, see max_step).
constexpr double kStepMargin = 0.05;
void check_one(const Outcome& o, double bound) {
  CHECK(o.clean.invalid == 0);
  CHECK(o.faulted.invalid == 0);
  CHECK(o.faulted.max_extent < 2.5);
  CHECK(o.recovery <= bound);
  CHECK(o.step_after <= o.step_clean + kStepMargin);
}
// Over the idle performer (clip 0: mostly MC idle) and the performer walking in place (clip 1).
void check(FaultSpan s, double bound) {
  for (int clip : {0, 1}) check_one(run_fault(s, clip), bound);
}

}  // namespace

TEST_CASE("reliability: the fault-free run is valid and deterministic", "[reliability][faults]") {
  const Outcome o = run_fault(span(Fault::kNone));
  CHECK(o.clean.invalid == 0);
  CHECK(o.recovery == 0.0);
}

// After dropped frames the walking performer (clip 1) returns to MC walk, but the clip may play
// at another gait phase than in the fault-free run (the player's clock): recovery_time judges MC
// frames by mode and motion, max_step the continuity of the poses.
TEST_CASE("reliability: dropped frames", "[reliability][faults]") {
  check(span(Fault::kDropFrames), 2.0);
  // and the performer walking through the room (clip 1 travelling, printed "clip 1t")
  check_one(run_fault(span(Fault::kDropFrames), 1, {}, false), 2.0);
}

TEST_CASE("reliability: recovery judges MC frames by the decision, DM/HC frames by the pose", "[reliability][faults]") {
  // Two synthetic traces, 4 s at 30 Hz, recovery measured from t = 1 s with a 1 s hold.
  auto trace = [](Mode m, int motion, double x) {
    RunTrace r;
    const int n = 120;
    r.rel.assign(n, std::vector<Eigen::Vector3d>(3, Eigen::Vector3d(x, 1.0, 0.0)));
    r.mode.assign(n, m);
    r.motion.assign(n, motion);
    r.have.assign(n, 1);
    r.step.assign(n, 0.0);
    r.gap.assign(n, 1.0 / 30);
    return r;
  };
  const RunTrace clean = trace(Mode::MC, 1, 0.0);
  RunTrace phase = trace(Mode::MC, 1, 0.4);  // the same motion at another phase: 40 cm apart
  CHECK(recovery_time(clean, phase, 1.0, 0.10, 1.0) == 0.0);
  RunTrace other = trace(Mode::MC, 2, 0.0);  // another motion: never recovered
  CHECK(std::isinf(recovery_time(clean, other, 1.0, 0.10, 1.0)));
  for (int k = 60; k < 120; ++k) other.motion[k] = 1;  // back to the clean run's motion at 2 s
  CHECK(recovery_time(clean, other, 1.0, 0.10, 1.0) == Approx(1.0));
  const RunTrace dm = trace(Mode::DM, -1, 0.0);
  RunTrace dm_off = trace(Mode::DM, -1, 0.4);  // in DM the pose counts
  CHECK(std::isinf(recovery_time(dm, dm_off, 1.0, 0.10, 1.0)));
  for (int k = 90; k < 120; ++k) dm_off.rel[k] = dm.rel[k];
  CHECK(recovery_time(dm, dm_off, 1.0, 0.10, 2.0 / 3) == Approx(2.0));  // the pose agrees from 3 s
  RunTrace mode = trace(Mode::DM, 1, 0.0);  // a different mode is never recovered
  CHECK(std::isinf(recovery_time(clean, mode, 1.0, 0.10, 1.0)));
  // continuity: the largest step, leaving out the first update after a gap
  RunTrace steps = trace(Mode::DM, -1, 0.0);
  steps.step[40] = 0.3;
  steps.step[50] = 0.9;
  steps.gap[50] = 3.0;
  CHECK(max_step(steps, 1.0, 4.0) == Approx(0.3));
  CHECK(max_step(steps, 1.5, 4.0) == Approx(0.0));
}
TEST_CASE("reliability: repeated timestamps", "[reliability][faults]") { check(span(Fault::kRepeatTime), 2.0); }
TEST_CASE("reliability: backwards timestamps", "[reliability][faults]") { check(span(Fault::kBackwardsTime), 2.0); }
TEST_CASE("reliability: NaN coordinates", "[reliability][faults]") {
  check(span(Fault::kNaN, right_arm() | left_leg()), 2.0);
}
TEST_CASE("reliability: inf coordinates", "[reliability][faults]") {
  check(span(Fault::kInf, right_arm() | left_leg()), 2.0);
}
TEST_CASE("reliability: joints at the origin with confidence 1", "[reliability][faults]") {
  check(span(Fault::kOrigin, right_arm() | left_leg()), 2.0);
}
TEST_CASE("reliability: zero confidence everywhere", "[reliability][faults]") {
  check(span(Fault::kZeroConfidence), 2.0);
}
TEST_CASE("reliability: one limb lost for seconds", "[reliability][faults]") {
  check(span(Fault::kLimbLost, right_arm()), 2.0);
}
TEST_CASE("reliability: the performer leaves and comes back elsewhere", "[reliability][faults]") {
  check(span(Fault::kPerformerLeaves), 2.0);
}
// By default the controller follows one body (ControllerOptions::follow_body): the second
// person's frames are ignored, so the character does not alternate between the two.
TEST_CASE("reliability: a second person in view", "[reliability][faults]") {
  for (int clip : {0, 1}) {
    const Outcome o = run_fault(span(Fault::kSecondPerson), clip);
    check_one(o, 2.0);
    CHECK(o.faulted.other_updates >= 80);  // ~90 frames of the second person in 3 s
    CHECK(o.faulted.other_moved == 0);     // none of them moved the character
    CHECK(o.err_during <= 0.02);
  }
}
TEST_CASE("reliability: a second person in view, body following off", "[reliability][faults]") {
  // Off, every frame drives the character: it alternates between the two people, but stays valid.
  ControllerOptions opt;
  opt.follow_body = false;
  for (int clip : {0, 1}) {
    const Outcome o = run_fault(span(Fault::kSecondPerson), clip, opt);
    CHECK(o.faulted.invalid == 0);
    CHECK(o.faulted.max_extent < 2.5);
    CHECK(o.faulted.other_moved >= o.faulted.other_updates / 2);
    CHECK(o.recovery <= 2.0);
  }
}
TEST_CASE("reliability: the whole skeleton jumps by metres", "[reliability][faults]") {
  check(span(Fault::kJump), 2.0);
}

TEST_CASE("reliability: a clip index outside the library, or of another motion, is rejected", "[reliability]") {
  // The default Recogniser names clips of its training database, which need not be the motion
  // library's list: ClipPlayer::start used to index motion_of_clip_ with it unchecked (heap read
  // past the end), then silently played the motion's first clip. Intention::clip is a library
  // index (LibraryClipMap maps database clips): anything else is an error.
  const Skeleton s = synth::cmu_like();
  const MotionLibrary lib = synth::library(s);
  ClipPlayer p(s, lib, {});
  CHECK_THROWS_AS(p.request(synth::kWalk, static_cast<int>(lib.clips.size()) + 5, 0.5), Error);
  CHECK_THROWS_AS(p.request(synth::kWalk, lib.motions[synth::kIdle].clips[0], 0.5), Error);
  p.request(synth::kWalk, lib.motions[synth::kWalk].clips[0], 0.5);
  p.update(1.0 / 30.0);
  CHECK(p.clip() == lib.motions[synth::kWalk].clips[0]);
  CHECK(p.pose().valid());
}
