// puppetry — UTKinect-Action3D reader (Kinect v1 SDK skeletons, 20 joints; Xia et al. 2012), a
// real tracker recording for the performer side (paper Sect. 6.1: Kinect input; DESIGN.md "Real
// trackers": resample by timestamp, the file's ids are irregular and sometimes duplicated).
//
// File: one line per stored skeleton, 61 numbers `frame_id x1 y1 z1 ... x20 y20 z20`, Kinect
// SDK v1 joint order (kinect_v1_map()'s source set), metres, camera space. frame_id counts the
// Kinect's 30 fps stream: time = frame_id / 30 s. Ids jump by 2-10 (gaps of several seconds
// happen) and some ids occur twice in a row; they never decrease (a decrease is an error).
// Duplicated ids: the two lines differ by about as much as three ids' worth of motion (measured
// over the 7 files: mean |difference| 0.5-9 cm against 0.2-1.4 cm per id between neighbours), so
// they are two samples with one stamp; by default they are merged (averaged) into one frame at
// that id. Confidence is 1 for every joint (the files hold none).
#pragma once

#include <adapters/datasets/common.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace puppetry {
namespace datasets {

struct UtkinectOptions {
  enum class Duplicates { kMerge, kKeepFirst, kKeepLast };
  Duplicates duplicates = Duplicates::kMerge;  ///< lines repeating the previous line's frame id
  Coordinates coordinates = Coordinates::kWorld;
  double id_rate = 30.0;  ///< frame ids per second
};

/// Reads a UTKinect joints_sXX_eYY.txt file. Throws puppetry::Error "<file>:<line>: ..." on a
/// line without 61 numbers, a non-numeric or non-finite value, a non-integer or decreasing id.
inline DatasetFrames read_utkinect(const std::string& path, UtkinectOptions opt = {}) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open UTKinect file");
  DatasetFrames d;
  d.path = path;
  d.joints = kinect_v1_map().source;
  d.rate = opt.id_rate;
  std::string s;
  std::vector<std::pair<const char*, const char*>> f;
  int line = 0, merged = 1;
  while (std::getline(in, s)) {
    ++line;
    detail::split_ws(s, f);
    if (f.empty()) continue;
    if (f.size() != 61)
      detail::fail(path, line, "expected 61 numbers (frame id + 20 joints x y z), found " + std::to_string(f.size()));
    const double idv = detail::parse_double(f[0], path, line, "frame id");
    if (idv != std::floor(idv) || idv < 0 || idv > 1e9) detail::fail(path, line, "frame id is not a non-negative integer");
    const int id = static_cast<int>(idv);
    TrackerFrame fr;
    fr.joint_count = 20;
    fr.time = id / opt.id_rate;
    for (int j = 0; j < 20; ++j) {
      Eigen::Vector3d p(detail::parse_double(f[1 + 3 * j], path, line, "x"),
                        detail::parse_double(f[2 + 3 * j], path, line, "y"),
                        detail::parse_double(f[3 + 3 * j], path, line, "z"));
      fr.position[j] = opt.coordinates == Coordinates::kWorld ? camera_to_world(p) : p;
      fr.confidence[j] = 1.0f;
    }
    ++d.lines;
    if (!d.frame_ids.empty() && id < d.frame_ids.back())
      detail::fail(path, line, "frame id " + std::to_string(id) + " is below the previous id " +
                                   std::to_string(d.frame_ids.back()));
    if (!d.frame_ids.empty() && id == d.frame_ids.back()) {
      ++d.duplicates;
      TrackerFrame& last = d.frames.back();
      switch (opt.duplicates) {
        case UtkinectOptions::Duplicates::kKeepFirst: break;
        case UtkinectOptions::Duplicates::kKeepLast: last = fr; break;
        case UtkinectOptions::Duplicates::kMerge:
          // running mean over the lines sharing this id
          ++merged;
          for (int j = 0; j < 20; ++j) last.position[j] += (fr.position[j] - last.position[j]) / merged;
          break;
      }
      continue;
    }
    merged = 1;
    d.frames.push_back(fr);
    d.frame_ids.push_back(id);
  }
  return d;
}

}  // namespace datasets
}  // namespace puppetry
