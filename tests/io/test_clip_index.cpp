// Clip index reader on a hand-written index (format of ../shared/data/cmu/INDEX.tsv).
#include <adapters/asf/clip_index.hpp>

#include "io_samples.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace puppetry;
namespace fs = std::filesystem;

TEST_CASE("clip index: columns by name, segments, paths relative to the index", "[io][index]") {
  const fs::path dir = fs::temp_directory_path() / "puppetry_test_clip_index";
  fs::remove_all(dir);
  fs::create_directories(dir / "db" / "07");
  std::ofstream(dir / "db" / "07" / "07.asf") << io_samples::kAsf;
  std::ofstream(dir / "db" / "07" / "07_01.amc") << io_samples::kAmc;
  std::ofstream(dir / "db" / "07" / "07_02.amc", std::ios::binary) << "1\r\nroot 0 0 0 0 0 0\r\na 0\r\nb 0 0\r\n";
  // Columns in another order than the CMU index, an extra column, CRLF, a class with a colon.
  std::ofstream(dir / "db" / "INDEX.tsv", std::ios::binary)
      << "notes\tclass\tframes\tfile\tsubject\ttrial\tsegments\tfps\r\n"
      << "two frames\twalk_forward\t2\t07/07_01.amc\t07\t01\twalk_forward:1-1;idle:2-2\t60\r\n"
      << "\tother:kick (standing)\t1\t07/07_02.amc\t07\t02\t\t\r\n";
  const auto rows = asf::read_clip_index((dir / "db" / "INDEX.tsv").string());
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].file == "07/07_01.amc");
  CHECK(rows[0].subject == "07");
  CHECK(rows[0].trial == "01");
  CHECK(rows[0].cls == "walk_forward");
  CHECK(rows[0].frames == 2);
  CHECK(rows[0].fps == 60.0);
  REQUIRE(rows[0].segments.size() == 2);
  CHECK(rows[0].segments[1].cls == "idle");
  CHECK(rows[0].segments[1].first == 2);
  CHECK(rows[0].segments[1].last == 2);
  CHECK(fs::path(rows[0].path).is_absolute());
  CHECK(fs::equivalent(rows[0].path, dir / "db" / "07" / "07_01.amc"));
  CHECK(fs::equivalent(rows[0].asf_path, dir / "db" / "07" / "07.asf"));
  CHECK(rows[1].cls == "other:kick (standing)");
  CHECK(rows[1].fps == 120.0);  // empty fps: the CMU default
  CHECK(rows[1].segments.empty());
  CHECK(rows[1].line == 3);

  const Clip c = asf::load_indexed_clip(rows[0]);
  CHECK(c.frame_count() == 2);
  CHECK(c.fps == 60.0);
  CHECK(c.name == "07_01");
  asf::ClipLoader loader;
  CHECK(loader.load(rows[1]).frame_count() == 1);
  CHECK(&loader.skeleton(rows[0]) == &loader.skeleton(rows[1]));  // one ASF per subject

  // A frame count that disagrees with the index is an error naming both.
  asf::IndexRow wrong = rows[0];
  wrong.frames = 3;
  CHECK_THROWS_WITH(loader.load(wrong), Catch::Contains("07_01.amc") && Catch::Contains("says 3"));
  fs::remove_all(dir);
}
