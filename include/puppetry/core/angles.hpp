// puppetry — wrap_angle: an angle in radians brought into [-pi, pi) (headings and yaw rates of
// the root, paper Sect. 5.1's turning walks; one definition for features, player and controller).
#pragma once

#include <cmath>

namespace puppetry {

/// `a` (radians) wrapped into [-pi, pi).
inline double wrap_angle(double a) {
  constexpr double pi = 3.14159265358979323846;
  a = std::fmod(a + pi, 2.0 * pi);
  if (a < 0) a += 2.0 * pi;
  return a - pi;
}

}  // namespace puppetry
