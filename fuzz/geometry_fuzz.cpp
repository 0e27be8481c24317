// Geometry harness: bytes become a small road (1-4 rings of 0-64 points) whose coordinates mix
// small integers (exact touching and collinear cases), huge (up to 1e15), tiny (1e-300) and
// near-degenerate values (ulp steps, rounded points on earlier edges, repeats). validate()
// runs on every road; triangulate(), preview() and compare() on valid ones, with cheap
// invariants: triangle areas sum to the road's area, preview points stay in the control
// points' bounds (a B-spline is a convex combination).
#include "fuzz_util.hpp"

#include "../geometry/src/validate_paths.hpp"

#include "roadloop/geometry/compare.hpp"
#include "roadloop/geometry/live.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace {

using roadloop::fuzz::Bytes;
using roadloop::geometry::Ring;
using roadloop::geometry::Road;

constexpr double kMax = 1e15;

double clampFinite(double v) {
  if (!std::isfinite(v)) return 0.0;
  return std::fabs(v) > kMax ? std::fmod(v, kMax) : v;
}

/// One coordinate pair; `ring` is the ring being built, `road` the rings before it.
glm::dvec2 point(Bytes& in, const Ring& ring, const Road& road, double offset, bool nonFinite) {
  const std::uint8_t kind = in.byte() % 8;
  switch (kind) {
    case 0:
    case 1:
      return {offset + in.small(8), offset + in.small(8)};
    case 2: {  // huge: multiples of 1e15 / 8, so coordinates reach the 1e15 limit exactly
      const double unit = kMax / 8.0;
      return {unit * in.small(8), unit * in.small(8)};
    }
    case 3:
      return {1e-300 * in.small(8), 1e-300 * in.small(8)};
    case 4: {  // a few ulps away from the previous point
      const glm::dvec2 p = ring.empty() ? glm::dvec2{offset, offset} : ring.back();
      return {roadloop::fuzz::ulps(p.x, in.small(2)), roadloop::fuzz::ulps(p.y, in.small(2))};
    }
    case 5: {  // on (after rounding) an edge between two earlier points of this ring
      if (ring.size() < 2) return {offset + in.small(8), offset + in.small(8)};
      const glm::dvec2 a = ring[in.byte() % ring.size()];
      const glm::dvec2 b = ring[in.byte() % ring.size()];
      const double s = in.byte() / 255.0;
      return a + s * (b - a);
    }
    case 6: {  // an exact repeat of any earlier point, of this ring or an earlier one
      const std::uint8_t r = in.byte();
      const Ring& from =
          road.rings.empty() || r % 2 == 0 ? ring : road.rings[r % road.rings.size()];
      if (from.empty()) return {offset, offset};
      return from[in.byte() % from.size()];
    }
    default: {
      const double x = in.raw(), y = in.raw();
      if (nonFinite) return {x, y};
      return {clampFinite(x), clampFinite(y)};
    }
  }
}

Road makeRoad(Bytes& in, bool nonFinite) {
  constexpr double kOffsets[] = {0.0, 1e6, 562949953421312.0 /* 2^49 */, kMax - 16.0};
  Road road;
  const int rings = 1 + in.byte() % 4;
  for (int k = 0; k < rings; ++k) {
    const int n = in.byte() % 65;
    const double offset = kOffsets[in.byte() % 4];
    Ring ring;
    for (int i = 0; i < n; ++i) ring.push_back(point(in, ring, road, offset, nonFinite));
    road.rings.push_back(std::move(ring));
  }
  return road;
}

// Quad precision: a product of two doubles is exact in __float128, so the shoelace and the
// triangles' cross products below carry no cancellation error worth speaking of. The
// library's own areas are doubles: they may differ by the rounding of their products.
__extension__ typedef __float128 Quad;

