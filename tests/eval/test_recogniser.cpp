// The default Recogniser on synthetic motions: MC on database motions, DM on a pose unlike all
// of them, HC with the right part when one arm does something else, NaN input, push == offline.
#include <catch2/catch.hpp>

#include <puppetry/recognition/intention_filter.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

using namespace puppetry;

namespace {

const double kRest[kTrackerJointCount][3] = {
    {0, 1.65, 0},     {0, 1.45, 0},     {0.18, 1.42, 0},  {-0.18, 1.42, 0}, {0.22, 1.15, 0},
    {-0.22, 1.15, 0}, {0.24, 0.88, 0},  {-0.24, 0.88, 0}, {0, 1.15, 0},     {0.1, 0.95, 0},
    {-0.1, 0.95, 0},  {0.1, 0.5, 0.02}, {-0.1, 0.5, 0.02}, {0.1, 0.08, 0},  {-0.1, 0.08, 0}};

/// Synthetic motion: 0 idle (tiny sway), 1 "walk" (limbs swing at 1 Hz), 2 "run" (2 Hz, larger).
/// `subject` varies the amplitude and phase a little. `left_arm_motion` >= 0 swaps the left arm.
TrackerFrame synth(int motion, int k, int subject, int left_arm_motion = -1, int right_arm_motion = -1) {
  TrackerFrame f;
  f.time = k / 30.0;
  for (int j = 0; j < kTrackerJointCount; ++j) {
    const int m = (left_arm_motion >= 0 && body_part_of(j) == kBodyLeftArm)    ? left_arm_motion
                  : (right_arm_motion >= 0 && body_part_of(j) == kBodyRightArm) ? right_arm_motion
                                                                                : motion;
    const double amp = (m == 0 ? 0.01 : m == 1 ? 0.15 : 0.3) * (1.0 + 0.08 * subject);
    const double hz = m == 0 ? 0.3 : m == 1 ? 1.0 : 2.0;
    const bool shoulder = j == kLeftShoulder || j == kRightShoulder;  // the heading line stays put
    const double side = shoulder ? 0.0 : (j % 2 ? 1.0 : -1.0) * (body_part_of(j) >= kBodyLeftArm ? 1.0 : 0.2);
    const double s = std::sin(2 * 3.14159265 * hz * f.time + 0.3 * subject);
    f.position[j] = Eigen::Vector3d(kRest[j][0], kRest[j][1] + (m == 2 ? 0.04 * std::abs(s) : 0.0),
                                    kRest[j][2] + amp * side * s * (kRest[j][1] < 1.0 || body_part_of(j) >= kBodyLeftArm ? 1 : 0));
    f.confidence[j] = 1.0f;
  }
  return f;
}

std::shared_ptr<const RecogniserModel> synthetic_model(RecogniserConfig cfg = {}) {
  cfg.window_ms = 512;
  MotionDatabase<HeadingFeatures> db({"idle", "walk_forward", "run_forward"}, HeadingFeatures(cfg.parts), 30.0);
  for (int m = 0; m < 3; ++m)
    for (int s = 0; s < 3; ++s) {
      std::vector<TrackerFrame> frames;
      for (int k = 0; k < 150; ++k) frames.push_back(synth(m, k, s));
      db.add_frames("m" + std::to_string(m) + "s" + std::to_string(s), "s" + std::to_string(s), m, frames);
    }
  db.build_windows(FeatureWindow::frames_for(cfg.window_ms, 30.0));
  std::vector<int> train(db.windows.size());
  for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
  return std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
}

}  // namespace

TEST_CASE("Recogniser: database motions give MC with the right motion", "[eval][recogniser]") {
  auto model = synthetic_model();
  Recogniser<> rec(model);
  for (int m = 0; m < 3; ++m) {
    rec.reset();
    int right = 0, mc = 0, n = 0;
    for (int k = 0; k < 120; ++k) {
      const Intention& it = rec.push(synth(m, k + 7, 1));
      if (k < rec.window_frames() - 1) {
        CHECK(it.mode == Mode::DM);  // window not full yet
        continue;
      }
      ++n;
      right += it.motion == m;
      mc += it.mode == Mode::MC;
      CHECK(std::isfinite(it.distance));
    }
    INFO("motion " << m);
    CHECK(right == n);
    CHECK(mc >= n * 9 / 10);
  }
}

