// triangulate(): the triangles' areas sum to the road's area, and with no rings touching
// there are V - 2 + 2H of them; degenerate inputs give no triangles rather than a crash.
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace roadloop::geometry {
namespace {

double triangleArea(const Triangulation& t, const std::array<std::uint32_t, 3>& f) {
  const glm::dvec2 a = t.vertices[f[0]], b = t.vertices[f[1]], c = t.vertices[f[2]];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

Ring star(int n, double r0, double jitter, glm::dvec2 centre, unsigned seed, bool ccw = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0 - jitter, 1.0 + jitter);
  Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = (ccw ? 1 : -1) * 2 * M_PI * i / n;
    const double r = r0 * u(rng);
    ring.push_back(centre + glm::dvec2(r * std::cos(a), r * std::sin(a)));
  }
  return ring;
}

void expectInvariants(const Road& road, std::size_t holes) {
  ASSERT_TRUE(validate(road).valid);
  const Triangulation t = triangulate(road);
  EXPECT_EQ(t.triangles.size(), road.vertexCount() - 2 + 2 * holes);
  double sum = 0.0;
  for (const auto& f : t.triangles) {
    const double a = triangleArea(t, f);
    EXPECT_GT(a, 0.0) << "triangles are counter-clockwise and not degenerate";
    sum += a;
  }
  EXPECT_NEAR(sum, area(road), 1e-9 * std::abs(area(road)));
  EXPECT_NEAR(t.area, area(road), 1e-9 * std::abs(area(road)));
}

TEST(Triangulate, SquareHasTwoTriangles) {
  expectInvariants(Road{{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}}, 0);
}

TEST(Triangulate, CollinearRunsAndClockwiseLoops) {
  expectInvariants(Road{{{{0, 0}, {0, 10}, {5, 10}, {10, 10}, {10, 5}, {10, 0}, {5, 0}}}}, 0);
}

TEST(Triangulate, RandomStarsAndRingRoads) {
  for (unsigned seed = 0; seed < 30; ++seed) {
    const int n = 10 + static_cast<int>(seed) * 37;
    expectInvariants(Road{{star(n, 100.0, 0.3, {0, 0}, seed)}}, 0);
    expectInvariants(Road{{star(n, 100.0, 0.1, {0, 0}, seed),
                           star(n / 2 + 3, 40.0, 0.2, {0, 0}, seed + 1, false)}},
                     1);
    expectInvariants(Road{{star(n, 100.0, 0.05, {0, 0}, seed), star(12, 20.0, 0.2, {-45, 0}, seed),
                           star(12, 20.0, 0.2, {45, 0}, seed + 7)}},
                     2);
  }
}

TEST(Triangulate, TouchingRingsStillSumToTheArea) {
  const Road road{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{5, 0}, {7, 4}, {3, 4}}}};
  ASSERT_TRUE(validate(road).valid);
  const Triangulation t = triangulate(road);
  EXPECT_NEAR(t.area, area(road), 1e-12);
}

TEST(Triangulate, DegenerateInputsGiveNoTriangles) {
  EXPECT_TRUE(triangulate(Road{}).triangles.empty());
  EXPECT_TRUE(triangulate(Road{{{{0, 0}, {1, 1}}}}).triangles.empty());
  EXPECT_TRUE(triangulate(Road{{{{0, 0}, {1, 1}, {2, 2}, {3, 3}}}}).triangles.empty());
  EXPECT_TRUE(triangulate(Road{{{{0, 0}, {0, 0}, {0, 0}}}}).triangles.empty());
}

TEST(Triangulate, FigureEightDoesNotThrow) {
  const Triangulation t = triangulate(Road{{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}});
  EXPECT_FALSE(t.triangles.empty());
  EXPECT_EQ(t.vertices.size(), 5u);  // the crossing became a Steiner point
  EXPECT_NEAR(t.area, 50.0, 1e-9);
}

// 200 nested squares (an invalid road: holes in holes) fill by the even-odd rule, the
// innermost faces 200 constrained edges deep: a face keeps its nesting depth in 8 bits, so
// depths past 126 keep their parity alone (a depth of 129 that wrapped to -127 would be
// unfilled).
TEST(Triangulate, DeeplyNestedRingsFillByParity) {
  Road road;
  constexpr int kRings = 200;
  for (int k = 0; k < kRings; ++k) {
    const double h = kRings - k;  // half the side, the outermost first
    road.rings.push_back({{-h, -h}, {h, -h}, {h, h}, {-h, h}});
  }
  // Level L (1 outermost) lies between half sides 201 - L and 200 - L; filled when L is odd.
  double expected = 0.0;
  for (int level = 1; level <= kRings; ++level) {
    const double a = kRings + 1 - level, b = kRings - level;
    if (level % 2 == 1) expected += 4.0 * (a * a - b * b);
  }
  const Triangulation t = triangulate(road);
  double sum = 0.0;
  for (const auto& f : t.triangles) sum += triangleArea(t, f);
  EXPECT_DOUBLE_EQ(sum, expected);
  EXPECT_DOUBLE_EQ(t.area, expected);
}

