// tests/demo: the demo material the repository ships (data/demo/, written by puppetry-author)
// is reproducible, loads like a CMU subject through the project's own adapters, moves the way
// the README says (gait frequencies, speeds, turning sign, jump heights, planted feet), and the
// viewer page renders in headless Chromium with both figures visible. Nothing here reads
// ../shared or PUPPETRY_DATA.
#include <author/demo_material.hpp>
#include <viewer/demo_preview.hpp>
#include <viewer/viewer_html.hpp>

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/core/joint_map.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace puppetry;

namespace {

fs::path demo_dir() { return fs::path(PUPPETRY_SOURCE_DIR) / "data" / "demo"; }

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(PUPPETRY_BINARY_DIR) / "tests" / "demo" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// Everything this file needs is in the repository: point PUPPETRY_DATA somewhere empty.
struct NoSharedData {
  NoSharedData() { setenv("PUPPETRY_DATA", "/nonexistent/puppetry-demo-test", 1); }
};
const NoSharedData no_shared_data;

struct Loaded {
  std::vector<asf::IndexRow> index;
  std::vector<Clip> clips;
};

const Loaded& loaded() {
  static const Loaded l = [] {
    Loaded x;
    x.index = asf::read_clip_index((demo_dir() / "INDEX.tsv").string());
    asf::ClipLoader loader;
    for (const auto& r : x.index) x.clips.push_back(loader.load(r));
    return x;
  }();
  return l;
}

double heading_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  return std::atan2(z.x(), z.z());
}

/// Per-frame world positions of a clip (FK).
std::vector<std::vector<Eigen::Vector3d>> positions_of(const Clip& c) {
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const Pose& p : c.frames) out.push_back(global_positions(c.skeleton, p));
  return out;
}

/// Number of lift-offs (height crossing `level` upwards) of a joint per second.
double lift_rate(const std::vector<std::vector<Eigen::Vector3d>>& P, int j, double level, double fps) {
  int n = 0;
  for (std::size_t k = 1; k < P.size(); ++k)
    if (P[k - 1][j].y() <= level && P[k][j].y() > level) ++n;
  return n / ((P.size() - 1) / fps);
}

}  // namespace

TEST_CASE("puppetry-author reproduces the shipped data/demo byte for byte", "[demo]") {
  const fs::path out = fresh_dir("author");
  const std::string cmd = std::string("\"") + PUPPETRY_AUTHOR_EXE + "\" --out \"" + out.string() + "\" > \"" +
                          (out / "log.txt").string() + "\" 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  int files = 0;
  std::uintmax_t total = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name == "log.txt") continue;
    ++files;
    INFO(name << ": data/demo is out of date with puppetry-author (or an adapter it writes through changed); "
                 "regenerate with `puppetry-author --out data/demo` and commit");
    REQUIRE(fs::exists(demo_dir() / name));
    const std::string a = slurp(e.path()), b = slurp(demo_dir() / name);
    total += b.size();
    CHECK(a.size() == b.size());
    CHECK(a == b);
  }
  CHECK(files == 33);  // demo.asf, 27 clips, INDEX.tsv, performer.jsonl/.tsv, mimicry.jsonl/.tsv (teach take)
  CHECK(total < 4000000u);  // small enough to ship (3.9 MB with the teach take)
  // The in-process generator (what the tool writes) agrees too.
  for (const auto& [name, text] : author::demo_material()) {
    INFO(name);
    CHECK(text == slurp(demo_dir() / name));
  }
}

