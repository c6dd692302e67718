// Tests: joint labels (Sect. 4.2), labels JSON, CombinationTable (Sect. 4.3), thresholds (Sect. 4.4),
// the constrained-joint gate.
#include <puppetry/io/labels_json.hpp>
#include <puppetry/recognition/paper/combination_table.hpp>
#include <puppetry/recognition/paper/constraint_gate.hpp>
#include <puppetry/recognition/paper/features.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>
#include <puppetry/recognition/paper/thresholds.hpp>

#include <catch2/catch.hpp>

#include <test_data.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include <unistd.h>

using namespace puppetry;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("puppetry_rec_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("Paper labels: 9 motions, 5/7 active joints, feet constrained, table of 472 (480)", "[recognition][labels][table]") {
  const MotionLabels l = MotionLabels::paper();
  REQUIRE_NOTHROW(l.validate());
  REQUIRE(l.size() == 9);
  const char* names[] = {"idle", "walk_forward", "walk_right", "walk_left", "run_forward", "run_right", "run_left", "jump_low", "jump_high"};
  for (int i = 0; i < 9; ++i) CHECK(l.motions[std::size_t(i)].name == names[i]);
  for (int i = 0; i < 7; ++i) {
    CHECK(popcount_u32(l.motions[std::size_t(i)].active) == 5);
    CHECK(l.motions[std::size_t(i)].constrained == ((1u << kLeftFoot) | (1u << kRightFoot)));
  }
  for (int i = 7; i < 9; ++i) {
    CHECK(popcount_u32(l.motions[std::size_t(i)].active) == 7);
    CHECK(l.motions[std::size_t(i)].constrained == 0);
  }
  const CombinationTable t(l.active_masks());
  CHECK(t.size() == 472);
  CHECK(t.size_with_repeated_empty_sets() == 480);
  CHECK(CombinationTable::expected_size(l.active_masks()) == 472);
  // The paper's formula ν·2^μ − (ν−1) for the equal-μ groups: 7·2^5 − 6 + 2·2^7 − 2 + ... = 472 overall.
  CHECK(7 * 32 + 2 * 128 - 8 == 472);

  // Shipped JSON equals the built-in labels.
  const auto path = (puppetry_test::source_dir() / "data" / "labels" / "paper.json").string();
  const MotionLabels j = read_labels_json(path);
  REQUIRE(j.size() == l.size());
  CHECK(j.joints == l.joints);
  for (int i = 0; i < l.size(); ++i) {
    CHECK(j.motions[std::size_t(i)].name == l.motions[std::size_t(i)].name);
    CHECK(j.motions[std::size_t(i)].active == l.motions[std::size_t(i)].active);
    CHECK(j.motions[std::size_t(i)].constrained == l.motions[std::size_t(i)].constrained);
  }
  // Round trip through labels_to_json / write / read.
  const std::string out = write_tmp("roundtrip.json", "");
  write_labels_json(l, out);
  const MotionLabels back = read_labels_json(out);
  CHECK(back.motions[8].active == l.motions[8].active);
  CHECK(back.names_of(back.motions[0].constrained) == std::vector<std::string>{"left_foot", "right_foot"});
  std::filesystem::remove(out);
}

