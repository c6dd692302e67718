// puppetry-bench — a trained default recogniser (DESIGN.md item 6) for the per-frame cases: on
// the real CMU clips (../shared/data/cmu via the ASF loader) when present, else the project's
// data/demo clips, else synthetic in-place motions (one per paper motion), and the tracker frames
// to replay through it.
#pragma once

#include "bench_data.hpp"
#include "cmu_fixture.hpp"
#include <synthetic_frames.hpp>  // tests/support

#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace puppetry_bench {

inline std::vector<std::string> paper_motion_names() {
  return {"idle", "walk_forward", "walk_right", "walk_left", "run_forward", "run_right", "run_left", "jump_low", "jump_high"};
}

struct TrainedRecogniser {
  std::shared_ptr<const puppetry::MotionDatabase<puppetry::HeadingFeatures>> db;  ///< the tracker-frame database
  std::shared_ptr<const puppetry::RecogniserModel> model;
  std::vector<puppetry::TrackerFrame> replay;  ///< frames to push (a whole database clip)
  std::string source;                          ///< "CMU (47 clips)" or "synthetic"
};

using puppetry_support::synthetic_motion_frame;

inline const TrainedRecogniser& trained_recogniser() {
  static const TrainedRecogniser r = [] {
    using namespace puppetry;
    TrainedRecogniser t;
    RecogniserConfig cfg;  // the defaults (512 ms, PCA 16, k 9)
    const double rate = 30.0;
    auto dbp = std::make_shared<MotionDatabase<HeadingFeatures>>(paper_motion_names(), HeadingFeatures(cfg.parts), rate);
    MotionDatabase<HeadingFeatures>& db = *dbp;
    bool loaded = false;
#if PUPPETRY_BENCH_HAVE_ASF
    if (const CmuData* cmu = cmu_data()) {
      for (std::size_t k = 0; k < cmu->rows.size(); ++k) {
        const auto& row = cmu->rows[k];
        std::vector<LabelSegment> segs;
        for (const auto& s : row.segments) segs.push_back({s.cls, s.first, s.last});
        db.add_clip(cmu->clips[k], row.subject, row.cls, segs);
      }
      t.source = cmu->source;
      loaded = true;
    }
#endif
    if (!loaded) {
      for (int i = 0; i < static_cast<int>(db.motions.size()); ++i)
        for (int s = 0; s < 2; ++s) {
          std::vector<TrackerFrame> frames;
          for (int k = 0; k < 300; ++k) frames.push_back(synthetic_motion_frame(i, k + 37 * s, rate));
          db.add_frames("synthetic_" + std::to_string(i) + "_" + std::to_string(s), "s" + std::to_string(s), i, frames);
        }
      t.source = "synthetic (9 motions x 2 clips x 300 frames)";
    }
    db.build_windows(FeatureWindow::frames_for(cfg.window_ms, rate));
    std::vector<int> train(db.windows.size());
    for (std::size_t w = 0; w < train.size(); ++w) train[w] = static_cast<int>(w);
    t.model = std::make_shared<const RecogniserModel>(train_recogniser(db, train, cfg));
    // Replay: the longest clip, looped by the caller.
    std::size_t best = 0;
    for (std::size_t c = 0; c < db.clips.size(); ++c)
      if (db.clips[c].frames.size() > db.clips[best].frames.size()) best = c;
    t.replay = db.clips[best].frames;
    t.db = dbp;
    return t;
  }();
  return r;
}

}  // namespace puppetry_bench
