// puppetry-author — the demo material the repository ships in data/demo/ (DESIGN.md "Data": the
// project's own small motion set): the CMU-style skeleton demo.asf, the authored clips
// demo_NN.amc at 120 fps with INDEX.tsv in the CMU index format, and the scripted performer
// recording performer.jsonl with its ground truth performer.tsv. All of it deterministic.
#pragma once

#include "demo_performer.hpp"

#include <puppetry/core/clip.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace puppetry {
namespace author {

constexpr double kClipFps = 120.0;
inline const char* kSubject = "demo";

/// One authored clip: its plan, the rounded dof frames and the file name.
struct AuthoredClip {
  std::string file;   ///< e.g. "demo_04.amc"
  int trial = 0;
  ClipPlan plan;
  std::vector<DofFrame> frames;
};

inline std::string trial_file(int trial) {
  char b[32];
  std::snprintf(b, sizeof b, "%s_%02d.amc", kSubject, trial);
  return b;
}

/// All clips of the demo database, in INDEX order.
inline std::vector<AuthoredClip> authored_clips() {
  const Body& body = demo_character();
  const BodyGeometry g = geometry_of(body);
  std::vector<AuthoredClip> out;
  int trial = 0;
  for (ClipPlan& plan : demo_clip_plans(g)) {
    AuthoredClip c;
    c.trial = ++trial;
    c.file = trial_file(c.trial);
    const int n = static_cast<int>(std::floor(plan.duration * kClipFps + 1e-9)) + 1;
    for (int k = 0; k < n; ++k) {
      DofFrame f = solve(body, plan.spec(k / kClipFps));
      round_frame(body, f);
      c.frames.push_back(std::move(f));
    }
    c.plan = std::move(plan);
    out.push_back(std::move(c));
  }
  return out;
}

/// An authored clip as a puppetry Clip on the demo skeleton (what the ASF/AMC reader gives).
inline Clip to_clip(const AuthoredClip& a) {
  Clip c;
  c.name = std::string(kSubject) + "_" + (a.trial < 10 ? "0" : "") + std::to_string(a.trial);
  c.skeleton = demo_character().skeleton;
  c.fps = kClipFps;
  for (const auto& f : a.frames) c.frames.push_back(pose_of(demo_character(), f));
  return c;
}

inline std::string amc_text(const AuthoredClip& c) {
  std::string s = "#!OML:ASF demo.asf\n# authored by puppetry-author (examples/author): " + c.plan.motion +
                  ", procedural key frames; project-made, not CMU data\n:FULLY-SPECIFIED\n:DEGREES\n";
  s.reserve(c.frames.size() * 480);
  for (std::size_t k = 0; k < c.frames.size(); ++k) append_amc_frame(demo_character(), c.frames[k], static_cast<int>(k + 1), s);
  return s;
}

/// Heading (degrees, +Y) of the root's forward axis.
inline double root_heading_deg(const DofFrame& f) {
  const Eigen::Vector3d z = euler_xyz_deg(f.angles[0]) * Eigen::Vector3d::UnitZ();
  return std::atan2(z.x(), z.z()) / kDeg;
}

/// Segments column: frame ranges (1-based, inclusive) per class; jumps are framed by idle.
inline std::string segments_of(const AuthoredClip& c) {
  const int n = static_cast<int>(c.frames.size());
  if (c.plan.motion.rfind("jump", 0) != 0) return c.plan.motion + ":1-" + std::to_string(n);
  // Jump: from the first frame the root moves noticeably (crouch) to the end of the recovery.
  const double h0 = c.frames[0].root_pos.y();
  int a = 0, b = n - 1;
  while (a < n - 1 && std::abs(c.frames[a].root_pos.y() - h0) < 0.01) ++a;
  while (b > a && std::abs(c.frames[b].root_pos.y() - h0) < 0.01) --b;
  return "idle:1-" + std::to_string(a) + ";" + c.plan.motion + ":" + std::to_string(a + 1) + "-" + std::to_string(b + 1) +
         ";idle:" + std::to_string(b + 2) + "-" + std::to_string(n);
}

/// INDEX.tsv in the CMU index format (same columns as ../shared/data/cmu/INDEX.tsv).
inline std::string index_text(const std::vector<AuthoredClip>& clips) {
  std::string s =
      "file\tsubject\ttrial\tclass\tframes\tsource_repo\tsource_path\tcmu_description\tfps\tsegments\troot_rise_m\t"
      "heading_change_deg\tmean_speed_mps\tsource_commit\tgit_blob\tline_endings\tnotes\n";
  for (const auto& c : clips) {
    const int n = static_cast<int>(c.frames.size());
    double top = -1e9, path = 0, turn = 0;
    for (int k = 0; k < n; ++k) {
      top = std::max(top, c.frames[k].root_pos.y());
      if (k) {
        Eigen::Vector3d d = c.frames[k].root_pos - c.frames[k - 1].root_pos;
        d.y() = 0;
        path += d.norm();
        double dh = root_heading_deg(c.frames[k]) - root_heading_deg(c.frames[k - 1]);
        while (dh > 180) dh -= 360;
        while (dh < -180) dh += 360;
        turn += dh;
      }
    }
    const double dur = (n - 1) / kClipFps;
    s += c.file + "\t" + kSubject + "\t" + std::to_string(c.trial) + "\t" + c.plan.motion + "\t" + std::to_string(n) +
         "\tpuppetry\texamples/author\t" + c.plan.description + "\t120\t" + segments_of(c) + "\t" +
         fmt(top - c.frames[0].root_pos.y(), 3) + "\t" + fmt(turn, 1) + "\t" + fmt(path / dur, 2) +
         "\t\t\tLF\tproject-authored procedural clip (puppetry-author); not CMU data\n";
  }
  return s;
}

inline const char* kPerformerSource =
    "puppetry-author scripted performer (synthetic, in place; world frame: metres, +Y up, floor y=0, "
    "the performer faces +Z, its left is +X; seeded noise 4 mm)";

inline const char* kMimicrySource =
    "puppetry-author teach take: the scripted performer mimicking each motion on the spot (performer-space "
    "training examples; synthetic, world frame as performer.jsonl; seeded noise 4 mm)";

/// Every file of data/demo/ by name, with its exact content.
inline std::map<std::string, std::string> demo_material() {
  std::map<std::string, std::string> files;
  files["demo.asf"] = asf_text(demo_character(), "puppetry-demo",
                               "Demo character for puppetry, authored by puppetry-author (examples/author).");
  const auto clips = authored_clips();
  for (const auto& c : clips) files[c.file] = amc_text(c);
  files["INDEX.tsv"] = index_text(clips);
  files["performer.jsonl"] = recording_text(performer_frames(), kPerformerRate, kPerformerSource);
  files["performer.tsv"] = performer_truth_text(performer_script(geometry_of(demo_performer_body())));
  files["mimicry.jsonl"] = recording_text(mimicry_frames(), kPerformerRate, kMimicrySource);
  files["mimicry.tsv"] = performer_truth_text(mimicry_script(geometry_of(demo_performer_body())));
  return files;
}

/// Writes the material into `dir` (created if needed); returns the names written.
inline std::vector<std::string> write_demo_material(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> names;
  for (const auto& [name, text] : demo_material()) {
    std::ofstream f(dir / name, std::ios::binary);
    if (!f) throw Error("puppetry-author: cannot write " + (dir / name).string());
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!f) throw Error("puppetry-author: write failed for " + (dir / name).string());
    names.push_back(name);
  }
  return names;
}

}  // namespace author
}  // namespace puppetry
