// puppetry — PuppetModel: what build_puppet produced, immutable and shared (offline product,
// runtime input; paper Fig. 2 "pre-processing" output): the character, the motion library it
// plays, the recogniser model (default or the paper's) over the same motions, the map from the
// recogniser's database clips to library clips, and the options the Controller needs. An engine
// keeps a std::shared_ptr<const PuppetModel> and makes one recogniser per character from it.
#pragma once

#include <puppetry/build/puppet_config.hpp>
#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/controller.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/input/performer_space.hpp>
#include <puppetry/recognition/library_clip_map.hpp>
#include <puppetry/recognition/paper/paper_puppet_recogniser.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>
#include <puppetry/recognition/puppet_recogniser.hpp>
#include <puppetry/recognition/recogniser.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace puppetry {

/// What one performer take contributed.
struct TakeReport {
  std::string name, person;
  int clips = 0;
  long frames = 0;
  std::map<std::string, long> frames_per_motion;
  std::string note;  ///< why the take was left out ("" when used)
};

/// What build_puppet did (for messages).
struct BuildReport {
  int database_clips = 0, windows = 0, library_clips = 0;
  std::vector<TakeReport> takes;
};

struct PuppetModel {
  std::vector<std::string> motions;  ///< = library.motions names, = the recogniser's motions
  PuppetMethod method = PuppetMethod::Default;
  double rate = 30.0;                ///< tracker rate (Hz)
  Skeleton character;
  std::string character_name;
  MotionLibrary library;
  std::shared_ptr<const LibraryClipMap> clip_map;
  RetargetOptions retarget;          ///< the Controller's retargeting (as the examples were made)
  BodyProportions idle_proportions;  ///< the database's mean idle pose (standing calibration); invalid when no idle

  // Default method.
  std::shared_ptr<const RecogniserModel> recogniser_model;

  // Paper method: the training features (PaperRecogniser recomputes its thresholds from them,
  // milliseconds), the labels and the labels -> library motion map.
  MotionLabels labels;
  PaperRecogniserOptions paper_options;
  int paper_window_frames = 0;
  std::vector<std::vector<std::vector<float>>> paper_training;
  std::vector<int> paper_to_library;

  BuildReport report;

  /// The recogniser's window in frames (the config's window_ms / paper_window_ms at `rate`).
  int window_frames() const {
    return method == PuppetMethod::Paper ? paper_window_frames : (recogniser_model ? recogniser_model->window_frames : 0);
  }

  /// A default-method recogniser for one character (Intention::clip in library space).
  PuppetRecogniser recogniser() const {
    if (method != PuppetMethod::Default || !recogniser_model)
      throw Error("PuppetModel: built for the paper's method; use paper_recogniser()");
    return PuppetRecogniser(recogniser_model, clip_map);
  }

  /// A paper-method recogniser for one character.
  PaperPuppetRecogniser paper_recogniser() const {
    if (method != PuppetMethod::Paper) throw Error("PuppetModel: built for the default method; use recogniser()");
    auto rec = std::make_shared<PaperRecogniser<float>>(labels, PaperFeatures<float>(), paper_training, paper_options);
    return PaperPuppetRecogniser(std::move(rec), paper_window_frames, paper_to_library);
  }

  /// The Controller's options for this model: its defaults with the model's retargeting.
  ControllerOptions controller_options() const {
    ControllerOptions o;
    o.retarget = retarget;
    return o;
  }
};

}  // namespace puppetry
