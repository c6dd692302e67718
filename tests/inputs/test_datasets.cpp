#include <adapters/datasets/datasets.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <test_data.hpp>

#include <catch2/catch.hpp>

#include "test_text.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace puppetry;
using namespace puppetry_test;
using namespace puppetry::datasets;
namespace fs = std::filesystem;

namespace {
// Rows of a README markdown table whose first cell names a file ending in `suffix`.
std::vector<std::vector<std::string>> readme_rows(const fs::path& readme, const std::string& suffix) {
  std::ifstream in(readme);
  std::vector<std::vector<std::string>> rows;
  std::string s;
  while (std::getline(in, s)) {
    if (s.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(s.substr(1));
    std::string c;
    while (std::getline(ss, c, '|')) {
      const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
    }
    if (!cells.empty() && cells[0].size() > suffix.size() &&
        cells[0].compare(cells[0].size() - suffix.size(), suffix.size(), suffix) == 0)
      rows.push_back(cells);
  }
  return rows;
}

bool all_finite(const DatasetFrames& d) {
  for (const auto& f : d.frames) {
    if (!std::isfinite(f.time)) return false;
    for (int j = 0; j < f.joint_count; ++j)
      if (!f.position[j].allFinite() || !std::isfinite(f.confidence[j])) return false;
  }
  return true;
}

std::string ut_line(int id, double x = 0.1) {
  std::string s = std::to_string(id);
  for (int k = 0; k < 60; ++k) s += " " + std::to_string(x + k * 0.01);
  return s + "\n";
}
}  // namespace

TEST_CASE("every UTKinect file reads with the README's line, id and duplicate counts", "[inputs][datasets][data]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  const auto rows = readme_rows(dir / "utkinect_action3d" / "README.md", ".txt");
  REQUIRE(rows.size() == 7);
  for (const auto& r : rows) {
    INFO(r[0]);
    const auto d = read_utkinect((dir / "utkinect_action3d" / r[0]).string());
    const int lines = std::stoi(r[2]);
    const int first = std::stoi(r[3].substr(0, r[3].find('-'))), last = std::stoi(r[3].substr(r[3].find('-') + 1));
    const int dups = std::stoi(r[4]);
    CHECK(d.lines == lines);
    CHECK(d.duplicates == dups);
    CHECK(static_cast<int>(d.size()) == lines - dups);  // duplicates merged
    CHECK(d.frame_ids.front() == first);
    CHECK(d.frame_ids.back() == last);
    CHECK(d.frames.front().time == Approx(first / 30.0));
    CHECK(all_finite(d));
    for (std::size_t k = 1; k < d.size(); ++k) REQUIRE(d.frame_ids[k] > d.frame_ids[k - 1]);
    // world convention: head above the hips, the performer's left (ShoulderLeft) at larger x
    // than the right when facing the sensor, the performer in front of the sensor (-Z)
    const auto& f = d.frames[d.size() / 2];
    CHECK(f.position[3].y() > f.position[0].y());
    CHECK(f.position[4].x() > f.position[8].x());
    CHECK(f.position[0].z() < -1.0);
    FrameSequence seq = d.sequence();
    MappedSource<FrameSequence> mapped(seq);
    TrackerFrame t;
    REQUIRE(mapped.next(t));
    CHECK(t.all_tracked());
  }
}

TEST_CASE("UTKinect duplicated ids are merged, or kept first/last by option", "[inputs][datasets]") {
  const auto path = write_text("dup.txt", ut_line(10, 0.1) + ut_line(10, 0.3) + ut_line(12, 0.5) + ut_line(12, 0.6) + ut_line(12, 0.8) + ut_line(15, 1.0));
  UtkinectOptions o;
  o.coordinates = Coordinates::kCamera;
  auto d = read_utkinect(path, o);
  REQUIRE(d.size() == 3);
  CHECK(d.duplicates == 3);
  CHECK(d.frame_ids == std::vector<int>{10, 12, 15});
  CHECK(d.frames[0].position[0].x() == Approx(0.2));
  CHECK(d.frames[1].position[0].x() == Approx((0.5 + 0.6 + 0.8) / 3));
  CHECK(d.frames[1].time == Approx(12 / 30.0));
  o.duplicates = UtkinectOptions::Duplicates::kKeepFirst;
  CHECK(read_utkinect(path, o).frames[1].position[0].x() == Approx(0.5));
  o.duplicates = UtkinectOptions::Duplicates::kKeepLast;
  CHECK(read_utkinect(path, o).frames[1].position[0].x() == Approx(0.8));
  o.coordinates = Coordinates::kWorld;
  CHECK(read_utkinect(path, o).frames[2].position[0].x() == Approx(-1.0));
}

TEST_CASE("every MSR Action3D file reads with the README's frame count", "[inputs][datasets][data]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  const auto rows = readme_rows(dir / "msr_action3d" / "README.md", ".txt");
  REQUIRE(rows.size() == 54);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "msr_action3d"))
    if (e.path().extension() == ".txt") ++files;
  CHECK(files == 54);
  for (const auto& r : rows) {
    INFO(r[0]);
    const auto d = read_msr_action3d((dir / "msr_action3d" / r[0]).string());
    CHECK(static_cast<int>(d.size()) == std::stoi(r[4]));
    CHECK(all_finite(d));
    CHECK(d.frames.back().time == Approx((d.size() - 1) / 15.0));
    const auto& f = d.frames[0];
    CHECK(f.position[19].y() > f.position[6].y());  // head above hip centre
    CHECK(f.position[0].x() > f.position[1].x());   // left shoulder at +X
    FrameSequence seq = d.sequence();
    MappedSource<FrameSequence> mapped(seq);
    TrackerFrame t;
    REQUIRE(mapped.next(t));
    CHECK(t.all_tracked());  // inferred joints keep a small confidence
  }
}

