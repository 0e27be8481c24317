// Issue 13 item 5: roadloop's hand-written spatial indexes against CGAL's box_intersection_d
// and AABB_tree and Boost.Geometry's rtree, each on the workload the product gives it:
//  1. SegmentGrid (validate's exact pass, LiveRoad): the candidate pairs of edges, each decided
//     exactly as validate does, on the smooth star of 10^3, 10^5, 10^6 and the jittered of 10^3,
//     10^5 vertices and the star {10007/11} (long chords, where validate falls back to the grid).
//  2. compare()'s nearest-edge tree: every level-3 preview point to the control polyline and
//     every control vertex to the preview polyline (Hausdorff and mean), 10^4 and 10^5 vertices.
//  3. RoadLocator::nearestBoundary: the clearance of 10^5 car bodies on the road to its
//     boundary, 10^5-vertex road, unbounded and with check's cutoff (least + length + width).
//  4. The body broad phase: all pairs of overlapping boxes among 10^4 car bodies on the city
//     road (check_bench's road and car distribution), the grid built afresh each time as
//     bodyFlags and checkRoad do every frame and sample.
// Every library variant is held to ours: the same meeting pairs, the same distances (1e-9
// relative), or the benchmark stops with an error. CGAL 5.5 has no 2D AABB traits: its tree
// holds 3D segments at z = 0.
#include "polygons.hpp"

#include "../geometry/src/segment_grid.hpp"
#include "../scene/src/broad_phase.hpp"
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/compare.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/validate.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/box_intersection_d.h>
#include <benchmark/benchmark.h>
#include <boost/function_output_iterator.hpp>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace roadloop::geometry::detail {
// compare.cpp: compare()'s distance step, the nearest-edge tree's whole workload.
std::pair<double, double> previewDistances(const Road& road, const Preview& preview);
}  // namespace roadloop::geometry::detail

namespace roadloop::bench {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using BBox = bg::model::box<BPoint>;
using BSegment = bg::model::segment<BPoint>;
using K3 = CGAL::Simple_cartesian<double>;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

constexpr double kInf = std::numeric_limits<double>::infinity();

bool close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

// ---- 1. candidate edge pairs ------------------------------------------------------------

/// The star polygon {10007/11} on a circle of radius 10^6 (geometry_bench's many crossings).
geometry::Ring chordStar() {
  const int p = 10007, q = 11;
  geometry::Ring ring;
  for (int i = 0; i < p; ++i) {
    const double t = 2.0 * M_PI * static_cast<double>((static_cast<long>(i) * q) % p) / p;
    ring.push_back({1e6 * std::cos(t), 1e6 * std::sin(t)});
  }
  return ring;
}

/// range(1): 0 smooth star, 1 jittered star, 2 the chord star (range(0) ignored).
geometry::Ring pairShape(const benchmark::State& state) {
  if (state.range(1) == 2) return chordStar();
  return starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1) == 1);
}

std::vector<std::array<glm::dvec2, 2>> edgeBoxes(const geometry::Ring& ring) {
  std::vector<std::array<glm::dvec2, 2>> boxes(ring.size());
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const glm::dvec2 a = ring[i], b = ring[i + 1 == ring.size() ? 0 : i + 1];
    boxes[i] = {glm::min(a, b), glm::max(a, b)};
  }
  return boxes;
}

bool boxesMeet(const std::array<glm::dvec2, 2>& a, const std::array<glm::dvec2, 2>& b) {
  return !(b[0].x > a[1].x || a[0].x > b[1].x || b[0].y > a[1].y || a[0].y > b[1].y);
}

