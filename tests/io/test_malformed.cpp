// Malformed input: a table of broken ASF, AMC, BVH and clip-index files, each rejected with a
// puppetry::Error that names the file and the line and says what was expected; plus truncated
// and mutated files that must either parse to valid clips or throw puppetry::Error (never crash).
#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/bvh/bvh.hpp>

#include "io_samples.hpp"

#include <catch2/catch.hpp>

#include "test_text.hpp"

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace puppetry;
using namespace puppetry_test;
namespace fs = std::filesystem;

namespace {

std::string cut(const std::string& s, const std::string& from, const std::string& to) {
  const auto a = s.find(from);
  const auto b = to.empty() ? s.size() : s.find(to, a);
  if (a == std::string::npos || b == std::string::npos) FAIL("test table: cut markers not found");
  return s.substr(0, a) + s.substr(b);
}

/// 1-based line of the first occurrence of `at`; `at` empty: the last non-empty line.
int line_of(const std::string& s, const std::string& at) {
  if (at.empty()) {
    int n = 0, last = 1;
    std::istringstream in(s);
    std::string l;
    while (std::getline(in, l)) {
      ++n;
      if (l.find_first_not_of(" \t\r") != std::string::npos) last = n;
    }
    return last;
  }
  const auto p = s.find(at);
  if (p == std::string::npos) return -1000;
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<long>(p), '\n'));
}

enum Kind { ASF, AMC, BVH, INDEX };

struct Case {
  Kind kind;
  const char* what;
  std::string text;
  std::string at;  // text on the expected line ("" = last non-empty line)
  int line;        // expected line when > 0 (overrides `at`); added to line_of(at) when < 0
  const char* fragment;
};

std::string run(const Case& c, const std::string& name) {
  try {
    switch (c.kind) {
      case ASF: asf::parse_asf_text(c.text, name); break;
      case AMC: {
        const asf::Asf a = asf::parse_asf_text(io_samples::kAsf, "good.asf");
        asf::parse_amc_values(a, c.text, name);
        break;
      }
      case BVH: bvh::parse_bvh_text(c.text, name); break;
      case INDEX: asf::read_clip_index(name); break;
    }
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT A puppetry::Error: ") + e.what();
  }
  return "NO ERROR";
}

}  // namespace

