#pragma once
// Point-in-road queries: is a point on the filled road (loop minus holes, boundary included)?
// A locator built once answers many queries exactly from the few edges of one grid cell.
// It does not check the road: validity is validate.hpp's job.

#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/road.hpp"

#include <glm/vec2.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace roadloop::geometry {

/// Exact point-in-road queries for many points. A uniform grid of about one cell per edge stores
/// per cell the edges meeting it and the parity of the road's crossings at the midpoint of its
/// right border; a query counts crossings of its own cell's edges only. Verdicts come from exact
/// orientation predicates (no tolerance). Build O(n + cells the edges cross); a query visits the
/// edges of its cell that may reach its y, allocation-free (a spiky road whose long edges crowd
/// the cells costs more per query). Copyable; holds its own copy of the vertices.
class RoadLocator {
 public:
  /// An empty locator: every point is off road.
  RoadLocator() = default;

  /// Builds the grid over all rings' edges. Precondition: validate(road).valid. Any other road
  /// with finite coordinates gets the even-odd rule over all rings (boundary still counting as
  /// road); a non-finite coordinate or no vertex at all gives the empty locator. Never throws
  /// except std::bad_alloc.
  explicit RoadLocator(const Road& road);

  /// Whether p is on the road: inside the loop and not strictly inside any hole, a point on any
  /// ring's boundary counting as road. Exact; points outside the road's bounds, and NaN, are off
  /// road. Never fails.
  bool onRoad(glm::dvec2 p) const;

  /// Whether the closed convex quad q (counter-clockwise) lies on the road: its four corners on
  /// road and no point of the road's boundary inside it (SPEC section 7's body test; touching
  /// the boundary counts as road). Exact on the corners as given; visits the grid cells under
  /// q's bounds. Never fails.
  bool containsQuad(const Quad& q) const;

  /// The least distance from q to the road's boundary, with the boundary point reaching it.
  struct Nearest {
    double distance = 0.0;       ///< road units, in doubles (a measurement, not a verdict)
    glm::dvec2 point{0.0, 0.0};  ///< on the boundary
  };
  /// Nearest boundary point to the quad (0 when the boundary meets it), looking only for
  /// points nearer than `cutoff`: when none is, the distance is +inf (as for the empty
  /// locator). A branch-and-bound descent of a bounding-box tree over the edges in ring order,
  /// the child of the lesser bound first, skipping every node farther than the best so far (or
  /// the cutoff) by its box, its box in q's own frame, or its chord widened by how far its
  /// edges stray from it, so a small cutoff makes the search cheap. Allocation-free; never
  /// fails.
  Nearest nearestBoundary(const Quad& q,
                          double cutoff = std::numeric_limits<double>::infinity()) const;

  /// Number of grid cells (0 when empty); for tests and benchmarks.
  std::size_t cellCount() const { return cells_.empty() ? 0 : cells_.size() - 1; }
  /// Number of (cell, edge) entries stored; for tests and benchmarks.
  std::size_t entryCount() const { return ids_.size(); }

 private:
  struct Edge {  // `a` is the lower end (smaller y), `b` the upper one
    glm::dvec2 a{0.0, 0.0};
    glm::dvec2 b{0.0, 0.0};
  };
  // Cell c owns entries [first, cells_[c + 1].first): first its tall edges, then from
  // shortFirst on its short ones sorted by lower y; and the odd endpoints
  // [oddFirst, cells_[c + 1].oddFirst). cells_ ends with a sentinel.
  // 16 bytes a cell (about one a vertex); each cell's parity is in base_.
  struct Cell {
    std::uint32_t first = 0;
    std::uint32_t shortFirst = 0;
    std::uint32_t oddFirst = 0;
    float shortHeight = 0.0f;  // at least the height of every short edge (rounded up)
  };

  enum class Where { Off, Boundary, Inside };
  Where where(glm::dvec2 p) const;  // onRoad, telling the boundary from the inside
  // p on the boundary, q != p: whether the points of the segment p -> q just beyond p are on
  // the road, from the edges holding p; none when they do not tell (an invalid road).
  std::optional<bool> toward(glm::dvec2 p, glm::dvec2 q) const;
  bool segmentOnRoad(glm::dvec2 a, glm::dvec2 b) const;  // a != b, both ends on the road
  Nearest nearestBoundary(const Quad& q, double cutoff, bool squares) const;
  std::size_t column(double x) const;
  std::size_t row(double y) const;
  void setGrid(double cell);
  template <class F>
  void forEachCell(const Edge& e, F&& f) const;
  std::uint64_t countEntries() const;
  void build();
  void finishCell(std::size_t i, std::size_t j, std::vector<std::uint32_t>& ids,
                  std::vector<double>& right);

