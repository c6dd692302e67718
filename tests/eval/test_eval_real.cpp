// puppetry-eval on the real CMU clips (skipped without ../shared/data/cmu): bounded versions of
// the issue-3 targets (subject-LOO at 512 ms, segment-LOO, paper mode, DM on database motions,
// hybrid windows), train/test on two index files, and bad inputs.
#include <catch2/catch.hpp>

#include <eval/evaluation.hpp>
#include <puppetry/io/labels_json.hpp>

#include "test_data.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace puppetry;
namespace fs = std::filesystem;

namespace {

/// The CMU clips, loaded once per test run.
eval::LoadedData& cmu() {
  static eval::LoadedData data = [] {
    eval::LoadedData d;
    eval::add_index(d, (puppetry_test::cmu_dir() / "INDEX.tsv").string(), true, true, false);
    return d;
  }();
  return data;
}

/// Under the sanitizers (PUPPETRY_SANITIZE: the ASan+UBSan tree of `make test`) the three largest
/// evaluations below run on about a quarter of their volume (one replaced part of four, 30 folds):
/// the same code paths, checked for memory errors and undefined behaviour, in a quarter of the time
/// (they were 227 s of that tree's run). Their figures' floors are checked by the Release run of
/// the same tests, on the whole volume, in the same `make test`.
#if defined(PUPPETRY_SANITIZE)
constexpr bool kFullVolume = false;
#else
constexpr bool kFullVolume = true;
#endif

/// The replaced parts the hybrid evaluations loop over.
std::vector<int> hybrid_parts() {
  if (kFullVolume) return {kBodyLeftArm, kBodyRightArm, kBodyLeftLeg, kBodyRightLeg};
  return {kBodyRightArm};
}

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("puppetry_test_eval_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// A small index in `dir` naming real CMU clips by paths relative to it.
void write_index(const fs::path& dir, const std::vector<std::string>& rows_of_cmu_index) {
  std::ifstream in(puppetry_test::cmu_dir() / "INDEX.tsv");
  std::string header, line;
  std::getline(in, header);
  std::ofstream out(dir / "INDEX.tsv");
  out << header << "\n";
  const std::string rel = fs::relative(puppetry_test::cmu_dir(), dir).string();
  while (std::getline(in, line)) {
    const std::string file = line.substr(0, line.find('\t'));
    for (const auto& r : rows_of_cmu_index)
      if (file == r) out << rel << "/" << line << "\n";
  }
}

}  // namespace

TEST_CASE("eval: subject-LOO at 512 ms, default recogniser (target >= 90 % on trained classes)", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  for (const auto& c : cmu().db.clips) CHECK(c.in_place);  // mocap: mimicked in place (no root travel feature)
  eval::Options opt;
  opt.protocol = eval::Protocol::SubjectLoo;
  opt.progress = false;
  const eval::Scores s = eval::evaluate(cmu(), opt);
  WARN("subject-LOO 512 ms: trained-class " << 100 * s.trained_accuracy() << " %, all-class " << 100 * s.accuracy()
       << " %, mean per-class " << 100 * s.mean_class_accuracy() << " %, DM " << 100 * s.dm_share() << " %, windows " << s.windows);
  CHECK(s.trained_accuracy() >= 0.90);
  CHECK(s.dm_share() < 0.05);  // DM on real clips of database motions
  // run_left / run_right come from subject 16 only: no training data when 16 is held out
  CHECK(std::find(s.untrained_classes.begin(), s.untrained_classes.end(), "run_left") != s.untrained_classes.end());
  const auto single = eval::single_source_classes(cmu(), true);
  CHECK(std::find(single.begin(), single.end(), "run_right") != single.end());
}

TEST_CASE("eval: segment-LOO (the paper's protocol), default recogniser >= 95.5 %", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  eval::Options opt;
  opt.protocol = eval::Protocol::SegmentLoo;
  opt.progress = false;
  if (!kFullVolume) opt.max_folds = 30;
  const eval::Scores s = eval::evaluate(cmu(), opt);
  WARN("segment-LOO 512 ms: " << 100 * s.accuracy() << " % over " << s.windows << " held-out segments, DM " << 100 * s.dm_share() << " %");
  if (!kFullVolume) {
    CHECK(s.windows > 0);
    WARN("sanitizer run: 30 folds, the floors are checked by the Release run");
    return;
  }
  CHECK(s.accuracy() >= 0.955);
  CHECK(s.dm_share() < 0.05);
  CHECK(s.windows > 100);
}

TEST_CASE("eval: paper mode, exhaustive and mask search give the same confusion matrix", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  eval::Options opt;
  opt.method = eval::Method::Paper;
  opt.protocol = eval::Protocol::SegmentLoo;
  opt.config.window_ms = 256;
  opt.labels = read_labels_json((puppetry_test::source_dir() / "data/labels/paper.json").string());
  opt.progress = false;
  const eval::Scores ex = eval::evaluate(cmu(), opt);
  opt.paper_mask_search = true;
  const eval::Scores mask = eval::evaluate(cmu(), opt);
  CHECK(ex.confusion == mask.confusion);
  CHECK(CombinationTable(opt.labels.active_masks()).size() == 472);
  WARN("paper mode segment-LOO 256 ms: " << 100 * ex.accuracy() << " % (paper: 95.5 %), DM " << 100 * ex.dm_share() << " %");
  CHECK(ex.accuracy() > 0.3);
  CHECK(ex.accuracy() < 0.8);
}

TEST_CASE("eval: windows outside the database (other segments) get DM or HC more often than database motions", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  eval::Options opt;
  opt.protocol = eval::Protocol::SubjectLoo;
  opt.progress = false;
  const eval::Scores s = eval::evaluate(cmu(), opt);
  REQUIRE(s.negatives > 20);
  const double neg = double(s.negatives_dm + s.negatives_hc) / s.negatives;
  const double pos = double(s.dm + s.hc) / s.windows;
  WARN("DM or HC: " << 100 * neg << " % of " << s.negatives << " windows in `other` segments, " << 100 * pos
       << " % of database-motion windows");
  CHECK(neg > pos);
}

TEST_CASE("eval: hybrid windows from real clips, whole-window part rule (the first release's, performer path's)", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  RecogniserConfig cfg;
  cfg.whole_window_parts();
  long n = 0, hc = 0;
  for (int part : hybrid_parts()) {
    const eval::HybridScores h = eval::evaluate_hybrid(cmu(), cfg, part, 40);
    WARN(body_part_name(part) << ": HC with that part " << 100 * h.hc_share() << " % of " << h.windows << " hybrid windows (only that part "
         << 100.0 * h.exactly_part / std::max(1L, h.windows) << " %, DM " << 100.0 * h.dm / std::max(1L, h.windows) << " %)");
    n += h.windows;
    hc += h.hc_with_part;
    CHECK(h.windows >= 30);
  }
  // measured 72.2 % (puppetry-eval --hybrid 60 --part-subwindows 1 --part-pool 0 --percentile 0.9):
  // below issue 3's 80 %, which the default sub-window rule reaches (next test)
  if (kFullVolume) CHECK(double(hc) / n >= 0.60);
}

namespace {
/// The default part rule (RecogniserConfig{}): parts compared over 5 sub-windows, candidates
/// chosen by the rest of the body among the motion's 32 nearest windows, HC threshold at the 75th
/// percentile (README "Reproducing the paper", DM and HC on real data).
RecogniserConfig part_rule_config() {
  RecogniserConfig cfg;
  REQUIRE(cfg.part_subwindows == 5);
  REQUIRE(cfg.part_pool == 32);
  REQUIRE(cfg.percentile == 0.75);
  return cfg;
}
}  // namespace

TEST_CASE("eval: default part rule, hybrid windows from real clips give HC with the replaced part (issue 3: >= 80 %)", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const RecogniserConfig cfg = part_rule_config();
  long n = 0, hc = 0, nd = 0, hcd = 0, hc_host = 0;
  for (int part : hybrid_parts()) {
    const eval::HybridScores h = eval::evaluate_hybrid(cmu(), cfg, part, 60);  // = puppetry-eval --hybrid 60
    hc_host += h.host_hc_with_part;
    WARN(body_part_name(part) << " (part rule): HC with that part " << 100 * h.hc_share() << " % of " << h.windows << ", distinct "
         << 100 * h.distinct_hc_share() << " % of " << h.distinct << ", DM " << 100.0 * h.dm / std::max(1L, h.windows) << " %");
    n += h.windows;
    hc += h.hc_with_part;
    nd += h.distinct;
    hcd += h.distinct_hc_with_part;
  }
  REQUIRE(nd > 0);
  WARN("part rule: HC with the replaced part " << 100.0 * hc / n << " % of " << n << " hybrids, " << 100.0 * hcd / nd << " % of " << nd
       << " distinct ones");
  // measured with the part-hypothesis vote (issue 12): 82.3 % of 288 / 85.0 % of 266 distinct, the
  // host's motion in 92.4 % of the HC-with-part windows (whole-body vote: 83.3 / 86.1 / 88.8 %);
  // issue 12's target (90 % / 95 %) is not reached: the floors are under the measured figures
  WARN("host motion among HC with the part: " << 100.0 * hc_host / std::max(1L, hc) << " %");
  if (!kFullVolume) return;  // one part under the sanitizers: the floors are the Release run's
  CHECK(double(hc) / n >= 0.80);
  CHECK(double(hcd) / nd >= 0.83);
  CHECK(double(hc_host) / std::max(1L, hc) >= 0.90);
}

TEST_CASE("eval: default part rule, DM rare on database motions, DM or HC on most windows of motions outside the database", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  eval::Options opt;
  opt.protocol = eval::Protocol::SubjectLoo;
  opt.progress = false;
  opt.config = part_rule_config();
  const eval::Scores s = eval::evaluate(cmu(), opt);
  REQUIRE(s.other_rows > 100);
  const double other = double(s.other_rows_dm + s.other_rows_hc) / s.other_rows;
  const double pos = double(s.dm + s.hc) / s.windows;
  const double neg = double(s.negatives_dm + s.negatives_hc) / std::max(1L, s.negatives);
  WARN("part rule, subject-LOO: DM " << 100 * s.dm_share() << " %, DM or HC " << 100 * pos << " % on database motions; DM or HC "
       << 100 * other << " % of " << s.other_rows << " other:... row windows, " << 100 * neg << " % of " << s.negatives
       << " `other`-segment windows; trained-class accuracy " << 100 * s.trained_accuracy() << " %");
  CHECK(s.dm_share() < 0.05);            // measured 3.2 % (whole-body vote: 3.9 %)
  CHECK(other > 0.80);                   // measured 87.1 % (DM 3.7 + HC 83.4; whole-body vote 88.2 %)
  CHECK(pos < 0.28);                     // measured 24.7 % (whole-window rule: 30.9 %)
  CHECK(neg > pos);
  CHECK(s.trained_accuracy() >= 0.913);  // measured 91.7 % (whole-body vote: 91.3 %, issue 12: not lower)
}

TEST_CASE("eval: --train A --test B with two different index files", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const fs::path a = temp_dir("train"), b = temp_dir("test");
  write_index(a, {"16/16_15.amc", "16/16_16.amc", "16/16_21.amc", "16/16_35.amc", "16/16_36.amc", "16/16_45.amc", "16/16_01.amc",
                  "16/16_02.amc", "16/16_03.amc", "16/16_04.amc", "16/16_07.amc"});
  write_index(b, {"02/02_01.amc", "02/02_03.amc", "13/13_39.amc"});
  eval::LoadedData data;
  eval::add_index(data, (a / "INDEX.tsv").string(), true, false, false);
  eval::add_index(data, (b / "INDEX.tsv").string(), false, true, false);
  REQUIRE(data.db.clips.size() == 14);
  eval::Options opt;
  opt.protocol = eval::Protocol::TrainTest;
  opt.progress = false;
  const eval::Scores s = eval::evaluate(data, opt);
  CHECK(s.folds == 1);
  CHECK(s.windows > 100);
  WARN("train on 11 clips of subject 16, test on subjects 02 and 13: " << 100 * s.accuracy() << " %");
  CHECK(s.accuracy() > 0.6);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("eval: bad inputs are clear errors", "[eval][real]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  const fs::path d = temp_dir("bad");
  // labels JSON errors
  {
    std::ofstream(d / "broken.json") << "{ \"joints\": [\"head\", ";
    CHECK_THROWS_AS(read_labels_json((d / "broken.json").string()), Error);
    std::ofstream(d / "unknown.json") << R"({"joints": ["head"], "motions": [{"name": "idle", "active": ["elbow"]}]})";
    CHECK_THROWS_WITH(read_labels_json((d / "unknown.json").string()), Catch::Contains("elbow"));
  }
  // an index row naming a missing file
  {
    write_index(d, {"16/16_15.amc"});
    std::ofstream(d / "INDEX.tsv", std::ios::app) << fs::relative(puppetry_test::cmu_dir(), d).string()
                                                  << "/16/16_99.amc\t16\t99\twalk_forward\t100\n";
    eval::LoadedData data;
    CHECK_THROWS_WITH(eval::add_index(data, (d / "INDEX.tsv").string(), true, true, false), Catch::Contains("16_99"));
  }
  // a window longer than every clip
  {
    write_index(d, {"16/16_49.amc"});
    eval::LoadedData data;
    eval::add_index(data, (d / "INDEX.tsv").string(), true, true, false);
    eval::Options opt;
    opt.progress = false;
    opt.config.window_ms = 5000;
    CHECK_THROWS_WITH(eval::evaluate(data, opt), Catch::Contains("longer than every clip"));
  }
  // NaN in a frame of a clip
  {
    eval::LoadedData data;
    write_index(d, {"16/16_49.amc"});
    eval::add_index(data, (d / "INDEX.tsv").string(), true, true, false);
    Clip c = asf::load_indexed_clip(asf::read_clip_index((d / "INDEX.tsv").string())[0]);
    c.frames[10].root.x() = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(data.db.add_clip(c, "16", "run_right", {}), Catch::Contains("frame 11"));
  }
  fs::remove_all(d);
}

TEST_CASE("eval: --mimicry adds performer-space examples to training only, the scored set is unchanged", "[eval][real][mimicry]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  PUPPETRY_REQUIRE_DATA(puppetry_test::kinect_dir(), "Kinect recordings");
  const fs::path a = temp_dir("mimicry");
  write_index(a, {"16/16_15.amc", "16/16_16.amc", "16/16_35.amc", "16/16_36.amc", "16/16_01.amc", "02/02_01.amc", "02/02_03.amc",
                  "13/13_39.amc"});
  eval::Options opt;
  opt.protocol = eval::Protocol::SubjectLoo;
  opt.progress = false;
  eval::LoadedData plain;
  eval::add_index(plain, (a / "INDEX.tsv").string(), true, true, false);
  const eval::Scores s0 = eval::evaluate(plain, opt);
  eval::LoadedData data;
  eval::add_index(data, (a / "INDEX.tsv").string(), true, true, false);
  const std::size_t cmu_clips = data.db.clips.size();
  const eval::MimicryAdded m = eval::add_mimicry(data, (puppetry_test::kinect_dir() / "MIMICRY.tsv").string(), true);
  CHECK(m.persons == 14);  // 7 UTKinect + 7 MSR Action3D subjects
  CHECK(m.clips > 50);
  CHECK(m.frames_per_class.count("run_forward"));
  CHECK(m.frames_per_class.count("walk_forward"));
  CHECK(m.frames_per_class.count("idle"));
  CHECK(m.other_rows > 50);
  CHECK(m.other_clips == 0);  // training-only: other:... rows are not added
  REQUIRE(data.clip_train.size() == data.db.clips.size());
  REQUIRE(data.clip_test.size() == data.db.clips.size());
  for (std::size_t c = cmu_clips; c < data.db.clips.size(); ++c) {
    CHECK(data.clip_test[c] == 0);
    CHECK(data.performer_clip[c] == 1);
  }
  const eval::Scores s1 = eval::evaluate(data, opt);
  WARN("subject-LOO on 8 CMU clips: training windows per fold " << s0.training_windows / std::max(1, s0.folds) << " -> "
                                                                << s1.training_windows / std::max(1, s1.folds) << " with --mimicry; accuracy "
                                                                << 100 * s0.accuracy() << " % -> " << 100 * s1.accuracy() << " %");
  CHECK(s1.folds == s0.folds);      // the mimicry persons are never held out
  CHECK(s1.windows == s0.windows);  // nor scored
  CHECK(s1.training_windows > s0.training_windows + 1000 * s0.folds);
  CHECK(s1.accuracy() > 0.3);
  // Test-only (--test-mimicry): scored, never trained on; other:... rows become the negatives.
  eval::LoadedData test;
  eval::add_index(test, (a / "INDEX.tsv").string(), true, false, false);
  eval::add_mimicry(test, (puppetry_test::kinect_dir() / "MIMICRY.tsv").string(), false);
  eval::Options tt = opt;
  tt.protocol = eval::Protocol::TrainTest;
  const eval::Scores s2 = eval::evaluate(test, tt);
  CHECK(s2.windows > 1000);
  CHECK(s2.other_rows > 1000);
  long cmu_train = 0;
  for (const auto& w : test.db.windows) cmu_train += w.label >= 0 && test.clip_train[static_cast<std::size_t>(w.clip)] ? 1 : 0;
  CHECK(s2.folds == 1);
  CHECK(s2.training_windows == cmu_train);  // the CMU clips only
  fs::remove_all(a);
}

TEST_CASE("eval: bad MIMICRY rows are file:line errors", "[eval][mimicry]") {
  const fs::path d = temp_dir("bad_mimicry");
  const std::string header = "file\tformat\tsubject\tclass\tfirst\tlast\taction\tnote\n";
  std::ofstream(d / "missing.tsv") << header << "msr_action3d/none.txt\tmsr-action3d\ts01\trun_forward\t1\t30\tjogging\t\n";
  std::ofstream(d / "class.tsv") << header << "a.txt\tutkinect\ts01\twalk_forward\t1\t30\twalk\t\n"
                                 << "a.txt\tutkinect\ts01\tskipping\t40\t90\tskip\t\n";
  std::ofstream(d / "other.tsv") << header << "a.txt\tutkinect\ts01\tother:\t1\t30\t\t\n";
  std::ofstream(d / "range.tsv") << header << "a.txt\tutkinect\ts01\tidle\t90\t30\t\t\n";
  eval::LoadedData data;
  CHECK_THROWS_WITH(eval::add_mimicry(data, (d / "missing.tsv").string(), true),
                    Catch::Contains("missing.tsv:2: file 'msr_action3d/none.txt' not found"));
  CHECK_THROWS_WITH(eval::add_mimicry(data, (d / "class.tsv").string(), true), Catch::Contains("class.tsv:3: unknown class 'skipping'"));
  CHECK_THROWS_WITH(eval::add_mimicry(data, (d / "other.tsv").string(), true), Catch::Contains("other.tsv:2:"));
  CHECK_THROWS_WITH(eval::add_mimicry(data, (d / "range.tsv").string(), true), Catch::Contains("range.tsv:2: first 90 is after last 30"));
  CHECK_THROWS_WITH(eval::add_mimicry(data, (d / "nope.tsv").string(), true), Catch::Contains("nope.tsv"));
  CHECK(data.db.clips.empty());
  fs::remove_all(d);
}

#ifdef PUPPETRY_EVAL_EXE
TEST_CASE("eval: the program's --mimicry prints what it added and keeps the JSON keys", "[eval][real][mimicry][cli]") {
  PUPPETRY_REQUIRE_DATA(puppetry_test::cmu_dir(), "CMU clips");
  PUPPETRY_REQUIRE_DATA(puppetry_test::kinect_dir(), "Kinect recordings");
  const fs::path a = temp_dir("mimicry_cli");
  write_index(a, {"16/16_15.amc", "16/16_35.amc", "16/16_01.amc", "02/02_01.amc", "13/13_39.amc"});
  const std::string base = std::string("timeout 300 \"") + PUPPETRY_EVAL_EXE + "\" --quiet --protocol subject-loo --train \"" +
                           (a / "INDEX.tsv").string() + "\"";
  const std::string mim = " --mimicry \"" + (puppetry_test::kinect_dir() / "MIMICRY.tsv").string() + "\"";
  auto run = [&](const std::string& args, const fs::path& out) {
    return std::system((base + args + " > \"" + out.string() + "\" 2> \"" + out.string() + ".err\"").c_str());
  };
  REQUIRE(run(" --json", a / "plain.json") == 0);
  REQUIRE(run(" --json" + mim, a / "mimicry.json") == 0);
  REQUIRE(run(mim, a / "mimicry.txt") == 0);
  auto slurp = [](const fs::path& p) {
    std::ifstream f(p);
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  };
  const auto j0 = nlohmann::json::parse(slurp(a / "plain.json")), j1 = nlohmann::json::parse(slurp(a / "mimicry.json"));
  for (const auto& [k, v] : j0.items()) CHECK(j1.contains(k));
  CHECK(j1["windows"] == j0["windows"]);
  REQUIRE(j1["mimicry"].size() == 1);
  CHECK(j1["mimicry"][0]["use"] == "train");
  CHECK(j1["mimicry"][0]["persons"] == 14);
  CHECK(j1["training_windows_per_fold"].get<double>() > j0["training_windows_per_fold"].get<double>() + 1000);
  CHECK(slurp(a / "mimicry.json.err").find("--mimicry") != std::string::npos);  // the report goes to stderr with --json
  const std::string text = slurp(a / "mimicry.txt");
  CHECK(text.find("14 persons") != std::string::npos);
  CHECK(text.find("training-only in every fold") != std::string::npos);
  CHECK(text.find("training windows per fold") != std::string::npos);
  // The same index for training and testing is refused.
  CHECK(run(mim + " --test-mimicry \"" + (puppetry_test::kinect_dir() / "MIMICRY.tsv").string() + "\"", a / "same.txt") != 0);
  CHECK(slurp(a / "same.txt.err").find("name the same index") != std::string::npos);
  fs::remove_all(a);
}
#endif