TEST_CASE("demo.asf loads through the ASF adapter like a CMU subject", "[demo]") {
  const asf::Asf a = asf::read_asf((demo_dir() / "demo.asf").string());
  CHECK(a.skeleton.names == cmu_bone_names());
  CHECK(a.metres_per_unit == Approx(0.0254 / 0.45));
  // Same skeleton as the author's in-memory one, and the CMU joint map works on it.
  const Skeleton& s = author::demo_character().skeleton;
  REQUIRE(a.skeleton.size() == s.size());
  for (int j = 0; j < s.size(); ++j) {
    INFO(s.names[j]);
    CHECK(a.skeleton.parents[j] == s.parents[j]);
    CHECK((a.skeleton.offsets[j] - s.offsets[j]).norm() < 1e-6);  // the reader normalises directions
    CHECK((a.skeleton.tips[j] - s.tips[j]).norm() < 1e-6);
  }
  JointMap m = cmu_map(a.skeleton);
  TrackerFrame f;
  Pose rest = Pose::rest(a.skeleton);
  rest.root = Eigen::Vector3d(0, 0.98, 0);
  pose_to_tracker(a.skeleton, rest, m, 0, f);
  // Plausible adult proportions: head ~1.6 m, shoulders ~1.4 m, hips ~0.9 m, hands at the hips.
  CHECK(f.position[kHead].y() == Approx(1.62).margin(0.06));
  CHECK(f.position[kLeftShoulder].y() == Approx(1.41).margin(0.05));
  CHECK(f.position[kLeftHip].y() == Approx(0.89).margin(0.04));
  CHECK(f.position[kLeftFoot].y() == Approx(0.07).margin(0.03));
  CHECK(f.position[kLeftShoulder].x() > 0.1);  // left is +X
  CHECK(f.position[kRightShoulder].x() < -0.1);
}