/// What the product does with a candidate pair, the same for every index: validate's exact
/// decision (here CGAL's filtered do_intersect on the closed segments). The pairs that meet,
/// with a checksum, must be the same for every index; the candidates may differ (the grid
/// gives only pairs sharing a cell, the others every pair of meeting boxes).
struct PairSink {
  const geometry::Ring* ring = nullptr;
  std::uint64_t candidates = 0, meeting = 0, sum = 0;
  void add(std::uint32_t i, std::uint32_t j) {
    if (i > j) std::swap(i, j);
    ++candidates;
    const std::size_t n = ring->size();
    const glm::dvec2 a = (*ring)[i], b = (*ring)[i + 1 == n ? 0 : i + 1];
    const glm::dvec2 c = (*ring)[j], d = (*ring)[j + 1 == n ? 0 : j + 1];
    if (!CGAL::do_intersect(Epick::Segment_2({a.x, a.y}, {b.x, b.y}),
                            Epick::Segment_2({c.x, c.y}, {d.x, d.y})))
      return;
    ++meeting;
    sum += (std::uint64_t{i} * 1000003u) ^ j;
  }
};

/// The reference: the boxes sorted by x and swept (no index), each meeting pair to the sink.
template <class Sink>
Sink sweepPairs(const std::vector<std::array<glm::dvec2, 2>>& boxes, Sink sink) {
  std::vector<std::uint32_t> order(boxes.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return boxes[a][0].x < boxes[b][0].x; });
  for (std::size_t x = 0; x < order.size(); ++x)
    for (std::size_t y = x + 1; y < order.size() && boxes[order[y]][0].x <= boxes[order[x]][1].x;
         ++y)
      if (boxesMeet(boxes[order[x]], boxes[order[y]])) sink.add(order[x], order[y]);
  return sink;
}

PairSink referencePairs(const geometry::Ring& ring,
                        const std::vector<std::array<glm::dvec2, 2>>& boxes) {
  return sweepPairs(boxes, PairSink{&ring});
}

void labelPairs(benchmark::State& state, const PairSink& got, const PairSink& want,
                const char* index) {
  if (got.meeting != want.meeting || got.sum != want.sum)
    state.SkipWithError("meeting pairs differ");
  state.counters["candidates"] = static_cast<double>(got.candidates);
  state.counters["meeting"] = static_cast<double>(got.meeting);
  static const char* const shapes[] = {"smooth", "jittered", "star {10007/11}"};
  state.SetLabel(std::string(shapes[state.range(1)]) + ", " + index);
}

/// Ours: the grid over every edge, queried with every edge (validate's exact pass when all
/// edges are flagged; LiveRoad's index), each pair once (LiveRoad's stamps) and box-tested.
void BM_Pairs_SegmentGrid(benchmark::State& state) {
  const geometry::Ring ring = pairShape(state);
  const auto boxes = edgeBoxes(ring);
  const std::size_t n = ring.size();
  PairSink sink;
  std::vector<std::uint32_t> seen(n);
  for (auto _ : state) {
    sink = {&ring};
    std::vector<geometry::detail::GridSegment> segments(n);
    for (std::size_t i = 0; i < n; ++i) segments[i] = {ring[i], ring[i + 1 == n ? 0 : i + 1]};
    geometry::detail::SegmentGrid grid;
    grid.build(segments);
    std::fill(seen.begin(), seen.end(), ~std::uint32_t{0});
    for (std::uint32_t j = 0; j < n; ++j)
      grid.forEachNear(segments[j], [&](std::uint32_t k) {
        if (k <= j || seen[k] == j) return;
        seen[k] = j;
        if (boxesMeet(boxes[j], boxes[k])) sink.add(j, k);
      });
    benchmark::DoNotOptimize(sink);
  }
  labelPairs(state, sink, referencePairs(ring, boxes), "SegmentGrid");
}

