// Constrained Delaunay triangulation of the filled road. Points go in as one spatially
// sorted batch (inserting constraint by constraint took 84 s for 10^6 vertices; the batch
// takes about a second), constraints then by vertex handle. Faces are marked inside by their
// nesting depth, counted in constrained edges crossed from the infinite face (CGAL 5.5 has no
// mark_domain_in_triangulation).
#include "roadloop/geometry/triangulate.hpp"

#include "roadloop/geometry/grow.hpp"

#include "area_sum.hpp"
#include "exact_sum.hpp"
#include "live_fill.hpp"
#include "predicates.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <numeric>

namespace roadloop::geometry {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
/// FaceInfo::slot of a face without a place in the list (it holds 29 bits).
constexpr std::uint32_t kNoSlot = (std::uint32_t{1} << 29) - 1;
/// Inside faces one vertex move may delete before the list is patched, not re-listed.
constexpr std::size_t kFreedSlots = 4096;

/// While LiveFill updates its triangulation, where the faces CGAL deletes leave their places
/// in the list of inside triangles (reserved beforehand: a destructor must not allocate).
struct FreedSlots {
  std::vector<std::uint32_t> slots;
  bool overflow = false;
};
thread_local FreedSlots* freedSlots = nullptr;

/// One 32-bit word, which fits the 4 bytes CGAL's constrained face leaves before its 8-byte
/// alignment: a face is 56 bytes (at 10^6 vertices, 2.1 M faces).
struct FaceInfo {
  // LiveFill only: the face's place in the list of inside triangles (kNoSlot: outside, or not
  // listed yet), and whether LiveFill::markAround's pass has reached it (cleared after it).
  std::uint32_t slot : 29 = kNoSlot;
  std::uint32_t visited : 1 = 0;
  // The parity of the nesting depth (triangulate(): odd is inside) or
  // LiveFill's mark (0 outside, 1 inside); -1: not known. A face whose vertices CGAL sets (a
  // flip, a new face) is -1 again (MarkedFaceBase), which is how LiveFill finds the faces an
  // edit changed.
  std::int32_t nesting : 2 = -1;

  /// A nesting depth's parity, a mark, or -1.
  void setNesting(int n) { nesting = n < 0 ? -1 : (n & 1); }
  /// A place below kNoSlot (LiveFill::reset keeps every road's below it), or kNoSlot.
  void setSlot(std::size_t s) {
    assert(s <= kNoSlot);
    slot = static_cast<std::uint32_t>(s) & kNoSlot;
  }

  FaceInfo() = default;
  // A copy of a face is another face: it holds no place of its own yet.
  FaceInfo(const FaceInfo& o) : visited(o.visited), nesting(o.nesting) {}
  FaceInfo& operator=(const FaceInfo& o) {
    slot = kNoSlot, visited = o.visited, nesting = o.nesting;
    return *this;
  }
  ~FaceInfo() {
    if (slot == kNoSlot || freedSlots == nullptr) return;
    if (freedSlots->slots.size() < freedSlots->slots.capacity())
      freedSlots->slots.push_back(slot);
    else
      freedSlots->overflow = true;
  }
};
static_assert(sizeof(FaceInfo) == 4, "slot, visited and nesting in one word");

using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
/// CGAL's face with FaceInfo, whose mark is forgotten (-1) whenever CGAL sets or permutes the
/// face's vertices: the triangle it listed is then no longer this face's. (The TDS calls these
/// through the face type it was rebound to, this one.)
template <class Fb0 = CGAL::Triangulation_face_base_with_info_2<
              FaceInfo, K, CGAL::Constrained_triangulation_face_base_2<K>>>
class MarkedFaceBase : public Fb0 {
 public:
  using Vertex_handle = typename Fb0::Vertex_handle;
  template <typename Tds2>
  struct Rebind_TDS {
    using Other = MarkedFaceBase<typename Fb0::template Rebind_TDS<Tds2>::Other>;
  };
  using Fb0::Fb0;

  void set_vertex(int i, const Vertex_handle& v) {
    Fb0::set_vertex(i, v);
    forget();
  }
  void set_vertices() {
    Fb0::set_vertices();
    forget();
  }
  void set_vertices(const Vertex_handle& v0, const Vertex_handle& v1, const Vertex_handle& v2) {
    Fb0::set_vertices(v0, v1, v2);
    forget();
  }
  void reorient() {
    Fb0::reorient();
    forget();
  }
  void ccw_permute() {
    Fb0::ccw_permute();
    forget();
  }
  void cw_permute() {
    Fb0::cw_permute();
    forget();
  }

