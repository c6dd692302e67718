// puppetry-puppet end to end (issue 5 "Done when"): the shipped demo (no ../shared data), real
// CMU clips with the performer simulator (walk -> MC, spliced arm -> HC, body size), real Kinect
// recordings (a bounded subset; scripts/puppet-kinect-table.sh runs them all), and the error paths.
// Runs the built program, reads what it wrote.
#include "test_data.hpp"
#include "test_text.hpp"

#include <adapters/bvh/bvh.hpp>
#include <adapters/performer/teach_recording.hpp>
#include <adapters/recording/recording.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace puppetry;

namespace {

using puppetry_test::slurp;  // tests/support/test_text.hpp

using puppetry_test::fresh_dir;

using puppetry_test::q;

/// Runs the program with `args` (PUPPETRY_DATA pointed at `data`); returns the exit status and
/// leaves stdout + stderr in `log`.
int puppet(const std::string& args, const fs::path& log, const fs::path& data = {}) {
  std::string cmd = data.empty() ? "" : "PUPPETRY_DATA=" + q(data) + " ";
  cmd += "timeout 300 " + q(PUPPETRY_PUPPET_EXE) + " " + args + " > " + q(log) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

/// Share of frames with this mode (and motion, unless empty).
double share(const nlohmann::json& timeline, const std::string& mode, const std::string& motion = "",
             const std::string& part = "") {
  long n = 0, k = 0;
  for (const auto& e : timeline) {
    ++n;
    if (e["mode"] != mode || (!motion.empty() && e["motion"] != motion)) continue;
    if (!part.empty()) {
      bool has = false;
      for (const auto& p : e["user_parts"]) has = has || p == part;
      if (!has) continue;
    }
    ++k;
  }
  return n ? double(k) / n : 0.0;
}

std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"})
    if (std::system((std::string("command -v ") + name + " > /dev/null 2>&1").c_str()) == 0) return name;
  return "";
}

std::string chromium_cmd(const std::string& exe, const fs::path& profile, const std::string& what, const std::string& url,
                         const fs::path& log) {
  return "timeout 120 " + exe +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
         " --disable-component-update --disable-sync --user-data-dir=" + q(profile) +
         " --enable-logging=stderr --v=0 --window-size=1280,800 " + what + " \"" + url + "\" 2> " + q(log);
}

}  // namespace