/// CGAL's box_self_intersection_d (closed boxes: touching ones are reported, as ours).
void BM_Pairs_CgalBoxIntersection(benchmark::State& state) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::uint32_t>;
  const geometry::Ring ring = pairShape(state);
  const auto boxes = edgeBoxes(ring);
  PairSink sink;
  for (auto _ : state) {
    sink = {&ring};
    std::vector<Box> cgal;
    cgal.reserve(boxes.size());
    for (std::uint32_t i = 0; i < boxes.size(); ++i) {
      double lo[2] = {boxes[i][0].x, boxes[i][0].y}, hi[2] = {boxes[i][1].x, boxes[i][1].y};
      cgal.emplace_back(lo, hi, i);
    }
    CGAL::box_self_intersection_d(cgal.begin(), cgal.end(), [&](const Box& a, const Box& b) {
      sink.add(a.info(), b.info());
    });
    benchmark::DoNotOptimize(sink);
  }
  labelPairs(state, sink, referencePairs(ring, boxes), "CGAL box_self_intersection_d");
}

using BoxValue = std::pair<BBox, std::uint32_t>;

BBox toBoost(const std::array<glm::dvec2, 2>& b) {
  return BBox(BPoint(b[0].x, b[0].y), BPoint(b[1].x, b[1].y));
}

/// Boost.Geometry's rtree, bulk-loaded (STR packing), queried with every edge's box.
void BM_Pairs_BoostRtree(benchmark::State& state) {
  const geometry::Ring ring = pairShape(state);
  const auto boxes = edgeBoxes(ring);
  PairSink sink;
  for (auto _ : state) {
    sink = {&ring};
    std::vector<BoxValue> values(boxes.size());
    for (std::uint32_t i = 0; i < boxes.size(); ++i) values[i] = {toBoost(boxes[i]), i};
    const bgi::rtree<BoxValue, bgi::rstar<16>> tree(values.begin(), values.end());
    for (std::uint32_t i = 0; i < boxes.size(); ++i)
      tree.query(bgi::intersects(values[i].first),
                 boost::make_function_output_iterator([&](const BoxValue& v) {
                   if (v.second > i) sink.add(i, v.second);
                 }));
    benchmark::DoNotOptimize(sink);
  }
  labelPairs(state, sink, referencePairs(ring, boxes), "Boost rtree");
}

/// The product's own pair search for context: validate() as a whole (sweep and prune on the
/// stars, so no grid; the Shamos-Hoey sweep and the grid over the flagged edges on the chords).
void BM_Pairs_ValidateWhole(benchmark::State& state) {
  const geometry::Road road{{pairShape(state)}};
  for (auto _ : state) benchmark::DoNotOptimize(geometry::validate(road));
  static const char* const shapes[] = {"smooth", "jittered", "star {10007/11}"};
  state.SetLabel(std::string(shapes[state.range(1)]) + ", validate() whole");
}

/// The jittered star of 10^6 vertices is left out: its edges are radial spikes of up to 200
/// units 0.006 apart, so some 10^9 pairs of boxes meet (10^5: 1.2 * 10^7 sharing a grid cell),
/// and validate() never searches pairs there (sweep and prune gives up; the Shamos-Hoey sweep
/// flags no edge, so the grid is never built).
void pairSizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t n : {1000, 100000, 1000000}) b->Args({n, 0});
  for (std::int64_t n : {1000, 100000}) b->Args({n, 1});
  b->Args({10007, 2});
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_Pairs_SegmentGrid)->Apply(pairSizes);
BENCHMARK(BM_Pairs_CgalBoxIntersection)->Apply(pairSizes);
BENCHMARK(BM_Pairs_BoostRtree)->Apply(pairSizes);
BENCHMARK(BM_Pairs_ValidateWhole)->Apply(pairSizes);

// ---- 2. nearest edge: compare()'s distances -----------------------------------------------

double segmentDistanceSquared(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a, ap = p - a;
  const double len2 = glm::dot(ab, ab);
  const double t = std::clamp(len2 > 0.0 ? glm::dot(ap, ab) / len2 : 0.0, 0.0, 1.0);
  const glm::dvec2 d = ap - t * ab;
  return glm::dot(d, d);
}

struct CompareCase {
  geometry::Road road;
  geometry::Preview preview;
  std::pair<double, double> ours;
};

