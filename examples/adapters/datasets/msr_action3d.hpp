// puppetry — MSR Action3D skeleton reader (20 joints in MSR's own order; Li et al. 2010), real
// depth-camera skeletons for the performer side (DESIGN.md "Real trackers": a16 is jogging on
// the spot, in-place mimicry of running).
//
// File: 4 numbers per line `x y z c`; 20 consecutive lines make one frame (msr_action3d_map()'s
// source order: ShoulderLeft, ShoulderRight, ShoulderCenter, Spine, HipLeft, HipRight,
// HipCenter, ElbowLeft, ..., FootRight, Head); metres, camera space; frames at 15 fps, so frame
// k (1-based) is at time (k-1)/15 s. c is a per-joint confidence, mostly 0 or 1; c = 0 marks an
// *inferred* joint, not a missing one (ShoulderCenter, Spine and HipCenter have c = 0 in 87-99 %
// of the frames, yet their positions are good), so by default c = 0 becomes confidence
// `inferred_confidence` (0.2, like a Kinect SDK "inferred" joint) and the joint stays usable;
// set it to 0 to treat such joints as untracked.
#pragma once

#include <adapters/datasets/common.hpp>

#include <fstream>
#include <string>
#include <vector>

namespace puppetry {
namespace datasets {

struct MsrAction3dOptions {
  Coordinates coordinates = Coordinates::kWorld;
  double rate = 15.0;                ///< frames per second
  float inferred_confidence = 0.2f;  ///< confidence given to joints with c = 0
};

/// Reads an MSR Action3D aXX_sYY_eZZ_skeleton3D.txt file. Throws puppetry::Error
/// "<file>:<line>: ..." on a line without 4 numbers, a non-numeric or non-finite value, a
/// confidence outside [0,1], or an incomplete last frame.
inline DatasetFrames read_msr_action3d(const std::string& path, MsrAction3dOptions opt = {}) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open MSR Action3D file");
  DatasetFrames d;
  d.path = path;
  d.joints = msr_action3d_map().source;
  d.rate = opt.rate;
  std::string s;
  std::vector<std::pair<const char*, const char*>> f;
  int line = 0, joint = 0, last_line = 0;
  TrackerFrame fr;
  fr.joint_count = 20;
  while (std::getline(in, s)) {
    ++line;
    detail::split_ws(s, f);
    if (f.empty()) continue;
    if (f.size() != 4) detail::fail(path, line, "expected 4 numbers (x y z c), found " + std::to_string(f.size()));
    Eigen::Vector3d p(detail::parse_double(f[0], path, line, "x"), detail::parse_double(f[1], path, line, "y"),
                      detail::parse_double(f[2], path, line, "z"));
    const double c = detail::parse_double(f[3], path, line, "confidence");
    if (c < 0.0 || c > 1.0) detail::fail(path, line, "confidence " + std::to_string(c) + " is outside [0,1]");
    fr.position[joint] = opt.coordinates == Coordinates::kWorld ? camera_to_world(p) : p;
    fr.confidence[joint] = c == 0.0 ? opt.inferred_confidence : static_cast<float>(c);
    ++d.lines;
    last_line = line;
    if (++joint == 20) {
      const int index = static_cast<int>(d.frames.size()) + 1;
      fr.time = (index - 1) / opt.rate;
      d.frames.push_back(fr);
      d.frame_ids.push_back(index);
      joint = 0;
    }
  }
  if (joint != 0)
    detail::fail(path, last_line, "incomplete frame: " + std::to_string(d.lines) +
                                      " joint lines is not a multiple of 20 (last frame has " + std::to_string(joint) +
                                      " joints)");
  return d;
}

}  // namespace datasets
}  // namespace puppetry