TEST_CASE("the demo command on the shipped material: recogniser-decided DM, MC and HC, BVH, page", "[puppet][demo]") {
  const fs::path empty = fresh_dir("no-data");
  const fs::path bin = fs::path(PUPPETRY_BINARY_DIR);
  const fs::path out = bin / "demo";
  fs::remove_all(out);
  const fs::path log = fresh_dir("demo-log") / "run.log";
  // The demo command itself (scripts/run-demo.sh), without ../shared: the shipped database.
  const std::string cmd = "PUPPETRY_DATA=" + q(empty) + " timeout 300 " + q(fs::path(PUPPETRY_SOURCE_DIR) / "scripts" / "run-demo.sh") +
                          " " + q(bin) + " > " + q(log) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO(slurp(log));
  REQUIRE(rc == 0);
  CHECK(slurp(log).find("data/demo/INDEX.tsv") != std::string::npos);
  CHECK(slurp(log).find(out.string() + "/index.html") != std::string::npos);
  const auto timeline = read_json(out / "timeline.json");
  REQUIRE(timeline.size() == 1530);  // 51 s at 30 Hz
  for (const auto& e : timeline) {
    REQUIRE(e.contains("t"));
    REQUIRE(e["root"].size() == 3);
    REQUIRE(e["user_parts"].is_array());
  }
  // The three modes, as the recogniser decided them (the program never reads the truth to decide).
  CHECK(share(timeline, "MC") > 0.3);
  CHECK(share(timeline, "HC") > 0.02);
  CHECK(share(timeline, "DM") > 0.02);
  CHECK(share(timeline, "MC", "walk_forward") > 0.05);
  CHECK(share(timeline, "MC", "run_forward") > 0.05);
  CHECK(share(timeline, "MC", "idle") > 0.1);
  // Agreement with performer.tsv, per segment (printed; most frames overall).
  const auto summary = read_json(out / "summary.json");
  for (const auto& s : summary["segments"])
    WARN(s["mode"].get<std::string>() << " " << s["motion"].get<std::string>() << " " << s["t0"].get<double>() << "-"
                                      << s["t1"].get<double>() << " s: " << 100 * s["agree"].get<double>() << " %");
  CHECK(summary["agreement"].get<double>() > 0.5);
  // character.bvh reads back with the project's reader.
  const Clip c = bvh::read_bvh((out / "character.bvh").string());
  CHECK(c.frame_count() == 1530);
  CHECK(c.skeleton.size() == 31);
  CHECK(c.fps == Approx(30.0));
  // ... and imports into Blender (headless; skipped without blender): 31 bones, 1530 frames.
  if (std::system("command -v blender > /dev/null 2>&1") == 0) {
    const fs::path blog = fresh_dir("blender") / "blender.log";
    std::system(("cd " + q(blog.parent_path()) + " && timeout 300 blender -b --python " +
                 q(fs::path(PUPPETRY_SOURCE_DIR) / "tests" / "io" / "blender_import.py") + " -- " + q(out / "character.bvh") +
                 " 31 1530 > " + q(blog) + " 2>&1").c_str());
    INFO(slurp(blog));
    CHECK(slurp(blog).find("PUPPETRY_BLENDER_OK") != std::string::npos);
  } else {
    WARN("SKIPPED: blender not found; character.bvh not imported into Blender");
  }
  // index.html renders in headless Chromium: status ok, no console errors, both figures drawn.
  const std::string html = slurp(out / "index.html");
  CHECK(html.find("ground truth") != std::string::npos);
  for (const char* bad : {"http://", "https://", "<link", "src="}) CHECK(html.find(bad) == std::string::npos);
  const std::string exe = find_chromium();
  if (exe.empty()) {
    WARN("SKIPPED: chromium not found on PATH; the page was not rendered");
    return;
  }
  const fs::path dir = fresh_dir("browser");
  const std::string url = "file://" + (out / "index.html").string() + "#t=15&paused";
  const fs::path dom = dir / "dom.html", log1 = dir / "dom.log", shot = dir / "shot.png", log2 = dir / "shot.log";
  REQUIRE(std::system((chromium_cmd(exe, dir / "p1", "--dump-dom", url, log1) + " > " + q(dom)).c_str()) == 0);
  CHECK(slurp(dom).find("id=\"status\">ok frames=") != std::string::npos);
  REQUIRE(std::system(chromium_cmd(exe, dir / "p2", "--screenshot=" + q(shot), url, log2).c_str()) == 0);
  for (const fs::path& lg : {log1, log2}) {
    CHECK(slurp(lg).find("Uncaught") == std::string::npos);
    CHECK(slurp(lg).find("CONSOLE") == std::string::npos);
  }
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) return;
  const fs::path counts = dir / "counts.txt";
  REQUIRE(std::system(("python3 " + q(fs::path(PUPPETRY_SOURCE_DIR) / "tests" / "demo" / "png_figures.py") + " " + q(shot) +
                       " 90 680 > " + q(counts)).c_str()) == 0);
  int left = 0, right = 0, w = 0, h = 0;
  REQUIRE(std::sscanf(slurp(counts).c_str(), "left=%d right=%d width=%d height=%d", &left, &right, &w, &h) == 4);
  INFO("performer pixels " << left << ", character pixels " << right);
  CHECK(left > 300);
  CHECK(right > 300);
}

TEST_CASE("real CMU clips: a walk is MC walk, a spliced arm is HC with that arm, body size does not matter", "[puppet][cmu]") {
  const fs::path cmu = puppetry_test::cmu_dir();
  PUPPETRY_REQUIRE_DATA(cmu, "CMU clips");
  const std::string db = "--database " + q(cmu / "INDEX.tsv") + " --quiet";
  const std::string walk = "--performer-asf " + q(cmu / "16" / "16.asf") + " --performer-amc " + q(cmu / "16" / "16_15.amc");
  const std::string arm = " --splice right_arm=" + q(cmu / "16" / "16_35.amc");  // a run: the arm pumps, elbow bent
  struct Case {
    std::string name, args;
  };
  for (const Case& c : {Case{"walk", walk}, Case{"walk-0.6", walk + " --scale 0.6"}, Case{"walk-1.2", walk + " --scale 1.2"}}) {
    const fs::path out = fresh_dir("cmu-" + c.name);
    REQUIRE(puppet(c.args + " " + db + " --out " + q(out), out / "log.txt") == 0);
    const auto t = read_json(out / "timeline.json");
    const double mc = share(t, "MC", "walk_forward");
    WARN(c.name << ": MC walk_forward " << 100 * mc << " % of " << t.size() << " frames");
    CHECK(mc > 0.5);
  }
  for (const Case& c : {Case{"hc", walk + arm}, Case{"hc-0.6", walk + arm + " --scale 0.6"}, Case{"hc-1.2", walk + arm + " --scale 1.2"}}) {
    const fs::path out = fresh_dir("cmu-" + c.name);
    REQUIRE(puppet(c.args + " " + db + " --out " + q(out), out / "log.txt") == 0);
    const auto t = read_json(out / "timeline.json");
    const double hc = share(t, "HC", "walk_forward", "right_arm");
    WARN(c.name << ": HC walk_forward with right_arm performer-driven " << 100 * hc << " % of " << t.size() << " frames");
    CHECK(hc > 0.5);
  }
}

