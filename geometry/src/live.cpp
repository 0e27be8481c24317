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
  std::vector<bool> moved;  // edge id -> its grid entry is stale (a bit an edge)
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
    moved.assign(segments.size(), false);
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

  void markMoved(std::uint32_t id) {
    if (moved[id]) return;
    moved[id] = true;
    movedList.push_back(id);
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
        out.triangulation.vertices.reserve(n);
        if (n + 2 * h >= 2) out.triangulation.triangles.reserve(n + 2 * h - 2);
        fill.reset(road, out.triangulation);
        liveFill = fill.ready();
      } else {
        try {
          out.triangulation = triangulate(road);
        } catch (const std::bad_alloc&) {
          throw;
        } catch (const std::exception&) {
          out.triangulation = {};
        }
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

  void updatePreview(LiveResults& out) {
    out.preview.rings.clear();
    out.preview.level = options.previewLevel;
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
        evaluator->evaluate(road, out.preview);
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception&) {
        out.preview.rings.clear();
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
  impl_->road = road;
  impl_->options = options;
  impl_->full(out);
}

void LiveRoad::setOptions(const LiveOptions& options, LiveResults& out) {
  impl_->trianglesKnown = false;
  Impl& m = *impl_;
  const LiveOptions old = m.options;
  m.options = options;
  if (old.fill != options.fill) {
    m.full(out);
    return;
  }
  if (old.preview != options.preview || old.previewLevel != options.previewLevel ||
      old.maxPreviewPoints != options.maxPreviewPoints)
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
  Validation& v = out.validation;
  if (m.sumsReady) {
    m.sumVertex(k, a, p0, b, -1.0);
    m.sumVertex(k, a, p, b, 1.0);
    m.sumsReady = m.rounded(k) && m.rounded(Impl::kLength);
  }
  v.area = m.sumsReady ? m.areaFromSums() : area(m.road);
  v.perimeter = m.sumsReady ? m.lengthValue : perimeter(m.road);
  // A simple ring turns the way its area's sign says (exact): the turn at its lowest-leftmost
  // vertex that validate() reads, without finding that vertex.
  const auto turn = [&](std::size_t ringIndex) {
    return m.sumsReady && m.twiceArea[ringIndex].exact()
               ? (m.twiceAreaValue[ringIndex] > 0.0 ? Orientation::CounterClockwise
                                                    : Orientation::Clockwise)
               : detail::simpleRingOrientation(m.road.rings[ringIndex]);
  };
  if (ring == 0) v.orientation = turn(0);
  if (m.liveFill) {
    m.fill.moveVertex(m.road, ring, index, turn(k), out.triangulation);
    // A valid road of n vertices and h holes fills with n + 2h - 2 triangles (no point is
    // added); a face marked on the wrong side changes that count, and the fill is rebuilt.
    // Their areas sum to the road's (exactly, in exact arithmetic): the figure above.
    const std::size_t expected = m.offsets.back() + 2 * (m.road.rings.size() - 1) - 2;
    if (out.triangulation.triangles.size() != expected)
      m.fill.reset(m.road, out.triangulation);
    else
      out.triangulation.area = v.area;
  }
  m.trianglesKnown = m.liveFill && m.fill.changedTriangles() != nullptr;
  if (!out.preview.rings.empty() && m.evaluator) {
    try {
      m.evaluator->updateVertex(m.road, ring, index, out.preview);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception&) {
      out.preview.rings.clear();
    }
  }
  if (m.movedList.size() > kMaxMovedEdges) m.buildIndex();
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
  if (out.preview.rings.empty() || !m.evaluator) {
    m.updatePreview(out);
    return out.preview.rings.empty() ? LiveUpdate::Incremental : LiveUpdate::Full;
  }
  try {
    m.evaluator->updateVertex(m.road, ring, index, out.preview);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception&) {
    out.preview.rings.clear();  // a corner of the ring refused: no preview, as evaluate()
  }
  return LiveUpdate::Incremental;
}

const std::vector<std::uint32_t>* LiveRoad::changedTriangles() const {
  return impl_->trianglesKnown ? impl_->fill.changedTriangles() : nullptr;
}

}  // namespace roadloop::geometry
