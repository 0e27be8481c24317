#pragma once
// The filled road as triangles: a CGAL constrained Delaunay triangulation of the loop minus
// its holes, with faces marked inside by nesting depth. It does not check validity: call
// validate() first; on an invalid road the result is whatever the constraints give.

#include "roadloop/geometry/road.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace roadloop::geometry {

/// Triangles of the filled road over their own vertex array.
struct Triangulation {
  std::vector<glm::dvec2> vertices;                     ///< distinct input points
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise, inside only
  double area = 0.0;                                    ///< sum of the triangles' areas

  bool operator==(const Triangulation&) const = default;
};

/// Triangulates the filled road (loop minus holes). Returns no triangles when the points
/// do not span a plane (dimension < 2) or there is no ring.
Triangulation triangulate(const Road& road);

}  // namespace roadloop::geometry