// Issue 12, the spliced-arm lag (docs/latency.md "Spliced arm"): a CMU subject left out of the
// database (02: an index of the other clips, absolute paths, written to a temporary directory),
// walking (02_01) with the right arm of a standing clip; from the first frame the recogniser calls
// anything but DM to the first decided HC walk_forward with exactly right_arm (as
// `scripts/lag-report.py --first-recognised HC --motion walk_forward --want-parts right_arm`).
// Two donors: 16_06 (idle to 1.9 s, its elbow bends from ~1.25 s to prepare a jump) and 10_01 (stands
// still for 3.5 s). Measured (2026-12-18 #4, defaults): 1.20 s and 1.53 s; issue 12 asks <= 0.7 s
// (not reached by default: while the donor arm hangs, it is inside walk_forward's right-arm
// threshold). With the opt-in arm swing test (`--swing-fraction 0.1`, RecogniserConfig::
// swing_fraction: the hanging arm does not swing with the stride; session 2026-12-18 #5):
// 0.40 s with both donors, under the 0.7 s.
// The floors are over the measured figures with a frame or two of margin.
TEST_CASE("real CMU clips: lag of the spliced arm's HC, subject left out, two standing donors", "[puppet][cmu][latency]") {
  const fs::path cmu = puppetry_test::cmu_dir();
  PUPPETRY_REQUIRE_DATA(cmu, "CMU clips");
  const fs::path dir = fresh_dir("splice-lag");
  {
    std::ifstream in(cmu / "INDEX.tsv");
    std::ofstream out(dir / "INDEX_no02.tsv");
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    const std::string abs = fs::absolute(cmu).lexically_normal().string();
    while (std::getline(in, line)) {
      const auto a = line.find('\t'), b = line.find('\t', a + 1);
      if (a == std::string::npos || line.substr(a + 1, b - a - 1) == "02") continue;
      out << abs << "/" << line << "\n";
    }
  }
  struct Donor {
    std::string clip;
    double measured, floor;
    std::string extra;  // puppetry-puppet options (the opt-in arm swing test)
  };
  for (const Donor& d : {Donor{"16/16_06.amc", 1.20, 1.35, ""}, Donor{"10/10_01.amc", 1.53, 1.70, ""},
                        Donor{"16/16_06.amc", 0.40, 0.50, " --swing-fraction 0.1"}, Donor{"10/10_01.amc", 0.40, 0.50, " --swing-fraction 0.1"}}) {
    const fs::path out = dir / (fs::path(d.clip).stem().string() + (d.extra.empty() ? "" : "_swing"));
    REQUIRE(puppet("--performer-asf " + q(cmu / "02" / "02.asf") + " --performer-amc " + q(cmu / "02" / "02_01.amc") +
                       " --splice right_arm=" + q(cmu / d.clip) + " --database " + q(dir / "INDEX_no02.tsv") + d.extra + " --quiet --out " + q(out),
                   out.string() + ".log") == 0);
    const auto t = read_json(out / "timeline.json");
    double t_rec = -1, t_hc = -1;
    for (const auto& e : t) {
      if (t_rec < 0 && e["raw_mode"] != "DM") t_rec = e["t"].get<double>();
      if (t_hc < 0 && e["mode"] == "HC" && e["motion"] == "walk_forward" && e["user_parts"].size() == 1 && e["user_parts"][0] == "right_arm")
        t_hc = e["t"].get<double>();
    }
    REQUIRE(t_rec >= 0);
    REQUIRE(t_hc >= 0);  // the spliced arm is handed to the performer within the take
    WARN("donor " << d.clip << d.extra << ": first recognised " << t_rec << " s, HC walk_forward [right_arm] after " << t_hc - t_rec << " s (measured "
                  << d.measured << " s; issue 12: <= 0.7 s)");
    CHECK(t_hc - t_rec <= d.floor);
  }
}