CompareCase compareCase(const benchmark::State& state) {
  CompareCase c;
  c.road =
      geometry::Road{{starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1) == 1)}};
  c.preview = geometry::preview(c.road);
  c.ours = geometry::detail::previewDistances(c.road, c.preview);
  return c;
}

/// Hausdorff and mean as compare() defines them, the nearest distances from `nearest`, a
/// callable (index over the polyline `to`, query point, index of a point known near it on
/// `to`) -> squared distance; `makeIndex(ring)` builds the index over a closed polyline.
template <class MakeIndex, class Nearest>
std::pair<double, double> libraryDistances(const CompareCase& c, MakeIndex&& makeIndex,
                                           Nearest&& nearest) {
  double hausdorff2 = 0.0, sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < c.road.rings.size(); ++k) {
    const geometry::Ring& control = c.road.rings[k];
    const geometry::Ring& smooth = c.preview.rings[k];
    const std::size_t n = control.size(), m = smooth.size(), perSpan = m / n;
    {
      const auto index = makeIndex(control);
      for (std::size_t j = 0; j < m; ++j) {
        const double d2 = nearest(index, smooth[j], j / perSpan);
        hausdorff2 = std::max(hausdorff2, d2);
        sum += std::sqrt(d2);
      }
    }
    const auto index = makeIndex(smooth);
    for (std::size_t i = 0; i < n; ++i)
      hausdorff2 = std::max(hausdorff2, nearest(index, control[i], i * perSpan));
    count += m;
  }
  return {std::sqrt(hausdorff2), sum / static_cast<double>(count)};
}

void labelCompare(benchmark::State& state, const CompareCase& c, std::pair<double, double> got,
                  const char* index) {
  if (!close(got.first, c.ours.first) || !close(got.second, c.ours.second))
    state.SkipWithError("distances differ from compare()'s");
  state.counters["queries"] = static_cast<double>(c.road.vertexCount() + c.preview.rings[0].size());
  state.SetLabel(std::string(state.range(1) ? "jittered" : "smooth") + ", " + index);
}

/// Ours: compare()'s distance step (two trees, seeded bounds), the tree builds included.
void BM_Nearest_Ours(benchmark::State& state) {
  const CompareCase c = compareCase(state);
  std::pair<double, double> got;
  for (auto _ : state) {
    got = geometry::detail::previewDistances(c.road, c.preview);
    benchmark::DoNotOptimize(got);
  }
  labelCompare(state, c, got, "NearestEdge (compare.cpp)");
}

/// CGAL's AABB_tree over 3D segments at z = 0, each query given a hint on the polyline (the
/// point of `to` known near it, as ours seeds its bound), so no KD-tree is built.
void BM_Nearest_CgalAabb(benchmark::State& state) {
  using Segments = std::vector<K3::Segment_3>;
  using Primitive = CGAL::AABB_segment_primitive<K3, Segments::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K3, Primitive>>;
  struct Index {
    Segments segments;
    Tree tree;
    const geometry::Ring* ring;
  };
  const CompareCase c = compareCase(state);
  auto makeIndex = [](const geometry::Ring& ring) {
    auto index = std::make_unique<Index>();
    index->ring = &ring;
    const std::size_t n = ring.size();
    index->segments.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec2 a = ring[i], b = ring[i + 1 == n ? 0 : i + 1];
      index->segments.emplace_back(K3::Point_3(a.x, a.y, 0.0), K3::Point_3(b.x, b.y, 0.0));
    }
    index->tree.insert(index->segments.begin(), index->segments.end());
    index->tree.build();
    return index;
  };
  auto nearest = [](const std::unique_ptr<Index>& index, glm::dvec2 p, std::size_t near) {
    const glm::dvec2 h = (*index->ring)[near];
    const K3::Point_3 q(p.x, p.y, 0.0);
    const K3::Point_3 closest = index->tree.closest_point(q, K3::Point_3(h.x, h.y, 0.0));
    const double dx = closest.x() - p.x, dy = closest.y() - p.y;
    return dx * dx + dy * dy;
  };
  std::pair<double, double> got;
  for (auto _ : state) {
    got = libraryDistances(c, makeIndex, nearest);
    benchmark::DoNotOptimize(got);
  }
  labelCompare(state, c, got, "CGAL AABB_tree, hinted");
}