/// An exact sum of quad numbers (Shewchuk's grow-expansion: two-sum is exact in quad for these
/// magnitudes). A triangle's six products a x b + b x c + c x a are each exact in quad, but their
/// plain quad sum is not: a triangle of area 1e-285 with products of 1e15 loses its whole area
/// to their rounding (FUZZING.md, finding 9).
class ExactSum {
 public:
  void add(Quad q) {
    std::size_t k = 0;
    for (const Quad e : parts_) {
      const Quad s = q + e, bb = s - q, err = (q - (s - bb)) + (e - bb);
      if (err != 0) parts_[k++] = err;
      q = s;
    }
    parts_.resize(k);
    if (q != 0) parts_.push_back(q);
  }
  void add(const ExactSum& other) {
    for (const Quad e : other.parts_) add(e);
  }
  /// The sum, rounded: components in increasing magnitude, so the sign is exact.
  Quad value() const {
    Quad v = 0;
    for (const Quad e : parts_) v += e;
    return v;
  }

 private:
  std::vector<Quad> parts_;  // non-overlapping, increasing magnitude, no zeros
};

struct QuadArea {
  Quad area = 0;           ///< |loop| - sum |holes|
  double magnitude = 0.0;  ///< sum of |products|: what a double area's rounding scales with
  double fan = 0.0;        ///< the same for products of differences from each ring's vertex 0
};

QuadArea quadArea(const Road& road) {
  QuadArea out;
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    const Ring& r = road.rings[k];
    Quad twice = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const glm::dvec2 p = r[i], q = r[(i + 1) % r.size()];
      twice += Quad(p.x) * Quad(q.y) - Quad(q.x) * Quad(p.y);
      out.magnitude += std::fabs(p.x * q.y) + std::fabs(q.x * p.y);
      const glm::dvec2 d = p - r[0], e = q - r[0];
      out.fan += std::fabs(d.x * e.y) + std::fabs(e.x * d.y) + std::fabs(d.x) + std::fabs(d.y);
    }
    const Quad a = (twice < 0 ? -twice : twice) / 2;
    out.area += k == 0 ? a : -a;
  }
  return out;
}

bool close(Quad a, Quad b, double relative, double absolute) {
  const Quad d = a > b ? a - b : b - a;
  const Quad m = (a < 0 ? -a : a) > (b < 0 ? -b : b) ? (a < 0 ? -a : a) : (b < 0 ? -b : b);
  return d <= Quad(relative) * m + Quad(absolute);
}

