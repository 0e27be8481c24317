// RoadLocator and onRoad(): hand-made verdicts, and an independent brute-force crossing-number
// oracle (filtered double orientation, exact rationals when in doubt) on random integer rings,
// a ring road, a large star and degenerate roads, with queries on vertices, on edges and at
// vertex heights; exact copies scaled by powers of two must keep every verdict.
#include "roadloop/geometry/locate.hpp"

#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>

#include <boost/multiprecision/cpp_int.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace roadloop::geometry {
namespace {

/// Exact sign of det[a - c, b - c]: Shewchuk's first-stage filter, else exact rationals.
int exactOrient(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const double left = (a.x - c.x) * (b.y - c.y), right = (a.y - c.y) * (b.x - c.x);
  const double det = left - right;
  const double bound = 3.3306690738754716e-16 * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  using R = boost::multiprecision::cpp_rational;
  const R exact = (R(a.x) - R(c.x)) * (R(b.y) - R(c.y)) - (R(a.y) - R(c.y)) * (R(b.x) - R(c.x));
  return exact > 0 ? 1 : (exact < 0 ? -1 : 0);
}

/// The reference: p on some edge, else an odd number of half-open rightward-ray crossings.
bool bruteOnRoad(const Road& road, glm::dvec2 p) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  bool inside = false;
  for (const Ring& ring : road.rings) {
    for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++) {
      glm::dvec2 lower = ring[prev], upper = ring[i];
      if (lower.y > upper.y) std::swap(lower, upper);
      if (p.y < lower.y || p.y > upper.y) continue;
      const int o = exactOrient(lower, upper, p);
      if (o == 0 && p.x >= std::min(lower.x, upper.x) && p.x <= std::max(lower.x, upper.x))
        return true;
      if (p.y < upper.y && o > 0) inside = !inside;
    }
  }
  return inside;
}

std::vector<glm::dvec2> vertices(const Road& road) {
  std::vector<glm::dvec2> out;
  for (const Ring& ring : road.rings) out.insert(out.end(), ring.begin(), ring.end());
  return out;
}

/// Queries that hit the degenerate cases: every vertex, points along edges (a + t (b - a),
/// on or within rounding of the edge), random points at vertex heights, random points in bounds.
std::vector<glm::dvec2> hardQueries(const Road& road, std::mt19937& rng, std::size_t count) {
  std::vector<glm::dvec2> out = vertices(road);
  const std::vector<glm::dvec2> vs = out;
  if (vs.empty()) return out;
  const Bounds box = bounds(road);
  const glm::dvec2 pad = 0.05 * (box.max - box.min) + glm::dvec2(1e-3);
  std::uniform_real_distribution<double> ux(box.min.x - pad.x, box.max.x + pad.x);
  std::uniform_real_distribution<double> uy(box.min.y - pad.y, box.max.y + pad.y);
  std::uniform_real_distribution<double> ut(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, vs.size() - 1);
  for (std::size_t k = 0; k < count; ++k) {
    const glm::dvec2 a = vs[pick(rng)];
    switch (k % 4) {
      case 0:
        out.push_back({ux(rng), uy(rng)});
        break;
      case 1:
        out.push_back({ux(rng), a.y});
        break;
      case 2:
        out.push_back({a.x, uy(rng)});
        break;
      default: {
        // Along an edge of a random ring: consecutive vertices within that ring.
        const Ring& ring = road.rings[k % road.rings.size()];
        if (ring.empty()) break;
        const std::size_t i = std::uniform_int_distribution<std::size_t>(0, ring.size() - 1)(rng);
        const glm::dvec2 p = ring[i], q = ring[(i + 1) % ring.size()];
        out.push_back(p + ut(rng) * (q - p));
        out.push_back(0.5 * (p + q));
      }
    }
  }
  return out;
}

