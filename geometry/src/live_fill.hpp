#pragma once
// The fill of a valid road kept between edits: a CGAL constrained Delaunay triangulation that
// a vertex move updates in place (the vertex and its two constraints out, the new point and its
// constraints in) instead of triangulating the whole road again. Defined in triangulate.cpp,
// beside triangulate(); no CGAL type here. Private to roadloop::geometry.

#include "roadloop/geometry/road.hpp"
#include "roadloop/geometry/triangulate.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace roadloop::geometry::detail {

class LiveFill {
 public:
  LiveFill();
  ~LiveFill();
  LiveFill(LiveFill&&) noexcept;
  LiveFill& operator=(LiveFill&&) noexcept;

  /// Triangulates a valid road (finite, distinct points, simple rings that do not cross) into
  /// `out`, whose vertices are the road's vertices ring by ring (vertex i of ring k at
  /// offset(k) + i); without `listVertices` out.vertices stays empty (the triangles index the
  /// road's vertices ring by ring all the same), here and in every later call until the next
  /// reset. Of a road whose edges cross it lists nothing and is not ready() (triangulate()
  /// fills such roads); other invalid roads are the caller's to avoid.
  void reset(const Road& road, Triangulation& out, bool listVertices = true);

  /// Vertex `index` of ring `ring` moved; `road` is the road after the move, still valid, and
  /// otherwise the road of the last call; `ringOrientation` the moved ring's orientation now.
  /// `out` must hold what the last call wrote. Updates out's triangles, not its area (the
  /// caller knows the road's, which a correct fill's triangles sum to).
  void moveVertex(const Road& road, int ring, int index, Orientation ringOrientation,
                  Triangulation& out);

  /// Vertex `index` of ring `ring` was inserted (the ring's later vertices moved up one) or
  /// deleted (they moved down one); `road` is the road after the change, valid before and
  /// after, otherwise the road of the last call;
  /// `ringOrientation` the ring's orientation after the change. Updates out's vertices and
  /// triangles (all later vertex indices move by one), not its area. A delete needs a ring of
  /// four vertices or more. An edit whose new edges cross another edge resets the fill from
  /// `road` (which then lists nothing and is not ready()), as moveVertex does.
  void insertVertex(const Road& road, int ring, int index, Orientation ringOrientation,
                    Triangulation& out);
  void deleteVertex(const Road& road, int ring, int index, Orientation ringOrientation,
                    Triangulation& out);

  /// The triangles (indices into out.triangles) the last moveVertex() rewrote, each inside
  /// face keeping its place in the list otherwise; null when the last call listed them all
  /// anew (a reset, or a move that changed too much), so any of them may have changed.
  const std::vector<std::uint32_t>* changedTriangles() const;

  /// Whether reset() built a triangulation that moveVertex() can update.
  bool ready() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roadloop::geometry::detail
