#pragma once
// The re-timing Bezier shared by retiming.cpp and interpolate.cpp, so Retiming's and
// SegmentCurve's arc parameter agree bit for bit. Internal to roadloop::anim.

#include <algorithm>

namespace roadloop::anim::detail {

/// s = distance / L at u for the control values 0, a0/3, L - a1/3, L (a0, a1 already clamped).
inline double arcParameter(double len, double a0, double a1, double u) {
  if (!(u > 0.0)) return 0.0;
  if (u >= 1.0) return 1.0;
  if (!(len > 0.0)) return u;
  // Bernstein form; the first control value is 0, and u = 1 gives L exactly.
  const double v = 1.0 - u;
  const double distance =
      3.0 * v * v * u * (a0 / 3.0) + 3.0 * v * u * u * (len - a1 / 3.0) + u * u * u * len;
  return std::clamp(distance / len, 0.0, 1.0);
}

}  // namespace roadloop::anim::detail