/// Whether d lies strictly inside the circle through the counter-clockwise a, b, c: the
/// in-circle determinant, exact in 128-bit integers for integer coordinates below 2^20.
bool strictlyInCircle(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
  __extension__ typedef __int128 I;
  const I ax = static_cast<I>(a.x - d.x), ay = static_cast<I>(a.y - d.y);
  const I bx = static_cast<I>(b.x - d.x), by = static_cast<I>(b.y - d.y);
  const I cx = static_cast<I>(c.x - d.x), cy = static_cast<I>(c.y - d.y);
  const I det = (ax * ax + ay * ay) * (bx * cy - by * cx) -
                (bx * bx + by * by) * (ax * cy - ay * cx) +
                (cx * cx + cy * cy) * (ax * by - ay * bx);
  return det > 0;
}

/// The road's ring edges as pairs of the triangulation's vertex indices, smaller first.
std::set<std::pair<std::uint32_t, std::uint32_t>> ringEdges(const Road& road,
                                                            const Triangulation& t) {
  std::map<std::pair<double, double>, std::uint32_t> index;
  for (std::uint32_t i = 0; i < t.vertices.size(); ++i)
    index[{t.vertices[i].x, t.vertices[i].y}] = i;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const Ring& ring : road.rings) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const glm::dvec2 p = ring[i], q = ring[(i + 1) % ring.size()];
      const std::uint32_t a = index.at({p.x, p.y}), b = index.at({q.x, q.y});
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return edges;
}

/// The fill is the road's constrained Delaunay triangulation: every ring edge is the side of
/// exactly one filled triangle, every other side is shared by two, and across each shared side
/// neither triangle's far corner lies strictly inside the other's circumcircle (an exact
/// test, so cocircular fours pass either way). A triangulation that covers the road with the
/// right area but is not Delaunay (points inserted without flips, say) fails.
void expectConstrainedDelaunay(const Road& road) {
  ASSERT_TRUE(validate(road).valid);
  const Triangulation t = triangulate(road);
  ASSERT_EQ(t.triangles.size(), road.vertexCount() - 2 + 2 * (road.rings.size() - 1));
  const auto constrained = ringEdges(road, t);
  // side (smaller index, larger) -> the filled triangles beside it
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> beside;
  for (std::size_t f = 0; f < t.triangles.size(); ++f) {
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t.triangles[f][i], b = t.triangles[f][(i + 1) % 3];
      beside[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  }
  std::size_t shared = 0;
  for (const auto& [side, faces] : beside) {
    if (constrained.count(side)) {
      EXPECT_EQ(faces.size(), 1u) << "ring edge " << side.first << "-" << side.second;
      continue;
    }
    ASSERT_EQ(faces.size(), 2u) << "side " << side.first << "-" << side.second;
    ++shared;
    for (int k = 0; k < 2; ++k) {
      const auto& tri = t.triangles[faces[k]];
      const auto& other = t.triangles[faces[1 - k]];
      std::uint32_t far = other[0];
      for (const std::uint32_t v : other)
        if (v != side.first && v != side.second) far = v;
      EXPECT_FALSE(strictlyInCircle(t.vertices[tri[0]], t.vertices[tri[1]], t.vertices[tri[2]],
                                    t.vertices[far]))
          << "side " << side.first << "-" << side.second << " is not Delaunay";
    }
  }
  EXPECT_EQ(constrained.size(), road.vertexCount());
  EXPECT_EQ(shared, (3 * t.triangles.size() - road.vertexCount()) / 2);
}

Ring rounded(Ring ring) {
  for (glm::dvec2& p : ring) p = glm::round(p);
  return ring;
}

TEST(Triangulate, TheFillIsConstrainedDelaunay) {
  for (unsigned seed = 0; seed < 8; ++seed) {
    SCOPED_TRACE(seed);
    const int n = 40 + static_cast<int>(seed) * 230;
    // Jittered stars and ring roads on integer points, radius 10^4.
    expectConstrainedDelaunay(Road{{rounded(star(n, 1e4, 0.3, {0, 0}, seed))}});
    expectConstrainedDelaunay(Road{{rounded(star(n, 1e4, 0.1, {0, 0}, seed)),
                                    rounded(star(n / 2 + 3, 4e3, 0.2, {0, 0}, seed + 1, false))}});
    // Evenly spaced on a circle, rounded: many near-cocircular fours.
    expectConstrainedDelaunay(Road{{rounded(star(n, 1e4, 0.0, {0, 0}, seed))}});
  }
  // A square ring of unit steps around a square hole: cocircular rectangles everywhere.
  Ring outer, hole;
  for (int i = 0; i < 40; ++i) outer.push_back({i, 0});
  for (int i = 0; i < 40; ++i) outer.push_back({40, i});
  for (int i = 40; i > 0; --i) outer.push_back({i, 40});
  for (int i = 40; i > 0; --i) outer.push_back({0, i});
  for (int i = 10; i < 30; ++i) hole.push_back({i, 10});
  for (int i = 10; i < 30; ++i) hole.push_back({30, i});
  for (int i = 30; i > 10; --i) hole.push_back({i, 30});
  for (int i = 30; i > 10; --i) hole.push_back({10, i});
  std::reverse(hole.begin(), hole.end());
  expectConstrainedDelaunay(Road{{outer, hole}});
}

}  // namespace
}  // namespace roadloop::geometry

