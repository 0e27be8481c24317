// LiveRoad: the road's derived data kept current under vertex moves and corner changes (which
// touch the preview alone: a few spans, PreviewEvaluator::updateVertex). The fast path needs the
// road valid before and after the move, and proves "after" from "before" locally:
//  1. the two new edges meet no other edge (adjacent edges only at their shared vertex), so
//     every ring stays simple and the rings stay pairwise disjoint, except for touches that
//     were there before and did not involve the moved edges (fewer touches cannot disconnect
//     the interior);
//  2. no vertex of another ring lies in the region the two edges swept (the triangles
//     (a, p0, p1) and (p0, p1, b) for a vertex moving from p0 to p1 between neighbours a and
//     b), so which ring lies inside which is unchanged.
// Anything else (a meeting, a swept vertex) falls back to validate(), which then reports the
// problems exactly. Edges are found through a segment grid built at the last full update; the
// few edges moved since are kept aside and checked directly until the grid is rebuilt.
#include "roadloop/geometry/live.hpp"

#include "roadloop/geometry/grow.hpp"

#include "exact_sum.hpp"
#include "live_fill.hpp"
#include "predicates.hpp"
#include "segment_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <new>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace roadloop::geometry {

namespace {

using detail::Contact;
using detail::meet;
using detail::orient;

/// Moved edges kept aside before the grid is rebuilt.
constexpr std::size_t kMaxMovedEdges = 256;

bool finite(glm::dvec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

bool hasThreeDistinct(const Ring& ring) {
  std::size_t found = 0;
  glm::dvec2 seen[2];
  for (const glm::dvec2& p : ring) {
    if (!finite(p)) continue;
    if (found > 0 && p == seen[0]) continue;
    if (found > 1 && p == seen[1]) continue;
    if (found == 2) return true;
    seen[found++] = p;
  }
  return false;
}

/// Whether q lies in the closed triangle abc (a segment or a point when abc is degenerate).
bool inClosedTriangle(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 q) {
  const int o1 = orient(a, b, q), o2 = orient(b, c, q), o3 = orient(c, a, q);
  const bool pos = o1 > 0 || o2 > 0 || o3 > 0, neg = o1 < 0 || o2 < 0 || o3 < 0;
  if (pos && neg) return false;
  if (pos || neg) return true;
  // q on the line of a degenerate triangle: within its extent.
  const glm::dvec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
  return q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y;
}

}  // namespace

struct LiveRoad::Impl {
  Road road;
  LiveOptions options;
  bool valid = false;
  bool gridReady = false;
  // Ring k's edges are ids offsets[k] .. offsets[k+1]-1; an edge's ring is found in it (no
  // per-edge array: issue 10 item 5, memory).
  std::vector<std::uint32_t> offsets;
  detail::SegmentGrid grid;
  // Edge id -> its grid entry is stale. A byte an edge, not std::vector<bool>'s bit: an
  // insert or delete shifts it, which libstdc++ does bit by bit for vector<bool> (1.7 ms at
  // 10^6 edges, against 0.03 ms for bytes).
  std::vector<std::uint8_t> moved;
  std::vector<std::uint32_t> movedList;
  std::vector<std::uint32_t> candidates;  // one query's edge ids, sorted to visit each once
  detail::LiveFill fill;
  bool liveFill = false;        // the fill is LiveFill's (valid road), updatable in place
  bool trianglesKnown = false;  // the last call was an incremental move: changedTriangles()
  std::optional<PreviewEvaluator> evaluator;
  // The figures as area() and perimeter() sum them, exactly, kept by each move's four terms:
  // per ring twice its signed area, and every edge's length (see exact_sum.hpp).
  std::vector<detail::ExactSum> twiceArea;
  detail::ExactSum length;
  // Their values, rounded once when a sum changes (a step rounds only the moved ring's).
  std::vector<double> twiceAreaValue;
  double lengthValue = 0.0;
  bool sumsReady = false;  // finite sums of the current road

