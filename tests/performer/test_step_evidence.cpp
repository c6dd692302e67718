// Issue 12, step evidence (recognition/step_evidence.hpp, RecogniserConfig::step_quantile): a
// motion that hands an arm to the performer must be confirmed by the legs' steps. The statistic
// on synthetic legs, the runtime without allocation, and two Kinect folds of the
// leave-one-subject-out evaluation (skipped without the data).
#include <algorithm>
#include <alloc_hook.hpp>  // the one counting allocator of this executable (tests/support)

#include <adapters/performer/kinect_eval.hpp>
#include <kinect_data.hpp>
#include <puppetry/recognition/step_evidence.hpp>

#include <synthetic_frames.hpp>
#include <test_data.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

namespace {
// legs at phase offset `anti` (true: the left and right legs in anti-phase, as in a step; false:
// together, as a sway), plus a whole-body shift that must not count
std::vector<puppetry::TrackerFrame> step_ev_legs(bool anti, double amp, double hz, int n, double rate) {
  using namespace puppetry;
  std::vector<TrackerFrame> out;
  for (int k = 0; k < n; ++k) {
    TrackerFrame f;
    f.joint_count = kTrackerJointCount;
    f.time = k / rate;
    const double t = f.time, s = amp * std::sin(2 * M_PI * hz * t);
    const Eigen::Vector3d shift(0.03 * std::sin(7.0 * t), 0.02 * std::cos(5.0 * t), 0.01 * t);
    for (int j = 0; j < kTrackerJointCount; ++j) f.position[j] = shift + Eigen::Vector3d(0.0, 1.0, 0.0);
    f.position[kLeftKnee] += Eigen::Vector3d(0.1, -0.5, s);
    f.position[kLeftFoot] += Eigen::Vector3d(0.1, -0.9, 2 * s);
    f.position[kRightKnee] += Eigen::Vector3d(-0.1, -0.5, anti ? -s : s);
    f.position[kRightFoot] += Eigen::Vector3d(-0.1, -0.9, anti ? -2 * s : 2 * s);
    out.push_back(f);
  }
  return out;
}
}  // namespace

TEST_CASE("step_speed: legs against each other count, a sway and a whole-body shift do not", "[performer][step]") {
  using namespace puppetry;
  const double rate = 30.0, amp = 0.1, hz = 1.5;
  const auto anti = step_ev_legs(true, amp, hz, 61, rate);
  const auto sway = step_ev_legs(false, amp, hz, 61, rate);
  auto at = [](const std::vector<TrackerFrame>& v) { return [&v](int i) -> const TrackerFrame& { return v[static_cast<std::size_t>(i)]; }; };
  const double sa = step_speed(at(anti), 61, rate), ss = step_speed(at(sway), 61, rate);
  // knees: each leg against the other moves amp sin(wt) -> RMS speed amp w / sqrt 2 (the feet
  // twice that; the smaller of the two counts)
  const double expect = amp * 2 * M_PI * hz / std::sqrt(2.0);
  CHECK(sa == Approx(expect).epsilon(0.03));
  CHECK(ss < 1e-9);
  CHECK(step_speed(at(anti), 1, rate) == 0.0);
  // a pair that moves on one side only is noise of that pair: the other pair decides
  auto noisy = sway;
  for (std::size_t k = 0; k < noisy.size(); ++k) noisy[k].position[kLeftFoot].z() += (k % 2 ? 0.05 : -0.05);
  CHECK(step_speed(at(noisy), 61, rate) < 1e-9);
}

