// puppetry — shared parts of the real Kinect dataset readers (DESIGN.md "Real trackers"): the
// camera-to-world convention, number parsing with file:line errors, and the frames container.
#pragma once

#include <puppetry/core/joint_map.hpp>
#include <puppetry/core/skeleton.hpp>
#include <puppetry/core/tracker_frame.hpp>
#include <puppetry/input/skeleton_source.hpp>

#include <Eigen/Core>

#include <charconv>
#include <cmath>
#include <cstddef>
#include <string>
#include <system_error>
#include <vector>

namespace puppetry {
namespace datasets {

/// How dataset readers place joints.
///  kWorld (default): puppetry's world convention. Kinect camera space (x to the sensor's left,
///    y up, z = depth away from the sensor) is turned 180 degrees about the vertical axis:
///    world = (-x, y, -z). The sensor sits at the origin looking along -Z; a performer facing the
///    sensor faces +Z with their left at +X, exactly like a character's rest pose, so a
///    performer facing the camera drives a character facing +Z (towards the camera that shows
///    it from the front). This is a rotation, not a mirror: the performer's left stays the
///    character's left. The sensor's tilt is not removed here (see tracker_normaliser.hpp).
///  kCamera: the file's camera-space numbers, unchanged.
enum class Coordinates { kWorld, kCamera };

/// Kinect camera space -> puppetry world (rotation by 180 degrees about +Y).
inline Eigen::Vector3d camera_to_world(const Eigen::Vector3d& p) { return Eigen::Vector3d(-p.x(), p.y(), -p.z()); }

/// Frames read from one dataset file.
struct DatasetFrames {
  std::string path;
  JointSet joints;                 ///< the file's joint set (name "kinect_v1" or "msr_action3d")
  double rate = 30.0;              ///< clock of frame_ids (UTKinect: 30 ids/s; MSR: 15 frames/s)
  std::vector<TrackerFrame> frames;
  std::vector<int> frame_ids;      ///< UTKinect: frame id; MSR Action3D: 1-based frame index
  int duplicates = 0;              ///< UTKinect: lines whose id repeated the previous line's id
  int lines = 0;                   ///< data lines read

  std::size_t size() const { return frames.size(); }
  /// As a skeleton source (rate: UTKinect's nominal 30, MSR's 15).
  FrameSequence sequence() const { return FrameSequence(joints, rate, frames); }
  /// The frames whose id lies in [first, last] (inclusive), e.g. a MIMICRY.tsv row's range.
  DatasetFrames range(int first, int last) const {
    DatasetFrames r;
    r.path = path;
    r.joints = joints;
    r.rate = rate;
    for (std::size_t k = 0; k < frames.size(); ++k)
      if (frame_ids[k] >= first && frame_ids[k] <= last) {
        r.frames.push_back(frames[k]);
        r.frame_ids.push_back(frame_ids[k]);
      }
    return r;
  }
};

namespace detail {

[[noreturn]] inline void fail(const std::string& path, int line, const std::string& what) {
  throw Error(path + ":" + std::to_string(line) + ": " + what);
}

/// Splits a line into whitespace-separated fields (views into `s`).
inline void split_ws(const std::string& s, std::vector<std::pair<const char*, const char*>>& out) {
  out.clear();
  const char* p = s.data();
  const char* e = p + s.size();
  while (p < e) {
    while (p < e && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
    const char* b = p;
    while (p < e && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
    if (p > b) out.emplace_back(b, p);
  }
}

inline double parse_double(const std::pair<const char*, const char*>& f, const std::string& path, int line,
                           const char* what) {
  double v = 0;
  const char* b = f.first;
  if (b < f.second && *b == '+') ++b;
  auto r = std::from_chars(b, f.second, v);
  if (r.ec != std::errc() || r.ptr != f.second)
    fail(path, line, std::string(what) + " '" + std::string(f.first, f.second) + "' is not a number");
  if (!std::isfinite(v)) fail(path, line, std::string(what) + " is not finite");
  return v;
}

}  // namespace detail
}  // namespace datasets
}  // namespace puppetry