  // Kept against CGAL's AABB_tree (point distance + box range) and Boost.Geometry's rtree
  // (incremental nearest), bench/index_bench.cpp BM_Clearance_*, 2026-12-16 at load 2-6:
  // clearance of 10^5 bodies on a 10^5-vertex road 0.66-0.75 s against 10.6-15.0 s and
  // 105-116 s; the bound in the body's own frame is what prunes.
  // The bounding-box tree of nearestBoundary: node k's children are k + 1 and `right` (0 for
  // a leaf, which holds edges [begin, end)); nodes in depth-first order, the root first.
  // Beside its box, a node bounds its edges by its chord (an end of edge(begin) to an end of
  // edge(end - 1), the farther pair: on a chain of the ring its first and last vertex)
  // widened by `deviation` (every point of its edges lies that near the chord): on a smooth
  // ring the chord is a far tighter bound than the box where the boundary runs nearly
  // tangent to the distance circle.
  struct Node {
    glm::dvec2 lo{0.0, 0.0};
    glm::dvec2 hi{0.0, 0.0};
    double deviation = 0.0;
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
    std::uint32_t right = 0;
    std::uint8_t chordEnds = 0;  // bit 0: the chord starts at edge(begin).b, not .a; bit 1:
                                 // it ends at edge(end - 1).b, not .a
  };
  std::array<glm::dvec2, 2> chord(const Node& node) const {
    const Edge first = edge(node.begin), last = edge(node.end - 1);
    return {node.chordEnds & 1 ? first.b : first.a, node.chordEnds & 2 ? last.b : last.a};
  }
  std::uint32_t buildTree(std::uint32_t begin, std::uint32_t end);

  // Edge e of ring k runs from the ring's vertex before points_[e] to points_[e] (its first
  // edge from the ring's last vertex): the rings' vertices once, 16 bytes an edge, not 32.
  static constexpr std::uint8_t kLeftIn = 1;       // the road lies left of a -> b
  static constexpr std::uint8_t kFirstOfRing = 2;  // the edge starts at its ring's last vertex
  Edge edge(std::uint32_t id) const {
    const glm::dvec2& q = points_[id];
    const glm::dvec2& p = points_[(edgeBits_[id] & kFirstOfRing) != 0 ? lastOfRing(id) : id - 1];
    return p.y <= q.y ? Edge{p, q} : Edge{q, p};
  }
  std::uint32_t lastOfRing(std::uint32_t first) const;  // the last vertex of the ring it starts
  std::size_t edgeCount() const { return points_.size(); }
  std::vector<glm::dvec2> points_;         // the rings' vertices, ring by ring
  std::vector<std::uint8_t> edgeBits_;     // per edge: kLeftIn, kFirstOfRing
  std::vector<std::uint32_t> ringStarts_;  // each ring's first edge, then the edge count
  std::vector<Node> tree_;
  glm::dvec2 lo_{1.0, 1.0};  // bounds of all vertices; empty when lo_ > hi_
  glm::dvec2 hi_{-1.0, -1.0};
  double cell_ = 1.0;         // cell size
  double inv_ = 1.0;          // 1 / cell size
  double far_ = 0.0;          // the largest |coordinate| of the road
  bool squares_ = true;       // nearestBoundary may compare squared distances (no over/underflow)
  double margin_ = 0.0;       // absolute slack covering rounding when assigning edges to cells
  std::size_t nx_ = 0;        // columns
  std::size_t ny_ = 0;        // rows
  std::vector<double> xs_;    // nx_ + 1 column borders, xs_[0] = lo_.x, xs_[nx_] >= hi_.x
  std::vector<double> ys_;    // ny_ + 1 row borders
  std::vector<double> ymid_;  // ny_ row midpoints: the reference points' y
  std::vector<Cell> cells_;
  std::vector<std::uint8_t> base_;  // per cell: crossing parity at the reference point, less
                                    // the cell's edges'
  std::vector<std::uint32_t> ids_;  // edge index per entry
  std::vector<double> lowY_;        // lower y of the edge per entry
  std::vector<double> oddY_;        // y of the endpoints right of the cell that count (see .cpp)
};

/// One-off form: whether p is on road by an exact O(n) crossing test over all edges, without
/// building a grid. Same verdicts and preconditions as RoadLocator(road).onRoad(p).
bool onRoad(const Road& road, glm::dvec2 p);

}  // namespace roadloop::geometry
