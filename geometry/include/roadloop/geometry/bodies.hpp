#pragma once
// Car bodies as convex quadrilaterals (SPEC section 7): the rectangle of a pose, whether two
// bodies' interiors meet, decided exactly on the corners as computed in doubles. Whether a
// body lies on the road and how far it is from the boundary are RoadLocator's (locate.hpp).

#include <glm/vec2.hpp>

#include <array>

namespace roadloop::geometry {

/// A convex quadrilateral, corners counter-clockwise (for a body: front right, front left,
/// back left, back right).
using Quad = std::array<glm::dvec2, 4>;

/// The rectangle of `size` = [length, width] centred on `centre`, its length along the heading
/// (degrees counter-clockwise from +x, any finite value; quarter turns exact). Corners in
/// doubles; never fails.
Quad bodyRectangle(glm::dvec2 centre, double headingDeg, glm::dvec2 size);

/// Whether the interiors of a and b intersect (touching along an edge or at a corner does not
/// count). Exact orientation predicates on the corners (separating axes); a quad whose corners
/// rounding made degenerate has no interior and meets nothing. Never fails.
bool interiorsIntersect(const Quad& a, const Quad& b);

/// The axis-aligned bounds of q: {min, max}.
std::array<glm::dvec2, 2> quadBounds(const Quad& q);

}  // namespace roadloop::geometry