TEST_CASE("step evidence: Recogniser::push allocates nothing and the stillest motion has no floor", "[performer][step][alloc]") {
  using namespace puppetry;
  RecogniserConfig cfg;
  cfg.window_ms = 256.0;
  cfg.mc_skip_cost = 0.0;  // the hypotheses (and the step evidence) on every window
  cfg.step_quantile = 0.35;
  const std::vector<std::string> motions = {"idle", "walk_forward", "run_forward"};
  MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(cfg.parts), 30.0);
  for (int i = 0; i < 3; ++i)
    for (int s = 0; s < 2; ++s) {
      std::vector<TrackerFrame> frames;
      for (int k = 0; k < 120; ++k)
        frames.push_back(i == 0 ? step_ev_legs(false, 0.02, 0.5, 120, 30.0)[static_cast<std::size_t>(k)]
                                : puppetry_support::synthetic_motion_frame(i, k + 17 * s));
      db.add_frames("m" + std::to_string(i) + "_" + std::to_string(s), "s" + std::to_string(s), i, frames);
    }
  db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
  std::vector<int> train(db.windows.size());
  for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
  auto model = std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
  REQUIRE(model->step_floor.size() == 3);
  CHECK(model->step_floor[0] == 0.0);  // idle: the stillest motion
  CHECK(model->step_floor[2] > 0.0);
  Recogniser<BruteForceSearch> rec(model);
  int k = 0;
  for (; k < rec.window_frames() + 2; ++k) rec.push(puppetry_support::synthetic_motion_frame(1, k));
  const long long n = allocations_during([&] {
    for (int e = 0; e < 300; ++e, ++k) rec.push(puppetry_support::synthetic_motion_frame((k / 100) % 3, k));
  });
  CHECK(n == 0);
  CHECK(rec.step_speed_of_window() >= 0.0);
  RecogniserConfig bad;
  bad.step_quantile = 0.6;
  CHECK_THROWS_AS(bad.validate(), Error);
}

// Two folds (s01, s04) of the Kinect leave-one-subject-out evaluation, filtered, measured
// 2026-12-18 (#4): standing arm waves after 1.2 s -> legs idle 31.4 % without the rule, 84.1 % with
// step_quantile 0.35 and clip floors; waves 86.7 -> 90.9 %, jogging 96.9 % both, walks 86.5 %
// both, standing idle 85.3 -> 85.5 %. #5: walk_forward's and run_forward's floors from the
// MIMICRY examples (performer_step_floors, 0.8 x their median: run_forward's; walk_forward's examples
// travel and keep the clip floor): legs idle 84.1 % (all 7 folds: docs/performer-space.md, 44.7 -> 91.0 %). The floors are under the measured figures; 0.35 was chosen on
// this evaluation.
TEST_CASE("Kinect: step evidence keeps the legs of standing wavers idle (two folds)", "[performer][data][step]") {
  PUPPETRY_REQUIRE_KINECT_AND_CMU();
  using namespace puppetry;
  performer::KinectEvalOptions opt;
  opt.progress = false;
  opt.only_subjects = {"s01", "s04"};
  opt.config.step_quantile = 0.0;  // the rule off (the default is 0.35)
  const auto [db, set] = puppetry_test::load_kinect_eval_data(opt.config);
  const auto base = performer::evaluate_kinect(db, set, opt);
  opt.config.step_quantile = 0.35;
  const auto step = performer::evaluate_kinect(db, set, opt);
  const int F = 1;  // filtered
  const auto& b = base.total;
  const auto& s = step.total;
  INFO("legs idle: default " << b.wave_legs_idle[F].share() << ", step evidence " << s.wave_legs_idle[F].share() << " of " << s.wave_legs_idle[F].n);
  REQUIRE(s.wave_legs_idle[F].n == 440);
  CHECK(s.wave_legs_idle[F].share() >= 0.80);                              // measured 84.1 % (target 90 %: all 7 folds 91.0 %)
  CHECK(s.wave_legs_idle[F].share() >= b.wave_legs_idle[F].share() + 0.45);  // measured +52.7 points
  CHECK(s.wave_arm[F].share() >= b.wave_arm[F].share());                    // 86.7 -> 90.9 %
  CHECK(s.jog_run[F].share() >= b.jog_run[F].share() - 1e-9);               // 96.9 % both
  CHECK(s.walk_walk[F].share() >= b.walk_walk[F].share() - 1e-9);           // 86.5 % both
  CHECK(s.stand_idle[F].share() >= b.stand_idle[F].share() - 1e-9);         // 85.3 -> 85.5 %
}

namespace {
// step_ev_legs plus a seeded tracker jitter of `noise` metres on every joint (the demo's 4 mm)
std::vector<puppetry::TrackerFrame> step_ev_noisy_legs(bool anti, double amp, double noise, unsigned seed, int n) {
  auto out = step_ev_legs(anti, amp, 1.5, n, 30.0);
  unsigned s = seed;
  const auto u = [&s]() { s = s * 1664525u + 1013904223u; return (s >> 8) * (1.0 / 16777216.0) - 0.5; };
  for (auto& f : out)
    for (int j = 0; j < puppetry::kTrackerJointCount; ++j) {
      const double x = u(), y = u(), z = u();  // in this order: a function's arguments are evaluated in an unspecified order (GCC and clang differ)
      f.position[j] += 2.0 * noise * Eigen::Vector3d(x, y, z);
    }
  return out;
}
}  // namespace