TEST_CASE("real Kinect recordings run end to end with finite output (subset)", "[puppet][kinect]") {
  const fs::path k = puppetry_test::kinect_dir();
  PUPPETRY_REQUIRE_DATA(k, "Kinect recordings");
  const std::string db = "--database " + q(fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo" / "INDEX.tsv") + " --no-mimicry --quiet";
  for (const auto& [format, file] : std::map<std::string, std::string>{{"utkinect", "utkinect_action3d/joints_s01_e01.txt"},
                                                                      {"msr-action3d", "msr_action3d/a16_s01_e01_skeleton3D.txt"}}) {
    const fs::path out = fresh_dir("kinect-" + format);
    REQUIRE(puppet("--kinect-dataset " + format + " " + q(k / file) + " " + db + " --out " + q(out), out / "log.txt") == 0);
    const auto s = read_json(out / "summary.json");
    CHECK(s["finite"].get<bool>());
    CHECK(s["frames"].get<long>() > 30);
    const std::string text = slurp(out / "timeline.json");
    CHECK(text.find("nan") == std::string::npos);
    CHECK(text.find("null") == std::string::npos);
  }
}

TEST_CASE("clear errors with exit status 1", "[puppet][errors]") {
  const fs::path dir = fresh_dir("errors");
  const fs::path log = dir / "log.txt";
  const std::string demo = "--database " + q(fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo" / "INDEX.tsv") + " --out " + q(dir / "out");
  CHECK(puppet("", log) == 1);
  CHECK(slurp(log).find("no performer given") != std::string::npos);
  CHECK(puppet("--bogus", log) == 1);
  CHECK(slurp(log).find("unknown argument '--bogus'") != std::string::npos);
  CHECK(puppet("--step-quantile 0.6", log) == 1);
  CHECK(slurp(log).find("--step-quantile must be in [0, 0.5]") != std::string::npos);
  CHECK(puppet("--recording", log) == 1);
  CHECK(slurp(log).find("needs a value") != std::string::npos);
  CHECK(puppet("--recording " + q(dir / "missing.jsonl") + " " + demo, log) == 1);
  CHECK(slurp(log).find("missing.jsonl: recording not found") != std::string::npos);
  std::ofstream(dir / "bad.jsonl") << "{\"format\":\"puppetry-recording\",\"version\":1}\n{\"t\":oops}\n";
  CHECK(puppet("--recording " + q(dir / "bad.jsonl") + " " + demo, log) == 1);
  CHECK(slurp(log).find("bad.jsonl") != std::string::npos);
  std::ofstream(dir / "not.jsonl") << "hello\n";
  CHECK(puppet("--recording " + q(dir / "not.jsonl") + " " + demo, log) == 1);
  CHECK(puppet("--recording " + q(fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo" / "performer.jsonl") + " --database " +
                   q(dir / "nope.tsv"),
               log) == 1);
  CHECK(slurp(log).find("nope.tsv") != std::string::npos);
  CHECK(puppet("--kinect-dataset kinect2 x.txt", log) == 1);
  CHECK(puppet("--recording a.jsonl --scale 0.5", log) == 1);
  CHECK(puppet("--performer-asf x.asf", log) == 1);
  CHECK(puppet("--recording a.jsonl --mode fancy", log) == 1);
  CHECK(puppet("--performer-asf " + q(dir / "x.asf") + " --performer-amc " + q(dir / "x.amc") + " " + demo, log) == 1);
  CHECK(slurp(log).find("not found") != std::string::npos);
  for (const std::string& line : {std::string("--help")}) CHECK(puppet(line, log) == 0);
  CHECK(slurp(log).find("usage: puppetry-puppet") != std::string::npos);
  // Never a crash: every failure above printed one "error:" line.
}

namespace {
fs::path demo_file(const std::string& name) { return fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo" / name; }
std::string demo_db() { return "--database " + q(demo_file("INDEX.tsv")); }
}  // namespace

TEST_CASE("puppet --teach writes a teach recording that reads back with its class and duration, and --examples uses it",
          "[puppet][teach]") {
  const fs::path dir = fresh_dir("teach");
  const fs::path log = dir / "log.txt";
  // The demo's teach take (data/demo/mimicry.jsonl) is another take than performer.jsonl: teach
  // from it, play performer.jsonl.
  struct Take {
    std::string cls;
    double from, seconds;
  };
  const std::vector<Take> takes = {{"idle", 0.5, 4}, {"walk_forward", 5.5, 7}, {"walk_left", 13.5, 3}, {"walk_right", 17.5, 3},
                                   {"run_forward", 24.5, 5}, {"jump_low", 41, 3}};
  std::string examples;
  for (const auto& t : takes) {
    const fs::path out = dir / (t.cls + ".jsonl");
    char buf[64];
    std::snprintf(buf, sizeof buf, " --teach-from %g --teach-seconds %g", t.from, t.seconds);
    REQUIRE(puppet("--recording " + q(demo_file("mimicry.jsonl")) + " --teach " + t.cls + buf + " --out " + q(out), log) == 0);
    CHECK(slurp(log).find("taught " + t.cls) != std::string::npos);
    const recording::Recording r = recording::read_recording(out.string());
    CHECK(performer::teach_motion(r.header) == t.cls);
    CHECK(r.header.joints.size() == 15);
    REQUIRE(r.frames.size() == static_cast<std::size_t>(std::lround(30 * t.seconds)));
    CHECK(r.frames.back().time - r.frames.front().time == Approx(t.seconds - 1.0 / 30).margin(1e-6));
    CHECK(r.frames.front().time == Approx(t.from).margin(1.0 / 30));
    examples += " --examples " + q(out);
  }
  // Played with the teach takes only (no mimicry.jsonl): the in-place performance is recognised.
  // Without any examples the recogniser trained on the translated clips decides DM on most of it.
  const fs::path with = dir / "with", without = dir / "without";
  REQUIRE(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --no-mimicry" + examples + " --out " + q(with),
                 log) == 0);
  CHECK(slurp(log).find("--examples") != std::string::npos);
  REQUIRE(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --no-mimicry --quiet --out " + q(without), log) == 0);
  const double a_with = read_json(with / "summary.json")["agreement"].get<double>();
  const double a_without = read_json(without / "summary.json")["agreement"].get<double>();
  WARN("agreement with performer.tsv: teach takes " << 100 * a_with << " %, no examples " << 100 * a_without << " %");
  CHECK(a_with > 0.6);
  CHECK(a_with > a_without + 0.3);
  const auto t = read_json(with / "timeline.json");
  CHECK(share(t, "MC", "run_forward") > 0.05);
  // Errors: an unknown class, no --out, a stretch past the end, a recording that is no teach take.
  CHECK(puppet("--recording " + q(demo_file("mimicry.jsonl")) + " --teach jogging --out " + q(dir / "x.jsonl"), log) == 1);
  CHECK(slurp(log).find("--teach: 'jogging' is not a motion of the database (idle, walk_forward") != std::string::npos);
  CHECK(puppet("--recording " + q(demo_file("mimicry.jsonl")) + " --teach idle", log) == 1);
  CHECK(slurp(log).find("--out FILE") != std::string::npos);
  CHECK(puppet("--recording " + q(demo_file("mimicry.jsonl")) + " --teach idle --teach-from 60 --out " + q(dir / "x.jsonl"), log) == 1);
  CHECK(slurp(log).find("a teach take needs at least 1 s") != std::string::npos);
  CHECK(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --examples " + q(demo_file("performer.jsonl")) +
                   " --out " + q(dir / "o"),
               log) == 1);
  CHECK(slurp(log).find("not a teach recording") != std::string::npos);
  // A teach recording of a class the database does not have (written through the library call).
  performer::write_teach_recording((dir / "cartwheel.jsonl").string(), "cartwheel",
                                   recording::read_recording((dir / "idle.jsonl").string()).frames);
  CHECK(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --examples " + q(dir / "cartwheel.jsonl") +
                   " --out " + q(dir / "o"),
               log) == 1);
  CHECK(slurp(log).find("teach recording of 'cartwheel', which is not a motion of the database") != std::string::npos);
}

TEST_CASE("puppet --calibrate: a standing start gives sane tilt, floor and size, a moving start is a clear error", "[puppet][calibrate]") {
  const fs::path dir = fresh_dir("calibrate");
  const fs::path log = dir / "log.txt";
  // performer.jsonl: standing for the first 4 s, world frame with the floor at y = 0, no tilt.
  REQUIRE(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --calibrate --quiet --out " + q(dir / "ok"),
                 log) == 0);
  const std::string text = slurp(log);
  INFO(text);
  double tilt = -1, floor_y = -1, height = -1, ratio = -1;
  const auto at = [&](const std::string& key) {
    const auto p = text.find(key);
    return p == std::string::npos ? std::string() : text.substr(p + key.size());
  };
  REQUIRE(std::sscanf(at("sensor tilt ").c_str(), "%lf", &tilt) == 1);
  REQUIRE(std::sscanf(at("floor at y = ").c_str(), "%lf", &floor_y) == 1);
  REQUIRE(std::sscanf(at("  performer ").c_str(), "%lf m head above feet, %lf", &height, &ratio) == 2);
  CHECK(tilt >= 0);
  CHECK(tilt < 3.0);                    // the scripted performer stands upright (the estimate's own error)
  CHECK(std::abs(floor_y) < 0.05);      // floor at y = 0
  CHECK(height > 1.3);
  CHECK(height < 1.8);                  // ankles to the head joint of a ~1.76 m body
  CHECK(ratio > 0.8);
  CHECK(ratio < 1.2);                   // the demo database's character is the same body
  const auto summary = read_json(dir / "ok" / "summary.json");
  CHECK(summary["finite"].get<bool>());
  CHECK(summary["calibration"]["tilt_deg"].get<double>() == Approx(tilt).margin(0.06));
  CHECK(summary["calibration"]["size_ratio"].get<double>() == Approx(ratio).margin(0.006));
  CHECK(summary["agreement"].get<double>() > 0.5);
  // A take that starts jogging: not standing still.
  REQUIRE(puppet("--recording " + q(demo_file("mimicry.jsonl")) + " --teach run_forward --teach-from 24.5 --teach-seconds 4 --out " +
                     q(dir / "jog.jsonl"),
                 log) == 0);
  CHECK(puppet("--recording " + q(dir / "jog.jsonl") + " " + demo_db() + " --calibrate --quiet --out " + q(dir / "bad"), log) == 1);
  CHECK(slurp(log).find("--calibrate: the performer is not standing still in the first 2.0 s") != std::string::npos);
  // Too short a stretch, and a bad SECONDS.
  CHECK(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --calibrate 0.5 --out " + q(dir / "bad"), log) == 1);
  CHECK(slurp(log).find("--calibrate: SECONDS must be in [1, 30]") != std::string::npos);
}

TEST_CASE("puppet --mimicry MIMICRY.tsv: bad rows are file:line errors", "[puppet][mimicry][errors]") {
  const fs::path dir = fresh_dir("mimicry-errors");
  const fs::path log = dir / "log.txt";
  const std::string header = "file\tformat\tsubject\tclass\tfirst\tlast\taction\tnote\n";
  std::ofstream(dir / "missing.tsv") << header << "utkinect_action3d/none.txt\tutkinect\ts01\twalk_forward\t1\t30\twalk\t\n";
  CHECK(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --mimicry " + q(dir / "missing.tsv") + " --out " +
                   q(dir / "o"),
               log) == 1);
  CHECK(slurp(log).find("missing.tsv:2: file 'utkinect_action3d/none.txt' not found") != std::string::npos);
  std::ofstream(dir / "class.tsv") << header << "a.txt\tutkinect\ts01\twalk_forward\t1\t30\twalk\t\n"
                                   << "a.txt\tutkinect\ts01\tjog_forward\t40\t90\tjog\t\n";
  CHECK(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --mimicry " + q(dir / "class.tsv") + " --out " +
                   q(dir / "o"),
               log) == 1);
  CHECK(slurp(log).find("class.tsv:3: unknown class 'jog_forward'") != std::string::npos);
  std::ofstream(dir / "format.tsv") << header << "a.txt\tkinect2\ts01\twalk_forward\t1\t30\twalk\t\n";
  CHECK(puppet("--recording " + q(demo_file("performer.jsonl")) + " " + demo_db() + " --mimicry " + q(dir / "format.tsv") + " --out " +
                   q(dir / "o"),
               log) == 1);
  CHECK(slurp(log).find("format.tsv:2: unknown format 'kinect2'") != std::string::npos);
}

