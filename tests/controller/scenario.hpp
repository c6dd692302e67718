// Test support: a synthetic motion library (idle, walk, walk_left, walk_right, jump) on the
// CMU-like skeleton and a performer stream (standing, waving, reaching) for controller tests.
#pragma once

#include <puppetry/control/clip_player.hpp>
#include <puppetry/control/controller.hpp>

#include "synthetic.hpp"

namespace synth {

enum { kIdle = 0, kWalk = 1, kWalkLeft = 2, kWalkRight = 3, kJump = 4 };

inline MotionLibrary library(const Skeleton& s) {
  MotionLibrary lib;
  lib.add_motion("idle", {idle(s)});
  lib.add_motion("walk_forward", {walk(s, 1.3, 0.0, 1.1, 2, 60.0, "walk")});
  lib.add_motion("walk_left", {walk(s, 1.1, 0.5, 1.1, 3, 60.0, "walk_left")});
  lib.add_motion("walk_right", {walk(s, 1.1, -0.5, 1.1, 3, 60.0, "walk_right")});
  lib.add_motion("jump_low", {jump(s)});
  return lib;
}

/// Performer poses.
inline Pose standing(const Skeleton& p) {
  Pose q = Pose::rest(p);
  arms_down(p, q);
  return q;
}
/// Right arm raised to the side, forearm waving about the elbow.
inline Pose waving(const Skeleton& p, double t) {
  Pose q = standing(p);
  q.local[p.at("rhumerus")] = rz(-0.5) * rx(-0.3);
  q.local[p.at("rradius")] = rz(-0.9 - 0.5 * std::sin(2 * M_PI * 1.5 * t));
  return q;
}
/// Both arms forward at chest height (reaching for / carrying a box).
inline Pose reaching(const Skeleton& p) {
  Pose q = standing(p);
  q.local[p.at("rhumerus")] = ry(-1.4) * rz(0.15);
  q.local[p.at("lhumerus")] = ry(1.4) * rz(-0.15);
  q.local[p.at("rradius")] = ry(0.2);
  q.local[p.at("lradius")] = ry(-0.2);
  return q;
}

}  // namespace synth
