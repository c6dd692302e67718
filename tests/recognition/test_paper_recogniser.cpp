// Tests: PaperRecogniser, the paper's method end to end (Sect. 4: Eq. 1-2 features, Sect. 4.2
// labels and gate, Sect. 4.3 table, Sect. 4.4 thresholds and search) on a synthetic performer.
#include <puppetry/recognition/paper/paper_recogniser.hpp>

#include <alloc_count.hpp>  // tests/support; the hook is alloc_hook.cpp

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace puppetry;

namespace {
constexpr double kPi = 3.14159265358979323846;

// A stick figure over the 15 TrackerJoints. Arms swing about the shoulder (amplitude per side,
// frequency), elbows bend, knees bend (bob), the whole body may bob vertically (jumps) and the
// feet may step (real locomotion: they move in the room).
struct Style {
  double left_amp = 0.05, right_amp = 0.05, freq = 0.5, elbow = 0.1, knee = 0.0, bob = 0.0, step = 0.0, wave = 0.0, sway = 0.0;
};
TrackerFrame pose(const Style& s, double t) {
  TrackerFrame f;
  f.time = t;
  const double ph = 2 * kPi * s.freq * t;
  const double lift = s.bob * std::max(0.0, std::sin(ph));
  auto set = [&](int j, double x, double y, double z) {
    f.position[std::size_t(j)] = Eigen::Vector3d(x, y + lift, z);
    f.confidence[std::size_t(j)] = 1.0f;
  };
  set(kLeftHip, 0.1, 1.0, 0);
  set(kRightHip, -0.1, 1.0, 0);
  set(kTorso, 0, 1.25, 0);
  set(kNeck, 0, 1.5, 0);
  set(kHead, s.sway * std::sin(3 * ph), 1.65, 0.02 * std::sin(ph));
  set(kLeftShoulder, 0.2, 1.45, 0);
  set(kRightShoulder, -0.2, 1.45, 0);
  auto arm = [&](int shoulder, int elbow, int hand, double amp, double sign, double wave) {
    const double a = amp * std::sin(ph) * sign;
    const Eigen::Vector3d sh = f.position[std::size_t(shoulder)];
    const Eigen::Vector3d el = sh + 0.28 * Eigen::Vector3d(0, -std::cos(a), std::sin(a));
    const double b = a + s.elbow + wave * (1.5 + std::sin(6 * 2 * kPi * t));
    const Eigen::Vector3d ha = el + 0.26 * Eigen::Vector3d(0, -std::cos(b), std::sin(b));
    f.position[std::size_t(elbow)] = el;
    f.position[std::size_t(hand)] = ha;
    f.confidence[std::size_t(elbow)] = f.confidence[std::size_t(hand)] = 1.0f;
  };
  arm(kLeftShoulder, kLeftElbow, kLeftHand, s.left_amp, 1.0, 0.0);
  arm(kRightShoulder, kRightElbow, kRightHand, s.right_amp, -1.0, s.wave);
  const double k = s.knee * std::max(0.0, std::sin(ph));
  set(kLeftKnee, 0.1, 0.55 + 0.5 * k, 0.1 * k);
  set(kRightKnee, -0.1, 0.55 + 0.5 * k, 0.1 * k);
  // Feet: planted on the floor (not lifted with the body) unless stepping or jumping.
  const double fy = s.bob > 0 ? 0.08 + lift : 0.08;
  // Stepping: the feet travel forward in the room at `step` m/s (real locomotion).
  f.position[kLeftFoot] = Eigen::Vector3d(0.1, fy, s.step * t);
  f.position[kRightFoot] = Eigen::Vector3d(-0.1, fy, s.step * t);
  f.confidence[kLeftFoot] = f.confidence[kRightFoot] = 1.0f;
  return f;
}

std::vector<Style> paper_styles() {
  std::vector<Style> v(9);
  v[0] = {0.05, 0.05, 0.3, 0.1};                    // idle
  v[1] = {0.45, 0.45, 0.9, 0.3};                    // walk forward
  v[2] = {0.65, 0.25, 0.9, 0.3};                    // walk right (asymmetric swing)
  v[3] = {0.25, 0.65, 0.9, 0.3};                    // walk left
  v[4] = {0.9, 0.9, 1.5, 1.2};                      // run forward (bent elbows, faster)
  v[5] = {1.15, 0.6, 1.5, 1.2};                     // run right
  v[6] = {0.6, 1.15, 1.5, 1.2};                     // run left
  v[7] = {0.3, 0.3, 1.0, 0.4, 0.5, 0.08};           // jump low
  v[8] = {1.2, 1.2, 0.7, 0.4, 1.0, 0.35};           // jump high
  return v;
}

FeatureWindow window_at(const Style& s, double t0, int n, double rate = 30.0) {
  FeatureWindow w(n);
  for (int i = 0; i < n; ++i) w.push(pose(s, t0 + i / rate));
  return w;
}

// Training windows: every frame start over a few cycles.
std::vector<std::vector<FeatureWindow>> training(const std::vector<Style>& styles, int n) {
  std::vector<std::vector<FeatureWindow>> out(styles.size());
  for (std::size_t i = 0; i < styles.size(); ++i)
    for (int f = 0; f < 120; ++f) out[i].push_back(window_at(styles[i], f / 30.0, n));
  return out;
}
}  // namespace