TEST_CASE("Recogniser: a pose unlike every motion gives DM, one arm elsewhere gives HC on that arm", "[eval][recogniser]") {
  auto model = synthetic_model();
  Recogniser<> rec(model);
  // Crouched with both arms raised and shaking fast: unlike idle, walk and run everywhere.
  int dm = 0, n = 0;
  for (int k = 0; k < 60; ++k) {
    TrackerFrame f = synth(0, k, 1);
    for (int j = 0; j < kTrackerJointCount; ++j) {
      if (body_part_of(j) == kBodyLeftArm || body_part_of(j) == kBodyRightArm)
        f.position[j] += Eigen::Vector3d(0.2 * std::sin(20.0 * f.time + j), 0.6, 0.3);
      if (j == kHead || j == kNeck) f.position[j] += Eigen::Vector3d(0, -0.3, 0.4);
      if (j == kLeftKnee || j == kRightKnee) f.position[j] += Eigen::Vector3d(0, 0.3, 0.4 + 0.2 * std::sin(15.0 * f.time));
      if (j == kLeftFoot || j == kRightFoot) f.position[j] += Eigen::Vector3d(0.3 * std::sin(12.0 * f.time), 0.4, 0.0);
    }
    const Intention& it = rec.push(f);
    if (k < rec.window_frames() - 1) continue;
    ++n;
    dm += it.mode == Mode::DM;
    if (it.mode == Mode::DM) {
      CHECK(it.motion == -1);
      CHECK(it.user_parts == kAllBodyParts);
      CHECK(it.combination == -1);  // no CombinationTable behind the default recogniser
    }
  }
  CHECK(dm == n);
  // Walking with the left arm doing the run's swing: HC, walk, left arm performer-driven.
  rec.reset();
  int hc = 0, mc = 0, dm2 = 0, hc_other = 0;
  n = 0;
  for (int k = 0; k < 90; ++k) {
    const Intention& it = rec.push(synth(1, k, 1, 2));
    if (k < rec.window_frames() - 1) continue;
    ++n;
    mc += it.mode == Mode::MC;
    dm2 += it.mode == Mode::DM;
    hc_other += it.mode == Mode::HC && !(it.motion == 1 && (it.user_parts & (1u << kBodyLeftArm)));
    if (it.mode == Mode::HC && it.motion == 1 && (it.user_parts & (1u << kBodyLeftArm))) {
      ++hc;
      CHECK((it.g_u & body_part_joints(kBodyLeftArm)) == body_part_joints(kBodyLeftArm));
      CHECK((it.g_mc & it.g_u) == 0);
      CHECK(it.combination == -1);
    }
  }
  // The default part rule compares each part over 5 sub-windows with candidates chosen by the
  // rest of the body: on this synthetic database (three subjects that differ only by amplitude
  // and phase, so its thresholds are tight) it calls 26 of these 76 windows DM and 50 HC with
  // the left arm (66 %); the whole-window rule gets >= 80 % HC (next test). Never MC.
  INFO("HC with the left arm " << hc << ", MC " << mc << ", DM " << dm2 << ", other HC " << hc_other << " of " << n);
  CHECK(mc == 0);
  CHECK(hc_other == 0);
  CHECK(hc >= n * 6 / 10);
}

TEST_CASE("Recogniser, whole-window part rule: one arm elsewhere gives HC on that arm", "[eval][recogniser]") {
  RecogniserConfig cfg;
  cfg.whole_window_parts();
  auto model = synthetic_model(cfg);
  Recogniser<> rec(model);
  int hc = 0, n = 0;
  for (int k = 0; k < 90; ++k) {
    const Intention& it = rec.push(synth(1, k, 1, 2));
    if (k < rec.window_frames() - 1) continue;
    ++n;
    if (it.mode == Mode::HC && it.motion == 1 && (it.user_parts & (1u << kBodyLeftArm))) {
      ++hc;
      CHECK((it.g_u & body_part_joints(kBodyLeftArm)) == body_part_joints(kBodyLeftArm));
      CHECK((it.g_mc & it.g_u) == 0);
    }
  }
  CHECK(hc >= n * 8 / 10);
}

TEST_CASE("Recogniser: NaN and untracked joints never give NaN or a crash", "[eval][recogniser]") {
  auto model = synthetic_model();
  Recogniser<> rec(model);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // a joint never tracked: DM until it is
  for (int k = 0; k < 30; ++k) {
    TrackerFrame f = synth(1, k, 0);
    f.position[kRightFoot] = Eigen::Vector3d::Constant(nan);
    CHECK(rec.push(f).mode == Mode::DM);
  }
  int walk = 0;
  for (int k = 30; k < 90; ++k) {
    TrackerFrame f = synth(1, k, 0);
    if (k % 7 == 0) f.position[kLeftHand] = Eigen::Vector3d::Constant(nan);  // holds the last position
    if (k % 11 == 0) f.confidence[kHead] = 0.0f;
    if (k == 50) f.time = nan;
    const Intention& it = rec.push(f);
    CHECK(std::isfinite(it.distance));
    CHECK(std::isfinite(it.clip_time));
    walk += it.motion == 1;
  }
  CHECK(walk > 30);
  // recognise() on a NaN feature vector: DM
  std::vector<double> raw(static_cast<std::size_t>(model->features.dims()), nan);
  std::vector<double> praw(static_cast<std::size_t>(model->part_features.dims()), 0.0);
  Intention out;
  rec.recognise(raw.data(), praw.data(), out);
  CHECK(out.mode == Mode::DM);
}