 private:
  void forget() { this->info().setNesting(-1); }
};
using Fb = MarkedFaceBase<>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: crossing constraints (an invalid road) get an approximate Steiner
// point instead of an exception, so the viewer can still fill a road being dragged.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
// Three vertex and three neighbour handles, the TDS's byte, the three constraint flags, then
// the info (the info outermost: inside the constraint flags it would leave 8 bytes of padding).
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;
static_assert(sizeof(Cdt::Face) == 56, "a face of CGAL 5.5's layout with FaceInfo");

using Keyed = std::pair<K::Point_2, std::uint32_t>;

/// Inserts the points into the empty `cdt` as CGAL's `insert(first, last)` of (point, info)
/// pairs does: spatially sorted (CGAL's spatial_sort: shuffled, then a multiscale Hilbert
/// order), each located from the face of the one before, a point already present getting the
/// later info. The points go into a plain Delaunay triangulation of the same data structure,
/// which is then swapped in: with no constraints yet, the constrained triangulation's insert
/// only adds checks of constraints to the same flips (both break cocircular ties by CGAL's
/// symbolic perturbation, so the triangulation is the same). And the pairs themselves are
/// sorted, not an index array into copies of them as CGAL's insert does.
void insertSorted(Cdt& cdt, std::vector<Keyed>& batch) {
  using Traits = CGAL::Spatial_sort_traits_adapter_2<K, CGAL::First_of_pair_property_map<Keyed>>;
  CGAL::spatial_sort(batch.begin(), batch.end(), Traits());
  Dt dt;
  Dt::Face_handle hint;
  for (const Keyed& p : batch) {
    const Dt::Vertex_handle v = dt.insert(p.first, hint);  // a point present: its vertex
    v->info() = p.second;
    hint = v->face();
  }
  static_cast<CGAL::Triangulation_2<K, Tds>&>(cdt).swap(dt);
}

bool lexLess(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

/// Sum of the triangles' areas, compensated; `at(i)` is vertex i.
template <class PointAt>
double areaOfTriangles(const std::vector<std::array<std::uint32_t, 3>>& triangles, PointAt&& at) {
  // Each triangle as a fan from its corner nearest the origin: its differences, and so the
  // products, are then at most a few times those of any other way of writing its area (a
  // sliver with one corner at 1e15 and two near 0 loses everything from the far corner).
  const auto size = [](const glm::dvec2& p) { return std::max(std::abs(p.x), std::abs(p.y)); };
  detail::CrossSum sum;
  for (const auto& tri : triangles) {
    const glm::dvec2 a = at(tri[0]), b = at(tri[1]), c = at(tri[2]);
    const double sa = size(a), sb = size(b), sc = size(c);
    if (sa <= sb && sa <= sc) {
      sum.add(a, b, c);
    } else if (sb <= sc) {
      sum.add(b, c, a);
    } else {
      sum.add(c, a, b);
    }
  }
  // Most of the products cancelled (slivers mixing 1e15 and 1e-231 corners: the rounded
  // second-order terms are then no longer small beside the sum, FUZZING.md finding 26): the
  // exact sum of every triangle's shoelace terms instead (rare; lost only below 2^-1074).
  if (!(std::abs(sum.value()) > 0x1p-40 * sum.magnitude())) {
    detail::ExactSum exact;
    for (const auto& tri : triangles) {
      const glm::dvec2 a = at(tri[0]), b = at(tri[1]), c = at(tri[2]);
      exact.addCross(a, b, 1.0);
      exact.addCross(b, c, 1.0);
      exact.addCross(c, a, 1.0);
    }
    if (std::isfinite(exact.value())) return 0.5 * exact.value();
  }
  return 0.5 * sum.value();
}

double areaOf(const Triangulation& t) {
  return areaOfTriangles(t.triangles, [&](std::uint32_t i) { return t.vertices[i]; });
}

/// Flood fill from the infinite face: crossing a constrained edge goes one level deeper.
void markNesting(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().setNesting(-1);
  std::vector<Cdt::Face_handle> frontier{cdt.infinite_face()}, border, next;
  cdt.infinite_face()->info().setNesting(0);
  int level = 0;
  while (!frontier.empty()) {
    // Breadth-first within one level; faces across a constraint wait for the next level.
    while (!frontier.empty()) {
      const Cdt::Face_handle f = frontier.back();
      frontier.pop_back();
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Cdt::Edge(f, i))) {
          border.push_back(n);
        } else {
          n->info().setNesting(level);
          frontier.push_back(n);
        }
      }
    }
    ++level;
    for (const Cdt::Face_handle& f : border) {
      if (f->info().nesting != -1) continue;
      f->info().setNesting(level);
      frontier.push_back(f);
    }
    border.clear();
  }
}

/// Buffers reused by every triangulate() on this thread.
struct Scratch {
  std::vector<std::pair<glm::dvec2, std::uint32_t>> keyed;  // (point, flat index)
  std::vector<std::uint32_t> rankOf;                        // flat index -> distinct point
  std::vector<Cdt::Vertex_handle> byRank;
  std::vector<Keyed> batch;

