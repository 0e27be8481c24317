#pragma once
// Exact predicates shared by validate() and LiveRoad (defined in validate.cpp, where the sweep
// inlines them). Private to roadloop::geometry.

#include "roadloop/geometry/road.hpp"

#include <glm/vec2.hpp>

namespace roadloop::geometry::detail {

/// Exact orientation of (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear.
int orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c);

/// Lexicographic order: x, then y.
inline bool lexLess(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

/// How two closed segments meet.
enum class Contact { None, Cross, Touch, Overlap };

struct Meeting {
  Contact contact = Contact::None;
  glm::dvec2 point{0.0, 0.0};  ///< a meeting point (rounded for a crossing)
};

/// Exact classification of segments ab and cd (both non-degenerate).
Meeting meet(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d);

/// Exact orientation of a simple ring of at least 3 vertices (the turn at its lexicographically
/// smallest vertex).
Orientation simpleRingOrientation(const Ring& ring);

}  // namespace roadloop::geometry::detail