  void buildSums() {
    twiceArea.assign(road.rings.size(), detail::ExactSum{});
    length = detail::ExactSum{};
    for (std::size_t k = 0; k < road.rings.size(); ++k) {
      const Ring& r = road.rings[k];
      for (std::size_t i = 0, n = r.size(); i < n && n >= 2; ++i) {
        const glm::dvec2 &a = r[i], &b = r[i + 1 == n ? 0 : i + 1];
        if (n >= 3) twiceArea[k].addCross(a, b, 1.0);
        length.add(detail::edgeLength(a, b));
      }
    }
    twiceAreaValue.resize(twiceArea.size());
    sumsReady = true;
    for (std::size_t k = 0; k < twiceArea.size(); ++k) sumsReady = rounded(k) && sumsReady;
    sumsReady = rounded(kLength) && sumsReady;
  }
  static constexpr std::size_t kLength = ~std::size_t{0};
  /// Rounds ring k's sum (kLength: the length's) again; false when it is not finite.
  bool rounded(std::size_t k) {
    const double v =
        k == kLength ? (lengthValue = length.value()) : (twiceAreaValue[k] = twiceArea[k].value());
    return std::isfinite(v);
  }
  /// The edges a -> p -> b of a vertex: out of the sums (sign -1) or into them (+1).
  void sumVertex(std::size_t ring, glm::dvec2 a, glm::dvec2 p, glm::dvec2 b, double sign) {
    twiceArea[ring].addCross(a, p, sign);
    twiceArea[ring].addCross(p, b, sign);
    length.add(sign * detail::edgeLength(a, p));
    length.add(sign * detail::edgeLength(p, b));
  }
  /// area(road) from the sums: the loop's less the holes', each rounded as signedArea does.
  double areaFromSums() const {
    if (twiceArea.empty()) return 0.0;
    const double loop = 0.5 * twiceAreaValue[0];
    double a = std::abs(loop), scale = std::abs(loop);
    for (std::size_t k = 1; k < twiceArea.size(); ++k) {
      const double hole = std::abs(0.5 * twiceAreaValue[k]);
      a -= hole;
      scale += hole;
    }
    // Holes that almost fill the loop: the rings' sums merged exactly, as area() does.
    if (twiceArea.size() > 1 && !(std::abs(a) > 0x1p-40 * scale)) {
      detail::ExactSum total;
      for (std::size_t k = 0; k < twiceArea.size(); ++k) {
        total.add(twiceArea[k], (k == 0) == (twiceAreaValue[k] >= 0.0) ? 1.0 : -1.0);
      }
      if (std::isfinite(total.value())) return 0.5 * total.value();
    }
    return a;
  }

  /// The ring of edge `id` (a binary search over the rings' first edges).
  std::uint32_t ringOf(std::uint32_t id) const {
    if (offsets.size() <= 2) return 0;
    const auto it = std::upper_bound(offsets.begin() + 1, offsets.end(), id);
    return static_cast<std::uint32_t>(it - offsets.begin() - 1);
  }

  glm::dvec2 edgeStart(std::uint32_t id) const {
    const std::uint32_t k = ringOf(id);
    return road.rings[k][id - offsets[k]];
  }
  glm::dvec2 edgeEnd(std::uint32_t id) const {
    const std::uint32_t k = ringOf(id);
    const Ring& r = road.rings[k];
    const std::uint32_t i = id - offsets[k] + 1;
    return r[i == r.size() ? 0 : i];
  }

  void buildIndex() {
    offsets.clear();
    std::vector<detail::GridSegment> segments;
    segments.reserve(road.vertexCount());
    for (std::size_t k = 0; k < road.rings.size(); ++k) {
      const Ring& r = road.rings[k];
      offsets.push_back(static_cast<std::uint32_t>(segments.size()));
      for (std::size_t i = 0; i < r.size(); ++i) {
        segments.push_back({r[i], r[i + 1 == r.size() ? 0 : i + 1]});
      }
    }
    offsets.push_back(static_cast<std::uint32_t>(segments.size()));
    grid.build(segments);
    moved.assign(segments.size(), 0);
    movedList.clear();
    gridReady = true;
  }

  /// Calls f(id) once for every edge whose current geometry may share a grid cell with the
  /// segment (or, for a box query, the box).
  template <class Query, class F>
  void forCandidates(Query&& query, F&& f) {
    candidates.clear();
    query([&](std::uint32_t id) {
      if (!moved[id]) candidates.push_back(id);
    });
    candidates.insert(candidates.end(), movedList.begin(), movedList.end());
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (std::uint32_t id : candidates) f(id);
  }

