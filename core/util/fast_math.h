// Arctangents for the per-avatar loops of the crowd, about three times as fast as std::atan2:
// the argument reduced to [0, 1] and the polynomial of Abramowitz & Stegun 4.4.49, at most 2e-8
// rad off the exact value (test_navigation sweeps the circle). Used where an angle enters a
// Gaussian of width pi/6 (eq. 12-13) or picks a place in a table of 512 directions (the phase
// maps' table), where 2e-8 rad changes nothing that matters.
#pragma once

#include <cmath>
#include <numbers>

namespace synergy {

// atan(x) for x in [0, 1].
inline double atan_unit(double x) {
  const double x2 = x * x;
  return x * (1 + x2 * (-0.3333314528 + x2 * (0.1999355085 + x2 * (-0.1420889944 + x2 * (0.1065626393 +
              x2 * (-0.0752896400 + x2 * (0.0429096138 + x2 * (-0.0161657367 + x2 * 0.0028662257))))))));
}

// atan2(y, x) for x > 0 (|result| < pi/2).
inline double atan2_right_half(double y, double x) {
  const double a = std::abs(y);
  const double r = a > x ? std::numbers::pi / 2 - atan_unit(x / a) : atan_unit(a / x);
  return y < 0 ? -r : r;
}

// atan2(y, x) in any quadrant, in [-pi, pi]; 0 at the origin. Unlike std::atan2 it does not
// tell -0 from +0 (atan2(0, -1) is pi for either zero).
inline double fast_atan2(double y, double x) {
  const double a = std::abs(y), b = std::abs(x);
  if (!(a > 0 || b > 0)) return 0;
  double r = a > b ? std::numbers::pi / 2 - atan_unit(b / a) : atan_unit(a / b);
  if (x < 0) r = std::numbers::pi - r;
  return y < 0 ? -r : r;
}

}  // namespace synergy