TEST_CASE("puppet --mimicry MIMICRY.tsv on a held-out Kinect subject: jogging on the spot becomes run_forward", "[puppet][mimicry][kinect]") {
  const fs::path k = puppetry_test::kinect_dir(), cmu = puppetry_test::cmu_dir();
  PUPPETRY_REQUIRE_DATA(k, "Kinect recordings");
  PUPPETRY_REQUIRE_DATA(cmu, "CMU clips");
  const fs::path dir = fresh_dir("mimicry-kinect");
  const fs::path log = dir / "log.txt";
  // MIMICRY.tsv without subject s01 (absolute paths: the index may live anywhere).
  {
    std::ifstream in(k / "MIMICRY.tsv");
    std::ofstream out(dir / "no_s01.tsv");
    std::string line;
    std::getline(in, line);
    out << line << "\n";
    while (std::getline(in, line)) {
      const auto c1 = line.find('\t'), c2 = line.find('\t', c1 + 1), c3 = line.find('\t', c2 + 1);
      if (line.substr(c2 + 1, c3 - c2 - 1) == "s01") continue;
      out << (k / line.substr(0, c1)).string() << line.substr(c1) << "\n";
    }
  }
  const std::string jog = "--kinect-dataset msr-action3d " + q(k / "msr_action3d" / "a16_s01_e01_skeleton3D.txt") + " --database " +
                          q(cmu / "INDEX.tsv");
  REQUIRE(puppet(jog + " --mimicry " + q(dir / "no_s01.tsv") + " --out " + q(dir / "with"), log) == 0);
  CHECK(slurp(log).find("persons") != std::string::npos);
  CHECK(slurp(log).find("other:... rows left out") != std::string::npos);
  REQUIRE(puppet(jog + " --no-mimicry --quiet --out " + q(dir / "without"), log) == 0);
  const double with = share(read_json(dir / "with" / "timeline.json"), "MC", "run_forward");
  const double without = share(read_json(dir / "without" / "timeline.json"), "MC", "run_forward") +
                         share(read_json(dir / "without" / "timeline.json"), "HC", "run_forward");
  WARN("a16_s01_e01 (jogging on the spot, s01 held out): MC run_forward " << 100 * with << " % with the other subjects' examples, "
                                                                           << 100 * without << " % (MC or HC) without");
  CHECK(with > 0.4);
  CHECK(without < 0.1);
}