  /// Frees the buffers a large road grew, so a thread keeps only what small roads need.
  void trim() {
    auto one = [](auto& v) {
      if (v.capacity() > kKeep) std::remove_reference_t<decltype(v)>().swap(v);
    };
    one(keyed), one(rankOf), one(byRank), one(batch);
  }
  static constexpr std::size_t kKeep = std::size_t{1} << 14;  // elements
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

Triangulation triangulate(const Road& road) {
  Triangulation out;
  Scratch& m = scratch();
  struct TrimAtExit {
    Scratch& m;
    ~TrimAtExit() { m.trim(); }
  } trimAtExit{m};
  const std::size_t total = road.vertexCount();
  auto finite = [](const glm::dvec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); };
  // Distinct finite points in lexicographic order (the output's vertices), and each ring
  // vertex's rank among them.
  m.keyed.clear();
  std::uint32_t flat = 0;
  for (const Ring& ring : road.rings)
    for (const glm::dvec2& p : ring) {
      if (finite(p)) m.keyed.emplace_back(p, flat);
      ++flat;
    }
  std::sort(m.keyed.begin(), m.keyed.end(),
            [](const auto& x, const auto& y) { return lexLess(x.first, y.first); });
  m.rankOf.assign(total, ~0u);
  std::vector<glm::dvec2> points;
  points.reserve(m.keyed.size());
  for (const auto& [p, f] : m.keyed) {
    if (points.empty() || points.back() != p) points.push_back(p);
    m.rankOf[f] = static_cast<std::uint32_t>(points.size() - 1);
  }
  if (points.size() < 3) return out;

  Cdt cdt;
  m.byRank.assign(points.size(), Cdt::Vertex_handle());
  m.batch.clear();
  m.batch.reserve(points.size());
  for (std::uint32_t i = 0; i < points.size(); ++i)
    m.batch.emplace_back(K::Point_2(points[i].x, points[i].y), i);
  insertSorted(cdt, m.batch);
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
    m.byRank[v->info()] = v;
  if (cdt.dimension() < 2) return out;  // all points collinear: nothing to fill

  flat = 0;
  for (const Ring& ring : road.rings) {
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t a = m.rankOf[flat + i], b = m.rankOf[flat + (i + 1) % n];
      if (a == ~0u || b == ~0u || a == b) continue;
      cdt.insert_constraint(m.byRank[a], m.byRank[b]);
    }
    flat += static_cast<std::uint32_t>(n);
  }
  markNesting(cdt);

  // Steiner points of crossing constraints get indices after the input points.
  out.vertices = std::move(points);
  std::uint32_t next = static_cast<std::uint32_t>(out.vertices.size());
  for (auto it = cdt.finite_vertices_begin(); it != cdt.finite_vertices_end(); ++it) {
    const Cdt::Vertex_handle v = it;
    if (v->info() < m.byRank.size() && m.byRank[v->info()] == v) continue;
    v->info() = next++;
    out.vertices.emplace_back(v->point().x(), v->point().y());
  }
  out.triangles.reserve(total);
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting % 2 != 1) continue;
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  out.area = areaOf(out);
  return out;
}

namespace detail {

namespace {
/// While alive, the faces CGAL deletes note their places in the triangle list in `f`.
struct Journal {
  explicit Journal(FreedSlots& f) { freedSlots = &f; }
  ~Journal() { freedSlots = nullptr; }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
};
}  // namespace

struct LiveFill::Impl {
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;  // by flat index
  // A vertex's info is its id: its flat index when the fill was reset; a vertex inserted
  // since takes the next id. flatOf maps ids to flat indices (kGone: deleted); it is empty
  // while no vertex was inserted or deleted since the reset (id == flat).
  std::vector<std::uint32_t> flatOf;
  std::vector<std::uint32_t> offsets;  // ring k starts at offsets[k]
  std::vector<char> ccw;               // by ring: counter-clockwise
  std::vector<char> shared;            // by flat index: its point is another's too
  std::vector<Cdt::Face_handle> pending, queue, touched, remarked, fresh;
  FreedSlots freed;
  std::vector<std::uint32_t> changed;  // the slots the last move rewrote
  bool allChanged = true;              // or: the last call listed every triangle anew
  bool anyShared = false;
  bool ready = false;
  bool listVertices = true;  // out.vertices holds the road's vertices (else it stays empty)

  static constexpr std::uint32_t kGone = ~0u;

  bool identity() const { return flatOf.empty(); }
  std::uint32_t flat(std::uint32_t id) const { return identity() ? id : flatOf[id]; }
  /// A face's ids as the triangle list holds them: flat indices.
  std::array<std::uint32_t, 3> flats(const std::array<std::uint32_t, 3>& ids) const {
    if (identity()) return ids;
    return {flatOf[ids[0]], flatOf[ids[1]], flatOf[ids[2]]};
  }

  /// The ring holding a flat index: the last to start at or before it (a ring of no vertex
  /// starts where the next one does). A search of the few ring starts, not 4 bytes a vertex.
  std::uint32_t ringOf(std::uint32_t flat) const {
    return static_cast<std::uint32_t>(std::upper_bound(offsets.begin(), offsets.end(), flat) -
                                      offsets.begin() - 1);
  }

  /// The road's vertex at a flat index.
  static glm::dvec2 pointAt(const Road& road, const std::vector<std::uint32_t>& offsets,
                            std::uint32_t ring, std::uint32_t flat) {
    return road.rings[ring][flat - offsets[ring]];
  }
  glm::dvec2 pointAt(const Road& road, std::uint32_t flat) const {
    return pointAt(road, offsets, ringOf(flat), flat);
  }