TEST_CASE("PaperRecogniser: window in, Intention out on a synthetic performer", "[recognition][paper]") {
  const MotionLabels labels = MotionLabels::paper();
  const auto styles = paper_styles();
  const int n = FeatureWindow::frames_for(256, 30);
  const auto train = training(styles, n);
  auto rec = PaperRecogniser<float>::from_windows(labels, PaperFeatures<float>(), train);
  auto ex = PaperRecogniser<float, ExhaustiveSearch<float>>::from_windows(labels, PaperFeatures<float>(), train);
  REQUIRE(rec.model().table().size() == 472);
  REQUIRE(rec.dimension() == 30);

  // Held-out windows (start times between the training frames): the paper's MC for most.
  int correct = 0, total = 0;
  Intention in, in2;
  for (int i = 0; i < 9; ++i)
    for (int f = 0; f < 40; ++f) {
      const FeatureWindow w = window_at(styles[std::size_t(i)], (f + 0.5) / 10.0, n);
      const SearchResult r = rec.recognise(w, in);
      const SearchResult r2 = ex.recognise(w, in2);
      REQUIRE(r.index == r2.index);
      REQUIRE(in.mode == in2.mode);
      if (in.motion == i) ++correct;
      ++total;
    }
  const double acc = double(correct) / total;
  WARN("synthetic performer, paper labels and thresholds, 256 ms: " << correct << " / " << total << " held-out windows recognised (" << acc << ")");
  CHECK(acc >= 0.6);

  // A still, idle-like performer: idle, MC.
  rec.recognise(window_at(styles[0], 0.37, n), in);
  CHECK(in.motion == 0);
  CHECK(in.mode == Mode::MC);
  CHECK(in.g_u == 0);
  CHECK(in.g_mc == labels.motions[0].active);

  // Idle body, the right hand waving fast: hybrid, the right arm's joints driven by the performer.
  Style wave = styles[0];
  wave.wave = 1.0;
  rec.recognise(window_at(wave, 0.37, n), in);
  CHECK(in.mode == Mode::HC);
  CHECK(in.motion == 0);
  CHECK((in.g_u & (1u << kRightHand)) != 0);
  CHECK((in.g_mc & (1u << kHead)) != 0);
  CHECK((in.user_parts & (1u << kBodyRightArm)) != 0);
  CHECK((in.user_parts & (1u << kBodyLeftLeg)) == 0);

  // Arms flailing, head swaying, knees pumping high: nothing explains any joint: DM. (With the
  // legs straight the knees alone match jump_low: HC on the knees, which is the paper's answer.)
  Style wild = styles[0];
  wild.sway = 0.3;
  wild.knee = 2.0;
  wild.left_amp = wild.right_amp = 3.0;
  wild.freq = 4.0;
  wild.elbow = 2.5;
  rec.recognise(window_at(wild, 0.1, n), in);
  CHECK(in.mode == Mode::DM);
  CHECK(in.combination == 0);
  CHECK(in.motion == -1);
  CHECK(in.user_parts == kAllBodyParts);

  // Walking arms with the feet stepping in the room: the gate rejects idle/walk/run.
  Style stepping = styles[1];
  stepping.step = 1.4;
  rec.recognise(window_at(stepping, 0.2, n), in);
  CHECK((in.motion < 0 || in.motion >= 7));
  CHECK((rec.last_still() & (1u << kLeftFoot)) == 0);
  // ... and with the gate off (mocap-style input) it is a walk again.
  PaperRecogniserOptions off;
  off.gate = false;
  auto nogate = PaperRecogniser<float>::from_windows(labels, PaperFeatures<float>(), train, off);
  nogate.recognise(window_at(stepping, 0.2, n), in);
  CHECK(in.motion == 1);

  // The per-frame step does not allocate.
  const FeatureWindow w = window_at(styles[4], 0.25, n);
  CHECK(alloc_hook::allocations_per_call([&] { rec.recognise(w, in); }) == 0.0);
  CHECK(alloc_hook::allocations_per_call([&] { ex.recognise(w, in); }) == 0.0);

  // A window too short for velocities: every feature NaN, DM (never UB).
  FeatureWindow one(8);
  one.push(pose(styles[0], 0.0));
  rec.recognise(one, in);
  CHECK(in.mode == Mode::DM);
  // Feature-vector entry point checks the dimension.
  std::vector<float> f(29);
  CHECK_THROWS_AS(rec.recognise_features(f.data(), 29, kAllJoints, in), Error);
}