/// Boost.Geometry's rtree over the segments (bulk-loaded), nearest(p, 1) per query.
void BM_Nearest_BoostRtree(benchmark::State& state) {
  using Value = std::pair<BSegment, std::uint32_t>;
  using Tree = bgi::rtree<Value, bgi::rstar<16>>;
  const CompareCase c = compareCase(state);
  auto makeIndex = [](const geometry::Ring& ring) {
    const std::size_t n = ring.size();
    std::vector<Value> values(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      const glm::dvec2 a = ring[i], b = ring[i + 1 == n ? 0 : i + 1];
      values[i] = {BSegment(BPoint(a.x, a.y), BPoint(b.x, b.y)), i};
    }
    return std::make_pair(Tree(values.begin(), values.end()), &ring);
  };
  auto nearest = [](const std::pair<Tree, const geometry::Ring*>& index, glm::dvec2 p,
                    std::size_t) {
    double best = kInf;
    const geometry::Ring& ring = *index.second;
    index.first.query(bgi::nearest(BPoint(p.x, p.y), 1),
                      boost::make_function_output_iterator([&](const Value& v) {
                        const std::size_t e = v.second;
                        best = segmentDistanceSquared(p, ring[e],
                                                      ring[e + 1 == ring.size() ? 0 : e + 1]);
                      }));
    return best;
  };
  std::pair<double, double> got;
  for (auto _ : state) {
    got = libraryDistances(c, makeIndex, nearest);
    benchmark::DoNotOptimize(got);
  }
  labelCompare(state, c, got, "Boost rtree nearest");
}

void nearestSizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t shape : {0, 1})
    for (std::int64_t n : {10000, 100000}) b->Args({n, shape});
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_Nearest_Ours)->Apply(nearestSizes);
BENCHMARK(BM_Nearest_CgalAabb)->Apply(nearestSizes);
BENCHMARK(BM_Nearest_BoostRtree)->Apply(nearestSizes);

// ---- 3. clearance: bodies to the boundary -------------------------------------------------

/// check_bench's city road: the 10^5-vertex smooth star scaled by 3.
geometry::Road cityRoad() {
  geometry::Ring ring = starPolygon(100000, false);
  for (glm::dvec2& v : ring) v *= 3.0;
  return geometry::Road{{std::move(ring)}};
}

/// n bodies of 4.5 m x 1.8 m placed as check_bench's cars drive: a home uniform in the disc
/// of radius 2000, within 40 m of it, any heading.
std::vector<geometry::Quad> cityBodies(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), angle(0.0, 6.283185307179586),
      head(-180.0, 180.0);
  std::vector<geometry::Quad> bodies;
  bodies.reserve(n);
  for (std::size_t c = 0; c < n; ++c) {
    const double r = 2000.0 * std::sqrt(unit(rng)), a = angle(rng);
    const double rk = 40.0 * std::sqrt(unit(rng)), ak = angle(rng);
    const glm::dvec2 at(r * std::cos(a) + rk * std::cos(ak), r * std::sin(a) + rk * std::sin(ak));
    bodies.push_back(geometry::bodyRectangle(at, head(rng), {4.5, 1.8}));
  }
  return bodies;
}

int orientD(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return (d > 0.0) - (d < 0.0);
}

/// Distance from the convex quad q to the segment ab (0 when they meet), in doubles.
double quadSegmentDistance(const geometry::Quad& q, glm::dvec2 a, glm::dvec2 b) {
  bool aIn = true, bIn = true;
  double best2 = kInf;
  for (std::size_t s = 0; s < 4; ++s) {
    const glm::dvec2 u = q[s], v = q[(s + 1) % 4];
    const int oa = orientD(u, v, a), ob = orientD(u, v, b);
    aIn = aIn && oa >= 0;
    bIn = bIn && ob >= 0;
    if (oa * ob <= 0 && orientD(a, b, u) * orientD(a, b, v) <= 0) return 0.0;
    best2 = std::min({best2, segmentDistanceSquared(u, a, b), segmentDistanceSquared(a, u, v),
                      segmentDistanceSquared(b, u, v)});
  }
  return aIn || bIn ? 0.0 : std::sqrt(best2);
}