void checkTriangulation(const Road& road, const roadloop::geometry::Validation& v) {
  const auto t = roadloop::geometry::triangulate(road);
  const QuadArea exact = quadArea(road);
  ExactSum total;
  for (const auto& tri : t.triangles) {
    for (const auto i : tri) ROADLOOP_FUZZ_CHECK(i < t.vertices.size());
    const glm::dvec2 a = t.vertices[tri[0]], b = t.vertices[tri[1]], c = t.vertices[tri[2]];
    // Twice the area as a x b + b x c + c x a: exact products, summed exactly.
    ExactSum twice;
    twice.add(Quad(a.x) * Quad(b.y));
    twice.add(-(Quad(b.x) * Quad(a.y)));
    twice.add(Quad(b.x) * Quad(c.y));
    twice.add(-(Quad(c.x) * Quad(b.y)));
    twice.add(Quad(c.x) * Quad(a.y));
    twice.add(-(Quad(a.x) * Quad(c.y)));
    const Quad cross = twice.value();
    const double products =
        std::fabs((b.x - a.x) * (c.y - a.y)) + std::fabs((b.y - a.y) * (c.x - a.x));
    // Counter-clockwise, up to the quad rounding of the six products' sum (a sliver near a
    // point of 1e15 has a true cross product far below that rounding).
    const auto absq = [](Quad q) { return q < 0 ? -q : q; };
    const Quad form = absq(Quad(a.x) * Quad(b.y)) + absq(Quad(b.x) * Quad(a.y)) +
                      absq(Quad(b.x) * Quad(c.y)) + absq(Quad(c.x) * Quad(b.y)) +
                      absq(Quad(c.x) * Quad(a.y)) + absq(Quad(a.x) * Quad(c.y));
    ROADLOOP_FUZZ_CHECK(cross >= -1e-25 * Quad(products) - Quad(1e-30) * form);
    total.add(twice);
  }
  const Quad sum = total.value() / 2;
  // Below ~1e-290 the products are subnormal or zero and carry no relative precision; above
  // ~1e150 (coordinates only the API allows: files stop at 1e15) double products overflow.
  const auto box = roadloop::geometry::bounds(road);
  const double largest = std::max(
      {std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.max.x), std::fabs(box.max.y)});
  if (exact.area > Quad(1e-290) && largest <= 1e150) {
    ROADLOOP_FUZZ_CHECK(!t.triangles.empty());
    if (const char* print = std::getenv("ROADLOOP_FUZZ_PRINT"); print && print[0] == '1')
      std::fprintf(stderr, "tiling: triangles sum %.17g, exact %.17g, %zu triangles\n",
                   static_cast<double>(sum), static_cast<double>(exact.area), t.triangles.size());
    ROADLOOP_FUZZ_CHECK(close(sum, exact.area, 1e-6, 1e-30 * exact.magnitude));
    // validate() and triangulate() sum cross products of exact (double-double) differences
    // (FUZZING.md, finding 5, fixed): within about 2^-100 of the coordinates' products.
    if (const char* print = std::getenv("ROADLOOP_FUZZ_PRINT"); print && print[0] == '1')
      std::fprintf(stderr, "areas: validate %.17g, triangulate %.17g, exact %.17g, magnitude %g\n",
                   v.area, t.area, static_cast<double>(exact.area), exact.magnitude);
    ROADLOOP_FUZZ_CHECK(close(Quad(v.area), exact.area, 1e-12, 1e-28 * exact.magnitude + 1e-290));
    ROADLOOP_FUZZ_CHECK(close(Quad(t.area), exact.area, 1e-12, 1e-28 * exact.magnitude + 1e-290));
  }
}

void checkPreview(const Road& road, int level) {
  const auto p = roadloop::geometry::preview(road, {level});
  ROADLOOP_FUZZ_CHECK(p.level == level);
  ROADLOOP_FUZZ_CHECK(p.rings.size() == road.rings.size());
  const auto box = roadloop::geometry::bounds(road);
  const double slack = 1e-9 * std::max({1.0, std::fabs(box.min.x), std::fabs(box.min.y),
                                        std::fabs(box.max.x), std::fabs(box.max.y)});
  for (std::size_t k = 0; k < p.rings.size(); ++k) {
    ROADLOOP_FUZZ_CHECK(p.rings[k].size() == road.rings[k].size() << level);
    for (const auto& q : p.rings[k]) {
      ROADLOOP_FUZZ_CHECK(std::isfinite(q.x) && std::isfinite(q.y));
      ROADLOOP_FUZZ_CHECK(q.x >= box.min.x - slack && q.x <= box.max.x + slack);
      ROADLOOP_FUZZ_CHECK(q.y >= box.min.y - slack && q.y <= box.max.y + slack);
    }
  }
  const auto c = roadloop::geometry::compare(road, p);
  ROADLOOP_FUZZ_CHECK(c.level == level);
  // Distances are finite whenever they can be: all points lie in a box of half-side 2^1021.
  const double largest = std::max(
      {std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.max.x), std::fabs(box.max.y)});
  ROADLOOP_FUZZ_CHECK(c.hausdorff >= 0.0 && c.meanDistance >= 0.0);
  if (largest < 0x1p1021) {
    ROADLOOP_FUZZ_CHECK(std::isfinite(c.hausdorff) && std::isfinite(c.meanDistance));
  }
  ROADLOOP_FUZZ_CHECK(c.meanDistance <= c.hausdorff * (1 + 1e-12));
}