  std::uint32_t next(std::uint32_t flat) const {
    const std::uint32_t k = ringOf(flat);
    return flat + 1 == offsets[k + 1] ? offsets[k] : flat + 1;
  }

  /// Marks every face inside (1) or outside (0) from the ring edges alone and lists the inside
  /// ones in `out` as it goes: a face beside an edge of ring k lies on its interior side when it
  /// is left of the edge's direction and the ring is counter-clockwise (or right and
  /// clockwise); the road is the loop's interior outside the holes. Faces without a constrained
  /// edge take a neighbour's mark. One pass over the faces, no flood from the infinite face.
  /// False when a constraint is not one ring edge (a touch split it); `out` is then partial.
  bool markFromRingEdges(Triangulation& out) {
    pending.clear();
    out.triangles.clear();
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      const int mark = ruleMark(f);
      if (mark == -2) return false;
      f->info().setNesting(mark);
      f->info().slot = kNoSlot;
      if (mark < 0) {
        pending.push_back(f);
      } else if (mark == 1) {
        f->info().setSlot(out.triangles.size());
        out.triangles.push_back(flats(idsOf(f)));
      }
    }
    // Breadth-first from the pending faces next to a marked one (or to the infinite face).
    queue.clear();
    for (const Cdt::Face_handle& f : pending) {
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        const int mark = cdt.is_infinite(n) ? 0 : n->info().nesting;
        if (mark < 0) continue;
        f->info().setNesting(mark);
        queue.push_back(f);
        break;
      }
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Cdt::Face_handle f = queue[head];
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (cdt.is_infinite(n) || n->info().nesting >= 0) continue;
        n->info().setNesting(f->info().nesting);
        queue.push_back(n);
      }
    }
    for (const Cdt::Face_handle& f : pending) {
      if (f->info().nesting < 0) f->info().setNesting(0);  // unreachable: not in the road
      if (f->info().nesting != 1) continue;
      f->info().setSlot(out.triangles.size());
      out.triangles.push_back(flats(idsOf(f)));
    }
    return true;
  }

  static std::array<std::uint32_t, 3> idsOf(const Cdt::Face_handle& f) {
    return {f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
  }

  /// The mark of a face by the ring-edge rule: 1 inside, 0 outside, -1 no constrained edge,
  /// -2 a constraint that is not one ring edge.
  int ruleMark(const Cdt::Face_handle& f) const {
    for (int i = 0; i < 3; ++i) {
      if (!f->is_constrained(i)) continue;
      const std::uint32_t u = flat(f->vertex(Cdt::ccw(i))->info()),
                          w = flat(f->vertex(Cdt::cw(i))->info());
      bool left;
      if (next(u) == w) {
        left = true;
      } else if (next(w) == u) {
        left = false;
      } else {
        return -2;
      }
      const std::uint32_t k = ringOf(u);
      const bool interior = left == (ccw[k] != 0);
      return (k == 0) == interior ? 1 : 0;
    }
    return -1;
  }

  /// After a vertex move (the moved vertex and its ring neighbours given), re-marks only the
  /// faces CGAL created or changed (their mark is -1 again; found breadth-first from the
  /// three vertices' faces), then the unchanged faces whose side the move swapped (they border
  /// a re-marked face across an unconstrained edge with the other mark). Every wrong face is
  /// reached: two unchanged faces keep the edge between them, across which they had one mark
  /// before, so a wrong region borders a changed face. False when this cannot decide (a touch,
  /// a changed face cut off from every ring edge): the caller marks everything.
  bool markAround(const std::array<Cdt::Vertex_handle, 3>& seeds) {
    touched.clear();
    remarked.clear();
    // The faces reached are those in touched and remarked; their flags are cleared on the way
    // out, so that every face is unvisited between passes.
    struct Unvisit {
      Impl& m;
      ~Unvisit() {
        for (const std::vector<Cdt::Face_handle>* faces : {&m.touched, &m.remarked})
          for (const Cdt::Face_handle& f : *faces) f->info().visited = 0;
      }
    } const unvisit{*this};
    // Listed first, then flagged: a push that throws leaves no flag the guard cannot see.
    auto take = [&](const Cdt::Face_handle& f) {
      if (cdt.is_infinite(f) || f->info().visited) return;
      touched.push_back(f);
      f->info().visited = 1;
    };
    for (const Cdt::Vertex_handle& s : seeds) {
      auto fc = cdt.incident_faces(s);
      const auto done = fc;
      do take(fc);
      while (++fc != done);
    }
    for (std::size_t j = 0; j < touched.size(); ++j) {
      const Cdt::Face_handle f = touched[j];
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (cdt.is_infinite(n) || n->info().visited) continue;
        if (n->info().nesting < 0) take(n);
      }
    }
    pending.clear();
    for (const Cdt::Face_handle& f : touched) {
      const int mark = ruleMark(f);
      if (mark == -2) return false;
      f->info().setNesting(mark);
      if (mark < 0) pending.push_back(f);
    }
    // Changed faces without a ring edge take a marked changed neighbour's mark (or outside,
    // next to the infinite face).
    queue.clear();
    for (const Cdt::Face_handle& f : pending) {
      for (int i = 0; i < 3; ++i) {
        if (f->is_constrained(i)) continue;
        const Cdt::Face_handle n = f->neighbor(i);
        const bool infinite = cdt.is_infinite(n);
        if (!infinite && (!n->info().visited || n->info().nesting < 0)) continue;
        f->info().setNesting(infinite ? 0 : n->info().nesting);
        queue.push_back(f);
        break;
      }
    }
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Cdt::Face_handle f = queue[head];
      for (int i = 0; i < 3; ++i) {
        if (f->is_constrained(i)) continue;
        const Cdt::Face_handle n = f->neighbor(i);
        if (cdt.is_infinite(n) || !n->info().visited || n->info().nesting >= 0) continue;
        n->info().setNesting(f->info().nesting);
        queue.push_back(n);
      }
    }
    for (const Cdt::Face_handle& f : pending)
      if (f->info().nesting < 0) return false;
    // Unchanged faces on the wrong side now: flood from the changed faces across unconstrained
    // edges into faces with the other mark.
    queue.assign(touched.begin(), touched.end());
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const Cdt::Face_handle f = queue[head];
      for (int i = 0; i < 3; ++i) {
        if (f->is_constrained(i)) continue;
        const Cdt::Face_handle n = f->neighbor(i);
        if (cdt.is_infinite(n) || n->info().visited) continue;
        if (n->info().nesting == f->info().nesting) continue;
        remarked.push_back(n);
        n->info().visited = 1;
        n->info().setNesting(f->info().nesting);
        queue.push_back(n);
      }
    }
    return true;
  }

  /// The inside faces listed anew, from their marks; the area is the caller's
  /// (LiveFill::moveVertex).
  void listInside(Triangulation& out) {
    out.triangles.clear();
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
      f->info().slot = kNoSlot;
      if (f->info().nesting != 1) continue;
      f->info().setSlot(out.triangles.size());
      out.triangles.push_back(flats(idsOf(f)));
    }
    changed.clear();
    allChanged = true;
  }

  /// After markAround: the list of inside triangles patched where faces changed, each keeping
  /// its place; new inside faces take the places deleted or now outside faces left. False when
  /// the count of inside faces changed and `resized` is not set (a vertex inserted or deleted:
  /// the list then grows or shrinks by the difference), or a place cannot be found (the caller
  /// lists them all again).
  bool patchInside(Triangulation& out, bool resized = false) {
    std::vector<std::uint32_t>& free = freed.slots;
    if (freed.overflow) return false;
    // touched (changed faces) and remarked (unchanged faces whose side swapped, none of them
    // touched): every face whose triangle or side may differ from the list. Each holds its own
    // place, or none.
    fresh.clear();
    changed.clear();
    allChanged = false;
    for (const std::vector<Cdt::Face_handle>* faces : {&touched, &remarked}) {
      for (const Cdt::Face_handle& f : *faces) {
        FaceInfo& info = f->info();
        const bool inside = info.nesting == 1;
        if (info.slot != kNoSlot && info.slot < out.triangles.size()) {
          if (inside) {
            out.triangles[info.slot] = flats(idsOf(f));
            changed.push_back(info.slot);
            continue;
          }
          free.push_back(info.slot);
        }
        info.slot = kNoSlot;
        if (inside) fresh.push_back(f);
      }
    }
    if (fresh.size() != free.size() && !resized) return false;
    const std::size_t pairs = std::min(fresh.size(), free.size());
    for (std::size_t k = 0; k < pairs; ++k) {
      fresh[k]->info().setSlot(free[k]);
      out.triangles[free[k]] = flats(idsOf(fresh[k]));
      changed.push_back(free[k]);
    }
    // A vertex in or out: one inside face more (appended) or fewer (the last triangle moves
    // into the place left over; the largest places first, so that the last is never free).
    for (std::size_t k = pairs; k < fresh.size(); ++k) {
      fresh[k]->info().setSlot(out.triangles.size());
      out.triangles.push_back(flats(idsOf(fresh[k])));
    }
    if (free.size() > pairs) {
      std::sort(free.begin() + static_cast<std::ptrdiff_t>(pairs), free.end(), std::greater<>());
      for (std::size_t k = pairs; k < free.size(); ++k) {
        const std::uint32_t s = free[k];
        const auto last = static_cast<std::uint32_t>(out.triangles.size() - 1);
        if (s != last) {
          const Cdt::Face_handle f = faceAtSlot(out, last);
          if (f == Cdt::Face_handle()) return false;
          f->info().setSlot(s);
          out.triangles[s] = out.triangles[last];
        }
        out.triangles.pop_back();
      }
    }
    return true;
  }

  /// The face listed at `slot` (found among the faces of its triangle's first vertex), or null.
  Cdt::Face_handle faceAtSlot(const Triangulation& out, std::uint32_t slot) const {
    const std::uint32_t v = out.triangles[slot][0];
    if (v >= handles.size()) return {};
    auto fc = cdt.incident_faces(handles[v]);
    const auto done = fc;
    do {
      if (!cdt.is_infinite(fc) && fc->info().slot == slot) return fc;
    } while (++fc != done);
    return {};
  }

  /// Whether only the vertex's own two ring constraints (to prev and next) end at it: a shared
  /// point, or a constraint of another ring through it (or of its own edges through another
  /// ring's vertex), makes the caller rebuild the fill.
  bool ownConstraintsOnly(std::uint32_t flatIndex, const Cdt::Vertex_handle& prev,
                          const Cdt::Vertex_handle& next) const {
    if (shared[flatIndex]) return false;
    const Cdt::Vertex_handle v = handles[flatIndex];
    bool own = true;
    for (auto e = cdt.incident_edges(v), done = e; own;) {
      if (cdt.is_constrained(*e)) {
        const Cdt::Face_handle f = e->first;
        const Cdt::Vertex_handle a = f->vertex(Cdt::ccw(e->second)),
                                 b = f->vertex(Cdt::cw(e->second));
        const Cdt::Vertex_handle other = a == v ? b : a;
        own = other == prev || other == next;
      }
      if (++e == done) break;
    }
    return own;
  }

  /// Removes v with its constraints. False when the other vertices are collinear (a triangle
  /// with its base subdivided): the caller starts over, with the journal off.
  bool removeVertex(const Cdt::Vertex_handle& v) {
    cdt.remove_incident_constraints(v);
    cdt.remove(v);
    return cdt.dimension() >= 2;
  }

  /// Before CGAL deletes faces: their places in the triangle list are noted (patchInside
  /// reuses them) while a Journal is alive.
  void startJournal() {
    freed.slots.clear();
    freed.slots.reserve(kFreedSlots);
    freed.overflow = false;
  }

  /// Ids stop being flat indices: flatOf is set up (once after a reset).
  void leaveIdentity() {
    if (!identity()) return;
    flatOf.reserve(handles.capacity());
    flatOf.resize(handles.size());
    std::iota(flatOf.begin(), flatOf.end(), 0u);
  }

  /// The flat indices from `from` on move by `delta` (+1: a vertex inserted at `from`; -1: the
  /// vertex at from - 1 deleted), in the id map (kGone stays) and the listed triangles (whose
  /// places of deleted faces hold stale values that patchInside overwrites). Branch-free
  /// selects, which the compiler vectorises.
  void shiftFlats(std::uint32_t from, int delta, Triangulation& out) {
    const auto step = static_cast<std::uint32_t>(delta);  // modulo 2^32: -1 subtracts one
    for (std::uint32_t& f : flatOf) f += ((f >= from) & (f != kGone)) ? step : 0u;
    for (auto& tri : out.triangles)
      for (std::uint32_t& f : tri) f += f >= from ? step : 0u;
  }

  /// After a vertex went in or out of ring k: the faces around `seeds` marked again and the
  /// list patched (every index moved, so no triangle counts as unchanged).
  void afterResize(const Road& road, std::size_t k, Orientation ringOrientation,
                   const std::array<Cdt::Vertex_handle, 3>& seeds, Triangulation& out) {
    const char turn = ringOrientation == Orientation::CounterClockwise;
    if (turn != ccw[k] || !markAround(seeds) || !patchInside(out, /*resized=*/true)) {
      ccw[k] = turn;
      extract(road, out);
    }
    changed.clear();
    allChanged = true;
  }

  void extract(const Road& road, Triangulation& out) {
    if (anyShared || !markFromRingEdges(out)) {
      markNesting(cdt);
      out.triangles.clear();
      for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        // The depth's parity is a mark, as markAround keeps them.
        f->info().slot = kNoSlot;
        if (f->info().nesting != 1) continue;
        f->info().setSlot(out.triangles.size());
        out.triangles.push_back(flats(idsOf(f)));
      }
    }
    out.area = listVertices ? areaOf(out) : areaOfTriangles(out.triangles, [&](std::uint32_t i) {
      return pointAt(road, i);
    });
    changed.clear();
    allChanged = true;
  }
};

