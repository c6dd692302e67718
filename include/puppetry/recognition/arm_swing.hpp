// puppetry — arm swing in step with the legs (issue 12; gait biomechanics: in walking and running each arm swings in anti-phase with the leg of its side): an arm that hangs still or waves does not follow the stride.
#pragma once

#include <puppetry/core/tracker_frame.hpp>

#include <cmath>

namespace puppetry {

/// In-step swing of the left and the right arm over a window, from the raw (not standardised)
/// velocity block of HeadingFeatures part features with `subwindows` sub-windows (the
/// RecogniserModel::part_features layout: [sub-window][non-root joint slot][left, up, forward]).
/// Per sub-window r: the step rate s_r = forward mean velocity of the left foot minus the right
/// foot's, and each arm's forward mean velocity of the hand relative to its shoulder, h_r. The
/// right hand swings forward with the left foot, the left hand with the right foot, so the swing
/// of the right arm is mean(h s) / sqrt(mean(s^2) + eps^2) and of the left arm -mean(h s) / (the
/// same): the hand's forward speed along the legs' step, m/s. Velocities, not centred (a stride's
/// velocities average 0): over a window near half a stride long, mean(cos^2) is ~1/2 whatever the
/// stride's phase, so the value hardly depends on where in the stride the window lies (positions,
/// centred per window, lose the swing where the window straddles a foot's turning point). A
/// walking or running arm gives ~0.2-0.8 m/s; an arm hanging still, or hanging from a swaying
/// torso, ~0 or below; an arm waving out of step either sign; legs that do not step
/// (mean(s^2) << eps^2): ~0. eps = 0.1 m/s. out[0] = left arm, out[1] = right arm; fewer than 2
/// sub-windows: 0, 0. No allocation; NaN in the input gives NaN.
inline void arm_swing(const double* part_raw, int subwindows, double out[2]) {
  out[0] = out[1] = 0.0;
  if (subwindows < 2) return;
  constexpr int kJ = kTrackerJointCount - 1;  // non-root joint slots (HeadingFeatures::kJoints)
  const int n = subwindows;
  const auto slot = [](int joint) { return joint < kTorso ? joint : joint - 1; };
  const auto fwd_velocity = [&](int r, int joint) { return part_raw[(n * kJ + r * kJ + slot(joint)) * 3 + 2]; };
  double ss = 0, sl = 0, sr = 0;
  for (int r = 0; r < n; ++r) {
    const double s = fwd_velocity(r, kLeftFoot) - fwd_velocity(r, kRightFoot);
    ss += s * s;
    sl += s * (fwd_velocity(r, kLeftHand) - fwd_velocity(r, kLeftShoulder));
    sr += s * (fwd_velocity(r, kRightHand) - fwd_velocity(r, kRightShoulder));
  }
  constexpr double eps = 0.1;
  const double norm = std::sqrt(ss / n + eps * eps);
  out[0] = -sl / n / norm;
  out[1] = sr / n / norm;
}

}  // namespace puppetry
