// Issue 12, arm swing in step with the legs (recognition/arm_swing.hpp, RecogniserConfig::
// swing_fraction): the statistic on a synthetic gait (a swinging arm, whatever the stride's phase
// in the window; a hanging, a waving or an out-of-phase arm; legs that do not step), the floors
// calibrated by train_recogniser, and the runtime: an arm hanging beside a walk is handed to the
// performer even where its distance stays inside the HC threshold, a swinging one is not, and
// Recogniser::push does not allocate with the floors on. The CMU figures: docs/recognition.md.
#include <alloc_count.hpp>

#include <puppetry/recognition/arm_swing.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <synthetic_frames.hpp>
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {
enum class ArmSwingMode { swing, hang, wave, antiphase };
// A synthetic walker on the spot: the feet swing forward and back at the stride frequency `hz`
// (left foot +A sin, right foot -A sin), the right hand with the left foot (+B sin), the left hand
// with the right foot; the right arm does what `right` says. `phase`: the stride's phase at t = 0.
puppetry::TrackerFrame arm_swing_walker(int k, double rate, double phase, ArmSwingMode right, double arm_amp = 0.15,
                                        double hz = 0.9, bool legs_step = true) {
  using namespace puppetry;
  const auto& rest = puppetry_support::kStandingRest15;
  TrackerFrame f;
  f.time = k / rate;
  f.joint_count = kTrackerJointCount;
  for (int j = 0; j < kTrackerJointCount; ++j) {
    f.position[j] = Eigen::Vector3d(rest[j][0], rest[j][1], rest[j][2]);
    f.confidence[j] = 1.0f;
  }
  const double w = 2 * M_PI * hz, s = std::sin(w * f.time + phase);
  const double a = legs_step ? 0.25 : 0.0, b = arm_amp;
  f.position[kLeftFoot].z() += a * s;
  f.position[kLeftKnee].z() += 0.5 * a * s;
  f.position[kRightFoot].z() -= a * s;
  f.position[kRightKnee].z() -= 0.5 * a * s;
  f.position[kLeftHand].z() -= b * s;
  f.position[kLeftElbow].z() -= 0.5 * b * s;
  switch (right) {
    case ArmSwingMode::swing: f.position[kRightHand].z() += b * s, f.position[kRightElbow].z() += 0.5 * b * s; break;
    case ArmSwingMode::antiphase: f.position[kRightHand].z() -= b * s, f.position[kRightElbow].z() -= 0.5 * b * s; break;
    case ArmSwingMode::hang: break;
    case ArmSwingMode::wave: {  // raised, side to side at 2 Hz, out of step with the stride
      const double u = std::sin(2 * M_PI * 2.0 * f.time);
      f.position[kRightElbow] = Eigen::Vector3d(-0.3, 1.5, 0.0);
      f.position[kRightHand] = Eigen::Vector3d(-0.3 - 0.15 * u, 1.75, 0.0);
      break;
    }
  }
  return f;
}

// arm_swing() of the window of n frames from frame `first` (part features with 5 sub-windows)
void arm_swing_of(const std::vector<puppetry::TrackerFrame>& v, int first, int n, double out[2]) {
  const puppetry::HeadingFeatures hf(5, 30.0);
  std::vector<double> raw(static_cast<std::size_t>(hf.dims()));
  hf.compute_range([&](int t) -> const puppetry::TrackerFrame& { return v[static_cast<std::size_t>(first + t)]; }, n, 30.0, raw.data());
  puppetry::arm_swing(raw.data(), 5, out);
}

std::vector<puppetry::TrackerFrame> arm_swing_take(int n, double phase, ArmSwingMode right, double arm_amp = 0.15, bool legs_step = true) {
  std::vector<puppetry::TrackerFrame> v;
  for (int k = 0; k < n; ++k) v.push_back(arm_swing_walker(k, 30.0, phase, right, arm_amp, 0.9, legs_step));
  return v;
}
}  // namespace

TEST_CASE("arm_swing: a swinging arm whatever the stride's phase, not a hanging, waving or out-of-phase arm", "[recognition][swing]") {
  using namespace puppetry;
  const int W = 15;  // 512 ms at 30 Hz
  const auto walk = arm_swing_take(60, 0.0, ArmSwingMode::swing);
  const auto hang = arm_swing_take(60, 0.0, ArmSwingMode::hang);
  const auto wave = arm_swing_take(60, 0.0, ArmSwingMode::wave);
  const auto anti = arm_swing_take(60, 0.0, ArmSwingMode::antiphase);
  const auto still_legs = arm_swing_take(60, 0.0, ArmSwingMode::swing, 0.15, false);
  // the hand's forward speed along the step: B w / sqrt 2 for sinusoids (0.6 m/s), less the
  // sub-windows' averaging and eps; over every start of the window within a stride
  double lo = 1e9, hi = -1e9;
  for (int first = 0; first + W <= 45; first += 2) {
    double sw[2], sh[2], sv[2], sa[2], ss[2];
    arm_swing_of(walk, first, W, sw);
    arm_swing_of(hang, first, W, sh);
    arm_swing_of(wave, first, W, sv);
    arm_swing_of(anti, first, W, sa);
    arm_swing_of(still_legs, first, W, ss);
    INFO("window from frame " << first << ": swing " << sw[0] << " / " << sw[1] << ", hanging " << sh[1] << ", waving " << sv[1]
                              << ", anti-phase " << sa[1] << ", still legs " << ss[0]);
    CHECK(sw[0] == Approx(sw[1]).epsilon(1e-9));  // mirror-symmetric gait
    lo = std::min(lo, sw[1]);
    hi = std::max(hi, sw[1]);
    CHECK(sh[0] == Approx(sw[0]).epsilon(1e-9));  // the other arm is unchanged
    CHECK(std::abs(sh[1]) < 0.01);                 // hanging still
    CHECK(std::abs(sv[1]) < 0.1 * sw[1]);          // waving out of step
    CHECK(sa[1] < -0.5 * sw[1]);                   // swinging against the step
    CHECK(std::abs(ss[0]) < 0.05);                 // legs that do not step: no phase to follow
  }
  CHECK(lo > 0.4);
  CHECK(hi < 0.75);
  CHECK(lo > 0.75 * hi);  // velocities over ~half a stride: nearly independent of the phase
  double none[2] = {1, 1};
  std::vector<double> zeros(static_cast<std::size_t>(HeadingFeatures(1, 30.0).dims()), 0.0);
  arm_swing(zeros.data(), 1, none);  // one sub-window: no phase
  CHECK(none[0] == 0.0);
  CHECK(none[1] == 0.0);
}