struct ClearanceCase {
  geometry::Road road;
  geometry::RoadLocator locator;
  std::vector<geometry::Quad> bodies;  // on the road
  std::vector<double> cutoffs;
  std::vector<double> ours;
};

/// 10^5 bodies on the road (containsQuad, as check searches only those); range(0): 0 the
/// first search of a car (no cutoff), 1 a later one (the least so far, here the true
/// distance, plus length + width, as road_check.cpp passes).
const ClearanceCase& clearanceCase(const benchmark::State& state) {
  static ClearanceCase c[2];
  ClearanceCase& k = c[state.range(0)];
  if (!k.bodies.empty()) return k;
  k.road = cityRoad();
  k.locator = geometry::RoadLocator(k.road);
  for (unsigned seed = 1; k.bodies.size() < 100000; ++seed)
    for (const geometry::Quad& q : cityBodies(50000, seed))
      if (k.bodies.size() < 100000 && k.locator.containsQuad(q)) k.bodies.push_back(q);
  for (const geometry::Quad& q : k.bodies) {
    const double d = k.locator.nearestBoundary(q).distance;
    k.cutoffs.push_back(state.range(0) ? d + 6.3 : kInf);
    k.ours.push_back(d);
  }
  return k;
}

void labelClearance(benchmark::State& state, const ClearanceCase& c, const std::vector<double>& got,
                    const char* index) {
  for (std::size_t i = 0; i < got.size(); ++i)
    if (!close(got[i], c.ours[i])) {
      state.SkipWithError("clearance differs from nearestBoundary's");
      break;
    }
  state.counters["queries"] = static_cast<double>(c.bodies.size());
  state.SetLabel(std::string(state.range(0) ? "cutoff least + 6.3 m" : "no cutoff") + ", " + index);
}

/// Ours: the locator's tree (built once with the locator, as check does; not timed here).
void BM_Clearance_Ours(benchmark::State& state) {
  const ClearanceCase& c = clearanceCase(state);
  std::vector<double> got(c.bodies.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < c.bodies.size(); ++i)
      got[i] = c.locator.nearestBoundary(c.bodies[i], c.cutoffs[i]).distance;
    benchmark::DoNotOptimize(got.data());
  }
  labelClearance(state, c, got, "RoadLocator::nearestBoundary");
}

using BoxTree = bgi::rtree<BoxValue, bgi::rstar<16>>;

BoxTree edgeRtree(const geometry::Ring& ring) {
  const auto boxes = edgeBoxes(ring);
  std::vector<BoxValue> values(boxes.size());
  for (std::uint32_t i = 0; i < boxes.size(); ++i) values[i] = {toBoost(boxes[i]), i};
  return BoxTree(values.begin(), values.end());
}