TEST_CASE("Recogniser: push() equals recognise() on the window's features, search_every holds", "[eval][recogniser]") {
  auto model = synthetic_model();
  Recogniser<> rec(model), offline(model);
  FeatureWindow w(rec.window_frames());
  std::vector<double> raw(static_cast<std::size_t>(model->features.dims()));
  REQUIRE(model->separate_part_features());  // the default part rule: parts over their own features
  std::vector<double> praw(static_cast<std::size_t>(model->part_features.dims()));
  for (int k = 0; k < 60; ++k) {
    const TrackerFrame f = synth(2, k, 2);
    w.push(f);
    const Intention a = rec.push(f);
    if (!w.full()) continue;
    model->features.compute(w, model->rate, raw.data());
    model->part_features.compute(w, model->rate, praw.data());
    Intention b;
    offline.recognise(raw.data(), praw.data(), b);
    Intention c;
    // without the part features the model needs: a clear error, not a silent DM
    CHECK_THROWS_WITH(offline.recognise(raw.data(), nullptr, c), Catch::Contains("part features"));
    CHECK(a.mode == b.mode);
    CHECK(a.motion == b.motion);
    CHECK(a.user_parts == b.user_parts);
    CHECK(a.db_clip == b.db_clip);
  }
  RecogniserConfig cfg;
  cfg.search_every = 3;
  auto m3 = synthetic_model(cfg);
  Recogniser<> r3(m3);
  for (int k = 0; k < 40; ++k) {
    const Intention& it = r3.push(synth(1, k, 0));
    if (k >= r3.window_frames()) CHECK(it.motion == 1);
  }
}

TEST_CASE("Recogniser: per-frame cost", "[eval][recogniser][timing]") {
  auto model = synthetic_model();
  Recogniser<> rec(model);
  for (int k = 0; k < 20; ++k) rec.push(synth(1, k, 0));
  const int n = 2000;
  const auto t0 = std::chrono::steady_clock::now();
  int walk = 0;
  for (int k = 20; k < 20 + n; ++k) walk += rec.push(synth(1, k, 0)).motion == 1;
  const double us = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  WARN("Recogniser::push on a " << model->size() << "-window synthetic database: " << us << " us per frame");
  CHECK(walk > n / 2);
  CHECK(us < 2000.0);  // a gross-regression guard only; timings belong to benchmarks
}

TEST_CASE("RecogniserConfig: invalid values are clear errors", "[eval][recogniser]") {
  RecogniserConfig c;
  c.k = 0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("k must be"));
  c = RecogniserConfig{};
  c.window_ms = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(c.validate(), Error);
  c = RecogniserConfig{};
  c.percentile = 1.5;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("percentile"));
  c = RecogniserConfig{};
  c.hypotheses = {BodyPartMask(1u << kBodyLeftArm)};  // must start with the whole-body vote
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("hypotheses"));
  c.hypotheses = {0u, kAllBodyParts};  // leaves nothing to vote with
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("hypothesis"));
  c = RecogniserConfig{};
  c.part_penalty = -1;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("part_penalty"));
  CHECK_THROWS_AS(Recogniser<>(nullptr), Error);
}

TEST_CASE("train_recogniser: the window is RecogniserConfig::window_ms (a database of another window is an error)", "[eval][recogniser]") {
  RecogniserConfig cfg;
  cfg.window_ms = 512;
  MotionDatabase<HeadingFeatures> db({"idle", "walk_forward"}, HeadingFeatures(cfg.parts), 30.0);
  for (int m = 0; m < 2; ++m) {
    std::vector<TrackerFrame> frames;
    for (int k = 0; k < 90; ++k) frames.push_back(synth(m, k, 0));
    db.add_frames("m" + std::to_string(m), "s0", m, frames);
  }
  db.build_windows(8);  // 256 ms, not the config's 512 ms (15 frames)
  std::vector<int> train(db.windows.size());
  for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
  CHECK_THROWS_WITH(train_recogniser(db, train, cfg), Catch::Contains("window_ms"));
  cfg.window_ms = 256;
  const RecogniserModel m = train_recogniser(db, train, cfg);
  CHECK(m.window_frames == 8);
}

