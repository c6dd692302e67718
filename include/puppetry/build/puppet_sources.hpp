// puppetry — PuppetSources: what build_puppet builds a character from (offline; paper Sect. 4.1
// "motion sequences s_i, one class each" + Sect. 6.2.2 personalization, DESIGN.md "Real
// trackers"): labelled clips (the motion database and the library the character plays) and
// performer takes (tracker frames of a person performing database motions, labelled per frame).
// File formats stay in the adapters (examples/adapters/asf: a clip index; adapters/performer:
// MIMICRY rows, mimicry recordings, teach takes), which fill these structs.
#pragma once

#include <puppetry/core/clip.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/recognition/motion_database.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace puppetry {

/// A clip with its labels (INDEX.tsv semantics, label_source_frames): the row's class and its
/// labelled segments, 1-based inclusive source frames ("idle:1-71;jump:72-272"); no segments =
/// the whole clip is `row_class`. Segments of the model's motions become library clips.
struct LabelledClip {
  Clip clip;
  std::string subject;        ///< e.g. "16" (subject-aware threshold calibration)
  std::string row_class;      ///< e.g. "jump_low", "other:dance"
  std::vector<LabelSegment> segments;
  std::string skeleton_name;  ///< where the skeleton came from ("16.asf"), for messages
};

/// Tracker frames of one person performing, with the motion of each frame (examples in the
/// recogniser's runtime space: build_puppet runs them through a Retargeter of the character
/// calibrated on `stance`, as the Controller treats its performer).
struct PerformerTake {
  std::string name;                  ///< clip names and messages ("mimicry.jsonl")
  std::string person;                ///< subject of the example clips (threshold calibration across persons)
  std::vector<TrackerFrame> frames;  ///< 15 TrackerJoints at the model's rate
  std::vector<std::uint8_t> reset;   ///< per frame: 1 = starts a new stretch (after a gap); empty = none
  std::vector<TrackerFrame> stance;  ///< frames of this person standing (calibration); at least 1
  struct Segment {
    std::string motion;  ///< a motion of the model
    std::string name;    ///< clip name stem
  };
  std::vector<Segment> segments;
  std::vector<int> segment;          ///< per frame: index into `segments`, -1 = not an example
  int min_frames = 2;                ///< runs of fewer frames are dropped
  /// MIMICRY-style examples of several persons: the default recogniser's per-part and DM
  /// thresholds are recalibrated on these takes' windows across persons
  /// (calibrate_performer_thresholds).
  bool calibrate_thresholds = false;
  /// false: a take whose calibration fails is left out with a note (BuildReport) instead of an error.
  bool required = true;
};

/// Everything build_puppet reads.
struct PuppetSources {
  std::vector<LabelledClip> clips;  ///< the first clip's skeleton is the character's
  std::vector<PerformerTake> takes;
  std::string name;                 ///< for messages ("data/demo/INDEX.tsv")
};

}  // namespace puppetry