/// Boost's rtree over the edges' boxes, its incremental nearest query from the body's box
/// (boxes in order of distance, each a lower bound of its edge's) stopped once a box is no
/// nearer than the best edge so far or the cutoff: the same branch and bound as ours. (With
/// k = the tree's size each query costs O(n): the query keeps k candidates.)
void BM_Clearance_BoostRtree(benchmark::State& state) {
  const ClearanceCase& c = clearanceCase(state);
  const geometry::Ring& ring = c.road.rings[0];
  const BoxTree tree = edgeRtree(ring);
  std::vector<double> got(c.bodies.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < c.bodies.size(); ++i) {
      const auto b = geometry::quadBounds(c.bodies[i]);
      const BBox box = toBoost(b);
      double best = c.cutoffs[i];
      bool found = false;
      // The query holds k boxes at a time: a search that would need more is made again.
      for (unsigned k = 256;; k *= 8) {
        best = c.cutoffs[i];
        found = false;
        bool done = false;
        unsigned seen = 0;
        for (auto it = tree.qbegin(bgi::nearest(box, k)); it != tree.qend(); ++it, ++seen) {
          if (best == 0.0 || bg::distance(box, it->first) >= best) {
            done = true;
            break;
          }
          const std::size_t e = it->second;
          const double d =
              quadSegmentDistance(c.bodies[i], ring[e], ring[e + 1 == ring.size() ? 0 : e + 1]);
          if (d < best) best = d, found = true;
        }
        if (done || seen < k) break;
      }
      got[i] = found ? best : kInf;
    }
    benchmark::DoNotOptimize(got.data());
  }
  labelClearance(state, c, got, "Boost rtree incremental nearest");
}

/// CGAL's AABB_tree (3D, z = 0): it has distance queries from points only, so the body's
/// centre gives an upper bound D (the body is within the centre's distance), and the edges
/// whose boxes meet the body's box grown by min(D, cutoff) are measured exactly.
void BM_Clearance_CgalAabb(benchmark::State& state) {
  using Segments = std::vector<K3::Segment_3>;
  using Primitive = CGAL::AABB_segment_primitive<K3, Segments::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K3, Primitive>>;
  const ClearanceCase& c = clearanceCase(state);
  const geometry::Ring& ring = c.road.rings[0];
  Segments segments;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const glm::dvec2 a = ring[i], b = ring[i + 1 == ring.size() ? 0 : i + 1];
    segments.emplace_back(K3::Point_3(a.x, a.y, 0.0), K3::Point_3(b.x, b.y, 0.0));
  }
  Tree tree(segments.begin(), segments.end());
  tree.build();
  tree.accelerate_distance_queries();
  std::vector<double> got(c.bodies.size());
  std::vector<Tree::Primitive_id> hits;
  for (auto _ : state) {
    for (std::size_t i = 0; i < c.bodies.size(); ++i) {
      const geometry::Quad& q = c.bodies[i];
      const glm::dvec2 centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
      const double reach = std::min(
          std::sqrt(tree.squared_distance(K3::Point_3(centre.x, centre.y, 0.0))), c.cutoffs[i]);
      const auto b = geometry::quadBounds(q);
      hits.clear();
      tree.all_intersected_primitives(
          CGAL::Bbox_3(b[0].x - reach, b[0].y - reach, -1.0, b[1].x + reach, b[1].y + reach, 1.0),
          std::back_inserter(hits));
      double best = c.cutoffs[i];
      bool found = false;
      for (const Tree::Primitive_id& id : hits) {
        const std::size_t e = static_cast<std::size_t>(id - segments.begin());
        const double d = quadSegmentDistance(q, ring[e], ring[e + 1 == ring.size() ? 0 : e + 1]);
        if (d < best) best = d, found = true;
      }
      got[i] = found ? best : kInf;
    }
    benchmark::DoNotOptimize(got.data());
  }
  labelClearance(state, c, got, "CGAL AABB_tree centre + box");
}

BENCHMARK(BM_Clearance_Ours)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Clearance_BoostRtree)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Clearance_CgalAabb)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The builds, apart: ours is part of RoadLocator's (its grid with it).
void BM_ClearanceBuild_OursLocator(benchmark::State& state) {
  const geometry::Road road = cityRoad();
  for (auto _ : state) benchmark::DoNotOptimize(geometry::RoadLocator(road));
  state.SetLabel("RoadLocator(road): grid and tree");
}
void BM_ClearanceBuild_BoostRtree(benchmark::State& state) {
  const geometry::Road road = cityRoad();
  for (auto _ : state) benchmark::DoNotOptimize(edgeRtree(road.rings[0]));
  state.SetLabel("Boost rtree over the edges' boxes");
}
BENCHMARK(BM_ClearanceBuild_OursLocator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ClearanceBuild_BoostRtree)->Unit(benchmark::kMillisecond);