TEST_CASE("swing_fraction: floors calibrated on the walks, a hanging arm handed over inside its distance threshold, no allocation", "[recognition][swing][alloc]") {
  using namespace puppetry;
  const std::vector<std::string> motions = {"idle", "walk_forward"};
  auto trained = [&](double fraction) {
    RecogniserConfig cfg;
    cfg.swing_fraction = fraction;
    cfg.slack = 1e3;       // HC thresholds so loose that no arm is out by its distance ...
    cfg.swing_gate = 0.0;  // ... so that only the swing test can hand one over
    MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(cfg.parts), 30.0);
    for (int s = 0; s < 2; ++s) {
      std::vector<TrackerFrame> idle;
      for (int k = 0; k < 120; ++k) {
        TrackerFrame f = arm_swing_walker(k, 30.0, 0.0, ArmSwingMode::hang, 0.0, 0.9, false);
        for (int j = 0; j < kTrackerJointCount; ++j) f.position[j].x() += 0.01 * std::sin(1.3 * f.time + j + s);  // a sway
        idle.push_back(f);
      }
      db.add_frames("idle_" + std::to_string(s), "s" + std::to_string(s), 0, idle);
      db.add_frames("walk_" + std::to_string(s), "s" + std::to_string(s), 1, arm_swing_take(120, 1.1 * s, ArmSwingMode::swing, 0.12 + 0.04 * s));
    }
    db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
    std::vector<int> train(db.windows.size());
    for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
    return std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
  };
  const auto off = trained(0.0), on = trained(0.1);
  CHECK(off->swing_floor.empty());
  REQUIRE(on->swing_floor.size() == 4u);
  CHECK(std::isinf(on->swing_floor[0]));  // idle's arms need not swing
  CHECK(std::isinf(on->swing_floor[1]));
  CHECK(on->swing_floor[2] > 0.02);  // a tenth of the walks' median swing (~0.4-0.6 m/s)
  CHECK(on->swing_floor[2] < 0.08);
  CHECK(on->swing_floor[3] == Approx(on->swing_floor[2]).epsilon(1e-6));

  // the walk of a third phase, the right arm swinging or hanging: per full window, HC right_arm?
  auto right_arm_out = [&](const std::shared_ptr<const RecogniserModel>& m, ArmSwingMode right, int& windows, int& walk) {
    Recogniser<> rec(m);
    int out = 0;
    windows = walk = 0;
    for (int k = 0; k < 150; ++k) {
      const Intention& it = rec.push(arm_swing_walker(k, 30.0, 2.3, right, 0.14));
      if (k + 1 < rec.window_frames()) continue;
      ++windows;
      walk += it.motion == 1;
      out += it.mode == Mode::HC && (it.user_parts & (1u << kBodyRightArm)) != 0;
    }
    return out;
  };
  int n = 0, walk = 0;
  CHECK(right_arm_out(off, ArmSwingMode::hang, n, walk) == 0);  // inside the (loose) distance threshold
  const int hang_on = right_arm_out(on, ArmSwingMode::hang, n, walk);
  INFO("hanging arm: HC right_arm in " << hang_on << " of " << n << " windows, walk_forward in " << walk);
  CHECK(walk >= 0.9 * n);
  CHECK(hang_on >= 0.9 * n);
  const int swing_on = right_arm_out(on, ArmSwingMode::swing, n, walk);
  CHECK(walk >= 0.9 * n);
  CHECK(swing_on == 0);

  // the frame loop with the floors on
  Recogniser<> rec(on);
  int k = 0;
  for (; k < rec.window_frames() + 2; ++k) rec.push(arm_swing_walker(k, 30.0, 0.0, ArmSwingMode::hang));
  int hc = 0;
  const long long allocs = allocations_during([&] {
    for (int e = 0; e < 200; ++e, ++k) hc += rec.push(arm_swing_walker(k, 30.0, 0.0, e < 100 ? ArmSwingMode::hang : ArmSwingMode::swing)).mode == Mode::HC;
  });
  CHECK(allocs == 0);
  CHECK(hc > 50);
}
