#pragma once
// The least radius of curvature of a ring's smooth preview (SPEC section 7): the limit curve
// itself, the closed uniform cubic B-spline of the ring's vertices (section 4), not its sample
// points. Per span the curvature is a closed form in the span's parameter; its maximum is
// found by sampling and refined by golden-section search.

#include "roadloop/geometry/road.hpp"

#include <glm/vec2.hpp>

namespace roadloop::geometry {

/// The least radius of curvature and where it is reached.
struct MinRadius {
  double radius = 0.0;         ///< road units; 0 at a cusp (the curve's tangent vanishes)
  glm::dvec2 point{0.0, 0.0};  ///< the point of the curve
  double parameter = 0.0;      ///< B-spline parameter, 0 at vertex 0, ring.size() all round
};

/// The least radius of curvature of the closed uniform cubic B-spline of `ring` (every vertex
/// of sharpness 0), within 1e-6 relative. Precondition: ring.size() >= 3 and finite points;
/// throws std::invalid_argument otherwise. O(n).
MinRadius minRadiusOfCurvature(const Ring& ring);

}  // namespace roadloop::geometry