LiveFill::LiveFill() : impl_(std::make_unique<Impl>()) {}
LiveFill::~LiveFill() = default;
LiveFill::LiveFill(LiveFill&&) noexcept = default;
LiveFill& LiveFill::operator=(LiveFill&&) noexcept = default;

bool LiveFill::ready() const {
  return impl_->ready;
}

void LiveFill::reset(const Road& road, Triangulation& out, bool listVertices) {
  Impl& m = *impl_;
  m.listVertices = listVertices;
  m.allChanged = true;
  m.changed.clear();
  m.cdt.clear();
  m.ready = false;
  m.flatOf.clear();
  m.offsets.clear();
  out.vertices.clear();
  out.triangles.clear();
  out.area = 0.0;
  std::uint32_t count = 0;  // vertices
  for (const Ring& ring : road.rings) {
    m.offsets.push_back(count);
    count += static_cast<std::uint32_t>(ring.size());
    if (listVertices) out.vertices.insert(out.vertices.end(), ring.begin(), ring.end());
  }
  m.offsets.push_back(count);
  if (std::size_t{count} + 2 * road.rings.size() >= kNoSlot) {
    // Its n + 2h - 2 inside triangles would not all have a place below kNoSlot: nothing is
    // listed and the fill is not ready(), as for crossing edges (over 5 * 10^8 vertices, some
    // 180 GB in the viewer); LiveRoad then triangulates the road in one go.
    out.vertices.clear();
    return;
  }
  // The per-vertex arrays with room for inserts (as LiveRoad's: moved, not copied to fresh
  // pages, until a sixty-fourth more vertices came).
  reserveWithRoom(m.handles, count);
  reserveWithRoom(m.shared, count);
  m.ccw.assign(road.rings.size(), 1);
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    if (road.rings[k].size() >= 3)
      m.ccw[k] = simpleRingOrientation(road.rings[k]) == Orientation::CounterClockwise;
  }
  std::vector<Keyed> batch;
  batch.reserve(count);
  for (std::uint32_t k = 0; k < road.rings.size(); ++k)
    for (std::uint32_t i = m.offsets[k]; i < m.offsets[k + 1]; ++i) {
      const glm::dvec2 p = Impl::pointAt(road, m.offsets, k, i);
      batch.emplace_back(K::Point_2(p.x, p.y), i);
    }
  insertSorted(m.cdt, batch);
  if (m.cdt.dimension() < 2) {
    out.vertices.clear();
    return;  // collinear: nothing to fill
  }
  m.handles.assign(count, {});
  for (auto v = m.cdt.finite_vertices_begin(); v != m.cdt.finite_vertices_end(); ++v)
    m.handles[v->info()] = v;
  // A point shared by two rings (a touch, which a valid road may have) is one vertex; moving
  // either copy rebuilds the fill.
  m.shared.assign(count, 0);
  m.anyShared = m.cdt.number_of_vertices() != count;
  if (m.anyShared) {
    for (std::uint32_t i = 0; i < count; ++i) {
      if (m.handles[i] != Cdt::Vertex_handle()) continue;
      const glm::dvec2 p = m.pointAt(road, i);
      m.handles[i] = m.cdt.insert(K::Point_2(p.x, p.y));
      m.shared[i] = 1;
      m.shared[m.handles[i]->info()] = 1;
    }
  }
  const std::size_t points = m.cdt.number_of_vertices();
  for (std::size_t k = 0; k + 1 < m.offsets.size(); ++k) {
    const std::uint32_t begin = m.offsets[k], end = m.offsets[k + 1];
    for (std::uint32_t i = begin; i < end; ++i)
      m.cdt.insert_constraint(m.handles[i], m.handles[i + 1 == end ? begin : i + 1]);
  }
  if (m.cdt.number_of_vertices() != points) {
    // Edges that cross (not a valid road): CGAL added a point where they meet, which has no
    // id. Nothing is listed; the caller triangulates such a road another way.
    out.triangles.clear();
    return;
  }
  m.extract(road, out);
  m.ready = true;
}