  /// Whether edge `e` (current geometry) meets any other edge other than at the vertex it
  /// shares with an adjacent edge.
  bool edgeMeetsOthers(std::uint32_t e) {
    const glm::dvec2 a = edgeStart(e), b = edgeEnd(e);
    if (a == b) return true;
    const std::uint32_t k = ringOf(e);
    const std::uint32_t begin = offsets[k], end = offsets[k + 1];
    const std::uint32_t prev = e == begin ? end - 1 : e - 1;
    const std::uint32_t next = e + 1 == end ? begin : e + 1;
    bool meets = false;
    forCandidates(
        [&](auto&& f) {
          grid.forEachNear({a, b}, f);
        },
        [&](std::uint32_t c) {
          if (meets || c == e) return;
          const detail::Meeting m = meet(a, b, edgeStart(c), edgeEnd(c));
          if (m.contact == Contact::None) return;
          // Adjacent edges share a vertex: only a fold back onto each other counts.
          if ((c == prev || c == next) && m.contact == Contact::Touch) return;
          meets = true;
        });
    return meets;
  }

  /// Whether a vertex of a ring other than `ring` lies in the closed triangles (a, p0, p1) or
  /// (p0, p1, b).
  bool sweptOverOtherRing(std::uint32_t ring, glm::dvec2 a, glm::dvec2 p0, glm::dvec2 p1,
                          glm::dvec2 b) {
    const glm::dvec2 lo = glm::min(glm::min(a, b), glm::min(p0, p1));
    const glm::dvec2 hi = glm::max(glm::max(a, b), glm::max(p0, p1));
    bool swept = false;
    forCandidates([&](auto&& f) { grid.forEachInBox(lo, hi, f); },
                  [&](std::uint32_t c) {
                    if (swept || ringOf(c) == ring) return;
                    const glm::dvec2 q = edgeStart(c);
                    swept = inClosedTriangle(a, p0, p1, q) || inClosedTriangle(p0, p1, b, q);
                  });
    return swept;
  }

  static constexpr std::uint32_t kNoEdge = ~0u;

  /// Whether the segment (a, b), about to replace edges `skip1` and `skip2` (ids as now),
  /// meets any current edge but those two, except for `adjacentA` touching it (at a, which they
  /// share) and `adjacentB` (at b).
  bool segmentMeetsOthers(glm::dvec2 a, glm::dvec2 b, std::uint32_t skip1, std::uint32_t skip2,
                          std::uint32_t adjacentA, std::uint32_t adjacentB) {
    if (a == b) return true;
    bool meets = false;
    forCandidates(
        [&](auto&& f) {
          grid.forEachNear({a, b}, f);
        },
        [&](std::uint32_t c) {
          if (meets || c == skip1 || c == skip2) return;
          const detail::Meeting m = meet(a, b, edgeStart(c), edgeEnd(c));
          if (m.contact == Contact::None) return;
          if ((c == adjacentA || c == adjacentB) && m.contact == Contact::Touch) return;
          meets = true;
        });
    return meets;
  }

  /// The ring's storage and the corners after an insertion of p at vertex i of ring k (as
  /// Document::insertVertex: the entries after it move up one; sharpness > 0 gets an entry).
  void insertIntoRoad(std::size_t k, std::size_t i, glm::dvec2 p, double sharpness) {
    Ring& r = road.rings[k];
    roomFor(r, 1);
    r.insert(r.begin() + static_cast<std::ptrdiff_t>(i), p);
    std::vector<Corner>& corners = road.corners;
    auto it = cornerAt(k, i);
    for (auto j = it; j != corners.end() && j->ring == k; ++j) ++j->vertex;
    if (sharpness > 0.0) corners.insert(it, Corner{k, i, sharpness});
  }
  /// The same for deleting vertex i of ring k (its entry goes, later ones move down one).
  void eraseFromRoad(std::size_t k, std::size_t i) {
    Ring& r = road.rings[k];
    r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
    std::vector<Corner>& corners = road.corners;
    auto it = cornerAt(k, i);
    if (it != corners.end() && it->ring == k && it->vertex == i) it = corners.erase(it);
    for (auto j = it; j != corners.end() && j->ring == k; ++j) --j->vertex;
  }
  std::vector<Corner>::iterator cornerAt(std::size_t k, std::size_t i) {
    return std::lower_bound(road.corners.begin(), road.corners.end(), std::make_pair(k, i),
                            [](const Corner& c, const std::pair<std::size_t, std::size_t>& key) {
                              return std::make_pair(c.ring, c.vertex) < key;
                            });
  }