TEST_CASE("the demo clips load through INDEX.tsv: 3 per motion at 120 fps, as authored", "[demo]") {
  const Loaded& l = loaded();
  REQUIRE(l.index.size() == 27);
  std::map<std::string, int> per;
  for (const auto& r : l.index) {
    ++per[r.cls];
    CHECK(r.fps == 120.0);
    CHECK(r.subject == "demo");
  }
  for (const auto& m : author::demo_motion_names()) CHECK(per[m] == 3);
  // Poses read back equal the author's (the files hold exactly what the author poses).
  const auto authored = author::authored_clips();
  REQUIRE(authored.size() == l.clips.size());
  for (std::size_t i = 0; i < authored.size(); ++i) {
    INFO(l.index[i].file);
    const Clip mine = author::to_clip(authored[i]);
    REQUIRE(mine.frame_count() == l.clips[i].frame_count());
    double worst = 0;
    for (int k = 0; k < mine.frame_count(); k += 7) {
      worst = std::max(worst, (mine.frames[k].root - l.clips[i].frames[k].root).norm());
      for (int j = 0; j < mine.skeleton.size(); ++j)
        worst = std::max(worst, mine.frames[k].local[j].angularDistance(l.clips[i].frames[k].local[j]));
    }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("demo clips move as documented: gait, speed, turning, jumps, planted feet", "[demo]") {
  const Loaded& l = loaded();
  const Skeleton& s = l.clips[0].skeleton;
  const int lt = s.at("ltoes"), rt = s.at("rtoes"), lhand = s.at("lhand"), lfoot = s.at("lfoot"),
            rfoot = s.at("rfoot");
  for (std::size_t i = 0; i < l.clips.size(); ++i) {
    const Clip& c = l.clips[i];
    const std::string cls = l.index[i].cls;
    INFO(l.index[i].file << " " << cls);
    const auto P = positions_of(c);
    const double dur = c.duration();
    Eigen::Vector3d d = c.frames.back().root - c.frames.front().root;
    d.y() = 0;
    double path = 0, rise = -1, lowest = 1e9, turn = 0;
    for (int k = 1; k < c.frame_count(); ++k) {
      Eigen::Vector3d step = c.frames[k].root - c.frames[k - 1].root;
      step.y() = 0;
      path += step.norm();
      double dh = heading_of(c.frames[k].local[0]) - heading_of(c.frames[k - 1].local[0]);
      dh = std::remainder(dh, 2 * M_PI);
      turn += dh;
    }
    for (int k = 0; k < c.frame_count(); ++k) {
      rise = std::max(rise, c.frames[k].root.y() - c.frames[0].root.y());
      lowest = std::min({lowest, P[k][lt].y(), P[k][rt].y()});
    }
    const double speed = path / dur, turn_deg = turn * 180 / M_PI;
    // Feet touch the floor (y = 0) and never sink far below it.
    CHECK(lowest > -0.02);
    CHECK(lowest < 0.04);
    const bool walk = cls.rfind("walk", 0) == 0, run = cls.rfind("run", 0) == 0;
    if (walk || run) {
      CHECK(speed == Approx(walk ? 1.2 : 3.0).margin(walk ? 0.2 : 0.4));
      const double stride_hz = lift_rate(P, lt, 0.03, c.fps);
      CHECK(stride_hz == Approx(walk ? 0.9 : 1.5).margin(walk ? 0.25 : 0.4));
      if (cls.find("left") != std::string::npos) CHECK(turn_deg > 30);
      else if (cls.find("right") != std::string::npos) CHECK(turn_deg < -30);
      else CHECK(std::abs(turn_deg) < 20);
      // Arms swing against the legs: the left hand is forward when the right foot is.
      double corr = 0;
      for (int k = 0; k < c.frame_count(); ++k) {
        const Eigen::Quaterniond yaw(Eigen::AngleAxisd(heading_of(c.frames[k].local[0]), Eigen::Vector3d::UnitY()));
        const Eigen::Vector3d hand = yaw.conjugate() * (P[k][lhand] - P[k][0]);
        const Eigen::Vector3d foot = yaw.conjugate() * (P[k][rfoot] - P[k][0]);
        corr += hand.z() * foot.z();
      }
      CHECK(corr > 0);
      // Planted feet stay put: while a ball is on the floor it moves slowly.
      double slide = 0;
      int planted = 0;
      for (int k = 1; k < c.frame_count(); ++k)
        for (int j : {lt, rt})
          if (P[k][j].y() < lowest + 0.01 && P[k - 1][j].y() < lowest + 0.01) {
            Eigen::Vector3d v = (P[k][j] - P[k - 1][j]) * c.fps;
            v.y() = 0;
            slide += v.norm();
            ++planted;
          }
      REQUIRE(planted > 0);
      CHECK(slide / planted < (walk ? 0.2 : 0.35));  // m/s, against 1.2 / 3 m/s of travel
    } else if (cls == "idle") {
      CHECK(speed < 0.1);
      CHECK(rise < 0.02);
    } else {
      CHECK(rise == Approx(cls == "jump_low" ? 0.25 : 0.5).margin(0.06));
      // Both feet leave the floor.
      double both = 0;
      for (int k = 0; k < c.frame_count(); ++k) both = std::max(both, std::min(P[k][lfoot].y(), P[k][rfoot].y()));
      CHECK(both > 0.15);
    }
  }
}

TEST_CASE("the performer recording visits idle, walking, HC waving, jogging, a jump and DM in place", "[demo]") {
  const recording::Recording r = recording::read_recording((demo_dir() / "performer.jsonl").string());
  REQUIRE(r.header.joints.size() == kTrackerJointCount);
  CHECK(r.header.joints.name == "tracker15");
  for (int j = 0; j < kTrackerJointCount; ++j) CHECK(r.header.joints.joints[j] == tracker_joint_name(j));
  CHECK(r.header.rate == 30.0);
  REQUIRE(r.frames.size() > 30u * 40);
  const double dur = r.frames.back().time;
  CHECK(dur >= 40.0);
  CHECK(dur <= 60.0);
  const auto truth = viewer::read_truth((demo_dir() / "performer.tsv").string());
  REQUIRE(!truth.empty());
  CHECK(truth.front().t0 == 0.0);
  CHECK(truth.back().t1 >= dur);
  std::map<std::string, int> modes;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    ++modes[truth[i].mode];
    if (i) CHECK(truth[i].t0 == truth[i - 1].t1);
    if (truth[i].mode == "HC") CHECK(truth[i].user_parts == "right_arm");
    if (truth[i].mode == "MC") CHECK(truth[i].user_parts == "-");
  }
  CHECK(modes["MC"] > 0);
  CHECK(modes["HC"] > 0);
  CHECK(modes["DM"] > 0);
  // In place: the torso stays within a small area.
  double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9;
  for (const auto& f : r.frames) {
    xmin = std::min(xmin, f.position[kTorso].x());
    xmax = std::max(xmax, f.position[kTorso].x());
    zmin = std::min(zmin, f.position[kTorso].z());
    zmax = std::max(zmax, f.position[kTorso].z());
    REQUIRE(f.all_tracked());
  }
  CHECK(xmax - xmin < 0.4);
  CHECK(zmax - zmin < 0.4);
  auto during = [&](const std::string& motion, const std::string& mode, auto fn) {
    for (const auto& seg : truth)
      if (seg.motion == motion && seg.mode == mode)
        for (const auto& f : r.frames)
          if (f.time >= seg.t0 + 0.5 && f.time < seg.t1 - 0.5) fn(f);
  };
  // HC: the right hand waves above the shoulders; the left hand stays low.
  double rhand = -1, lhand = -1;
  during("walk_forward", "HC", [&](const TrackerFrame& f) {
    rhand = std::max(rhand, f.position[kRightHand].y() - f.position[kRightShoulder].y());
    lhand = std::max(lhand, f.position[kLeftHand].y() - f.position[kLeftShoulder].y());
  });
  CHECK(rhand > 0.1);
  CHECK(lhand < -0.2);
  // Walking on the spot lifts the knees a little, jogging more; the jump leaves the floor.
  auto knee_range = [&](const std::string& motion) {
    double lo = 1e9, hi = -1e9;
    during(motion, "MC", [&](const TrackerFrame& f) {
      lo = std::min(lo, f.position[kLeftKnee].y());
      hi = std::max(hi, f.position[kLeftKnee].y());
    });
    return hi - lo;
  };
  CHECK(knee_range("walk_forward") > 0.03);
  CHECK(knee_range("run_forward") > knee_range("walk_forward"));
  double feet = -1;
  during("jump_low", "MC", [&](const TrackerFrame& f) {
    feet = std::max(feet, std::min(f.position[kLeftFoot].y(), f.position[kRightFoot].y()));
  });
  CHECK(feet > 0.2);  // both ankles well above their standing height (~0.07 m)
  // A jump row is labelled as the performer jumps (puppetry-author jump_extent, the database
  // clips' rule), idle around it: the torso has started its crouch within the row's first 0.2 s
  // and is back at its standing height in the idle row after it.
  int jump_rows = 0;
  for (std::size_t i = 1; i + 1 < truth.size(); ++i) {
    if (truth[i].motion.rfind("jump", 0) != 0) continue;
    ++jump_rows;
    CHECK(truth[i - 1].motion == "idle");
    CHECK(truth[i + 1].motion == "idle");
    double standing = 0, n = 0, dip = 0, after = 0;
    for (const auto& f : r.frames) {
      const double y = f.position[kTorso].y(), t = f.time;
      if (t >= truth[i].t0 - 0.3 && t < truth[i].t0) standing += y, ++n;
    }
    REQUIRE(n > 0);
    standing /= n;
    for (const auto& f : r.frames) {
      const double y = f.position[kTorso].y(), t = f.time;
      if (t >= truth[i].t0 && t < truth[i].t0 + 0.2) dip = std::max(dip, standing - y);
      if (t >= truth[i + 1].t0 + 0.1 && t < std::min(truth[i + 1].t1, truth[i + 1].t0 + 0.5))
        after = std::max(after, std::abs(y - standing));
    }
    WARN("jump row " << truth[i].t0 << "-" << truth[i].t1 << ": dip in its first 0.2 s " << dip << " m, off standing after " << after << " m");
    CHECK(dip > 0.02);    // measured 0.10 m (0.003 m on the old 3 s row, which began standing)
    CHECK(after < 0.02);  // measured 0.012 m
  }
  CHECK(jump_rows == 1);
}

namespace {

/// Finds a Chromium binary on PATH, or "".
std::string find_chromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    const std::string cmd = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return "";
}

std::string chromium_cmd(const std::string& exe, const fs::path& profile, const std::string& what,
                         const std::string& url, const fs::path& log) {
  return "timeout 120 " + exe +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
         " --disable-component-update --disable-sync --user-data-dir=\"" +
         profile.string() + "\" --enable-logging=stderr --v=0 --window-size=1280,800 " + what + " \"" + url + "\" 2> \"" +
         log.string() + "\"";
}

}  // namespace