TEST_CASE("malformed input table: every file rejected with file, line and what was expected", "[io][malformed]") {
  const std::string& A = io_samples::kAsf;
  const std::string& M = io_samples::kAmc;
  const std::string& B = io_samples::kBvh;
  std::vector<Case> cases = {
      // ---- ASF
      {ASF, "empty file", "", "", 1, "empty file"},
      {ASF, "only comments", "# nothing here\n\n   \n", "", 1, "empty file"},
      {ASF, "not an ASF at all (a BVH)", B, "", 1, "not an ASF file"},
      {ASF, "missing :bonedata", cut(A, ":bonedata", ":hierarchy"), ":hierarchy", 0, "missing ':bonedata'"},
      {ASF, "missing :root", cut(A, ":root", ":bonedata"), "", 0, "missing ':root'"},
      {ASF, "missing :hierarchy", cut(A, ":hierarchy", ""), "", 0, "missing ':hierarchy'"},
      {ASF, "hierarchy names a bone not in :bonedata", replace_once(A, "    a b\n", "    a b x\n"), "    a b x", 0,
       "bone 'x' in :hierarchy is not defined in :bonedata"},
      {ASF, "bone unknown to :hierarchy", replace_once(A, "root a c\n", "root a\n"), "id 3", -1, "'c' is not attached"},
      {ASF, "cycle", replace_once(replace_once(A, "root a c\n", "root c\n"), "    a b\n", "    a b\n    b a\n"), "    b a", 0, "cycle"},
      {ASF, "two parents", replace_once(A, "    a b\n", "    a b\n    c b\n"), "    c b", 0, "two parents"},
      {ASF, "root as a child", replace_once(A, "    a b\n", "    a root\n"), "    a root", 0, "'root' cannot be a child"},
      {ASF, "limits fewer than dofs", replace_once(A, "           (-20.0 20.0)\n", ""), "limits (-10.0 10.0)", 0,
       "expected 2 limit pairs"},
      {ASF, "non-numeric length", replace_once(A, "length 5", "length five"), "length five", 0, "expected a number for length"},
      {ASF, "NaN direction", replace_once(A, "direction 0 0 1", "direction 0 nan 1"), "direction 0 nan 1", 0, "expected a number"},
      {ASF, "direction with 2 numbers", replace_once(A, "direction 1 0 0", "direction 1 0"), "direction 1 0", 0,
       "expected 3 values for direction"},
      {ASF, "unknown dof", replace_once(A, "dof rz rx", "dof rz rw"), "dof rz rw", 0, "expected a dof"},
      {ASF, "repeated dof", replace_once(A, "dof rz rx", "dof rz rz"), "dof rz rz", 0, "repeated"},
      {ASF, "bone without end", replace_once(A, "     axis 0 0 0 XYZ\n  end\n:hierarchy", "     axis 0 0 0 XYZ\n:hierarchy"),
       ":hierarchy", 0, "expected 'end'"},
      {ASF, "bad angle unit", replace_once(A, "angle deg", "angle grad"), "angle grad", 0, "'deg' or 'rad'"},
      {ASF, "zero length unit", replace_once(A, "length 1.0", "length 0"), "length 0", 0, "positive length unit"},
      {ASF, "bad axis order", replace_once(A, "axis 0 0 90  XYZ", "axis 0 0 90 XXY"), "axis 0 0 90 XXY", 0, "rotation order"},
      {ASF, "repeated bone name", replace_once(A, "name c", "name a"), "id 3", -1, "repeated"},
      {ASF, "unknown bone keyword", replace_once(A, "     id 2", "     idx 2"), "idx 2", 0, "unknown bone keyword"},
      {ASF, "unknown root keyword", replace_once(A, "   axis XYZ\n", "   axes XYZ\n"), "axes XYZ", 0, "unknown :root keyword"},
      {ASF, "bad root channel", replace_once(A, "order TX TY TZ RX RY RZ", "order TX TY TW RX RY RZ"), "order TX", 0,
       "expected a root channel"},
      {ASF, "text before any section", "hello world\n" + A, "", 1, "not an ASF file"},
      {ASF, "binary data", std::string(":version\n\0\x01\x02", 12), "", 1, "NUL"},
      // ---- AMC (for the skeleton io_samples::kAsf)
      {AMC, "empty file", "", "", 1, "empty file"},
      {AMC, "not an AMC at all (an ASF)", A, "mass 1.0", 0, "expected a frame number"},
      {AMC, "no frames", ":FULLY-SPECIFIED\n:DEGREES\n", "", 0, "no frames"},
      {AMC, "dof count mismatch", replace_once(M, "a 90\n", "a 90 1\n"), "a 90 1", 0, "has 2 values, expected 1"},
      {AMC, "truncated frame", replace_once(M, "b -30 0\n", ""), "a 45", 0, "truncated frame 2"},
      {AMC, "truncated line", replace_once(M, "b -30 0\n", "b -30"), "b -30", 0, "has 1 values, expected 2"},
      {AMC, "non-numeric value", replace_once(M, "b 30 40", "b 30 forty"), "b 30 forty", 0, "expected a finite number"},
      {AMC, "NaN value", replace_once(M, "a 45", "a nan"), "a nan", 0, "expected a finite number"},
      {AMC, "overflowing value", replace_once(M, "a 90\n", "a 1e999\n"), "a 1e999", 0, "expected a finite number"},
      {AMC, "unknown bone", replace_once(M, "b 30 40", "z 30 40"), "z 30 40", 0, "not in the skeleton"},
      {AMC, "bone twice in a frame", replace_once(M, "b 30 40\n", "b 30 40\nb 1 2\n"), "b 1 2", 0, "appears twice"},
      {AMC, "frame number gap", replace_once(M, "2\nroot 1.5", "3\nroot 1.5"), "3\nroot 1.5", 0, "expected frame number 2"},
      {AMC, "binary data", std::string("1\nroot \0\0\0", 10), "", 2, "NUL"},
      // ---- BVH
      {BVH, "empty file", "", "", 1, "empty file"},
      {BVH, "not a BVH at all (an ASF)", A, "", 1, "not a BVH file"},
      {BVH, "missing closing brace", replace_once(B, "\t}\n}\nMOTION", "\t}\nMOTION"), "MOTION", 0, "missing '}'"},
      {BVH, "missing MOTION", cut(B, "MOTION", ""), "", 0, "missing MOTION"},
      {BVH, "truncated motion", replace_once(B, "20 91 5 90 0 0 0 0 45 -5\n", ""), "10 90 0", 0, "truncated"},
      {BVH, "value count mismatch", replace_once(B, "0 0 45 -5", "0 0 45"), "20 91 5", 0, "has 9 values, expected 10"},
      {BVH, "NaN in motion", replace_once(B, "0 0 45 -5", "0 0 45 nan"), "20 91 5", 0, "expected a finite number"},
      {BVH, "more frames than declared", replace_once(B, "Frames: 2", "Frames: 1"), "20 91 5", 0, "more frames"},
      {BVH, "bad channel name", replace_once(B, "CHANNELS 1 Xrotation", "CHANNELS 1 Xrot"), "CHANNELS 1 Xrot", 0,
       "expected a channel name"},
      {BVH, "channel count mismatch", replace_once(B, "CHANNELS 1 Xrotation", "CHANNELS 2 Xrotation"), "CHANNELS 2", 0,
       "lists only 1"},
      {BVH, "non-numeric OFFSET", replace_once(B, "OFFSET 0 50 0", "OFFSET 0 fifty 0"), "OFFSET 0 fifty", 0,
       "expected a number in OFFSET"},
      {BVH, "zero frame time", replace_once(B, "Frame Time: 0.0333333", "Frame Time: 0"), "Frame Time", 0, "positive frame time"},
      {BVH, "JOINT before ROOT", replace_once(B, "ROOT Hips", "JOINT Hips"), "JOINT Hips", 0, "expected ROOT"},
      {BVH, "repeated joint name", replace_once(B, "JOINT LeftUpLeg", "JOINT Spine"), "JOINT Spine\n\t{\n\t\tOFFSET 10", 0,
       "repeated"},
      {BVH, "garbage in hierarchy", replace_once(B, "\t\tOFFSET 0 10 0\n", "\t\tOFFSET 0 10 0\n\t\tSCALE 2\n"), "SCALE 2", 0,
       "expected ROOT, JOINT"},
      {BVH, "bad Frames line", replace_once(B, "Frames: 2", "Frames: two"), "Frames: two", 0, "expected 'Frames: <count>'"},
  };

  // Clip-index cases need real files on disk (paths are checked).
  const fs::path dir = fs::temp_directory_path() / "puppetry_test_malformed_index";
  fs::remove_all(dir);
  fs::create_directories(dir / "s");
  std::ofstream(dir / "s" / "s_01.amc") << "\n";
  std::ofstream(dir / "s" / "s.asf") << "\n";
  const std::string hdr = "file\tsubject\ttrial\tclass\tframes\tfps\tsegments\n";
  std::vector<std::pair<std::string, Case>> index_cases = {
      {"missing_column.tsv", {INDEX, "missing column", "file\tclass\n", "", 1, "missing: frames"}},
      {"bad_frames.tsv", {INDEX, "non-numeric frames", hdr + "s/s_01.amc\ts\t01\twalk\tabc\t120\t\n", "s/s_01", 0, "positive integer"}},
      {"bad_segment.tsv", {INDEX, "segment out of range", hdr + "s/s_01.amc\ts\t01\twalk\t100\t120\twalk:1-500\n", "s/s_01", 0,
                           "outside frames"}},
      {"bad_segment_syntax.tsv", {INDEX, "segment syntax", hdr + "s/s_01.amc\ts\t01\twalk\t100\t120\twalk1-5\n", "s/s_01", 0,
                                  "class:first-last"}},
      {"missing_clip.tsv", {INDEX, "missing clip file", hdr + "s/s_01.amc\ts\t01\twalk\t100\t120\t\ns/s_02.amc\ts\t02\twalk\t10\t120\t\n",
                            "s/s_02", 0, "clip file not found"}},
      {"missing_asf.tsv", {INDEX, "missing skeleton file", hdr + "s/s_01.amc\tt\t01\twalk\t100\t120\t\n", "s/s_01", 0,
                           "skeleton file not found"}},
      {"extra_fields.tsv", {INDEX, "too many fields", hdr + "s/s_01.amc\ts\t01\twalk\t100\t120\t\tx\ty\n", "s/s_01", 0, "fields"}},
      {"bad_fps.tsv", {INDEX, "bad fps", hdr + "s/s_01.amc\ts\t01\twalk\t100\t-5\t\n", "s/s_01", 0, "'fps'"}},
      {"empty.tsv", {INDEX, "empty index", "", "", 1, "empty clip index"}},
  };
  int count = 0;
  for (const Case& c : cases) {
    const std::string name = std::string("bad_") + (c.kind == ASF ? "asf" : c.kind == AMC ? "amc" : "bvh") + ".file";
    const int line = c.line > 0 ? c.line : line_of(c.text, c.at) + c.line;
    const std::string msg = run(c, name);
    INFO(c.what << " -> " << msg);
    CHECK(msg.rfind(name + ":" + std::to_string(line) + ": ", 0) == 0);
    CHECK(msg.find(c.fragment) != std::string::npos);
    ++count;
  }
  for (const auto& [file, c] : index_cases) {
    const std::string path = (dir / file).string();
    std::ofstream(path, std::ios::binary) << c.text;
    const int line = c.line > 0 ? c.line : line_of(c.text, c.at) + c.line;
    const std::string msg = run(c, path);
    INFO(c.what << " -> " << msg);
    CHECK(msg.rfind(path + ":" + std::to_string(line) + ": ", 0) == 0);
    CHECK(msg.find(c.fragment) != std::string::npos);
    ++count;
  }
  CHECK_THROWS_WITH(asf::read_clip_index((dir / "nope.tsv").string()), Catch::Contains("nope.tsv") && Catch::Contains("cannot open"));
  fs::remove_all(dir);
  CHECK(count >= 15);
  WARN("malformed inputs checked: " << count);
}