namespace {
/// performer.tsv rows: t0, t1, mode, motion ("-" in DM).
struct TruthRow {
  double t0 = 0, t1 = 0;
  std::string mode, motion;
};
std::vector<TruthRow> read_truth_rows(const fs::path& p) {
  std::vector<TruthRow> v;
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream f(line);
    TruthRow r;
    std::string a, b;
    std::getline(f, a, '\t');
    std::getline(f, b, '\t');
    std::getline(f, r.mode, '\t');
    std::getline(f, r.motion, '\t');
    if (a.empty()) continue;
    r.t0 = std::stod(a);
    r.t1 = std::stod(b);
    if (r.mode == "DM") r.motion = "-";
    v.push_back(r);
  }
  return v;
}
bool decided_is(const nlohmann::json& e, const TruthRow& r) {
  return e["mode"] == r.mode && (r.mode == "DM" || e["motion"] == r.motion);
}
/// Per change of the truth, the lag to the first frame decided as the new row that holds for
/// 0.3 s (or to the row's end); -1 when not reached (scripts/lag-report.py, the same rule).
std::vector<double> lags(const nlohmann::json& tl, const std::vector<TruthRow>& truth) {
  std::vector<double> out;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const TruthRow &a = truth[i - 1], &b = truth[i];
    if (a.mode == b.mode && a.motion == b.motion) continue;
    double lag = -1;
    for (std::size_t k = 0; k < tl.size() && lag < 0; ++k) {
      const double t = tl[k]["t"].get<double>();
      if (t < b.t0 || !decided_is(tl[k], b)) continue;
      if (t >= b.t1) break;
      bool holds = true;
      for (std::size_t q = k; q < tl.size() && tl[q]["t"].get<double>() < std::min(b.t1, t + 0.3); ++q) holds = holds && decided_is(tl[q], b);
      if (holds) lag = t - b.t0;
    }
    out.push_back(lag);
  }
  return out;
}