TEST_CASE("the viewer page is self-contained and renders both figures in headless Chromium", "[demo][browser]") {
  const fs::path dir = fresh_dir("viewer");
  const auto m = viewer::load_demo_material(demo_dir());
  const auto data = viewer::preview_viewer_data(m, 1);
  REQUIRE(data.times.size() == m.performer.frames.size());
  REQUIRE(data.character.frames.size() == data.times.size());
  REQUIRE(data.performer.frames.size() == data.times.size());
  const fs::path page = dir / "index.html";
  viewer::write_viewer_html(page.string(), data);
  const std::string html = slurp(page);
  // Self-contained: no network, no external files.
  for (const char* bad : {"http://", "https://", "<link", "src=", "@import", "url("}) {
    INFO(bad);
    CHECK(html.find(bad) == std::string::npos);
  }
  CHECK(html.find("<canvas") != std::string::npos);

  const std::string exe = find_chromium();
  if (exe.empty()) {
    WARN("SKIPPED: chromium not found on PATH (Debian: apt-get install chromium); the page was written to " +
         page.string() + " but not rendered");
    return;
  }
  const std::string url = "file://" + page.string() + "#t=15&paused";
  // 1. The DOM after the script ran: the page writes "ok ..." into #status, or "error: ...".
  const fs::path dom = dir / "dom.html", log1 = dir / "dom.log";
  const int rc1 = std::system((chromium_cmd(exe, fresh_dir("profile1"), "--dump-dom", url, log1) + " > \"" + dom.string() + "\"").c_str());
  REQUIRE(rc1 == 0);
  const std::string dumped = slurp(dom);
  INFO("status: " << dumped.substr(dumped.find("id=\"status\""), 120));
  CHECK(dumped.find("id=\"status\">ok frames=") != std::string::npos);
  CHECK(dumped.find("id=\"status\">error") == std::string::npos);
  // 2. A screenshot: no uncaught errors on the console, both figures drawn.
  const fs::path shot = dir / "shot.png", log2 = dir / "shot.log";
  const int rc2 = std::system(chromium_cmd(exe, fresh_dir("profile2"), "--screenshot=\"" + shot.string() + "\"", url, log2).c_str());
  REQUIRE(rc2 == 0);
  REQUIRE(fs::exists(shot));
  for (const fs::path& lg : {log1, log2}) {
    const std::string text = slurp(lg);
    INFO(lg.string());
    CHECK(text.find("Uncaught") == std::string::npos);
    CHECK(text.find("CONSOLE") == std::string::npos);  // the page logs nothing
  }
  const fs::path counts = dir / "counts.txt";
  const std::string py = "python3 \"" + std::string(PUPPETRY_SOURCE_DIR) + "/tests/demo/png_figures.py\" \"" +
                         shot.string() + "\" 90 680 > \"" + counts.string() + "\"";
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) {
    WARN("SKIPPED: python3 not found; screenshot at " + shot.string() + " not checked");
    return;
  }
  REQUIRE(std::system(py.c_str()) == 0);
  int left = 0, right = 0, w = 0, h = 0;
  REQUIRE(std::sscanf(slurp(counts).c_str(), "left=%d right=%d width=%d height=%d", &left, &right, &w, &h) == 4);
  INFO("screenshot " << shot.string() << ": performer pixels " << left << ", character pixels " << right);
  CHECK(w == 1280);
  CHECK(h == 800);
  CHECK(left > 300);
  CHECK(right > 300);
}

