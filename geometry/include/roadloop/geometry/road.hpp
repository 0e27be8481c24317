#pragma once
// The road as plain data: an outer loop and optional holes, each a closed ring of points.
// Measures that need no predicates (area, perimeter, bounds) live here; validity does not.

#include <glm/vec2.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace roadloop::geometry {

/// A closed ring of points; the first point is not repeated at the end.
using Ring = std::vector<glm::dvec2>;

/// An OpenSubdiv vertex sharpness on one vertex of the road (SPEC section 7's corners):
/// 0 is the smooth B-spline, 10 or more interpolates the vertex with a corner.
struct Corner {
  std::size_t ring = 0;    ///< 0 the loop, k hole k-1
  std::size_t vertex = 0;  ///< index into that ring
  double sharpness = 0.0;  ///< finite, 0..10 (readers refuse anything else)

  bool operator==(const Corner&) const = default;
};

/// The road: ring 0 is the outer loop, ring k >= 1 is hole k-1.
struct Road {
  /// No rings and no corners (an empty, invalid road).
  Road() = default;
  /// The rings given and their corners (a constructor rather than an aggregate, so that
  /// Road{{loop, hole}} needs no corners spelled out).
  Road(std::vector<Ring> loopAndHoles, std::vector<Corner> sharpVertices = {})
      : rings(std::move(loopAndHoles)), corners(std::move(sharpVertices)) {}

  std::vector<Ring> rings;  ///< Default: no rings (an empty, invalid road).
  /// Sharp vertices, sorted by (ring, vertex), at most one per vertex, each naming an
  /// existing vertex; a vertex not listed has sharpness 0. Default: none. Functions that
  /// take a Road check this where they use it (preview() throws std::invalid_argument).
  std::vector<Corner> corners;

  /// The outer loop; precondition: at least one ring.
  const Ring& loop() const { return rings.front(); }
  /// Number of holes (rings beyond the loop).
  std::size_t holeCount() const { return rings.empty() ? 0 : rings.size() - 1; }
  /// Total number of vertices over all rings.
  std::size_t vertexCount() const;

  bool operator==(const Road&) const = default;
};

/// Empty when road.corners keeps the invariant above (sorted, unique, existing vertices,
/// finite sharpness in 0..10), else a sentence naming the first entry that breaks it.
std::string cornersProblem(const Road& road);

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
