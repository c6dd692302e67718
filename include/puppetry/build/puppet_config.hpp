// puppetry — PuppetConfig: the one configuration of build_puppet (offline): the motions, the
// recogniser (default or the paper's, its window), the retargeting of performer examples and the
// rule that cuts library clips. The recogniser's window is RecogniserConfig::window_ms (default
// method) or paper_window_ms (paper): read in build_puppet only.
#pragma once

#include <puppetry/build/puppet_motions.hpp>
#include <puppetry/control/retarget.hpp>
#include <puppetry/input/tracker_model.hpp>
#include <puppetry/recognition/paper/joint_labels.hpp>
#include <puppetry/recognition/performer_examples.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <optional>
#include <string>
#include <vector>

namespace puppetry {

/// The default recogniser's configuration the puppet measured best: the library's defaults on
/// mocap alone; with performer-space examples in the training set performer_recogniser_config()
/// (whole-window part rule, root travel block) with DM at 3 of the 6 body parts out (instead of
/// 4) and the per-joint speed block at 0.5 (instead of 2) — the thresholds are calibrated across
/// "subjects" that include the in-place examples (wide). Measured on the shipped demo performer
/// (data/demo, puppetry-puppet): agreement with performer.tsv 60 % -> 71 %, the DM segment 0 % -> 93 %.
inline RecogniserConfig puppet_recogniser_config(bool with_performer_examples) {
  RecogniserConfig c;
  if (with_performer_examples) {
    c = performer_recogniser_config();
    c.dm_out_parts = 3;
    c.speed_weight = 0.5;
    c.travel_sd_floor = 0.1;  // the demo's in-place training sets: travel sd ~2 mm/s (docs/latency.md)
  }
  return c;
}

/// Which recogniser the model trains.
enum class PuppetMethod { Default, Paper };

struct PuppetConfig {
  std::vector<std::string> motions = puppet_motions();  ///< model = library motion order
  PuppetMethod method = PuppetMethod::Default;
  /// The default recogniser's configuration; unset = puppet_recogniser_config(the sources hold
  /// performer takes).
  std::optional<RecogniserConfig> recogniser;
  /// How performer frames enter the recogniser's space (and the Controller's retargeting,
  /// PuppetModel::controller_options): every joint with a non-zero confidence counts as tracked
  /// (Kinect SDKs' inferred joints have good positions).
  RetargetOptions retarget = [] {
    RetargetOptions o;
    o.min_confidence = 0.001f;
    return o;
  }();
  double rate = 30.0;                ///< tracker rate (Hz) of the database and the runtime
  double min_piece_seconds = 0.25;   ///< labelled segments shorter than this are not played
  /// Training in tracker space (default method): by default on for tracker input when the
  /// sources hold no performer take (the recogniser is then performer_recogniser_config() unless
  /// `recogniser` is set); set tracker_space.tracker_input = false for a mocap performer.
  TrackerSpaceOptions tracker_space;
  // The paper's method (method == Paper).
  MotionLabels labels = MotionLabels::paper();  ///< active / constrained joints per motion
  double paper_window_ms = 256.0;    ///< the paper's window (Sect. 6.1)
  int paper_stride = 2;              ///< training windows: every n-th end frame
  bool paper_gate = true;            ///< the stillness gate

  /// The default recogniser's configuration for these sources (the optional, or the puppet's).
  RecogniserConfig recogniser_for(bool with_performer_examples) const {
    return recogniser ? *recogniser : puppet_recogniser_config(with_performer_examples);
  }
};

}  // namespace puppetry