TEST_CASE("PaperRecogniser: construction errors", "[recognition][paper]") {
  const MotionLabels labels = MotionLabels::paper();
  const auto styles = paper_styles();
  auto train = training(styles, 8);
  train.pop_back();
  CHECK_THROWS_WITH(PaperRecogniser<float>::from_windows(labels, PaperFeatures<float>(), train), Catch::Contains("training data for 8"));
  auto all31 = PaperFeatures<float>::all_joints(15, 0, std::vector<std::string>(15, "x"));
  CHECK_THROWS_AS(PaperRecogniser<float>::from_windows(labels, all31, training(styles, 8)), Error);
  auto t2 = training(styles, 8);
  TrackerFrame lost = pose(styles[3], 0.0);
  lost.confidence[kHead] = 0.0f;
  for (int i = 0; i < 8; ++i) t2[3][5].push(lost);
  CHECK_THROWS_WITH(PaperRecogniser<float>::from_windows(labels, PaperFeatures<float>(), t2), Catch::Contains("'walk_left' window 5"));
}

namespace {
// A FeatureSet with vector features: per joint the mean root-relative position (3 dims, group 0)
// and the mean |velocity| (1 dim, group 1) — the paper's search over richer features.
struct VectorFeatures {
  using Scalar = float;
  PaperFeatures<float> paper;
  int dimension() const { return 4 * 15; }
  int joint_count() const { return 15; }
  int frame_joint(int k) const { return k; }
  std::string joint_name(int k) const { return tracker_joint_name(k); }
  int joint_of(int d) const { return d < 45 ? d / 3 : d - 45; }
  int group_of(int d) const { return d < 45 ? 0 : 1; }
  JointMask compute(const FeatureWindow& w, float* out) const {
    float tmp[30];
    const JointMask valid = paper.compute(w, tmp);
    for (int k = 0; k < 15; ++k) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (int t = 0; t < w.size(); ++t) m += w[t].position[std::size_t(k)] - 0.5 * (w[t].position[kLeftHip] + w[t].position[kRightHip]);
      m /= std::max(1, w.size());
      for (int c = 0; c < 3; ++c) out[3 * k + c] = float(m[c]);
      out[45 + k] = tmp[15 + k];
    }
    return valid;
  }
};
}  // namespace

TEST_CASE("PaperRecogniser over another FeatureSet (vector features through the generic layout)", "[recognition][paper]") {
  const MotionLabels labels = MotionLabels::paper();
  const auto styles = paper_styles();
  const int n = FeatureWindow::frames_for(256, 30);
  using Rec = PaperRecogniser<float, MaskSearch<float>, VectorFeatures>;
  auto rec = Rec::from_windows(labels, VectorFeatures(), training(styles, n));
  REQUIRE(rec.dimension() == 60);
  auto ex = PaperRecogniser<float, ExhaustiveSearch<float>, VectorFeatures>::from_windows(labels, VectorFeatures(), training(styles, n));
  int correct = 0, total = 0;
  Intention in, in2;
  for (int i = 0; i < 9; ++i)
    for (int f = 0; f < 20; ++f) {
      const FeatureWindow w = window_at(styles[std::size_t(i)], (f + 0.5) / 5.0, n);
      REQUIRE(rec.recognise(w, in).index == ex.recognise(w, in2).index);
      correct += in.motion == i;
      ++total;
    }
  WARN("synthetic performer, vector features through the paper's search: " << correct << " / " << total);
  CHECK(correct > total / 2);
}
