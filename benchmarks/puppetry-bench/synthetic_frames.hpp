// puppetry-bench — synthetic tracker frames (a performer swinging arms and legs in place) for the
// feature and recogniser benchmarks: the cost of a feature set depends on joints x frames only.
#pragma once

#include <puppetry/tracker_frame.hpp>

#include <cmath>

namespace puppetry_bench {

/// Frame k at `rate_hz` with `joints` joints (<= TrackerFrame::kMaxJoints): joint j on a small
/// circle around a rest point, all tracked. For 15 joints the rest points are a standing
/// TrackerJoint skeleton (so heading features see sensible hip and shoulder lines).
inline puppetry::TrackerFrame synthetic_frame(int k, int joints, double rate_hz = 30.0) {
  using namespace puppetry;
  static const double rest15[kTrackerJointCount][3] = {
      {0, 1.65, 0},     {0, 1.45, 0},     {0.18, 1.42, 0},  {-0.18, 1.42, 0}, {0.22, 1.15, 0},
      {-0.22, 1.15, 0}, {0.24, 0.88, 0},  {-0.24, 0.88, 0}, {0, 1.15, 0},     {0.1, 0.95, 0},
      {-0.1, 0.95, 0},  {0.1, 0.5, 0.02}, {-0.1, 0.5, 0.02}, {0.1, 0.08, 0},  {-0.1, 0.08, 0}};
  TrackerFrame f;
  f.time = k / rate_hz;
  f.joint_count = joints;
  const double t = f.time;
  for (int j = 0; j < joints; ++j) {
    const double* r = rest15[j % kTrackerJointCount];
    const double a = 0.05 + 0.01 * (j % 7);
    const double w = 6.0 + 0.3 * j;
    f.position[j] = Eigen::Vector3d(r[0] + 0.01 * (j / kTrackerJointCount), r[1] + a * std::sin(w * t + j),
                                    r[2] + a * std::cos(w * t + 0.5 * j));
    f.confidence[j] = 1.0f;
  }
  return f;
}

}  // namespace puppetry_bench
