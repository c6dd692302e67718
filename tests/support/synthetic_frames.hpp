// puppetry — synthetic tracker frames (a performer swinging arms and legs in place), shared by the
// tests (tests/alloc) and the benchmarks (puppetry-bench's feature and recogniser cases): the cost
// of a feature set depends on joints × frames only, and an allocation test only needs valid frames.
#pragma once

#include <puppetry/core/tracker_frame.hpp>

#include <cmath>

namespace puppetry_support {

/// A standing performer's 15 TrackerJoints (metres, y up): the rest pose of the
/// synthetic performers of the tests and benchmarks.
inline constexpr double kStandingRest15[puppetry::kTrackerJointCount][3] = {
    {0, 1.65, 0},     {0, 1.45, 0},     {0.18, 1.42, 0},  {-0.18, 1.42, 0}, {0.22, 1.15, 0},
    {-0.22, 1.15, 0}, {0.24, 0.88, 0},  {-0.24, 0.88, 0}, {0, 1.15, 0},     {0.1, 0.95, 0},
    {-0.1, 0.95, 0},  {0.1, 0.5, 0.02}, {-0.1, 0.5, 0.02}, {0.1, 0.08, 0},  {-0.1, 0.08, 0}};

/// Frame k at `rate_hz` with `joints` joints (<= TrackerFrame::kMaxJoints): joint j on a small
/// circle around a rest point, all tracked. For 15 joints the rest points are a standing
/// TrackerJoint skeleton (so heading features see sensible hip and shoulder lines); joints beyond
/// 15 reuse those rest points, shifted by 1 cm per round.
inline puppetry::TrackerFrame synthetic_frame(int k, int joints = puppetry::kTrackerJointCount, double rate_hz = 30.0) {
  using namespace puppetry;
  const auto& rest15 = kStandingRest15;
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

/// Synthetic motion i: frame k at `rate`, the 15 TrackerJoints swinging at a motion-specific rate
/// (synthetic_frame sped up (motion + 1) times).
inline puppetry::TrackerFrame synthetic_motion_frame(int motion, int k, double rate = 30.0) {
  puppetry::TrackerFrame f = synthetic_frame(k * (motion + 1), puppetry::kTrackerJointCount, rate * (motion + 1));
  f.time = k / rate;
  return f;
}

}  // namespace puppetry_support