TEST_CASE("malformed authored files under tests/io/malformed are rejected with file:line", "[io][malformed]") {
  const fs::path dir = fs::path(PUPPETRY_SOURCE_DIR) / "tests" / "io" / "malformed";
  REQUIRE(fs::is_directory(dir));
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string p = e.path().string();
    const std::string ext = e.path().extension().string();
    std::string msg = "NO ERROR";
    try {
      if (ext == ".asf") asf::read_asf(p);
      else if (ext == ".bvh") bvh::read_bvh(p);
      else if (ext == ".amc") asf::read_amc(asf::parse_asf_text(io_samples::kAsf, "good.asf"), p);
      else continue;
    } catch (const Error& err) {
      msg = err.what();
    }
    INFO(p << " -> " << msg);
    CHECK(msg.rfind(p + ":", 0) == 0);
    ++n;
  }
  CHECK(n >= 3);
}

TEST_CASE("truncated and mutated files parse to valid clips or throw puppetry::Error", "[io][malformed]") {
  const asf::Asf good = asf::parse_asf_text(io_samples::kAsf, "good.asf");
  auto check_one = [&](Kind kind, const std::string& text) {
    try {
      if (kind == ASF) {
        const asf::Asf a = asf::parse_asf_text(text, "t.asf");
        a.skeleton.validate();
      } else if (kind == AMC) {
        const asf::AmcMotion m = asf::parse_amc_values(good, text, "t.amc");
        const Clip c = asf::to_clip(good, m, 120, "t");
        c.validate();
      } else {
        const Clip c = bvh::parse_bvh_text(text, "t.bvh").clip;
        c.validate();
      }
    } catch (const Error& e) {
      const std::string w = e.what();
      if (w.find(":") == std::string::npos) FAIL("error without a location: " << w);
    } catch (const std::exception& e) {
      FAIL("not a puppetry::Error: " << e.what());
    }
  };
  std::mt19937 rng(1234);
  int tried = 0;
  for (auto [kind, src] : {std::pair<Kind, std::string>{ASF, io_samples::kAsf}, {AMC, io_samples::kAmc}, {BVH, io_samples::kBvh}}) {
    for (std::size_t n = 0; n <= src.size(); ++n, ++tried) check_one(kind, src.substr(0, n));
    static const char kJunk[] = "\0\n\r\t (){}:#-+.e0123456789xyzXYZ";
    const std::string junk(kJunk, sizeof kJunk - 1);
    for (int k = 0; k < 1500; ++k, ++tried) {
      std::string s = src;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        const std::size_t p = rng() % s.size();
        switch (rng() % 3) {
          case 0: s[p] = junk[rng() % junk.size()]; break;
          case 1: s.erase(p, 1 + rng() % 8); break;
          default: s.insert(p, 1, junk[rng() % junk.size()]); break;
        }
        if (s.empty()) s = "x";
      }
      check_one(kind, s);
    }
  }
  CHECK(tried > 5000);
}