TEST_CASE("Labels validation and JSON errors name the file and the problem", "[recognition][labels]") {
  MotionLabels l = MotionLabels::tracker_joints();
  CHECK(error_of([&] { l.validate(); }).find("no motions") != std::string::npos);
  l.add("walk", {"head"}, {"left_foot"});
  CHECK_NOTHROW(l.validate());
  CHECK(error_of([&] { l.add("x", {"tail"}, {}); }).find("unknown joint 'tail'") != std::string::npos);
  l.add("walk", {"head"}, {});
  CHECK(error_of([&] { l.validate(); }).find("duplicate motion 'walk'") != std::string::npos);
  l.motions.pop_back();
  l.add("empty", {}, {"left_foot"});
  CHECK(error_of([&] { l.validate(); }).find("'empty' has no active joint") != std::string::npos);
  l.motions.back().active = 1u << 20;
  CHECK(error_of([&] { l.validate(); }).find("unknown joint") != std::string::npos);

  struct Case { const char* json; const char* expect; };
  const Case cases[] = {
      {"{\"motions\": [{\"name\": \"a\", \"active\": [\"head\", \"tail\"]}]}", "unknown joint 'tail'"},
      {"{\"motions\": [{\"name\": \"a\", \"active\": []}]}", "has no active joint"},
      {"{\"motions\": [{\"name\": \"a\", \"active\": [\"head\"]}, {\"name\": \"a\", \"active\": [\"neck\"]}]}", "duplicate motion 'a'"},
      {"{\"motions\": [{\"name\": \"a\", \"activ\": [\"head\"]}]}", "unknown key \"activ\""},
      {"{\"motions\": [{\"name\": \"a\", \"active\": [\"head\", \"head\"]}]}", "listed twice"},
      {"{\"motions\": [{\"active\": [\"head\"]}]}", "no \"name\""},
      {"{\"motion\": []}", "unknown key \"motion\""},
      {"{}", "missing \"motions\""},
      {"{\"motions\": [{\"name\": \"a\", \"active\": \"head\"}]}", "must be an array"},
      {"{\"motions\": [ {\"name\": \"a\", ", "not valid JSON"},
      {"{\"joints\": [\"a\", \"b\"], \"motions\": [{\"name\": \"m\", \"active\": [\"b\"], \"constrained\": [\"c\"]}]}", "unknown joint 'c'"},
  };
  int n = 0;
  for (const Case& c : cases) {
    const std::string path = write_tmp("bad" + std::to_string(n++) + ".json", c.json);
    const std::string e = error_of([&] { read_labels_json(path); });
    INFO(c.json << " -> " << e);
    CHECK(e.find(path) != std::string::npos);
    CHECK(e.find(c.expect) != std::string::npos);
    std::filesystem::remove(path);
  }
  CHECK(error_of([] { read_labels_json("/nonexistent/labels.json"); }).find("/nonexistent/labels.json: cannot open") != std::string::npos);
  // Custom joint list (31-joint frames): masks over those joints.
  const std::string path = write_tmp("custom.json", "{\"joints\": [\"root\", \"lhand\", \"rhand\"], \"comment\": \"x\", \"motions\": "
                                                   "[{\"name\": \"wave\", \"active\": [\"rhand\"], \"_note\": 1}]}");
  const MotionLabels c = read_labels_json(path);
  CHECK(c.joint_count() == 3);
  CHECK(c.motions[0].active == 0b100);
  std::filesystem::remove(path);
}

TEST_CASE("CombinationTable: layout, O(1) index_of, size formula on random label sets", "[recognition][table]") {
  std::mt19937 rng(7u);
  for (int rep = 0; rep < 300; ++rep) {
    const int I = std::uniform_int_distribution<int>(1, 10)(rng);
    std::vector<JointMask> active;
    for (int i = 0; i < I; ++i) {
      JointMask a = 0;
      const int n = std::uniform_int_distribution<int>(1, 9)(rng);
      while (popcount_u32(a) < n) a |= 1u << std::uniform_int_distribution<int>(0, 31)(rng);
      active.push_back(a);
    }
    const CombinationTable t(active);
    std::int64_t expect = 1;
    for (JointMask a : active) expect += (std::int64_t(1) << popcount_u32(a)) - 1;
    REQUIRE(t.size() == expect);
    REQUIRE(t.size_with_repeated_empty_sets() == expect + I - 1);
    REQUIRE(t[0].motion == -1);
    REQUIRE(t[0].g_mc == 0);
    REQUIRE(t.index_of(0, 0) == 0);
    // Equal-μ label sets: ν·2^μ − (ν−1).
    for (int e = 1; e < t.size(); ++e) {
      const Combination& c = t[e];
      REQUIRE(c.g_mc != 0);
      REQUIRE((c.g_mc & ~t.active(c.motion)) == 0);
      REQUIRE(c.g_u == (t.active(c.motion) & ~c.g_mc));
      REQUIRE(t.index_of(c.motion, c.g_mc) == e);
      REQUIRE(t.checked_index_of(c.motion, c.g_mc) == e);
      REQUIRE(e >= t.offset(c.motion));
      REQUIRE(e < t.end(c.motion));
    }
  }
  const int mu = 6, nu = 4;
  const CombinationTable eq(std::vector<JointMask>(nu, (1u << mu) - 1u));
  CHECK(eq.size() == nu * (1 << mu) - (nu - 1));
  CHECK_THROWS_AS(CombinationTable(std::vector<JointMask>{0b1, 0}), Error);
  CHECK_THROWS_AS(CombinationTable(std::vector<JointMask>{0b0110}).checked_index_of(0, 0b1), Error);
  CHECK_THROWS_AS(CombinationTable(std::vector<JointMask>{0b0110}).checked_index_of(1, 0b10), Error);
  CHECK_THROWS_AS(CombinationTable(std::vector<JointMask>{0b0110}).at(4), Error);
  CHECK(pext_u32(0b101100u, 0b111100u) == 0b1011u);
  CHECK(pdep_u32(0b1011u, 0b111100u) == 0b101100u);
}