void LiveFill::moveVertex(const Road& road, int ring, int index, Orientation ringOrientation,
                          Triangulation& out) {
  Impl& m = *impl_;
  const auto k = static_cast<std::size_t>(ring);
  const Ring& r = road.rings[k];
  const auto n = static_cast<std::uint32_t>(r.size());
  const auto i = static_cast<std::uint32_t>(index);
  const std::uint32_t base = m.offsets[k];
  const std::uint32_t flat = base + i;
  const glm::dvec2 p = r[i];
  if (m.listVertices) out.vertices[flat] = p;

  Cdt::Vertex_handle v = m.handles[flat];
  const Cdt::Vertex_handle prev = m.handles[base + (i + n - 1) % n];
  const Cdt::Vertex_handle next = m.handles[base + (i + 1) % n];
  if (!m.ownConstraintsOnly(flat, prev, next)) {
    reset(road, out, m.listVertices);
    return;
  }
  const std::uint32_t id = v->info();
  m.startJournal();
  {
    const Journal journal(m.freed);
    if (!m.removeVertex(v)) {
      freedSlots = nullptr;  // the reset deletes every face
      reset(road, out, m.listVertices);
      return;
    }
    const std::size_t points = m.cdt.number_of_vertices() + 1;
    v = m.cdt.insert(K::Point_2(p.x, p.y), prev->face());
    v->info() = id;
    m.handles[flat] = v;
    m.cdt.insert_constraint(prev, v);
    m.cdt.insert_constraint(v, next);
    if (m.cdt.number_of_vertices() != points) {  // p was a vertex, or the new edges cross one
      freedSlots = nullptr;
      reset(road, out, m.listVertices);
      return;
    }
  }
  // A vertex move can turn its ring inside out (a triangle's apex across its base): every face
  // beside that ring changes side, so everything is marked again.
  const char ccw = ringOrientation == Orientation::CounterClockwise;
  if (ccw != m.ccw[k] || m.anyShared || !m.markAround({v, prev, next})) {
    m.ccw[k] = ccw;
    m.extract(road, out);
    return;
  }
  if (!m.patchInside(out)) m.listInside(out);
}

