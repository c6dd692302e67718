// puppetry — one entry for every tracker file the project reads (issue 14 item 0; paper Sect. 6.1:
// the tracker's skeleton in): UTKinect-Action3D, MSR Action3D, MediaPipe Pose, Azure Kinect
// body tracking, each as 15-joint tracker frames (per body, body ids kept) ready for
// FollowedBody and NormalisedSource. Header-only, needs nlohmann-json.
#pragma once

#include <adapters/datasets/datasets.hpp>
#include <adapters/k4abt/k4abt.hpp>
#include <adapters/mediapipe/mediapipe.hpp>

#include <puppetry/core/joint_map.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace puppetry {
namespace trackers {

namespace detail {
inline std::string fps_text(double rate) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", rate);
  return b;
}
}  // namespace detail

/// The formats read_tracker_file() knows, as given to `puppetry-puppet --tracker FORMAT FILE`.
inline const std::vector<std::string>& tracker_formats() {
  static const std::vector<std::string> f = {"utkinect", "msr-action3d", "mediapipe", "k4abt"};
  return f;
}

/// A tracker file as 15-joint frames (TrackerJoints) in file order; several bodies of one
/// instant share a time and differ in `bodies`.
struct TrackerTake {
  std::string format, path;
  std::string source_set;          ///< the file's own joint set ("kinect_v1", "mediapipe_pose", ...)
  double rate = 30.0;              ///< the file's nominal frames per second
  std::vector<TrackerFrame> frames;
  std::vector<int> bodies;         ///< body id per frame (0 for single-body formats)
  std::string note;                ///< one line about the file (hip-centred, bodies, ...)

  std::size_t size() const { return frames.size(); }
  /// As a skeleton source (joint set tracker15).
  FrameSequence sequence() const { return FrameSequence(tracker_joint_set(), rate, frames, bodies); }
};

/// Reads FILE in FORMAT (tracker_formats()); throws puppetry::Error naming an unknown format, or
/// the reader's error (file and line or frame).
inline TrackerTake read_tracker_file(const std::string& format, const std::string& path) {
  TrackerTake t;
  t.format = format;
  t.path = path;
  if (format == "utkinect" || format == "msr-action3d") {
    const datasets::DatasetFrames d = datasets::read_dataset_file(format, path);
    const JointMap m = tracker_map_for(d.joints);
    t.source_set = d.joints.name;
    t.rate = d.rate;
    t.frames.resize(d.frames.size());
    for (std::size_t k = 0; k < d.frames.size(); ++k) m.apply(d.frames[k], t.frames[k]);
    t.bodies.assign(t.frames.size(), 0);
    t.note = std::to_string(d.frames.size()) + " frames";
  } else if (format == "mediapipe") {
    const mediapipe::Take m = mediapipe::read_mediapipe(path);
    t.source_set = "mediapipe_pose";
    t.rate = m.rate;
    t.frames = m.frames;
    t.bodies = m.bodies;
    t.note = std::to_string(m.frames.size()) + " frames (" + m.layout + ", " + (m.timed ? "timed" : "untimed") + ", " +
             detail::fps_text(m.rate) + " fps)" + (m.hip_centred ? ", hip-centred" : "") +
             (m.floor_from_feet ? ": floor from the feet, no root travel" : "");
  } else if (format == "k4abt") {
    const k4abt::Take k = k4abt::read_k4abt(path);
    t.source_set = "k4abt";
    t.rate = k.rate;
    t.frames = k.frames;
    t.bodies = k.bodies;
    t.note = std::to_string(k.file_frames) + " frames, " + std::to_string(k.body_count) + " bod" + (k.body_count == 1 ? "y" : "ies");
  } else {
    std::string names;
    for (const auto& f : tracker_formats()) names += (names.empty() ? "" : ", ") + f;
    throw Error("tracker format '" + format + "' is not one of " + names);
  }
  return t;
}

}  // namespace trackers
}  // namespace puppetry
