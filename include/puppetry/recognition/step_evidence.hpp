// puppetry — step evidence: how fast the legs move *against each other* over a window (issue 12:
// a standing performer's legs must not be explained by a locomotion motion). Walking, running and
// jogging on the spot alternate the legs, so the vector between the left and right knee (and foot)
// changes quickly; a standing sway, a tracker's whole-body jitter or a waving performer's torso
// motion moves both legs together, and the vector between them hardly changes.
#pragma once

#include <puppetry/core/tracker_frame.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace puppetry {

/// Step speed of a window of n frames (at(i), oldest first; timestamps where they increase, else
/// 1 / rate_hz): for the knees and for the feet, the RMS over the window of the rate of change of
/// the vector between the left and the right joint, halved (the speed of each leg against the
/// other's, m/s); the smaller of the two (a stepping performer moves both apart, tracker noise on
/// one pair alone does not count as a step). Independent of the root and of its translation and
/// heading jitter (a whole-body shift cancels in the difference). 0 for n < 2. No allocation.
template <class At>
double step_speed(At&& at, int n, double rate_hz) {
  if (n < 2) return 0.0;
  const int pair[2][2] = {{kLeftKnee, kRightKnee}, {kLeftFoot, kRightFoot}};
  double best = std::numeric_limits<double>::infinity();
  for (const auto& pr : pair) {
    double s = 0.0;
    int m = 0;
    for (int i = 1; i < n; ++i) {
      const TrackerFrame& f0 = at(i - 1);
      const TrackerFrame& f1 = at(i);
      double dt = f1.time - f0.time;
      if (!(dt > 0) || !std::isfinite(dt)) dt = 1.0 / rate_hz;
      const Eigen::Vector3d d0 = f0.position[pr[0]] - f0.position[pr[1]];
      const Eigen::Vector3d d1 = f1.position[pr[0]] - f1.position[pr[1]];
      const double v = 0.5 * (d1 - d0).norm() / dt;
      if (!std::isfinite(v)) continue;
      s += v * v;
      ++m;
    }
    if (m > 0) best = std::min(best, std::sqrt(s / m));
  }
  return std::isfinite(best) ? best : 0.0;
}

}  // namespace puppetry
