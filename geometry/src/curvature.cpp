#include "roadloop/geometry/curvature.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace roadloop::geometry {
namespace {

// One span of the closed B-spline: control points p0..p3, parameter t in [0, 1].
struct Span {
  glm::dvec2 p0, p1, p2, p3;

  glm::dvec2 at(double t) const {
    const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    return (s * s * s * p0 + (3.0 * t3 - 6.0 * t2 + 4.0) * p1 +
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) * p2 + t3 * p3) /
           6.0;
  }
  // Radius of curvature |B'|^3 / |B' x B''|: +inf on a straight piece, 0 where B' = 0.
  double radius(double t) const {
    const double s = 1.0 - t, t2 = t * t;
    const glm::dvec2 d1 = 0.5 * (-s * s * p0 + (3.0 * t2 - 4.0 * t) * p1 +
                                 (-3.0 * t2 + 2.0 * t + 1.0) * p2 + t2 * p3);
    const glm::dvec2 d2 = s * p0 + (3.0 * t - 2.0) * p1 + (1.0 - 3.0 * t) * p2 + t * p3;
    const double speed = std::hypot(d1.x, d1.y);
    const double cross = std::abs(d1.x * d2.y - d1.y * d2.x);
    if (speed == 0.0) return 0.0;
    if (cross == 0.0) return std::numeric_limits<double>::infinity();
    return speed * speed * speed / cross;
  }
};

}  // namespace

MinRadius minRadiusOfCurvature(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 3) throw std::invalid_argument("a ring needs at least 3 vertices for its curvature");
  for (const glm::dvec2& p : ring) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("the ring has a non-finite vertex");
    }
  }
  constexpr int kSamples = 16;
  constexpr double kGolden = 0.6180339887498949;
  MinRadius best{std::numeric_limits<double>::infinity(), ring[0], 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    // Span i runs from parameter i to i + 1: control points i - 1 .. i + 2.
    const Span span{ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n], ring[(i + 2) % n]};
    std::array<double, kSamples + 1> r{};
    for (int k = 0; k <= kSamples; ++k) r[k] = span.radius(static_cast<double>(k) / kSamples);
    // Refine around every local minimum of the samples (golden-section search in its bracket).
    for (int k = 0; k <= kSamples; ++k) {
      if ((k > 0 && r[k - 1] < r[k]) || (k < kSamples && r[k + 1] < r[k])) continue;
      const double tk = static_cast<double>(k) / kSamples;
      if (r[k] < best.radius) best = {r[k], span.at(tk), static_cast<double>(i) + tk};
      if (!std::isfinite(r[k])) continue;  // straight: nothing to refine
      double a = std::max(0.0, tk - 1.0 / kSamples), b = std::min(1.0, tk + 1.0 / kSamples);
      double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
      double rc = span.radius(c), rd = span.radius(d);
      for (int it = 0; it < 80 && b - a > 1e-13; ++it) {
        if (rc < rd) {
          b = d;
          d = c;
          rd = rc;
          c = b - kGolden * (b - a);
          rc = span.radius(c);
        } else {
          a = c;
          c = d;
          rc = rd;
          d = a + kGolden * (b - a);
          rd = span.radius(d);
        }
      }
      if (rc < best.radius) best = {rc, span.at(c), static_cast<double>(i) + c};
      if (rd < best.radius) best = {rd, span.at(d), static_cast<double>(i) + d};
    }
  }
  return best;
}

}  // namespace roadloop::geometry
