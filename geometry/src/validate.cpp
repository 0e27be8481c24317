#include "roadloop/geometry/validate.hpp"

namespace roadloop::geometry {

std::string_view kindName(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::NonFinite: return "non_finite";
    case ProblemKind::TooFewVertices: return "too_few_vertices";
    case ProblemKind::DuplicateVertex: return "duplicate_vertex";
    case ProblemKind::SelfIntersection: return "self_intersection";
    case ProblemKind::HoleOutside: return "hole_outside";
    case ProblemKind::HoleCrossesLoop: return "hole_crosses_loop";
    case ProblemKind::HolesIntersect: return "holes_intersect";
    case ProblemKind::DisconnectedInterior: return "disconnected_interior";
  }
  return "unknown";
}

Validation validate(const Road& road, const ValidateOptions&) {
  Validation v;
  v.vertices = road.vertexCount();
  v.area = area(road);
  v.perimeter = perimeter(road);
  v.valid = !road.rings.empty();
  if (!road.rings.empty()) v.orientation = orientation(road.rings[0]);
  return v;
}

}  // namespace roadloop::geometry
