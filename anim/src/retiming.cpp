#include "roadloop/anim/retiming.hpp"

#include "retiming_curve.hpp"
#include "roadloop/anim/interpolate.hpp"

#include <algorithm>

namespace roadloop::anim {

Retiming retiming(double arcLength, double v0, double v1, double duration) {
  Retiming r;
  r.arcLength = arcLength;
  r.duration = duration;
  r.a0 = v0 * duration;
  r.a1 = v1 * duration;
  const double sum = r.a0 + r.a1;
  if (arcLength > 0.0 && sum > 3.0 * arcLength) {
    r.factor = 3.0 * arcLength / sum;
    r.a0 *= r.factor;
    r.a1 *= r.factor;
    r.clamped = true;
  }
  return r;
}

Retiming segmentRetiming(const Keyframe& k0, const Keyframe& k1) {
  return retiming(circularArc(k0, k1).length, k0.speed, k1.speed, k0.duration);
}

double arcParameter(const Retiming& r, double u) {
  return detail::arcParameter(r.arcLength, r.a0, r.a1, u);
}

double arcSpeed(const Retiming& r, double u) {
  const double len = r.arcLength;
  if (!(len > 0.0)) return 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const double v = 1.0 - u;
  // Derivative of the Bezier: 3 * sum of Bernstein(2) times the control value differences.
  // The middle difference is >= 0 after clamping; rounding may leave it a hair below.
  const double middle = std::max(0.0, len - r.a1 / 3.0 - r.a0 / 3.0);
  const double perU = 3.0 * (v * v * (r.a0 / 3.0) + 2.0 * u * v * middle + u * u * (r.a1 / 3.0));
  return perU / r.duration;
}

std::vector<RetimingSample> sampleRetiming(const Retiming& r, std::size_t count) {
  std::vector<RetimingSample> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double u = count == 1 ? 0.0 : static_cast<double>(k) / static_cast<double>(count - 1);
    out.push_back({u, arcParameter(r, u), arcSpeed(r, u)});
  }
  return out;
}

}  // namespace roadloop::anim