// ---- 4. broad phase: overlapping bodies ---------------------------------------------------

/// The broad phase's pairs, counted with a checksum (the exact body test after it is the
/// same for every index, and rare: about 250 pairs).
struct BoxPairSink {
  std::uint64_t count = 0, sum = 0;
  void add(std::uint32_t i, std::uint32_t j) {
    if (i > j) std::swap(i, j);
    ++count;
    sum += (std::uint64_t{i} * 1000003u) ^ j;
  }
};

struct BodyCase {
  std::vector<std::array<glm::dvec2, 2>> boxes;
  std::vector<std::uint32_t> ids;
  BoxPairSink want;
};

/// 10^4 bodies as check_bench's cars, at one instant.
const BodyCase& bodyCase() {
  static BodyCase c;
  if (!c.boxes.empty()) return c;
  for (const geometry::Quad& q : cityBodies(10000, 9)) {
    c.ids.push_back(static_cast<std::uint32_t>(c.boxes.size()));
    c.boxes.push_back(geometry::quadBounds(q));
  }
  c.want = sweepPairs(c.boxes, BoxPairSink{});
  return c;
}

void labelBodies(benchmark::State& state, const BodyCase& c, const BoxPairSink& got,
                 const char* index) {
  if (got.count != c.want.count || got.sum != c.want.sum) state.SkipWithError("pairs differ");
  state.counters["pairs"] = static_cast<double>(got.count);
  state.SetLabel(std::string("10^4 bodies, ") + index);
}

void BM_Bodies_OursGrid(benchmark::State& state) {
  const BodyCase& c = bodyCase();
  scene::detail::BroadPhaseScratch scratch;
  BoxPairSink sink;
  for (auto _ : state) {
    sink = {};
    scene::detail::overlappingPairs(
        c.boxes, c.ids, scratch, [](std::uint32_t, std::uint32_t) { return false; },
        [&](std::uint32_t i, std::uint32_t j) { sink.add(i, j); });
    benchmark::DoNotOptimize(sink);
  }
  labelBodies(state, c, sink, "overlappingPairs (broad_phase.hpp)");
}

void BM_Bodies_CgalBoxIntersection(benchmark::State& state) {
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::uint32_t>;
  const BodyCase& c = bodyCase();
  BoxPairSink sink;
  std::vector<Box> cgal;
  for (auto _ : state) {
    sink = {};
    cgal.clear();
    for (const std::uint32_t i : c.ids) {
      double lo[2] = {c.boxes[i][0].x, c.boxes[i][0].y}, hi[2] = {c.boxes[i][1].x, c.boxes[i][1].y};
      cgal.emplace_back(lo, hi, i);
    }
    CGAL::box_self_intersection_d(cgal.begin(), cgal.end(), [&](const Box& a, const Box& b) {
      sink.add(a.info(), b.info());
    });
    benchmark::DoNotOptimize(sink);
  }
  labelBodies(state, c, sink, "CGAL box_self_intersection_d");
}

void BM_Bodies_BoostRtree(benchmark::State& state) {
  const BodyCase& c = bodyCase();
  BoxPairSink sink;
  std::vector<BoxValue> values;
  for (auto _ : state) {
    sink = {};
    values.clear();
    for (const std::uint32_t i : c.ids) values.push_back({toBoost(c.boxes[i]), i});
    const BoxTree tree(values.begin(), values.end());
    for (const BoxValue& v : values)
      tree.query(bgi::intersects(v.first),
                 boost::make_function_output_iterator([&](const BoxValue& w) {
                   if (w.second > v.second) sink.add(v.second, w.second);
                 }));
    benchmark::DoNotOptimize(sink);
  }
  labelBodies(state, c, sink, "Boost rtree");
}

BENCHMARK(BM_Bodies_OursGrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bodies_CgalBoxIntersection)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Bodies_BoostRtree)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