/// The demo's figures with one database (docs/latency.md): median lag of the decided changes,
/// decided changes on steady input, whole-demo agreement and the segments' agreement.
struct DemoLatency {
  std::size_t changes = 0, reached = 0;
  double median = 1e9, steady_changes = 0, steady_seconds = 0, agreement = 0, walk_wave = 0, jump = 0;
  int raw_jump_low = 0, raw_jump_high = 0;  ///< the recogniser's raw frames of each jump in the jump row
};
DemoLatency demo_latency(const fs::path& database, const fs::path& out) {
  const fs::path demo = fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo";
  REQUIRE(puppet("--recording " + q(demo / "performer.jsonl") + " --database " + q(database) + " --mimicry " +
                     q(demo / "mimicry.jsonl") + " --quiet --out " + q(out),
                 out / "log.txt") == 0);
  const auto tl = read_json(out / "timeline.json");
  const auto truth = read_truth_rows(demo / "performer.tsv");
  const auto l = lags(tl, truth);
  DemoLatency d;
  std::vector<double> reached;
  for (double x : l)
    if (x >= 0) reached.push_back(x);
  std::sort(reached.begin(), reached.end());
  d.changes = l.size();
  d.reached = reached.size();
  if (!reached.empty())
    d.median = reached.size() % 2 ? reached[reached.size() / 2] : 0.5 * (reached[reached.size() / 2 - 1] + reached[reached.size() / 2]);
  // steady input: from 1.5 s into each row of at least 2.5 s to its end
  for (const auto& r : truth) {
    if (r.t1 - r.t0 < 2.5) continue;
    d.steady_seconds += r.t1 - r.t0 - 1.5;
    std::string last;
    for (const auto& e : tl) {
      const double t = e["t"].get<double>();
      if (t < r.t0 + 1.5 || t >= r.t1) continue;
      std::string s = e["mode"].get<std::string>() + "/" + e["motion"].get<std::string>();
      for (const auto& p : e["user_parts"]) s += "," + p.get<std::string>();
      if (!last.empty() && s != last) ++d.steady_changes;
      last = s;
    }
  }
  const auto summary = read_json(out / "summary.json");
  d.agreement = summary["agreement"].get<double>();
  for (const auto& s : summary["segments"]) {
    if (s["t0"].get<double>() == 11.0) d.walk_wave = s["parts_agree"].get<double>();  // HC walk_forward + right arm
    if (s["motion"] == "jump_low") d.jump = s["agree"].get<double>();
  }
  for (const auto& r : truth)
    if (r.motion == "jump_low")
      for (const auto& e : tl) {
        const double t = e["t"].get<double>();
        if (t < r.t0 - 1e-6 || t >= r.t1 - 1e-6 || e["raw_mode"] == "DM") continue;
        d.raw_jump_low += e["raw_motion"] == "jump_low";
        d.raw_jump_high += e["raw_motion"] == "jump_high";
      }
  WARN(database.string() << ": " << d.reached << " of " << d.changes << " changes reached, median lag " << d.median << " s; "
                         << d.steady_changes << " decided changes in " << d.steady_seconds << " s of steady input; agreement "
                         << 100 * d.agreement << " %, walk-and-wave (exact parts) " << 100 * d.walk_wave << " %, jump "
                         << 100 * d.jump << " % (raw jump_low : jump_high frames " << d.raw_jump_low << " : " << d.raw_jump_high << ")");
  return d;
}
}  // namespace