  /// Whether a preview is wanted for the road as it is (valid, level in range, not too big).
  bool previewWanted() const {
    return options.preview && valid && options.previewLevel >= 0 &&
           options.previewLevel <= kMaxPreviewLevel &&
           static_cast<double>(road.vertexCount()) * std::ldexp(1.0, options.previewLevel) <=
               static_cast<double>(options.maxPreviewPoints);
  }

  /// After a local change of ring k that kept the road valid: the figures from their exact
  /// sums (the caller moved the terms), the loop's orientation, the fill by `fillStep(turn)`
  /// (LiveFill's update for the change, given the ring's orientation now) and the preview by
  /// `previewStep(rings)` (its update near the change). After a vertex went in or out
  /// (`resized`), a preview that starts or stops being wanted (its size) is evaluated whole.
  template <class FillStep, class PreviewStep>
  void finishLocal(std::size_t k, bool resized, LiveResults& out, FillStep&& fillStep,
                   PreviewStep&& previewStep) {
    Validation& v = out.validation;
    if (sumsReady) sumsReady = rounded(k) && rounded(kLength);
    v.area = sumsReady ? areaFromSums() : area(road);
    v.perimeter = sumsReady ? lengthValue : perimeter(road);
    // A simple ring turns the way its area's sign says (exact): the turn at its lowest-leftmost
    // vertex that validate() reads, without finding that vertex.
    const auto turn = [&](std::size_t ringIndex) {
      return sumsReady && twiceArea[ringIndex].exact()
                 ? (twiceAreaValue[ringIndex] > 0.0 ? Orientation::CounterClockwise
                                                    : Orientation::Clockwise)
                 : detail::simpleRingOrientation(road.rings[ringIndex]);
    };
    if (k == 0) v.orientation = turn(0);
    if (liveFill) {
      fillStep(turn(k));
      // A valid road of n vertices and h holes fills with n + 2h - 2 triangles (no point is
      // added); a face marked on the wrong side changes that count, and the fill is rebuilt.
      // Their areas sum to the road's (exactly, in exact arithmetic): the figure above.
      const std::size_t expected = offsets.back() + 2 * (road.rings.size() - 1) - 2;
      if (out.triangulation.triangles.size() != expected) {
        fill.reset(road, out.triangulation, options.fillVertices);
      } else {
        out.triangulation.area = v.area;
      }
      liveFill = fill.ready();  // false once an edit found crossing edges
      if (!liveFill) fillWhole(out);
    } else if (options.fill) {
      fillWhole(out);  // a valid road LiveFill did not take (LiveFill::reset)
    }
    const bool had = hasPreview(out) && evaluator;
    if (had && (!resized || previewWanted())) {
      try {
        withPreview(out, previewStep);
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception&) {
        clearPreview(out);
      }
    } else if (resized && (had || previewWanted())) {
      updatePreview(out);  // a preview that starts or stops being wanted (its size)
    }
    if (movedList.size() > kMaxMovedEdges) buildIndex();
  }

  void markMoved(std::uint32_t id) {
    if (moved[id]) return;
    moved[id] = 1;
    movedList.push_back(id);
  }

  /// The road triangulated in one go: an invalid road's fill, and a valid road's that
  /// LiveFill does not take (too many triangles for its places; then after every change).
  void fillWhole(LiveResults& out) {
    try {
      out.triangulation = triangulate(road);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception&) {
      out.triangulation = {};
    }
  }