/// Expects the locator, the one-off function and the oracle to agree on every query.
void expectAgreement(const Road& road, const std::vector<glm::dvec2>& queries) {
  const RoadLocator locator(road);
  std::size_t mismatches = 0;
  for (const glm::dvec2& p : queries) {
    const bool expected = bruteOnRoad(road, p);
    if (locator.onRoad(p) != expected || onRoad(road, p) != expected) {
      if (++mismatches <= 5) {
        ADD_FAILURE() << "at (" << p.x << ", " << p.y << "): expected " << expected << ", locator "
                      << locator.onRoad(p) << ", one-off " << onRoad(road, p);
      }
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

Ring ellipse(double a, double b, int n, bool ccw = true) {
  Ring out;
  for (int i = 0; i < n; ++i) {
    double t = 2.0 * std::numbers::pi * i / n;
    if (!ccw) t = -t;
    out.push_back(
        {std::round(a * std::cos(t) * 1e6) / 1e6, std::round(b * std::sin(t) * 1e6) / 1e6});
  }
  return out;
}

const Road kSquareWithHole{
    {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 3}, {3, 7}, {7, 7}, {7, 3}}}};

TEST(Locate, SquareWithHoleHandMadeVerdicts) {
  const RoadLocator locator(kSquareWithHole);
  {
    const RoadLocator* l = &locator;
    EXPECT_TRUE(l->onRoad({1, 1}));
    EXPECT_TRUE(l->onRoad({9.5, 5}));
    EXPECT_FALSE(l->onRoad({5, 5}));        // strictly inside the hole
    EXPECT_FALSE(l->onRoad({3.5, 6.999}));  // inside the hole, near its corner
    EXPECT_TRUE(l->onRoad({3, 5}));         // hole boundary counts as road
    EXPECT_TRUE(l->onRoad({7, 7}));         // hole vertex
    EXPECT_TRUE(l->onRoad({0, 0}));         // loop vertex
    EXPECT_TRUE(l->onRoad({10, 4.25}));     // loop edge
    EXPECT_TRUE(l->onRoad({5, 10}));        // top edge: the upper y bound of the grid
    EXPECT_FALSE(l->onRoad({10.0000001, 5}));
    EXPECT_FALSE(l->onRoad({-1, 5}));
    EXPECT_FALSE(l->onRoad({5, 1e300}));
    EXPECT_FALSE(l->onRoad({std::numeric_limits<double>::quiet_NaN(), 5}));
    EXPECT_FALSE(l->onRoad({std::numeric_limits<double>::infinity(), 5}));
  }
  EXPECT_FALSE(onRoad(kSquareWithHole, {5, 5}));
  EXPECT_TRUE(onRoad(kSquareWithHole, {3, 3}));
  EXPECT_FALSE(RoadLocator().onRoad({0, 0}));
  EXPECT_FALSE(RoadLocator(Road{}).onRoad({0, 0}));
}

TEST(Locate, RandomIntegerRingsMatchBruteForce) {
  // Rings on a small integer grid: collinear runs, vertices at equal heights, queries on
  // vertices, on edges and on cell borders. Many are not valid roads; the even-odd rule must
  // still hold, so valid roads (counted below) are a subset of what is checked.
  std::mt19937 rng(12345);
  std::size_t validCount = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int span = trial % 3 == 0 ? 4 : 8;
    std::uniform_int_distribution<int> coord(0, span);
    Road road;
    const int rings = 1 + trial % 3;
    for (int r = 0; r < rings; ++r) {
      Ring ring;
      const int n = 3 + static_cast<int>(rng() % 8);
      for (int i = 0; i < n; ++i) ring.push_back({coord(rng), coord(rng)});
      road.rings.push_back(ring);
    }
    if (validate(road).valid) ++validCount;
    std::vector<glm::dvec2> queries;
    for (int y = -2; y <= 2 * span + 2; ++y)
      for (int x = -2; x <= 2 * span + 2; ++x) queries.push_back({0.5 * x, 0.5 * y});
    for (int y = 0; y <= 4 * span; ++y) queries.push_back({0.25 * (trial % (4 * span)), 0.25 * y});
    const std::vector<glm::dvec2> more = hardQueries(road, rng, 40);
    queries.insert(queries.end(), more.begin(), more.end());
    expectAgreement(road, queries);
    if (HasFailure()) {
      ADD_FAILURE() << "trial " << trial;
      return;
    }
  }
  EXPECT_GT(validCount, 20u);
}

TEST(Locate, GridAlignedDegeneraciesMatchBruteForce) {
  // Bounds [0, 8]^2 with 16 or 64 edges give cells of 2 or 1 (sqrt(area / edges)): cell borders
  // and reference points then sit on the integer and half-integer lattice, so vertices and
  // queries lie exactly on cell borders and at the reference points' heights.
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> coord(0, 8);
  for (int trial = 0; trial < 800; ++trial) {
    const int edges = trial % 2 == 0 ? 16 : 64;
    const int rings = 1 + trial % 4;
    Road road;
    int left = edges;
    for (int r = 0; r < rings; ++r) {
      const int n = r + 1 == rings ? left : std::max(3, edges / rings);
      left -= n;
      Ring ring;
      for (int i = 0; i < n; ++i) ring.push_back({coord(rng), coord(rng)});
      road.rings.push_back(ring);
    }
    road.rings[0][0] = {0, 0};
    road.rings[0][1] = {8, 8};
    const RoadLocator locator(road);
    ASSERT_EQ(locator.cellCount(), edges == 16 ? 25u : 81u);  // (8 / cell + 1)^2: aligned
    std::vector<glm::dvec2> queries;
    for (int y = -1; y <= 33; ++y)
      for (int x = -1; x <= 33; ++x) queries.push_back({0.25 * x, 0.25 * y});
    expectAgreement(road, queries);
    if (HasFailure()) {
      ADD_FAILURE() << "trial " << trial;
      return;
    }
  }
}