/// LiveRoad from a valid road, then up to 4 edits read from the input (vertex moves, inserts
/// and deletes): after each, its road must be the edited one and its results those of
/// validate() / triangulate() / preview() on it. At odd levels with the viewer's options: the
/// preview in floats, the fill listing no vertices of its own.
void checkLive(const Road& road, int level, Bytes& in) {
  roadloop::geometry::LiveRoad live;
  roadloop::geometry::LiveResults out;
  roadloop::geometry::LiveOptions options;
  options.previewLevel = level;
  const bool viewer = level % 2 == 1;
  options.previewInFloat = viewer;
  options.fillVertices = !viewer;
  live.reset(road, options, out);
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (int move = 0; move < 4 && !in.empty(); ++move) {
    const Road& now = live.road();
    const int choice = in.byte();
    const int ring = choice % static_cast<int>(now.rings.size());
    const auto rk = static_cast<std::size_t>(ring);
    const Ring& r = now.rings[rk];
    if (r.empty()) continue;
    // The ring byte's top bits: 0 and 1 a move, 2 an insert, 3 a delete.
    const int kind = (choice >> 6) & 3;
    Road expected = now;
    if (kind <= 1) {
      const int index = in.byte() % static_cast<int>(r.size());
      const glm::dvec2 p = point(in, r, now, 0.0, false);
      live.moveVertex(ring, index, p, out);
      expected.rings[rk][static_cast<std::size_t>(index)] = p;
    } else if (kind == 2) {
      const int index = in.byte() % static_cast<int>(r.size() + 1);
      const glm::dvec2 p = point(in, r, now, 0.0, false);
      const auto at = static_cast<std::size_t>(index);
      live.insertVertex(ring, index, p, 0.0, out);
      if (std::isfinite(p.x) && std::isfinite(p.y)) {
        expected.rings[rk].insert(expected.rings[rk].begin() + static_cast<std::ptrdiff_t>(at), p);
        for (auto& c : expected.corners)
          if (c.ring == rk && c.vertex >= at) ++c.vertex;
      }
    } else {
      const int index = in.byte() % static_cast<int>(r.size());
      const auto at = static_cast<std::size_t>(index);
      live.deleteVertex(ring, index, out);
      if (expected.rings[rk].size() > 3) {
        expected.rings[rk].erase(expected.rings[rk].begin() + static_cast<std::ptrdiff_t>(at));
        std::vector<roadloop::geometry::Corner> kept;
        for (auto c : expected.corners) {
          if (c.ring == rk && c.vertex == at) continue;
          if (c.ring == rk && c.vertex > at) --c.vertex;
          kept.push_back(c);
        }
        expected.corners = kept;
      }
    }
    ROADLOOP_FUZZ_CHECK(live.road() == expected);
    const Road& moved = live.road();
    const auto v = roadloop::geometry::validate(moved);
    if (const char* print = std::getenv("ROADLOOP_FUZZ_PRINT"); print && print[0] == '1') {
      std::fprintf(stderr, "%s in ring %d: live %s %zu problems, fresh %s %zu\n",
                   kind <= 1   ? "move"
                   : kind == 2 ? "insert"
                               : "delete",
                   ring, out.validation.valid ? "valid" : "invalid", out.validation.problems.size(),
                   v.valid ? "valid" : "invalid", v.problems.size());
      for (const auto& q : out.validation.problems)
        std::fprintf(stderr, "  live: %s\n", q.message.c_str());
      for (const auto& q : v.problems) std::fprintf(stderr, "  fresh: %s\n", q.message.c_str());
    }
    ROADLOOP_FUZZ_CHECK(out.validation.valid == v.valid);
    ROADLOOP_FUZZ_CHECK(out.validation.problems == v.problems);
    // LiveRoad's figures are exact sums rounded once, validate()'s compensated (area: about
    // 2^-100 of the products' magnitudes) or plain (perimeter: an ulp per edge).
    double products = 0.0, lengths = 0.0, edges = 0.0;
    for (const Ring& mr : moved.rings)
      for (std::size_t i = 0, n = mr.size(); i < n; ++i) {
        const glm::dvec2 &a = mr[i], &b = mr[i + 1 == n ? 0 : i + 1];
        products += std::abs(a.x * b.y) + std::abs(a.y * b.x);
        lengths += glm::distance(a, b);
        edges += 1.0;
      }
    const auto near = [&](double a, double b, double slack) {
      return same(a, b) || (std::isfinite(b) && std::abs(a - b) <= slack);
    };
    ROADLOOP_FUZZ_CHECK(near(out.validation.area, v.area, 1e-15 * products + 1e-300));
    ROADLOOP_FUZZ_CHECK(
        near(out.validation.perimeter, v.perimeter, 2.3e-16 * (edges + 1.0) * lengths + 1e-300));
    ROADLOOP_FUZZ_CHECK(out.validation.orientation == v.orientation);
    if (!v.valid) {
      ROADLOOP_FUZZ_CHECK(out.preview.rings.empty() && out.floatPreview.rings.empty());
      continue;
    }
    const auto box = roadloop::geometry::bounds(moved);
    const double largest = std::max(
        {std::fabs(box.min.x), std::fabs(box.min.y), std::fabs(box.max.x), std::fabs(box.max.y)});
    if (largest > 1e150) continue;  // areas overflow there (see checkTriangulation)
    // Any triangulation of a valid road has the same number of triangles.
    ROADLOOP_FUZZ_CHECK(out.triangulation.triangles.size() ==
                        roadloop::geometry::triangulate(moved).triangles.size());
    // Both are double-double sums: exact to about 2^-100 of the products involved (a sliver's
    // area can be far below that).
    ROADLOOP_FUZZ_CHECK(close(Quad(out.triangulation.area), Quad(v.area), 1e-9,
                              1e-28 * quadArea(moved).magnitude + 1e-290));
    // Without its own vertices the fill indexes the road's, ring by ring.
    const std::size_t fillVertices =
        viewer ? moved.vertexCount() : out.triangulation.vertices.size();
    if (viewer) ROADLOOP_FUZZ_CHECK(out.triangulation.vertices.empty());
    for (const auto& t : out.triangulation.triangles)
      for (const auto i : t) ROADLOOP_FUZZ_CHECK(i < fillVertices);
    const auto fresh = roadloop::geometry::preview(moved, {level});
    const double tolerance = 1e-12 * std::max(1.0, largest);
    if (viewer) {
      // The preview in floats: each point the double one rounded (beyond the float range,
      // infinite), so within the tolerance plus a float's ulp of it.
      ROADLOOP_FUZZ_CHECK(out.preview.rings.empty());
      ROADLOOP_FUZZ_CHECK(out.floatPreview.rings.size() == fresh.rings.size());
      const auto within = [&](float f, double d) {
        if (std::fabs(d) > 3.0e38) return std::isinf(f) || std::fabs(f) >= 3.0e38f;
        return std::fabs(static_cast<double>(f) - d) <= tolerance + std::fabs(d) * 0x1p-23;
      };
      for (std::size_t k = 0; k < fresh.rings.size(); ++k) {
        ROADLOOP_FUZZ_CHECK(out.floatPreview.rings[k].size() == fresh.rings[k].size());
        for (std::size_t j = 0; j < fresh.rings[k].size(); ++j) {
          ROADLOOP_FUZZ_CHECK(within(out.floatPreview.rings[k][j].x, fresh.rings[k][j].x));
          ROADLOOP_FUZZ_CHECK(within(out.floatPreview.rings[k][j].y, fresh.rings[k][j].y));
        }
      }
      continue;
    }
    ROADLOOP_FUZZ_CHECK(out.floatPreview.rings.empty());
    ROADLOOP_FUZZ_CHECK(out.preview.rings.size() == fresh.rings.size());
    for (std::size_t k = 0; k < fresh.rings.size(); ++k) {
      ROADLOOP_FUZZ_CHECK(out.preview.rings[k].size() == fresh.rings[k].size());
      for (std::size_t j = 0; j < fresh.rings[k].size(); ++j) {
        ROADLOOP_FUZZ_CHECK(std::fabs(out.preview.rings[k][j].x - fresh.rings[k][j].x) <=
                            tolerance);
        ROADLOOP_FUZZ_CHECK(std::fabs(out.preview.rings[k][j].y - fresh.rings[k][j].y) <=
                            tolerance);
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.byte();
  const int level = flags % 3;
  const bool nonFinite = (flags & 0x80) != 0;
  const Road road = makeRoad(in, nonFinite);
  if (const char* print = std::getenv("ROADLOOP_FUZZ_PRINT"); print && print[0] == '1') {
    // The road in full precision, to look at a finding.
    std::fprintf(stderr, "level %d\n", level);
    for (const Ring& r : road.rings) {
      std::fprintf(stderr, "ring:");
      for (const glm::dvec2& p : r) std::fprintf(stderr, " (%.17g, %.17g)", p.x, p.y);
      std::fprintf(stderr, "\n");
    }
  }

  const auto v = roadloop::geometry::validate(road);
  ROADLOOP_FUZZ_CHECK(v.valid == v.problems.empty());
  ROADLOOP_FUZZ_CHECK(v.vertices == road.vertexCount());
  // The monotone chains' fast path (validate() takes it from 256 vertices on, more than these
  // roads have) must come to the same answer, problem for problem.
  {
    using roadloop::geometry::detail::PairSearch;
    const auto chains = roadloop::geometry::detail::validateWith(road, {}, PairSearch::Chains);
    ROADLOOP_FUZZ_CHECK(chains.valid == v.valid && chains.problems == v.problems);
    // So must the Shamos-Hoey sweep with its exact pass, which validate() takes only where
    // many long edges lie side by side.
    const auto sweep = roadloop::geometry::detail::validateWith(road, {}, PairSearch::Sweep);
    ROADLOOP_FUZZ_CHECK(sweep.valid == v.valid && sweep.problems == v.problems);
    // No contact found: nothing to report but holes outside (a touch alone is no problem).
    if (roadloop::geometry::detail::chainsFindNoContact(road))
      for (const auto& p : v.problems)
        ROADLOOP_FUZZ_CHECK(p.kind == roadloop::geometry::ProblemKind::HoleOutside);
  }
  // Every reported point is a real place (a crossing is a construction: it must not be NaN).
  for (const auto& problem : v.problems)
    if (problem.kind != roadloop::geometry::ProblemKind::NonFinite)
      ROADLOOP_FUZZ_CHECK(std::isfinite(problem.point.x) && std::isfinite(problem.point.y));
  if (!v.valid) {
    // preview() needs no validity, only rings of 3 or more points; fewer is invalid_argument.
    const bool shortRing = std::any_of(road.rings.begin(), road.rings.end(),
                                       [](const Ring& r) { return r.size() < 3; });
    try {
      (void)roadloop::geometry::preview(road, {level});
      ROADLOOP_FUZZ_CHECK(!shortRing);
    } catch (const std::invalid_argument&) {
      ROADLOOP_FUZZ_CHECK(shortRing);
    }
    return 0;
  }
  // The orientation of a simple loop is exact, even where its float area underflows to 0.
  ROADLOOP_FUZZ_CHECK(v.orientation != roadloop::geometry::Orientation::Degenerate);
  checkTriangulation(road, v);
  checkPreview(road, level);
  checkLive(road, level, in);
  return 0;
}
