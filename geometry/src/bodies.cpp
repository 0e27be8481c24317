#include "roadloop/geometry/bodies.hpp"

#include "predicates.hpp"

#include <glm/common.hpp>

#include <cmath>
#include <numbers>

namespace roadloop::geometry {
namespace {

// Whether edge a -> b of a counter-clockwise quad separates it from the points: every point on
// the edge's line or outside (the quad's interior is left of the edge).
bool separates(const glm::dvec2& a, const glm::dvec2& b, const Quad& points) {
  for (const glm::dvec2& p : points) {
    if (detail::orient(a, b, p) > 0) return false;
  }
  return true;
}

// A quad with an interior: some corner strictly left of some edge (rounding can flatten one).
bool hasInterior(const Quad& q) {
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2& a = q[static_cast<std::size_t>(i)];
    const glm::dvec2& b = q[static_cast<std::size_t>((i + 1) % 4)];
    if (detail::orient(a, b, q[static_cast<std::size_t>((i + 2) % 4)]) > 0) return true;
  }
  return false;
}

}  // namespace

Quad bodyRectangle(glm::dvec2 centre, double headingDeg, glm::dvec2 size) {
  // Reduce the angle first: a heading of 1e300 degrees is still a direction. Quarter turns
  // are exact (cos 180 degrees in doubles leaves a 1e-16 tilt that would make a body facing
  // -x overlap one it only touches).
  // (remainder(x, 360) is x itself for |x| <= 180, the usual case: spare the library call.)
  const double reduced =
      std::abs(headingDeg) <= 180.0 ? headingDeg : std::remainder(headingDeg, 360.0);
  glm::dvec2 forward;
  if (reduced == 0.0) {
    forward = {1.0, 0.0};
  } else if (reduced == 90.0) {
    forward = {0.0, 1.0};
  } else if (reduced == -90.0) {
    forward = {0.0, -1.0};
  } else if (reduced == 180.0 || reduced == -180.0) {
    forward = {-1.0, 0.0};
  } else {
    const double radians = reduced * std::numbers::pi / 180.0;
    forward = {std::cos(radians), std::sin(radians)};
  }
  const glm::dvec2 left{-forward.y, forward.x};
  const glm::dvec2 f = 0.5 * size.x * forward, l = 0.5 * size.y * left;
  return {centre + f - l, centre + f + l, centre - f + l, centre - f - l};
}

bool interiorsIntersect(const Quad& a, const Quad& b) {
  if (!hasInterior(a) || !hasInterior(b)) return false;
  // Convex sets with disjoint interiors are weakly separated by a line through an edge of one.
  for (int i = 0; i < 4; ++i) {
    const auto j = static_cast<std::size_t>(i), k = static_cast<std::size_t>((i + 1) % 4);
    // An edge that rounding shrank to a point lies on no line: it separates nothing.
    if ((a[j] != a[k] && separates(a[j], a[k], b)) || (b[j] != b[k] && separates(b[j], b[k], a)))
      return false;
  }
  return true;
}

std::array<glm::dvec2, 2> quadBounds(const Quad& q) {
  glm::dvec2 lo = q[0], hi = q[0];
  for (const glm::dvec2& p : q) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return {lo, hi};
}

}  // namespace roadloop::geometry