TEST(Locate, ValidStarPolygonsWithHolesMatchBruteForce) {
  // Valid roads by construction: integer star-shaped loops, rectangular holes.
  std::mt19937 rng(777);
  std::size_t validCount = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 5 + trial % 40;
    Ring loop;
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * std::numbers::pi * i / n;
      const double r = std::uniform_real_distribution<double>(20.0, 40.0)(rng);
      loop.push_back({std::round(r * std::cos(t)), std::round(r * std::sin(t))});
    }
    Road road{{loop}};
    if (trial % 2 == 0) road.rings.push_back({{-5, -5}, {-5, 5}, {5, 5}, {5, -5}});
    if (trial % 4 == 0) road.rings.push_back({{5, 5}, {10, 5}, {10, 10}});  // touches hole 0
    if (!validate(road).valid) continue;
    ++validCount;
    expectAgreement(road, hardQueries(road, rng, 400));
    if (HasFailure()) {
      ADD_FAILURE() << "trial " << trial;
      return;
    }
  }
  EXPECT_GT(validCount, 50u);
}

TEST(Locate, RingRoadMatchesBruteForce) {
  const Road road{{ellipse(120, 70, 64), ellipse(80, 35, 48, false)}};
  ASSERT_TRUE(validate(road).valid);
  std::mt19937 rng(99);
  expectAgreement(road, hardQueries(road, rng, 20000));
  const RoadLocator locator(road);
  EXPECT_FALSE(locator.onRoad({0, 0}));    // the hole
  EXPECT_TRUE(locator.onRoad({100, 0}));   // the ring
  EXPECT_FALSE(locator.onRoad({121, 0}));  // outside, within bounds rounding
  EXPECT_TRUE(locator.onRoad({120, 0}));   // loop vertex
  EXPECT_TRUE(locator.onRoad({80, 0}));    // hole vertex
}

TEST(Locate, LargeStarMatchesBruteForce) {
  // The jittered 100 000-vertex star of scenes/large_star.json, rebuilt here: long spiky edges
  // make many edges per cell.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.9, 1.1);
  Ring star;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    const double r = 1000.0 * (1.0 + 0.05 * std::sin(12.0 * t)) * jitter(rng);
    star.push_back(
        {std::round(r * std::cos(t) * 1e6) / 1e6, std::round(r * std::sin(t) * 1e6) / 1e6});
  }
  const Road road{{star}};
  const RoadLocator locator(road);
  EXPECT_LE(locator.cellCount(), 3u * n + 1u);
  std::vector<glm::dvec2> queries = hardQueries(road, rng, 1000);
  // Vertices are on road by definition; the oracle only sees the rest.
  for (std::size_t i = 0; i < star.size(); ++i) ASSERT_TRUE(locator.onRoad(star[i])) << i;
  queries.erase(queries.begin(), queries.begin() + n);
  expectAgreement(road, queries);
}

