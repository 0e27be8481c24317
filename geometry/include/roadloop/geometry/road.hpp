#pragma once
// The road as plain data: an outer loop and optional holes, each a closed ring of points.
// Measures that need no predicates (area, perimeter, bounds) live here; validity does not.

#include <glm/vec2.hpp>

#include <cstddef>
#include <vector>

namespace roadloop::geometry {

/// A closed ring of points; the first point is not repeated at the end.
using Ring = std::vector<glm::dvec2>;

/// The road: ring 0 is the outer loop, ring k >= 1 is hole k-1.
struct Road {
  std::vector<Ring> rings;  ///< Default: no rings (an empty, invalid road).

  /// The outer loop; precondition: at least one ring.
  const Ring& loop() const { return rings.front(); }
  /// Number of holes (rings beyond the loop).
  std::size_t holeCount() const { return rings.empty() ? 0 : rings.size() - 1; }
  /// Total number of vertices over all rings.
  std::size_t vertexCount() const;

  bool operator==(const Road&) const = default;
};

/// Orientation of a ring by its signed area.
enum class Orientation { CounterClockwise, Clockwise, Degenerate };

/// Axis-aligned bounds; empty when min > max.
struct Bounds {
  glm::dvec2 min{1.0, 1.0};
  glm::dvec2 max{-1.0, -1.0};
  bool empty() const { return min.x > max.x || min.y > max.y; }
  double diagonal() const;
};

/// Signed area of a ring by the shoelace formula (positive when counter-clockwise), in
/// floating point with compensated summation; 0 for fewer than 3 points.
double signedArea(const Ring& ring);
/// Length of the closed polyline through the ring's points.
double perimeter(const Ring& ring);
/// Orientation of the ring by the sign of its signed area.
Orientation orientation(const Ring& ring);
/// |area(loop)| - sum |area(hole)|.
double area(const Road& road);
/// Sum of the perimeters of all rings.
double perimeter(const Road& road);
/// Bounds of all points of all rings.
Bounds bounds(const Road& road);

}  // namespace roadloop::geometry
