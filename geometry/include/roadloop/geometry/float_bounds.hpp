#pragma once
// Doubles rounded outwards to floats, for bounds kept or compared in floats (the locator's
// cells, the renderer's cull): a bound rounded this way still bounds, and a float compares
// with it exactly as with the double.

#include <cmath>
#include <limits>

namespace roadloop::geometry {

/// The least float at or above d (+inf past float's range; NaN stays NaN): for a float p,
/// p < d exactly when p < floatAtLeast(d).
inline float floatAtLeast(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) < d) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// The greatest float at or below d: for a float p, p > d exactly when p > floatAtMost(d).
inline float floatAtMost(double d) {
  float f = static_cast<float>(d);
  if (static_cast<double>(f) > d) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace roadloop::geometry
