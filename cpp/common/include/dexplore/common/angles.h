#pragma once
/// @file angles.h
/// Angle wrapping shared by the planners and the simulated bodies.

#include <cmath>

namespace dexplore {

/// `a` wrapped to (-pi, pi]. Within [-pi, pi] the IEEE remainder by 2 pi is `a` itself (the
/// quotient rounds to 0, ties to even), so only angles outside it pay for std::remainder.
inline double WrapAngle(double a) {
  if (!(std::abs(a) <= M_PI)) a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

/// |a - b| wrapped to [0, pi].
inline double AngleDiff(double a, double b) { return std::abs(WrapAngle(a - b)); }

}  // namespace dexplore