TEST_CASE("lag of the decided changes on the demo, and at most one change per 3 s on steady input", "[puppet][latency]") {
  const fs::path demo = fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo";
  const DemoLatency d = demo_latency(demo / "INDEX.tsv", fresh_dir("latency-demo"));
  REQUIRE(d.reached >= d.changes - 1);
  // measured 0.40 s (issue 12 target 0.5 s; 0.63 s before the motion-first / dwell 0.2 s rules,
  // the raw recogniser alone 0.43 s): docs/latency.md
  CHECK(d.median <= 0.5);
  CHECK(d.steady_changes <= d.steady_seconds / 3.0);  // measured 1 in 31 s
  CHECK(d.agreement >= 0.85);                         // measured 87.8 %
  CHECK(d.walk_wave >= 0.8);                          // measured 95.7 %
  // the jump row as the performer jumps (crouch to recovery, labelled as the database's jump
  // clips are, docs/latency.md "The jump segment"): measured 81.2 % (48.9 % on the old 3 s row)
  CHECK(d.jump >= 0.75);
  CHECK(d.raw_jump_low >= 4 * d.raw_jump_high);  // measured 42 : 0 frames (41 : 1 before the travel sd floor)
}

TEST_CASE("lag of the decided changes on the demo with the CMU database", "[puppet][latency][cmu]") {
  const fs::path cmu = puppetry_test::cmu_dir();
  PUPPETRY_REQUIRE_DATA(cmu, "CMU clips");
  const DemoLatency d = demo_latency(cmu / "INDEX.tsv", fresh_dir("latency-demo-cmu"));
  REQUIRE(d.reached >= d.changes - 1);
  CHECK(d.median <= 0.5);                              // measured 0.43 s (0.58 s before)
  CHECK(d.steady_changes <= d.steady_seconds / 3.0);  // measured 0 in 31 s
  CHECK(d.agreement >= 0.85);                         // measured 86.8 % (83.9 % on the old jump labels)
  CHECK(d.walk_wave >= 0.8);                          // measured 99.5 %
  // the jump row: measured 62.5 % (41.7 % before the travel block's sd floor and one-shots taken
  // as MC; the 75 % is not reached: the CMU clips label a jump's crouch idle, so the raw
  // jump starts 0.47 s into the row), docs/latency.md "The jump row with the CMU clips"
  CHECK(d.jump >= 0.55);
  // the raw output no longer alternates jump_low / jump_high through the flight: measured 30 : 3
  // frames (23 : 14 with the degenerate travel scale)
  CHECK(d.raw_jump_low >= 4 * d.raw_jump_high);
}