TEST_CASE("Thresholds: means, max deviations, slack, pooled sigma, training windows are in threshold", "[recognition][thresholds]") {
  std::mt19937 rng(99u);
  std::normal_distribution<float> g(0.0f, 1.0f);
  const int J = 4, I = 3;
  std::vector<std::vector<std::vector<float>>> w(I);
  for (int i = 0; i < I; ++i)
    for (int n = 0; n < 20 + 10 * i; ++n) {
      std::vector<float> f(2 * J);
      for (int d = 0; d < 2 * J; ++d) f[std::size_t(d)] = 0.5f * i + 0.1f * d + 0.05f * g(rng);
      w[std::size_t(i)].push_back(f);
    }
  const auto t = paper_thresholds<float>(w, J);
  REQUIRE_NOTHROW(t.validate());
  for (int i = 0; i < I; ++i)
    for (int k = 0; k < J; ++k) {
      double mean = 0, dev = 0;
      for (const auto& f : w[std::size_t(i)]) mean += f[std::size_t(J + k)];
      mean /= double(w[std::size_t(i)].size());
      for (const auto& f : w[std::size_t(i)]) dev = std::max(dev, std::abs(f[std::size_t(J + k)] - mean));
      CHECK(t.mean_v[t.at(i, k)] == Approx(mean).epsilon(1e-6));
      CHECK(t.tau_v[t.at(i, k)] == Approx(dev).epsilon(1e-4));
    }
  double pool = 0, cnt = 0;
  for (int i = 0; i < I; ++i)
    for (const auto& f : w[std::size_t(i)])
      for (int k = 0; k < J; ++k) {
        const double e = f[std::size_t(k)] - double(t.mean_p[t.at(i, k)]);
        pool += e * e;
        ++cnt;
      }
  CHECK(t.sigma_p == Approx(pool / cnt).epsilon(1e-3));
  // Every training window lies within its own motion's thresholds on every joint: with all
  // joints active, MaskSearch explains the whole motion (ratio 1) for each of them.
  const std::vector<JointMask> all(I, (1u << J) - 1u);
  auto model = std::make_shared<const PaperModel<float>>(all, std::vector<JointMask>(I, 0), t);
  MaskSearch<float> ms(model);
  for (int i = 0; i < I; ++i)
    for (const auto& f : w[std::size_t(i)]) {
      const SearchResult r = ms.run(f.data());
      REQUIRE(r.matched == J);
    }
  // Slack.
  auto t2 = paper_thresholds<float>(w, J, 1.5);
  CHECK(t2.tau_p[3] == Approx(1.5 * t.tau_p[3]));
  t2.set_slack(1.0);
  CHECK(t2.tau_p[3] == t.tau_p[3]);
  CHECK_THROWS_AS(t2.set_slack(-1), Error);
  // Pooled over active joints only.
  const auto t3 = paper_thresholds<float>(w, J, 1.0, std::vector<JointMask>(I, 0b1));
  CHECK(t3.sigma_p != t.sigma_p);
  // Errors.
  auto bad = w;
  bad[1][3].pop_back();
  CHECK_THROWS_WITH(paper_thresholds<float>(bad, J), Catch::Contains("motion 1 window 3"));
  bad = w;
  bad[2][0][1] = std::nanf("");
  CHECK_THROWS_WITH(paper_thresholds<float>(bad, J), Catch::Contains("not finite"));
  bad = w;
  bad[0].clear();
  CHECK_THROWS_WITH(paper_thresholds<float>(bad, J), Catch::Contains("no training windows"));
  // One window per motion: zero deviation, sigma falls back to 1.
  const auto t4 = paper_thresholds<float>({{w[0][0]}, {w[1][0]}}, J);
  CHECK(t4.tau_p[0] == 0.0f);
  CHECK(t4.sigma_p == 1.0f);
}

TEST_CASE("StillnessGate: planted feet pass, stepping feet fail, off reports all still", "[recognition][gate]") {
  PaperFeatures<float> pf;
  const JointMask feet = (1u << kLeftFoot) | (1u << kRightFoot);
  StillnessGate gate(pf, feet, 0.10);
  FeatureWindow w(8);
  CHECK((gate.still(w) & feet) == 0);  // empty window: nothing tracked, nothing still
  std::mt19937 rng(1u);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int t = 0; t < 8; ++t) {
    TrackerFrame f;
    f.time = t / 30.0;
    for (int j = 0; j < 15; ++j) {
      f.position[std::size_t(j)] = Eigen::Vector3d(0.1 * j, 0.0, 0.0);
      f.confidence[std::size_t(j)] = 1.0f;
    }
    f.position[kLeftFoot] += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));  // planted + 1 cm noise
    f.position[kRightFoot] += Eigen::Vector3d(0.0, 0.0, 3.0 * f.time);              // stepping at 3 m/s
    f.position[kHead] += Eigen::Vector3d(0.0, -0.4 * t / 7.0, 0.0);                 // stooping does not matter
    w.push(f);
  }
  const JointMask s = gate.still(w);
  CHECK((s & (1u << kLeftFoot)) != 0);
  CHECK((s & (1u << kRightFoot)) == 0);
  CHECK((s & (1u << kHead)) != 0);  // not watched: reported still
  StillnessGate off(pf, feet, 0.10, false);
  CHECK(off.still(w) == kAllJoints);
  CHECK_THROWS_AS(StillnessGate(pf, feet, -1.0), Error);
}
