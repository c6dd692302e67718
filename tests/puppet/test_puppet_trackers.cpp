// puppetry-puppet --tracker (issue 14 "Done when"): the real BlazePose squats (no confident
// locomotion, finite), and a CMU walk written by the project's own conversion as a MediaPipe take
// (33 landmarks, hip-centred, y down) and as a k4abt take (32 joints, mm) recognised like the
// same clip as 15 tracker joints (within 5 points). Skipped without ../shared/data.
#include "test_data.hpp"
#include "test_text.hpp"

#include <adapters/asf/asf.hpp>
#include <adapters/k4abt/k4abt.hpp>
#include <adapters/mediapipe/mediapipe.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace puppetry;

namespace {

using puppetry_test::slurp;  // tests/support/test_text.hpp

using puppetry_test::fresh_dir;

using puppetry_test::q;

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = "timeout 300 " + q(PUPPETRY_PUPPET_EXE) + " " + args + " > " + q(log) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Share of timeline frames in `mode` (and `motion`, unless empty).
double share_of(const nlohmann::json& t, const std::string& mode, const std::string& motion = "") {
  long n = 0, k = 0;
  for (const auto& e : t) {
    ++n;
    if (e["mode"] == mode && (motion.empty() || e["motion"] == motion)) ++k;
  }
  return n ? double(k) / n : 0.0;
}

}  // namespace

TEST_CASE("puppet --tracker mediapipe on the real squats: no confident locomotion, finite", "[puppet][trackers][data]") {
  const fs::path file = puppetry_test::data_dir() / "mediapipe" / "pose_squats_3d.full.json";
  const fs::path path = fs::exists(file) ? file : fs::path();
  PUPPETRY_REQUIRE_DATA(path, "../shared/data/mediapipe/pose_squats_3d.full.json");
  const fs::path out = fresh_dir("tracker-squats");
  REQUIRE(run("--tracker mediapipe " + q(path) + " --quiet --out " + q(out), out / "log.txt") == 0);
  const auto t = nlohmann::json::parse(slurp(out / "timeline.json"));
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(t.size() > 350);
  double loco = 0;
  for (const char* m : {"walk_forward", "walk_right", "walk_left", "run_forward", "run_right", "run_left", "jump_low", "jump_high"})
    loco += share_of(t, "MC", m);
  WARN("real squats: DM " << 100 * share_of(t, "DM") << " %, HC " << 100 * share_of(t, "HC") << " %, MC " << 100 * share_of(t, "MC")
                          << " % (locomotion " << 100 * loco << " %) of " << t.size() << " frames");
  CHECK(loco <= 0.10);
  CHECK(s.dump().find("\"finite\":true") != std::string::npos);
  // Hip-centred input, floor from the feet: the character squats on the spot (no root travel
  // across the floor; its hips go down and up with the performer's).
  double x0 = 1e9, x1 = -1e9, z0 = 1e9, z1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (std::size_t k = 30; k < t.size(); ++k) {  // after the retargeter's calibration frames
    const auto& r = t[k]["root"];
    x0 = std::min(x0, r[0].get<double>()), x1 = std::max(x1, r[0].get<double>());
    y0 = std::min(y0, r[1].get<double>()), y1 = std::max(y1, r[1].get<double>());
    z0 = std::min(z0, r[2].get<double>()), z1 = std::max(z1, r[2].get<double>());
  }
  WARN("real squats: character root x " << x0 << " .. " << x1 << ", y " << y0 << " .. " << y1 << ", z " << z0 << " .. " << z1 << " m");
  CHECK(x1 - x0 < 0.2);
  CHECK(z1 - z0 < 0.2);
  CHECK(y1 - y0 > 0.2);
}

TEST_CASE("puppet --tracker: a CMU walk as MediaPipe and k4abt takes is recognised like the same clip as 15 joints", "[puppet][trackers][cmu]") {
  const fs::path cmu = puppetry_test::cmu_dir();
  PUPPETRY_REQUIRE_DATA(cmu, "CMU clips");
  const fs::path asf_path = cmu / "16" / "16.asf", amc_path = cmu / "16" / "16_15.amc";
  const asf::Asf a = asf::read_asf(asf_path.string());
  const Clip clip = asf::read_amc(a, amc_path.string());
  const fs::path dir = fresh_dir("tracker-walk");
  // The project's own conversions: 30 fps, MediaPipe hip-centred y down (JSON lines), k4abt in mm.
  std::vector<double> times;
  mediapipe::write_mediapipe((dir / "walk_mediapipe.jsonl").string(), mediapipe::landmarks_from_clip(clip, 30.0, &times), times,
                             mediapipe::Layout::kJsonLines);
  const auto bodies = k4abt::bodies_from_clip(clip, 30.0, times);
  k4abt::write_k4abt((dir / "walk_k4abt.json").string(), bodies, times);
  const std::string db = " --database " + q(cmu / "INDEX.tsv") + " --quiet";
  struct Case {
    std::string name, args;
  };
  double mc[3] = {}, agree[3] = {};
  nlohmann::json first;
  int i = 0;
  for (const Case& c : {Case{"15 joints", "--performer-asf " + q(asf_path) + " --performer-amc " + q(amc_path)},
                        Case{"mediapipe", "--tracker mediapipe " + q(dir / "walk_mediapipe.jsonl")},
                        Case{"k4abt", "--tracker k4abt " + q(dir / "walk_k4abt.json")}}) {
    const fs::path out = dir / ("out-" + std::to_string(i));
    REQUIRE(run(c.args + db + " --out " + q(out), dir / ("log-" + std::to_string(i) + ".txt")) == 0);
    const auto t = nlohmann::json::parse(slurp(out / "timeline.json"));
    mc[i] = share_of(t, "MC", "walk_forward");
    if (i == 0) first = t;
    long same = 0;
    for (std::size_t k = 0; k < t.size() && k < first.size(); ++k) same += t[k]["mode"] == first[k]["mode"] && t[k]["motion"] == first[k]["motion"];
    agree[i] = first.empty() ? 0.0 : double(same) / first.size();
    WARN("16_15 walk as " << c.name << ": MC walk_forward " << 100 * mc[i] << " % of " << t.size() << " frames; same mode and motion as 15 joints on "
                          << 100 * agree[i] << " % of frames");
    ++i;
  }
  CHECK(mc[0] > 0.5);
  CHECK(std::abs(mc[1] - mc[0]) <= 0.05);
  CHECK(std::abs(mc[2] - mc[0]) <= 0.05);
  CHECK(agree[1] >= 0.95);
  CHECK(agree[2] >= 0.95);
}