void LiveFill::insertVertex(const Road& road, int ring, int index, Orientation ringOrientation,
                            Triangulation& out) {
  Impl& m = *impl_;
  const auto k = static_cast<std::size_t>(ring);
  const Ring& r = road.rings[k];
  const auto n = static_cast<std::uint32_t>(r.size());  // with the new vertex
  const auto i = static_cast<std::uint32_t>(index);
  const std::uint32_t base = m.offsets[k];
  const std::uint32_t flat = base + i;
  const glm::dvec2 p = r[i];
  // The new vertex's neighbours, by their flat indices before the insertion.
  const std::uint32_t oldN = n - 1;
  const Cdt::Vertex_handle prev = m.handles[base + (i + oldN - 1) % oldN];
  const Cdt::Vertex_handle next = m.handles[base + i % oldN];
  Cdt::Face_handle f;
  int e = 0;
  // One more inside triangle must still have a place below kNoSlot (reset lists nothing then).
  if (m.anyShared || out.triangles.size() + 2 >= kNoSlot || !m.cdt.is_edge(prev, next, f, e) ||
      !f->is_constrained(e)) {
    reset(road, out, m.listVertices);
    return;
  }
  m.startJournal();
  Cdt::Vertex_handle v;
  {
    const Journal journal(m.freed);
    const std::size_t before = m.cdt.number_of_vertices();
    m.cdt.remove_constrained_edge(f, e);
    v = m.cdt.insert(K::Point_2(p.x, p.y), prev->face());
    if (m.cdt.number_of_vertices() != before + 1) {  // p was a vertex already
      freedSlots = nullptr;
      reset(road, out, m.listVertices);
      return;
    }
    m.leaveIdentity();
    v->info() = static_cast<std::uint32_t>(m.flatOf.size());
    m.cdt.insert_constraint(prev, v);
    m.cdt.insert_constraint(v, next);
    if (m.cdt.number_of_vertices() != before + 1) {  // the new edges cross another one
      freedSlots = nullptr;
      reset(road, out, m.listVertices);
      return;
    }
  }
  m.shiftFlats(flat, +1, out);
  m.flatOf.push_back(flat);
  const auto at = [&](auto& vec) { return vec.begin() + static_cast<std::ptrdiff_t>(flat); };
  m.handles.insert(at(m.handles), v);
  m.shared.insert(at(m.shared), 0);
  for (std::size_t j = k + 1; j < m.offsets.size(); ++j) ++m.offsets[j];
  if (m.listVertices) out.vertices.insert(at(out.vertices), p);
  m.afterResize(road, k, ringOrientation, {v, prev, next}, out);
}

