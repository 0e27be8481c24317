#pragma once
// Validity of a road by the OGC Simple Features polygon rules (as GEOS's IsValid checks them),
// stricter in refusing repeated vertices. Verdicts come from exact predicates; reported
// points are rounded constructions. Every problem is reported, not just the first.

#include "roadloop/geometry/road.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace roadloop::geometry {

/// One kind per defect (SPEC section 4).
enum class ProblemKind {
  NonFinite,             ///< a coordinate is NaN or infinite (`ring`, `vertices: [i]`)
  TooFewVertices,        ///< fewer than 3 distinct vertices (`ring`)
  DuplicateVertex,       ///< a vertex repeated within one ring (`ring`, `vertices: [i, j]`)
  SelfIntersection,      ///< edges of one ring cross, touch or overlap (`ring`, `edges`)
  HoleOutside,           ///< a hole not inside the loop, or inside another hole (`ring`)
  HoleCrossesLoop,       ///< a hole crosses the loop or shares an edge with it (`rings`, `edges`)
  HolesIntersect,        ///< two holes cross or share an edge (`rings`, `edges`)
  DisconnectedInterior,  ///< touching rings cut the interior in pieces (`point`)
};

/// The snake_case name SPEC section 4 uses for a kind, e.g. "self_intersection".
std::string_view kindName(ProblemKind kind);

/// One defect. `rings` holds one ring index (ring-local kinds) or two (`rings: [a, b]`);
/// `indices` holds the vertex or edge indices the kind names (edge i runs from vertex i to
/// vertex i+1 mod n of its ring); for two rings, indices[0] is in rings[0], indices[1] in rings[1].
struct Problem {
  ProblemKind kind = ProblemKind::SelfIntersection;
  std::vector<int> rings;
  std::vector<int> indices;
  glm::dvec2 point{0.0, 0.0};
  std::string message;  ///< one human-readable sentence

  bool operator==(const Problem&) const = default;
};

/// The verdict and the summary figures of SPEC section 4.
struct Validation {
  bool valid = false;                                 ///< no problems
  std::vector<Problem> problems;                      ///< ordered by kind, then rings, then indices
  std::size_t vertices = 0;                           ///< over all rings
  double area = 0.0;                                  ///< |loop| - sum |holes|
  double perimeter = 0.0;                             ///< over all rings
  Orientation orientation = Orientation::Degenerate;  ///< of the loop; exact when it is simple
};

/// Options for validate().
struct ValidateOptions {
  /// Stop collecting after this many problems (default: unlimited, 0). The verdict stays exact.
  std::size_t maxProblems = 0;
};

/// Checks the road and locates every problem; O(n log n) for a valid road. Never throws on
/// bad geometry (NaN included): bad geometry is reported as problems.
Validation validate(const Road& road, const ValidateOptions& options = {});

}  // namespace roadloop::geometry