TEST_CASE("MIMICRY.tsv rows resolve to labelled frame ranges", "[inputs][datasets][data]") {
  const auto dir = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(dir, "Kinect recordings");
  MimicryIndex idx((dir / "MIMICRY.tsv").string());
  REQUIRE(idx.rows().size() == 124);
  std::map<std::string, int> per_class;
  for (const auto& r : idx.rows()) {
    INFO(r.file << " " << r.cls << " line " << r.line);
    const auto d = idx.labelled(r);
    CHECK(d.size() >= 2);
    CHECK(d.frame_ids.front() >= r.first);
    CHECK(d.frame_ids.back() <= r.last);
    if (r.format == "msr-action3d") CHECK(static_cast<int>(d.size()) == r.last - r.first + 1);
    per_class[r.cls] += static_cast<int>(d.size());
  }
  CHECK(per_class.at("run_forward") > 500);
  CHECK(per_class.at("walk_forward") > 100);
  CHECK(!idx.rows().front().action.empty());
}

TEST_CASE("malformed dataset files give errors naming file and line", "[inputs][datasets]") {
  std::string ut = ut_line(5) + ut_line(7);
  std::string bad = ut_line(9);
  bad.pop_back();
  bad += " 0.5\n";
  auto p = write_text("ut_count.txt", ut + bad);
  CHECK_THROWS_WITH(read_utkinect(p), Catch::Contains(p + ":3:") && Catch::Contains("expected 61 numbers"));
  std::string nn = ut_line(9);
  nn.replace(nn.find(' ') + 1, 3, "abc");
  p = write_text("ut_nonnum.txt", ut + "\n" + nn);
  CHECK_THROWS_WITH(read_utkinect(p), Catch::Contains(p + ":4:") && Catch::Contains("not a number"));
  p = write_text("ut_back.txt", ut + ut_line(6));
  CHECK_THROWS_WITH(read_utkinect(p), Catch::Contains(p + ":3:") && Catch::Contains("below the previous id"));
  p = write_text("ut_nan.txt", ut + "9" + std::string(" nan") + ut_line(0).substr(ut_line(0).find(' ') + 9));
  CHECK_THROWS_WITH(read_utkinect(p), Catch::Contains(p + ":3:"));
  CHECK_THROWS_WITH(read_utkinect("/nonexistent/joints.txt"), Catch::Contains("/nonexistent/joints.txt"));

  std::string msr;
  for (int k = 0; k < 25; ++k) msr += "0.1 0.2 2.5 1.000000\n";
  p = write_text("msr_incomplete.txt", msr);
  CHECK_THROWS_WITH(read_msr_action3d(p), Catch::Contains(p + ":25:") && Catch::Contains("multiple of 20"));
  p = write_text("msr_cols.txt", "0.1 0.2 2.5 1\n0.1 0.2 2.5\n");
  CHECK_THROWS_WITH(read_msr_action3d(p), Catch::Contains(p + ":2:") && Catch::Contains("expected 4 numbers"));
  p = write_text("msr_conf.txt", "0.1 0.2 2.5 1\n0.1 0.2 2.5 1.5\n");
  CHECK_THROWS_WITH(read_msr_action3d(p), Catch::Contains(p + ":2:") && Catch::Contains("outside [0,1]"));

  const std::string head = "file\tformat\tsubject\tclass\tfirst\tlast\taction\tnote\n";
  p = write_text("mim_int.tsv", head + "a.txt\tutkinect\ts01\twalk_forward\t10\tx\twalk\t\n");
  CHECK_THROWS_WITH(read_mimicry(p), Catch::Contains(p + ":2:") && Catch::Contains("not an integer"));
  p = write_text("mim_fmt.tsv", head + "a.txt\tutkinect\ts01\twalk_forward\t10\t20\t\t\nb.txt\tbvh\ts01\tidle\t1\t2\t\t\n");
  CHECK_THROWS_WITH(read_mimicry(p), Catch::Contains(p + ":3:") && Catch::Contains("unknown format"));
  p = write_text("mim_cols.tsv", head + "a.txt\tutkinect\ts01\n");
  CHECK_THROWS_WITH(read_mimicry(p), Catch::Contains(p + ":2:") && Catch::Contains("6 tab-separated"));
  p = write_text("mim_missing.tsv", head + "nothere.txt\tutkinect\ts01\twalk_forward\t10\t20\t\t\n");
  MimicryIndex idx(p);
  CHECK_THROWS_WITH(idx.labelled(idx.rows()[0]), Catch::Contains(p + ":2:") && Catch::Contains("nothere.txt"));
}