// A histogram road (teeth of random heights, so short vertical edges whose heights no float
// holds): points on a vertical edge a few ulps below its top are on the road. A cell scans
// its short edges down to its tallest one's height, kept as a float rounded up; rounded to
// nearest it would stop short of some of them.
TEST(Locate, PointsJustBelowAShortEdgesTopAreOnTheRoad) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> height(1.0, 1.2);
  constexpr int kTeeth = 2000;
  std::vector<double> h(kTeeth);
  for (double& t : h) t = height(rng);
  Ring ring;
  for (int k = 0; k < kTeeth; ++k) {
    ring.push_back({k, h[static_cast<std::size_t>(k)]});
    ring.push_back({k + 1, h[static_cast<std::size_t>(k)]});
  }
  ring.push_back({kTeeth, 0.0});
  ring.push_back({0.0, 0.0});
  std::reverse(ring.begin(), ring.end());  // counter-clockwise
  const Road road{{ring}};
  const RoadLocator locator(road);
  int checked = 0;
  for (int k = 0; k + 1 < kTeeth; ++k) {
    const double top = std::max(h[static_cast<std::size_t>(k)], h[static_cast<std::size_t>(k) + 1]);
    double y = top;
    for (int step = 0; step < 6; ++step) {
      y = std::nextafter(y, 0.0);
      const glm::dvec2 p{k + 1, y};
      ASSERT_TRUE(onRoad(road, p));
      ASSERT_TRUE(locator.onRoad(p)) << "tooth " << k << ", " << step + 1 << " ulps below";
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(Locate, ExactCopiesScaledByPowersOfTwoKeepEveryVerdict) {
  // x -> s x + o with s a power of two and o representable so that every coordinate stays exact:
  // the transformed road and query must give the untransformed verdict (far from unit scale,
  // where a tolerance or a bad grid margin would show).
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> coord(0, 8);
  const std::vector<std::pair<double, double>> transforms{
      {std::ldexp(1.0, -30), 1024.0},
      {std::ldexp(1.0, 30), std::ldexp(1.0, 40)},
      {std::ldexp(1.0, -600), -std::ldexp(1.0, -590)},
      {std::ldexp(1.0, 40), -std::ldexp(1.0, 45)}};
  for (int trial = 0; trial < 300; ++trial) {
    Road road;
    for (int r = 0; r < 1 + trial % 2; ++r) {
      Ring ring;
      for (int i = 0; i < 3 + trial % 6; ++i) ring.push_back({coord(rng), coord(rng)});
      road.rings.push_back(ring);
    }
    std::vector<glm::dvec2> queries;
    for (int y = -1; y <= 17; ++y)
      for (int x = -1; x <= 17; ++x) queries.push_back({0.5 * x, 0.5 * y});
    const RoadLocator reference(road);
    for (const auto& [s, o] : transforms) {
      Road moved = road;
      for (Ring& ring : moved.rings)
        for (glm::dvec2& v : ring) v = s * v + o;
      const RoadLocator locator(moved);
      for (const glm::dvec2& p : queries) {
        ASSERT_EQ(locator.onRoad(s * p + o), reference.onRoad(p))
            << "trial " << trial << " scale " << s << " at (" << p.x << ", " << p.y << ")";
      }
    }
    for (const glm::dvec2& p : queries) ASSERT_EQ(reference.onRoad(p), bruteOnRoad(road, p));
  }
}

TEST(Locate, DegenerateRoadsFollowTheEvenOddRule) {
  std::mt19937 rng(5);
  const std::vector<Road> roads{
      Road{{{{1, 1}}}},                              // one vertex
      Road{{{{0, 0}, {4, 2}}}},                      // two vertices
      Road{{{{0, 0}, {2, 1}, {4, 2}, {6, 3}}}},      // all collinear
      Road{{{{0, 0}, {0, 0}, {0, 0}}}},              // all equal
      Road{{{{0, 0}, {5, 0}, {5, 0}, {5, 5}}}},      // repeated vertex
      Road{{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}},  // figure eight
      Road{{{}, {{0, 0}, {3, 0}, {0, 3}}}},          // an empty ring
      Road{{{{0, 0}, {1e6, 0}, {1e6, 1e-6}}}},       // extremely thin
  };
  for (const Road& road : roads) {
    std::vector<glm::dvec2> queries = hardQueries(road, rng, 400);
    for (int y = -2; y <= 14; ++y)
      for (int x = -2; x <= 14; ++x) queries.push_back({0.5 * x, 0.5 * y});
    expectAgreement(road, queries);
  }
  const Road nonFinite{{{{0, 0}, {1, 0}, {std::numeric_limits<double>::infinity(), 1}}}};
  EXPECT_FALSE(RoadLocator(nonFinite).onRoad({0, 0}));
  EXPECT_FALSE(onRoad(nonFinite, {0, 0}));
}

TEST(Locate, GridHasAboutOneCellPerEdge) {
  const Road circle{{ellipse(100, 100, 10000)}};
  const RoadLocator locator(circle);
  EXPECT_GE(locator.cellCount(), 5000u);
  EXPECT_LE(locator.cellCount(), 20000u);
  EXPECT_LE(locator.entryCount(), 4u * 10000u);
  const Road thin{{{{0, 0}, {1e9, 0}, {1e9, 1}, {0, 1}}}};
  EXPECT_LE(RoadLocator(thin).cellCount(), 3u * 4u + 1u);
}

}  // namespace
}  // namespace roadloop::geometry
