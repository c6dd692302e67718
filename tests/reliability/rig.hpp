// Reliability test support (issue 7): a complete controller rig — character, motion library,
// default recogniser trained on the library's clips — over real CMU clips when the data folder is
// present (subject 16: idle, walk, run, jump), else over the synthetic CMU-like clips of
// tests/controller, plus the performer clip a PerformerSimulator plays. Used by the tracker-fault
// tests, the soak test / puppetry-soak and the thread-sharing test.
#pragma once

#include <adapters/asf/asf.hpp>
#include <adapters/asf/clip_index.hpp>

#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/input/performer_simulator.hpp>
#include <puppetry/recognition/heading_features.hpp>
#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/puppet_recogniser.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include "../controller/scenario.hpp"

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace reliability {

using namespace puppetry;

/// $PUPPETRY_DATA/cmu (default ../shared/data/cmu) when it holds INDEX.tsv, else empty.
inline std::filesystem::path cmu_dir() {
  std::filesystem::path d = PUPPETRY_DEFAULT_DATA;
  if (const char* env = std::getenv("PUPPETRY_DATA"); env && *env) d = env;
  d /= "cmu";
  return std::filesystem::exists(d / "INDEX.tsv") ? d : std::filesystem::path();
}

/// Frames [first, last] (1-based, inclusive) of a clip as a new clip.
inline Clip cut(const Clip& c, int first, int last, const std::string& name) {
  Clip r;
  r.name = name;
  r.skeleton = c.skeleton;
  r.fps = c.fps;
  for (int k = first - 1; k < last && k < c.frame_count(); ++k) r.frames.push_back(c.frames[k]);
  return r;
}

struct Rig {
  bool real = false;                 ///< real CMU clips (else synthetic)
  Skeleton character;
  MotionLibrary library;
  std::shared_ptr<const RecogniserModel> model;
  std::vector<Clip> performer;       ///< clips the performer simulator plays (idle, walk, run, jump)

  // The library is not cut from the database's clips: an empty clip map (the player chooses).
  using Ctl = Controller<PuppetRecogniser>;
  std::unique_ptr<Ctl> controller(ControllerOptions opt = {}) const {
    return std::make_unique<Ctl>(character, library, PuppetRecogniser(model, std::make_shared<const LibraryClipMap>()), opt);
  }
};

inline Rig make_rig() {
  Rig rig;
  const std::vector<std::string> motions = {"idle", "walk_forward", "run_forward", "jump_low"};
  RecogniserConfig cfg;  // the library's defaults, calibrated across windows (one subject)
  cfg.calibrate = RecogniserConfig::kAcrossWindow;
  MotionDatabase<HeadingFeatures> db(motions, HeadingFeatures(cfg.parts));
  const std::filesystem::path cmu = cmu_dir();
  if (!cmu.empty()) {
    rig.real = true;
    const auto rows = asf::read_clip_index((cmu / "INDEX.tsv").string());
    asf::ClipLoader loader;
    auto load = [&](const std::string& file) -> Clip {
      for (const auto& r : rows)
        if (r.file == file) {
          Clip c = loader.load(r);
          std::vector<LabelSegment> segs;
          for (const auto& s : r.segments) segs.push_back({s.cls, s.first, s.last});
          db.add_clip(c, r.subject, r.cls, segs);
          return c;
        }
      throw Error("reliability rig: " + file + " not in INDEX.tsv");
    };
    const Clip walk = load("16/16_15.amc"), walk2 = load("16/16_16.amc");
    const Clip run = load("16/16_35.amc"), run2 = load("16/16_36.amc");
    const Clip jump = load("16/16_01.amc"), jump2 = load("16/16_02.amc");
    rig.character = walk.skeleton;
    rig.library.add_motion("idle", {cut(jump2, 1, 198, "16_02_idle")});
    rig.library.add_motion("walk_forward", {walk});
    rig.library.add_motion("run_forward", {run});
    rig.library.add_motion("jump_low", {cut(jump, 72, 272, "16_01_jump")});
    rig.performer = {cut(jump2, 1, 198, "idle"), walk2, run2, jump};
  } else {
    rig.character = synth::cmu_like();
    MotionLibrary lib = synth::library(rig.character);
    for (const auto& m : lib.motions) {
      const int i = db.motion_index(m.name);
      if (i < 0) continue;
      rig.library.add_motion(m.name, {lib.clips[m.clips[0]]});
      for (int c : m.clips) db.add_clip(lib.clips[c], "synthetic", m.name, {});
    }
    for (const auto& m : rig.library.motions) rig.performer.push_back(rig.library.clips[m.clips[0]]);
  }
  db.build_windows(FeatureWindow::frames_for(cfg.window_ms, db.rate));
  std::vector<int> train(db.windows.size());
  for (std::size_t i = 0; i < train.size(); ++i) train[i] = static_cast<int>(i);
  rig.model = std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
  return rig;
}

}  // namespace reliability