TEST_CASE("step floors from performer examples pass an on-the-spot walk that the clip floor rejects", "[performer][step]") {
  using namespace puppetry;
  RecogniserConfig cfg;
  cfg.window_ms = 256.0;
  cfg.step_quantile = 0.35;
  const std::vector<std::string> motions = {"idle", "walk_forward"};
  MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(cfg.parts), 30.0);
  // database clips: a still stand and full-stride walks (legs 0.1 m apart at 1.5 Hz, ~0.47 m/s)
  for (int s = 0; s < 2; ++s) {
    db.add_frames("idle_" + std::to_string(s), "s" + std::to_string(s), 0, step_ev_legs(false, 0.02, 0.5, 90, 30.0));
    db.add_frames("walk_" + std::to_string(s), "s" + std::to_string(s), 1, step_ev_legs(true, 0.1, 1.5, 90, 30.0));
  }
  // performer examples: standing and walking on the spot (0.03 m strides) with 4 mm jitter
  const int first_example = static_cast<int>(db.clips.size());
  for (int s = 0; s < 2; ++s) {
    db.add_frames("take_idle_" + std::to_string(s), "p" + std::to_string(s), 0, step_ev_noisy_legs(false, 0.0, 0.004, 11u + s, 90));
    db.add_frames("take_walk_" + std::to_string(s), "p" + std::to_string(s), 1, step_ev_noisy_legs(true, 0.03, 0.004, 21u + s, 90));
  }
  std::vector<std::uint8_t> example(db.clips.size(), 0);
  for (std::size_t c = static_cast<std::size_t>(first_example); c < example.size(); ++c) example[c] = 1;
  db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
  std::vector<int> train(db.windows.size());
  for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
  RecogniserModel model = train_recogniser(db, train, cfg);
  REQUIRE(model.step_floor.size() == 2);
  const double clip_floor = model.step_floor[1];
  // new on-the-spot walks and new stands (other seeds), one window each: at 0.8 x the examples'
  // median a few genuine windows may fall under the floor, most must pass
  const int W = FeatureWindow::frames_for(cfg.window_ms, 30.0);
  auto at = [](const std::vector<TrackerFrame>& v) { return [&v](int i) -> const TrackerFrame& { return v[static_cast<std::size_t>(i)]; }; };
  std::vector<double> s_walk, s_stand;
  for (unsigned seed = 0; seed < 9; ++seed) {
    const auto walk = step_ev_noisy_legs(true, 0.03, 0.004, 99u + seed, W);
    const auto stand = step_ev_noisy_legs(false, 0.0, 0.004, 199u + seed, W);
    s_walk.push_back(step_speed(at(walk), W, 30.0));
    s_stand.push_back(step_speed(at(stand), W, 30.0));
  }
  const auto count_over = [](const std::vector<double>& v, double floor) {
    return static_cast<int>(std::count_if(v.begin(), v.end(), [floor](double x) { return x >= floor; }));
  };
  INFO("clip floor " << clip_floor << ", on-the-spot walks over it " << count_over(s_walk, clip_floor) << " of 9");
  CHECK(count_over(s_walk, clip_floor) == 0);  // full strides: the clip floor rejects every on-the-spot walk
  CHECK(performer_step_floors(model, db, example) == 2);
  const double example_floor = model.step_floor[1];
  INFO("example floor " << example_floor << ": walks over it " << count_over(s_walk, example_floor) << " of 9, stands "
                        << count_over(s_stand, example_floor));
  CHECK(model.step_floor[0] == 0.0);                     // idle: the stillest motion with examples
  CHECK(count_over(s_walk, example_floor) >= 6);         // the examples' floor passes most of them
  CHECK(count_over(s_stand, example_floor) == 0);        // and rejects every standing performer's jitter
  // no example of a motion: its clip floor stays
  std::vector<std::uint8_t> none(db.clips.size(), 0);
  RecogniserModel clip_only = train_recogniser(db, train, cfg);
  CHECK(performer_step_floors(clip_only, db, none) == 0);
  CHECK(clip_only.step_floor[1] == clip_floor);
}
