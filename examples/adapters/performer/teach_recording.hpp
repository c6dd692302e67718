// puppetry — the teach step's files (DESIGN.md "Real trackers": a short teach step adds the
// performer's own examples): a taught motion is written as a recording (adapters/recording/,
// format version 1) whose `source` names the class, "puppetry-teach:<class>", and read back as
// examples. Needs puppetry::json.
#pragma once

#include <adapters/recording/recording.hpp>

#include <puppetry/recognition/motion_database.hpp>
#include <puppetry/recognition/performer_examples.hpp>

#include <string>
#include <vector>

namespace puppetry {
namespace performer {

inline constexpr const char* kTeachSourcePrefix = "puppetry-teach:";

/// Writes the frames of one taught motion (any joint set; `joints` names it, e.g.
/// tracker_joint_set() or kinect_v1_map().source) as a recording whose source is
/// "puppetry-teach:<motion>".
inline void write_teach_recording(const std::string& path, const std::string& motion, const std::vector<TrackerFrame>& frames,
                                  const JointSet& joints = tracker_joint_set(), double rate = 30.0) {
  recording::Header h;
  h.joints = joints;
  h.rate = rate;
  h.source = std::string(kTeachSourcePrefix) + motion;
  recording::write_recording(path, h, frames);
}

/// The motion a teach recording holds ("" when the recording is not one).
inline std::string teach_motion(const recording::Header& h) {
  const std::string p = kTeachSourcePrefix;
  return h.source.rfind(p, 0) == 0 ? h.source.substr(p.size()) : std::string();
}

/// Reads a teach recording and adds it to `db` as examples of its motion (teach()): mapped onto
/// the 15 TrackerJoints through tracker_map_for(joint set), resampled, run through `input`.
/// Throws puppetry::Error when the recording names no motion of the database.
template <class Features>
std::vector<int> add_teach_recording(MotionDatabase<Features>& db, const std::string& path, PerformerInput& input,
                                     const std::string& subject = "performer") {
  const recording::Recording r = recording::read_recording(path);
  const std::string m = teach_motion(r.header);
  if (m.empty()) throw Error(path + ": not a teach recording (source \"" + r.header.source + "\")");
  const JointMap map = tracker_map_for(r.header.joints);
  return teach(db, m, r.frames, &map, input, subject);
}

}  // namespace performer
}  // namespace puppetry
