#pragma once
// Distances in long double, the oracles of the clearance tests (geometry's nearestBoundary,
// scene's checkRoad): plain formulas, nothing shared with the code under test.

#include <glm/vec2.hpp>

#include <algorithm>
#include <cmath>

namespace roadloop::test {

/// The distance from p to segment uv.
inline long double pointSegmentDistance(glm::dvec2 p, glm::dvec2 u, glm::dvec2 v) {
  const long double dx = static_cast<long double>(v.x) - u.x,
                    dy = static_cast<long double>(v.y) - u.y;
  const long double px = static_cast<long double>(p.x) - u.x,
                    py = static_cast<long double>(p.y) - u.y;
  const long double len2 = dx * dx + dy * dy;
  const long double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0L, 1.0L) : 0.0L;
  return std::hypot(px - t * dx, py - t * dy);
}

/// The distance between segments ab and cd that do not meet: the least of the four
/// end-to-segment distances.
inline long double segmentSegmentDistance(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
  return std::min({pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d),
                   pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)});
}

}  // namespace roadloop::test