TEST_CASE("viewer helpers: labels from an Intention, timeline bands, safe embedding", "[demo][viewer]") {
  const std::vector<std::string> names = author::demo_motion_names();
  Intention in;
  CHECK(viewer::label_of(in, names).mode == "DM");
  CHECK(viewer::label_of(in, names).motion == "-");
  CHECK(viewer::label_of(in, names).user_parts == "head,torso,left_arm,right_arm,left_leg,right_leg");
  in.mode = Mode::HC;
  in.motion = 1;
  in.user_parts = BodyPartMask(1u << kBodyRightArm);
  CHECK(viewer::label_of(in, names).motion == "walk_forward");
  CHECK(viewer::label_of(in, names).user_parts == "right_arm");
  in.mode = Mode::MC;
  CHECK(viewer::label_of(in, names).user_parts == "-");
  const std::vector<double> t = {0, 0.1, 0.2, 0.3};
  const std::vector<viewer::FrameLabel> l = {{"MC", "idle", "-"}, {"MC", "idle", "-"}, {"DM", "-", "all"}, {"MC", "idle", "-"}};
  const auto b = viewer::bands_of(t, l);
  REQUIRE(b.size() == 3);
  CHECK(b[0].t1 == Approx(0.2));
  CHECK(b[2].t1 == Approx(0.4));
  viewer::ViewerData d;
  d.title = "</script><b>";
  const std::string html = viewer::viewer_html(d);
  CHECK(html.find("</script><b>") == std::string::npos);  // data cannot close the script element
}