void LiveFill::deleteVertex(const Road& road, int ring, int index, Orientation ringOrientation,
                            Triangulation& out) {
  Impl& m = *impl_;
  const auto k = static_cast<std::size_t>(ring);
  const std::uint32_t base = m.offsets[k];
  const std::uint32_t oldN = m.offsets[k + 1] - base;  // with the deleted vertex
  const auto i = static_cast<std::uint32_t>(index);
  const std::uint32_t flat = base + i;
  const Cdt::Vertex_handle v = m.handles[flat];
  const Cdt::Vertex_handle prev = m.handles[base + (i + oldN - 1) % oldN];
  const Cdt::Vertex_handle next = m.handles[base + (i + 1) % oldN];
  if (m.anyShared || oldN < 4 || !m.ownConstraintsOnly(flat, prev, next)) {
    reset(road, out, m.listVertices);
    return;
  }
  m.startJournal();
  {
    const Journal journal(m.freed);
    m.leaveIdentity();
    m.flatOf[v->info()] = Impl::kGone;
    const std::size_t points = m.cdt.number_of_vertices() - 1;
    if (!m.removeVertex(v)) {
      freedSlots = nullptr;  // the reset deletes every face
      reset(road, out, m.listVertices);
      return;
    }
    m.cdt.insert_constraint(prev, next);
    if (m.cdt.number_of_vertices() != points) {  // the new edge crosses another one
      freedSlots = nullptr;
      reset(road, out, m.listVertices);
      return;
    }
  }
  m.shiftFlats(flat + 1, -1, out);
  const auto at = [&](auto& vec) { return vec.begin() + static_cast<std::ptrdiff_t>(flat); };
  m.handles.erase(at(m.handles));
  m.shared.erase(at(m.shared));
  for (std::size_t j = k + 1; j < m.offsets.size(); ++j) --m.offsets[j];
  if (m.listVertices) out.vertices.erase(at(out.vertices));
  m.afterResize(road, k, ringOrientation, {prev, next, next}, out);
}

const std::vector<std::uint32_t>* LiveFill::changedTriangles() const {
  return impl_->allChanged ? nullptr : &impl_->changed;
}

}  // namespace detail

}  // namespace roadloop::geometry
