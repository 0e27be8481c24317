#pragma once
// The least radius of curvature of a ring's smooth preview (SPEC section 7): the limit curve
// itself, the closed uniform cubic B-spline of the ring's vertices (section 4) shaped by the
// road's corners, not its sample points. Per span (per cubic piece of a span near a corner,
// from OpenSubdiv's limit stencils) the curvature is a closed form in the parameter; its
// maximum is found by sampling and refined by golden-section search.

#include "roadloop/geometry/road.hpp"

#include <glm/vec2.hpp>

#include <cstddef>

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

/// The same for ring `ring` of the road with the road's corners (preview.hpp's limit curve): 0
/// at a vertex of sharpness 10 where the curve turns (its control edges there are not one
/// straight line), the point that vertex; a semi-sharp vertex gives a tight but smooth curve
/// (OpenSubdiv's refinement down to level ceil(s)), measured on its cubic pieces. Throws
/// std::invalid_argument for a ring out of range, with fewer than 3 vertices or non-finite
/// points, or corners that break Road's invariant; std::runtime_error if OpenSubdiv fails.
MinRadius minRadiusOfCurvature(const Road& road, std::size_t ring);

}  // namespace roadloop::geometry