  void full(LiveResults& out) {
    out.validation = validate(road);
    valid = out.validation.valid;
    gridReady = false;
    liveFill = false;

    const bool nonFinite =
        std::any_of(out.validation.problems.begin(), out.validation.problems.end(),
                    [](const Problem& p) { return p.kind == ProblemKind::NonFinite; });
    out.triangulation = {};
    if (options.fill && !road.rings.empty() && !nonFinite && hasThreeDistinct(road.loop())) {
      if (valid) {
        // Exactly what a valid road fills with (n vertices, n + 2h - 2 triangles), so that the
        // ring-by-ring appends and the triangle list do not grow the vectors to twice that.
        const std::size_t n = road.vertexCount(), h = road.rings.size() - 1;
        if (options.fillVertices) reserveWithRoom(out.triangulation.vertices, n);
        if (n + 2 * h >= 2) reserveWithRoom(out.triangulation.triangles, n + 2 * h - 2);
        fill.reset(road, out.triangulation, options.fillVertices);
        liveFill = fill.ready();
        if (!liveFill) fillWhole(out);
      } else {
        fillWhole(out);
      }
    }

    updatePreview(out);
    if (valid) buildIndex();
    if (valid) buildSums();
    sumsReady = sumsReady && valid;
    if (sumsReady) {  // the figures every move will keep
      out.validation.area = areaFromSums();
      out.validation.perimeter = lengthValue;
    }
  }

  /// Calls f with the preview the options keep: in doubles, or in floats (previewInFloat).
  template <class F>
  void withPreview(LiveResults& out, F&& f) const {
    if (options.previewInFloat)
      f(out.floatPreview);
    else
      f(out.preview);
  }
  bool hasPreview(const LiveResults& out) const {
    return options.previewInFloat ? !out.floatPreview.rings.empty() : !out.preview.rings.empty();
  }
  static void clearPreview(LiveResults& out) {
    out.preview.rings.clear();
    out.floatPreview.rings.clear();
  }

