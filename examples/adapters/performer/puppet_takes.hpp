// puppetry adapters — performer files as build_puppet's PerformerTakes (offline; DESIGN.md "Real
// trackers", paper Sect. 6.2.2 personalization): a mimicry recording with its labels,
// the rows of a MIMICRY.tsv-format index (one take per recording, every person calibrated on
// their standing frames), and a teach recording (puppetry-puppet --teach). The file formats are
// read here; what the examples become is the library's (build/build_puppet.hpp).
#pragma once

#include <adapters/datasets/datasets.hpp>
#include <adapters/performer/mimicry_examples.hpp>
#include <adapters/performer/teach_recording.hpp>
#include <adapters/recording/recording.hpp>

#include <puppetry/build/performer_take.hpp>
#include <puppetry/build/puppet_sources.hpp>
#include <puppetry/input/skeleton_source.hpp>
#include <puppetry/input/tracker_normaliser.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace puppetry {
namespace performer {

/// A recording of a performer mimicking database motions in place with its performer.tsv-style
/// labels (labelled_take: calibrated on the first 15 fully tracked frames, every MC stretch of a
/// motion in `motions`, `margin` s trimmed at both ends, an example), subject "performer-examples".
inline PerformerTake mimicry_recording_take(const std::string& path, const std::vector<TimedLabel>& labels,
                                            const std::vector<std::string>& motions, double margin = 0.4) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw Error(path + ": mimicry examples not found");
  const recording::Recording r = recording::read_recording(path);
  FrameSequence seq = r.sequence();
  return labelled_take(seq, fs::path(path).filename().string(), labels, motions, margin);
}

/// What mimicry_index_takes read.
struct MimicryTakes {
  std::vector<PerformerTake> takes;
  int persons = 0, skipped_rows = 0;  ///< skipped: other:... rows (outside the database)
};

/// The recordings of a MIMICRY.tsv-format index (../shared/data/kinect/MIMICRY.tsv) as takes: each
/// person calibrated on their standing frames (calibration_frames: UTKinect standing between
/// actions, else still frames); every row of a motion in `motions` and every UTKinect standing
/// stretch (as idle) an example, subject = the person; thresholds recalibrated across persons.
/// Errors name the index and line (unknown class, missing file).
inline MimicryTakes mimicry_index_takes(const std::string& tsv, const std::vector<std::string>& motions, double rate = 30.0) {
  namespace fs = std::filesystem;
  if (!fs::exists(tsv)) throw Error(tsv + ": mimicry index not found");
  datasets::check_mimicry_classes(datasets::read_mimicry(tsv), motions, tsv);
  const MimicrySet set = load_mimicry(tsv, MimicryOptions{rate});
  const bool has_idle = std::find(motions.begin(), motions.end(), "idle") != motions.end();
  MimicryTakes out;
  std::vector<std::string> seen;
  for (const auto& r : set.recordings) {
    if (std::find(seen.begin(), seen.end(), r.person) == seen.end()) {
      seen.push_back(r.person);
      ++out.persons;
    }
    PerformerTake t;
    t.name = r.file;
    t.person = r.person;
    t.frames = r.frames.frames;
    t.reset = r.frames.reset;
    t.stance = calibration_frames(set, r.person);
    t.calibrate_thresholds = true;
    t.required = false;
    t.segment.assign(t.frames.size(), -1);
    std::vector<int> rows_here;
    for (int i : r.row)
      if (i >= 0 && std::find(rows_here.begin(), rows_here.end(), i) == rows_here.end()) rows_here.push_back(i);
    for (int i : rows_here) {
      const auto& row = set.rows[static_cast<std::size_t>(i)];
      if (!row.in_database() || std::find(motions.begin(), motions.end(), row.cls) == motions.end()) {
        ++out.skipped_rows;
        continue;
      }
      const int s = static_cast<int>(t.segments.size());
      t.segments.push_back({row.cls, r.person + ":" + row.cls + ":" + std::to_string(row.line)});
      for (std::size_t k = 0; k < t.frames.size(); ++k)
        if (r.row[k] == i) t.segment[k] = s;
    }
    if (has_idle) {
      const int s = static_cast<int>(t.segments.size());
      t.segments.push_back({"idle", r.person + ":standing"});
      for (std::size_t k = 0; k < t.frames.size(); ++k)
        if (r.standing[k]) t.segment[k] = s;
    }
    out.takes.push_back(std::move(t));
  }
  return out;
}

/// A teach recording (puppetry-puppet --teach CLASS, write_teach_recording) as a take of its
/// motion, which must be one of `motions`: every frame an example, calibrated on the take's own
/// fully tracked frames (for an in-place motion close to the person standing), subject "teach".
inline PerformerTake teach_take(const std::string& path, const std::vector<std::string>& motions) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw Error(path + ": teach recording not found");
  const recording::Recording r = recording::read_recording(path);
  const std::string motion = teach_motion(r.header);
  if (motion.empty())
    throw Error(path + ": not a teach recording (its source is \"" + r.header.source + "\", not \"" + kTeachSourcePrefix +
                "<class>\"; write one with puppetry-puppet --teach CLASS)");
  if (std::find(motions.begin(), motions.end(), motion) == motions.end())
    throw Error(path + ": teach recording of '" + motion + "', which is not a motion of the database");
  PerformerTake t;
  t.name = "teach:" + fs::path(path).filename().string();
  t.person = "teach";
  FrameSequence seq = r.sequence();
  read_tracker_frames(seq, t.frames, t.reset);
  for (const auto& f : t.frames)
    if (f.all_tracked()) t.stance.push_back(f);
  if (t.stance.size() < 15) throw Error(path + ": fewer than 15 fully tracked frames");
  t.segments.push_back({motion, t.name});
  t.segment.assign(t.frames.size(), 0);
  return t;
}

}  // namespace performer
}  // namespace puppetry