namespace {

// A sliver whose corners reach 1e15: its area, (1e15 + 2) / 2, is a small difference of
// products near 1e30, where one rounding of a double product is 1.4e14 (FUZZING.md, finding 5).
TEST(Areas, ASliverNearTheCoordinateLimitIsExact) {
  using roadloop::geometry::Ring;
  const Ring cw{{0, 0}, {1e15, 1e15 + 2}, {1e15 + 1, 1e15 + 2}};
  EXPECT_EQ(roadloop::geometry::signedArea(cw), -(1e15 + 2) / 2);
  const Ring ccw{cw[0], cw[2], cw[1]};
  const roadloop::geometry::Road road{{ccw}};
  EXPECT_EQ(roadloop::geometry::validate(road).area, (1e15 + 2) / 2);
  EXPECT_EQ(roadloop::geometry::triangulate(road).area, (1e15 + 2) / 2);
}

// Exact sums of quad numbers (Shewchuk's grow-expansion): a product of two doubles is exact in
// quad, and two-sum keeps every rounding error as a further component.
__extension__ typedef __float128 Quad;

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
  /// Adds cross(p, q) = p.x q.y - q.x p.y exactly.
  void addCross(const glm::dvec2& p, const glm::dvec2& q) {
    add(Quad(p.x) * Quad(q.y));
    add(-(Quad(q.x) * Quad(p.y)));
  }
  /// The sum rounded, its sign exact: the components are non-overlapping, smallest first.
  Quad value() const {
    Quad v = 0;
    for (const Quad e : parts_) v += e;
    return v;
  }

 private:
  std::vector<Quad> parts_;
};

// FUZZING.md, finding 9: three spikes from the origin, to (-7.5e14, -1e15), (-3, -3) and
// (-3.75e14, -3.75e14), each closed by points within 1e-299 of the origin; area 1.8125e-285.
// Two of the four triangles pair a far corner with (-3, -3): among their six products a x b +
// b x c + c x a are +-1.125e15, whose quad rounding (about 1e-19) swallows areas of 1e-285 and
// 1e-309. Only an exact sum tells a right tiling from a wrong one.
TEST(Areas, SpikesFromTheOriginAreTiledExactly) {
  using roadloop::geometry::Road;
  const Road road{{{{-0x0.0000000000001p-1022, -0x0.0000000000002p-1022},
                    {-0x1.550f7dca7p+49, -0x1.c6bf52634p+49},
                    {0x1.2c05bca99d4eep-994, 0x1.2c05bca99d4eep-994},
                    {-3.0, -3.0},
                    {-0x1.56e1fc2f8f359p-994, -0x1.01297d23ab683p-995},
                    {-0x1.550f7dca7p+48, -0x1.550f7dca7p+48}}}};
  const auto v = roadloop::geometry::validate(road);
  ASSERT_TRUE(v.valid);
  const auto& loop = road.rings[0];
  ExactSum twiceRoad;
  for (std::size_t i = 0; i < loop.size(); ++i) twiceRoad.addCross(loop[i], loop[(i + 1) % 6]);
  const double exact = static_cast<double>(twiceRoad.value() / 2);
  ASSERT_GT(exact, 1.8e-285);
  ASSERT_LT(exact, 1.82e-285);

  const auto t = roadloop::geometry::triangulate(road);
  ASSERT_EQ(t.triangles.size(), 4u);
  ExactSum difference = twiceRoad;
  for (const auto& f : t.triangles) {
    const glm::dvec2 a = t.vertices[f[0]], b = t.vertices[f[1]], c = t.vertices[f[2]];
    ExactSum twice;
    twice.addCross(a, b);
    twice.addCross(b, c);
    twice.addCross(c, a);
    EXPECT_GT(twice.value(), 0) << "each triangle is counter-clockwise, exactly";
    difference.addCross(b, a);
    difference.addCross(c, b);
    difference.addCross(a, c);
  }
  EXPECT_TRUE(difference.value() == 0) << "the triangles tile the road exactly";
  EXPECT_NEAR(t.area, exact, 1e-12 * exact);
  EXPECT_NEAR(v.area, exact, 1e-12 * exact);
}

// Far from the origin and tiny: the differences are exact and so is the area.
TEST(Areas, ATinyTriangleFarOffIsExact) {
  using roadloop::geometry::Ring;
  const double x = 123456789012345.0;
  const Ring r{{x, x}, {x + 0.5, x}, {x, x + 0.25}};
  EXPECT_EQ(roadloop::geometry::signedArea(r), 0.0625);
  EXPECT_EQ(roadloop::geometry::triangulate(roadloop::geometry::Road{{r}}).area, 0.0625);
}

}  // namespace