  void updatePreview(LiveResults& out) {
    clearPreview(out);
    out.preview.level = out.floatPreview.level = options.previewLevel;
    const bool levelOk = options.previewLevel >= 0 && options.previewLevel <= kMaxPreviewLevel;
    if (options.preview && valid && levelOk &&
        static_cast<double>(road.vertexCount()) * std::ldexp(1.0, options.previewLevel) <=
            static_cast<double>(options.maxPreviewPoints)) {
      try {
        if (!evaluator || evaluator->level() != options.previewLevel) {
          PreviewOptions po;
          po.level = options.previewLevel;
          evaluator.emplace(po);
        }
        // Each ring's storage with room for inserts (evaluate() resizes within it).
        const std::size_t span = std::size_t{1} << options.previewLevel;
        withPreview(out, [&](auto& preview) {
          preview.rings.resize(road.rings.size());
          for (std::size_t k = 0; k < road.rings.size(); ++k)
            reserveWithRoom(preview.rings[k], road.rings[k].size() * span);
          evaluator->evaluate(road, preview);
        });
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception&) {
        clearPreview(out);
      }
    }
  }
};

LiveRoad::LiveRoad() : impl_(std::make_unique<Impl>()) {}
LiveRoad::~LiveRoad() = default;
LiveRoad::LiveRoad(LiveRoad&&) noexcept = default;
LiveRoad& LiveRoad::operator=(LiveRoad&&) noexcept = default;

const Road& LiveRoad::road() const {
  return impl_->road;
}
const LiveOptions& LiveRoad::options() const {
  return impl_->options;
}

void LiveRoad::reset(const Road& road, const LiveOptions& options, LiveResults& out) {
  impl_->trianglesKnown = false;
  // The rings copied into storage with room for inserts (the road may be this one's own).
  Road& own = impl_->road;
  if (&road != &own) {
    own.corners = road.corners;
    own.rings.resize(road.rings.size());
    for (std::size_t k = 0; k < road.rings.size(); ++k) {
      own.rings[k].clear();
      reserveWithRoom(own.rings[k], road.rings[k].size());
      own.rings[k].assign(road.rings[k].begin(), road.rings[k].end());
    }
  } else {
    for (Ring& r : own.rings) reserveWithRoom(r, r.size());
  }
  impl_->options = options;
  impl_->full(out);
}

void LiveRoad::setOptions(const LiveOptions& options, LiveResults& out) {
  impl_->trianglesKnown = false;
  Impl& m = *impl_;
  const LiveOptions old = m.options;
  m.options = options;
  if (old.fill != options.fill || old.fillVertices != options.fillVertices) {
    m.full(out);
    return;
  }
  if (old.preview != options.preview || old.previewLevel != options.previewLevel ||
      old.maxPreviewPoints != options.maxPreviewPoints ||
      old.previewInFloat != options.previewInFloat)
    m.updatePreview(out);
}

LiveUpdate LiveRoad::moveVertex(int ring, int index, glm::dvec2 p, LiveResults& out) {
  impl_->trianglesKnown = false;
  Impl& m = *impl_;
  if (ring < 0 || static_cast<std::size_t>(ring) >= m.road.rings.size() || index < 0 ||
      static_cast<std::size_t>(index) >= m.road.rings[static_cast<std::size_t>(ring)].size() ||
      !finite(p))
    return LiveUpdate::Full;
  Ring& r = m.road.rings[static_cast<std::size_t>(ring)];
  const auto i = static_cast<std::size_t>(index);
  const glm::dvec2 p0 = r[i];
  if (p0 == p) return LiveUpdate::Incremental;
  r[i] = p;
  if (!m.valid || !m.gridReady || r.size() < 3) {
    m.full(out);
    return LiveUpdate::Full;
  }

  const auto k = static_cast<std::uint32_t>(ring);
  const std::uint32_t begin = m.offsets[k], end = m.offsets[k + 1];
  const std::uint32_t e2 = begin + static_cast<std::uint32_t>(i);  // p -> next
  const std::uint32_t e1 = e2 == begin ? end - 1 : e2 - 1;         // prev -> p
  m.markMoved(e1);
  m.markMoved(e2);
  const glm::dvec2 a = m.edgeStart(e1), b = m.edgeEnd(e2);
  const bool stillValid = !m.edgeMeetsOthers(e1) && !m.edgeMeetsOthers(e2) &&
                          !(m.road.rings.size() > 1 && m.sweptOverOtherRing(k, a, p0, p, b));
  if (!stillValid) {
    m.full(out);
    return LiveUpdate::Full;
  }

  // Still valid: the figures from their exact sums, by the moved vertex's terms (O(1)); the
  // fill and preview locally.
  if (m.sumsReady) {
    m.sumVertex(k, a, p0, b, -1.0);
    m.sumVertex(k, a, p, b, 1.0);
  }
  m.finishLocal(
      k, false, out,
      [&](Orientation turn) { m.fill.moveVertex(m.road, ring, index, turn, out.triangulation); },
      [&](auto& preview) { m.evaluator->updateVertex(m.road, ring, index, preview); });
  // Only when the list kept its places (not rebuilt after a wrong count).
  m.trianglesKnown = m.liveFill && m.fill.changedTriangles() != nullptr;
  return LiveUpdate::Incremental;
}

LiveUpdate LiveRoad::insertVertex(int ring, int index, glm::dvec2 p, double sharpness,
                                  LiveResults& out) {
  impl_->trianglesKnown = false;
  Impl& m = *impl_;
  if (ring < 0 || static_cast<std::size_t>(ring) >= m.road.rings.size() || index < 0 ||
      static_cast<std::size_t>(index) > m.road.rings[static_cast<std::size_t>(ring)].size() ||
      !finite(p) || !(sharpness >= 0.0 && sharpness <= 10.0))
    return LiveUpdate::Full;
  const auto k = static_cast<std::size_t>(ring);
  const auto i = static_cast<std::size_t>(index);
  const std::size_t n = m.road.rings[k].size();
  // The road stays valid when the edges a -> p -> b that replace a -> b meet no other edge
  // (their ring neighbours only at the vertices they share) and sweep over no other ring's
  // vertex (the triangle a, p, b): moveVertex's argument, checked before anything changes.
  bool local = m.valid && m.gridReady && n >= 3;
  glm::dvec2 a{0.0}, b{0.0};
  std::uint32_t edge = 0, first = 0;  // the edge a -> b; the new edge p -> b's id (after)
  if (local) {
    const Ring& r = m.road.rings[k];
    const std::uint32_t begin = m.offsets[k];
    a = r[(i + n - 1) % n];
    b = r[i % n];
    edge = begin + static_cast<std::uint32_t>((i + n - 1) % n);
    first = begin + static_cast<std::uint32_t>(i);
    const std::uint32_t before = begin + static_cast<std::uint32_t>((i + n - 2) % n);
    const std::uint32_t after = begin + static_cast<std::uint32_t>(i % n);
    local = p != a && p != b && meet(a, p, p, b).contact == Contact::Touch &&
            !m.segmentMeetsOthers(a, p, edge, edge, before, Impl::kNoEdge) &&
            !m.segmentMeetsOthers(p, b, edge, edge, Impl::kNoEdge, after) &&
            !(m.road.rings.size() > 1 &&
              m.sweptOverOtherRing(static_cast<std::uint32_t>(k), a, a, p, b));
  }
  m.insertIntoRoad(k, i, p, sharpness);
  if (!local) {
    m.full(out);
    return LiveUpdate::Full;
  }
  // The edge ids from `first` on move up one (the grid's, the moved edges'); a -> p keeps the
  // old edge's id, p -> b takes `first`; both are checked directly until the grid is rebuilt.
  m.grid.relabel([first](std::uint32_t id) { return id >= first ? id + 1 : id; });
  for (std::uint32_t& id : m.movedList)
    if (id >= first) ++id;
  m.moved.insert(m.moved.begin() + first, std::uint8_t{0});
  for (std::size_t j = k + 1; j < m.offsets.size(); ++j) ++m.offsets[j];
  m.markMoved(edge >= first ? edge + 1 : edge);
  m.markMoved(first);
  if (m.sumsReady) {
    m.twiceArea[k].addCross(a, b, -1.0);
    m.length.add(-detail::edgeLength(a, b));
    m.twiceArea[k].addCross(a, p, 1.0);
    m.twiceArea[k].addCross(p, b, 1.0);
    m.length.add(detail::edgeLength(a, p));
    m.length.add(detail::edgeLength(p, b));
  }
  ++out.validation.vertices;
  m.finishLocal(
      k, true, out,
      [&](Orientation turn) { m.fill.insertVertex(m.road, ring, index, turn, out.triangulation); },
      [&](auto& preview) {
        const std::size_t span = std::size_t{1} << preview.level;
        auto& pr = preview.rings[k];
        roomFor(pr, span);
        pr.insert(pr.begin() + static_cast<std::ptrdiff_t>(i * span), span,
                  typename std::decay_t<decltype(pr)>::value_type{0.0});
        m.evaluator->updateVertex(m.road, ring, index, preview);
      });
  return LiveUpdate::Incremental;
}

LiveUpdate LiveRoad::deleteVertex(int ring, int index, LiveResults& out) {
  impl_->trianglesKnown = false;
  Impl& m = *impl_;
  if (ring < 0 || static_cast<std::size_t>(ring) >= m.road.rings.size() || index < 0 ||
      static_cast<std::size_t>(index) >= m.road.rings[static_cast<std::size_t>(ring)].size() ||
      m.road.rings[static_cast<std::size_t>(ring)].size() <= 3)
    return LiveUpdate::Full;
  const auto k = static_cast<std::size_t>(ring);
  const auto i = static_cast<std::size_t>(index);
  const std::size_t n = m.road.rings[k].size();
  // As insertVertex: the edge a -> b that replaces a -> p -> b meets no other edge (its ring
  // neighbours only at a and b) and sweeps over no other ring's vertex.
  bool local = m.valid && m.gridReady;
  const Ring& r = m.road.rings[k];
  const glm::dvec2 a = r[(i + n - 1) % n], p = r[i], b = r[(i + 1) % n];
  std::uint32_t into = 0, outOf = 0;  // the edges a -> p and p -> b
  if (local) {
    const std::uint32_t begin = m.offsets[k];
    into = begin + static_cast<std::uint32_t>((i + n - 1) % n);
    outOf = begin + static_cast<std::uint32_t>(i);
    const std::uint32_t before = begin + static_cast<std::uint32_t>((i + n - 2) % n);
    const std::uint32_t after = begin + static_cast<std::uint32_t>((i + 1) % n);
    local = !m.segmentMeetsOthers(a, b, into, outOf, before, after) &&
            !(m.road.rings.size() > 1 &&
              m.sweptOverOtherRing(static_cast<std::uint32_t>(k), a, p, b, b));
  }
  m.eraseFromRoad(k, i);
  if (!local) {
    m.full(out);
    return LiveUpdate::Full;
  }
  // The edge ids after p -> b's move down one; a -> b keeps a -> p's id (checked directly
  // until the grid is rebuilt, as are the grid's stale entries of p -> b, now its id).
  const std::uint32_t merged = into > outOf ? into - 1 : into;
  m.grid.relabel([outOf, merged](std::uint32_t id) {
    return id == outOf ? merged : id > outOf ? id - 1 : id;
  });
  m.movedList.erase(std::remove(m.movedList.begin(), m.movedList.end(), outOf), m.movedList.end());
  for (std::uint32_t& id : m.movedList)
    if (id > outOf) --id;
  m.moved.erase(m.moved.begin() + outOf);
  for (std::size_t j = k + 1; j < m.offsets.size(); ++j) --m.offsets[j];
  m.markMoved(merged);
  if (m.sumsReady) {
    m.twiceArea[k].addCross(a, p, -1.0);
    m.twiceArea[k].addCross(p, b, -1.0);
    m.length.add(-detail::edgeLength(a, p));
    m.length.add(-detail::edgeLength(p, b));
    m.twiceArea[k].addCross(a, b, 1.0);
    m.length.add(detail::edgeLength(a, b));
  }
  --out.validation.vertices;
  const int at = static_cast<int>(i % (n - 1));  // the vertex after the deleted one
  m.finishLocal(
      k, true, out,
      [&](Orientation turn) { m.fill.deleteVertex(m.road, ring, index, turn, out.triangulation); },
      [&](auto& preview) {
        const std::size_t span = std::size_t{1} << preview.level;
        auto& pr = preview.rings[k];
        pr.erase(pr.begin() + static_cast<std::ptrdiff_t>(i * span),
                 pr.begin() + static_cast<std::ptrdiff_t>((i + 1) * span));
        m.evaluator->updateVertex(m.road, ring, at, preview);
      });
  return LiveUpdate::Incremental;
}

LiveUpdate LiveRoad::setSharpness(int ring, int index, double sharpness, LiveResults& out) {
  impl_->trianglesKnown = false;
  Impl& m = *impl_;
  if (ring < 0 || static_cast<std::size_t>(ring) >= m.road.rings.size() || index < 0 ||
      static_cast<std::size_t>(index) >= m.road.rings[static_cast<std::size_t>(ring)].size() ||
      !(sharpness >= 0.0 && sharpness <= 10.0))
    return LiveUpdate::Full;
  // The entry of (ring, index) in the sorted corners, as Road keeps them.
  std::vector<Corner>& corners = m.road.corners;
  const auto r = static_cast<std::size_t>(ring), v = static_cast<std::size_t>(index);
  const auto it =
      std::lower_bound(corners.begin(), corners.end(), std::make_pair(r, v),
                       [](const Corner& c, const std::pair<std::size_t, std::size_t>& k) {
                         return std::make_pair(c.ring, c.vertex) < k;
                       });
  const bool has = it != corners.end() && it->ring == r && it->vertex == v;
  if ((has ? it->sharpness : 0.0) == sharpness) return LiveUpdate::Incremental;
  if (sharpness == 0.0)
    corners.erase(it);
  else if (has)
    it->sharpness = sharpness;
  else
    corners.insert(it, Corner{r, v, sharpness});

  // Validation, fill and figures know nothing of corners; the preview is there only for a
  // valid road (else it stays empty, as a reset would leave it).
  if (!m.hasPreview(out) || !m.evaluator) {
    m.updatePreview(out);
    return m.hasPreview(out) ? LiveUpdate::Full : LiveUpdate::Incremental;
  }
  try {
    m.withPreview(out,
                  [&](auto& preview) { m.evaluator->updateVertex(m.road, ring, index, preview); });
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception&) {
    Impl::clearPreview(out);  // a corner of the ring refused: no preview, as evaluate()
  }
  return LiveUpdate::Incremental;
}

const std::vector<std::uint32_t>* LiveRoad::changedTriangles() const {
  return impl_->trianglesKnown ? impl_->fill.changedTriangles() : nullptr;
}

}  // namespace roadloop::geometry