TEST_CASE("Recogniser: the part-hypothesis vote keeps the legs' motion when both arms move like another", "[eval][recogniser]") {
  // Walking with both arms doing the run's swing. On this synthetic database both votes give
  // walk in 43 and HC walk + arms in 37 of 76 windows (measured; the real gain is on the demo:
  // docs/recognition.md): the hypotheses must never do worse than the whole-body vote ({0}).
  auto run = [](const RecogniserConfig& cfg, int& hc_walk_arms, int& walk, int& n) {
    auto model = synthetic_model(cfg);
    Recogniser<> rec(model);
    hc_walk_arms = walk = n = 0;
    for (int k = 0; k < 90; ++k) {
      const Intention& it = rec.push(synth(1, k, 1, 2, 2));
      if (k < rec.window_frames() - 1) continue;
      ++n;
      walk += it.motion == 1;
      const BodyPartMask arms = BodyPartMask((1u << kBodyLeftArm) | (1u << kBodyRightArm));
      hc_walk_arms += it.mode == Mode::HC && it.motion == 1 && (it.user_parts & arms) != 0 &&
                      (it.user_parts & ((1u << kBodyLeftLeg) | (1u << kBodyRightLeg))) == 0;
    }
  };
  RecogniserConfig whole;
  whole.hypotheses = {0u};
  int hc0, walk0, n0, hc1, walk1, n1;
  run(whole, hc0, walk0, n0);
  run(RecogniserConfig{}, hc1, walk1, n1);
  INFO("whole-body vote: walk " << walk0 << ", HC walk + arms " << hc0 << "; hypotheses: walk " << walk1 << ", HC walk + arms " << hc1
                                << " of " << n1);
  CHECK(n0 == n1);
  CHECK(walk1 >= walk0);
  CHECK(hc1 >= hc0);
  CHECK(hc1 >= n1 * 4 / 10);
}

// Issue 12, RecogniserConfig::contrast_thresholds (opt-in): the HC thresholds from spliced parts,
// kept within the genuine calibration distances' quantiles [contrast_low, contrast_high].
TEST_CASE("contrast_thresholds: the spliced parts' quantile, clamped to the genuine quantiles", "[eval][recogniser]") {
  std::vector<double> genuine, spliced;
  for (int i = 0; i <= 100; ++i) genuine.push_back(i);           // quantile q = 100 q
  for (int i = 0; i <= 100; ++i) spliced.push_back(40 + 2 * i);  // 40 .. 240
  CHECK(detail::contrast_threshold(genuine, spliced, 0.1, 0.3, 0.75) == Approx(60));  // inside: the spliced 10 %
  CHECK(detail::contrast_threshold(genuine, spliced, 0.0, 0.5, 0.75) == Approx(50));  // clamped at the low quantile
  CHECK(detail::contrast_threshold(genuine, spliced, 0.5, 0.3, 0.75) == Approx(75));  // clamped at the high one
  RecogniserConfig c;
  c.contrast_low = 0.8;  // above contrast_high
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("contrast_low"));
  c = RecogniserConfig{};
  c.contrast_miss = 1.5;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("contrast_miss"));

  // trained: every HC threshold between the genuine quantiles' (the same calibration samples);
  // the DM thresholds unchanged
  auto at = [](double percentile) {
    RecogniserConfig cfg;
    cfg.percentile = percentile;
    return synthetic_model(cfg);
  };
  const auto low = at(0.3), high = at(0.99), plain = at(0.75);
  RecogniserConfig cc;
  cc.contrast_thresholds = true;
  cc.contrast_miss = 0.1;
  cc.contrast_low = 0.3;
  cc.contrast_high = 0.99;
  const auto m = synthetic_model(cc);
  int looser = 0;
  for (int c2 = 0; c2 < m->motion_count(); ++c2)
    for (int p = 0; p < kBodyPartCount; ++p) {
      CHECK(m->threshold(c2, p) >= low->threshold(c2, p) * (1 - 1e-12));
      CHECK(m->threshold(c2, p) <= high->threshold(c2, p) * (1 + 1e-12));
      CHECK(m->dm_threshold(c2, p) == plain->dm_threshold(c2, p));
      if ((cc.hc_parts & (1u << p)) && m->threshold(c2, p) > plain->threshold(c2, p)) ++looser;
    }
  // the synthetic motions' limbs differ far more than their subjects do: the spliced limbs' 10 %
  // quantile lies beyond the genuine 75 % one for some motion and limb
  CHECK(looser > 0);
}
