// compare() against brute-force O(n m) distances and figures known in closed form.
#include "roadloop/geometry/compare.hpp"
#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace roadloop::geometry {
namespace {

double segmentDistance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

double bruteDistance(glm::dvec2 p, const Ring& ring) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ring.size(); ++i)
    best = std::min(best, segmentDistance(p, ring[i], ring[(i + 1) % ring.size()]));
  return best;
}

struct Brute {
  double hausdorff = 0.0;
  double mean = 0.0;
};

Brute bruteForce(const Road& road, const Preview& p) {
  Brute b;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    for (const glm::dvec2& q : p.rings[k]) {
      const double d = bruteDistance(q, road.rings[k]);
      b.hausdorff = std::max(b.hausdorff, d);
      sum += d;
      ++count;
    }
    for (const glm::dvec2& q : road.rings[k])
      b.hausdorff = std::max(b.hausdorff, bruteDistance(q, p.rings[k]));
  }
  b.mean = sum / static_cast<double>(count);
  return b;
}

Ring regularPolygon(std::size_t n, double radius, glm::dvec2 centre = {0.0, 0.0}) {
  Ring r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    r[i] = centre + radius * glm::dvec2(std::cos(a), std::sin(a));
  }
  return r;
}

Ring randomRing(std::size_t n, std::mt19937& rng, glm::dvec2 centre, double radius) {
  std::uniform_real_distribution<double> jitter(0.5, 1.0);
  Ring r = regularPolygon(n, 1.0);
  for (glm::dvec2& p : r) p = centre + radius * jitter(rng) * p;
  return r;
}

TEST(Compare, SquareAtLevelZeroHasKnownFigures) {
  // Level 0 shrinks the square to 2/3 of itself: each vertex limit is (P- + 4P + P+) / 6.
  const double r = 3.0;
  const Road road{{Ring{{r, 0.0}, {0.0, r}, {-r, 0.0}, {0.0, -r}}}};
  const Comparison c = compare(road, preview(road, {0}));
  EXPECT_EQ(c.level, 0);
  EXPECT_NEAR(c.hausdorff, r / 3, 1e-14);  // vertex to the inner square's vertex
  EXPECT_NEAR(c.meanDistance, r / (3 * std::sqrt(2.0)), 1e-14);  // inner vertex to outer edge
  EXPECT_NEAR(c.areaControl, 2 * r * r, 1e-13);
  EXPECT_NEAR(c.areaPreview, 8 * r * r / 9, 1e-13);
  EXPECT_NEAR(c.perimeterControl, 4 * std::sqrt(2.0) * r, 1e-13);
  EXPECT_NEAR(c.perimeterPreview, 4 * std::sqrt(2.0) * 2 * r / 3, 1e-13);
  EXPECT_TRUE(c.previewSimple);
}

// For a regular n-gon the farthest point is a vertex, whose nearest preview point is its own
// limit position (P- + 4P + P+) / 6, at distance R (1 - cos(2 pi / n)) / 3.
TEST(Compare, RegularPolygonHausdorffIsVertexToItsLimit) {
  for (std::size_t n : {3u, 6u, 12u, 40u})
    for (int level : {0, 2, 5}) {
      const double r = 7.0;
      const Road road{{regularPolygon(n, r, {5.0, -2.0})}};
      const Preview p = preview(road, {level});
      const Comparison c = compare(road, p);
      const double expected = r * (1 - std::cos(2 * std::numbers::pi / static_cast<double>(n))) / 3;
      EXPECT_NEAR(c.hausdorff, expected, 1e-12) << n << " " << level;
      const Brute b = bruteForce(road, p);
      EXPECT_NEAR(c.hausdorff, b.hausdorff, 1e-12);
      EXPECT_NEAR(c.meanDistance, b.mean, 1e-12);
    }
}

TEST(Compare, MatchesBruteForceOnRandomRoadsWithHoles) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    std::uniform_int_distribution<std::size_t> size(3, 40);
    const Road road{{randomRing(size(rng), rng, {0.0, 0.0}, 100.0),
                     randomRing(size(rng), rng, {40.0, 0.0}, 20.0),
                     randomRing(size(rng), rng, {-40.0, 0.0}, 20.0)}};
    for (int level = 0; level <= 4; ++level) {
      const Preview p = preview(road, {level});
      const Comparison c = compare(road, p);
      const Brute b = bruteForce(road, p);
      EXPECT_NEAR(c.hausdorff, b.hausdorff, 1e-12) << trial << " " << level;
      EXPECT_NEAR(c.meanDistance, b.mean, 1e-12) << trial << " " << level;
    }
  }
}

// Rings that preview() did not make (tangled, unrelated sizes): no index hints to lean on.
TEST(Compare, MatchesBruteForceOnArbitraryPolylines) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  for (int trial = 0; trial < 20; ++trial) {
    auto cloud = [&](std::size_t n) {
      Ring r(n);
      for (glm::dvec2& q : r) q = {coord(rng), coord(rng)};
      return r;
    };
    const Road road{{cloud(1 + static_cast<std::size_t>(trial)), cloud(7)}};
    Preview p;
    p.level = 1;
    p.rings = {cloud(31), cloud(2 + static_cast<std::size_t>(trial) * 3)};
    const Comparison c = compare(road, p);
    const Brute b = bruteForce(road, p);
    EXPECT_NEAR(c.hausdorff, b.hausdorff, 1e-12) << trial;
    EXPECT_NEAR(c.meanDistance, b.mean, 1e-12) << trial;
  }
}

// A few thousand vertices, half of them crowded into a tiny wiggle: the index must still find
// the true nearest edge everywhere.
TEST(Compare, MatchesBruteForceOnALargerClusteredRing) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
  Ring ring = randomRing(1500, rng, {0.0, 0.0}, 1000.0);
  for (std::size_t i = 0; i < 1500; ++i)
    ring.insert(ring.begin() + 1 + static_cast<std::ptrdiff_t>(i),
                ring[0] + glm::dvec2(1e-6 * static_cast<double>(i), noise(rng)));
  const Road road{{ring}};
  const Preview p = preview(road, {3});
  const Comparison c = compare(road, p);
  const Brute b = bruteForce(road, p);
  EXPECT_NEAR(c.hausdorff, b.hausdorff, 1e-10);
  EXPECT_NEAR(c.meanDistance, b.mean, 1e-10);
}

TEST(Compare, AreasAndPerimetersAreTheRoadMeasures) {
  std::mt19937 rng(4);
  const Road road{{randomRing(30, rng, {0.0, 0.0}, 100.0), randomRing(8, rng, {0.0, 0.0}, 20.0)}};
  const Preview p = preview(road, {3});
  const Comparison c = compare(road, p);
  const Road smooth{p.rings};
  EXPECT_EQ(c.areaControl, area(road));
  EXPECT_EQ(c.areaPreview, area(smooth));
  EXPECT_EQ(c.perimeterControl, perimeter(road));
  EXPECT_EQ(c.perimeterPreview, perimeter(smooth));
  // Smoothing cuts corners: the curve is shorter than the control polygon of a convex-ish ring.
  EXPECT_LT(perimeter(p.rings[1]), perimeter(road.rings[1]));
}

TEST(Compare, RejectsMismatchedRings) {
  std::mt19937 rng(5);
  const Road road{{randomRing(5, rng, {0.0, 0.0}, 1.0)}};
  Preview p = preview(road);
  p.rings.push_back(p.rings[0]);
  EXPECT_THROW(compare(road, p), std::invalid_argument);
  p.rings = {Ring{}};
  EXPECT_THROW(compare(road, p), std::invalid_argument);
}

// A ring road whose control rings are valid, a gap of 1 between loop and hole, but whose 4-vertex
// loop smooths far inwards (corners to 2/3) while the dense hole barely moves: they cross.
TEST(Compare, PreviewSimpleIsFalseWhenSmoothedRingsCross) {
  const Road bowTie{{Ring{{0.0, 0.0}, {2.0, 2.0}, {2.0, 0.0}, {0.0, 2.0}}}};
  EXPECT_FALSE(validate(bowTie).valid) << "validate() must reject a bow-tie";

  Ring hole;
  const double h = 9.0;
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < 40; ++i) {
      const double t = -h + 2 * h * i / 40.0;
      const glm::dvec2 q[4] = {{t, -h}, {h, t}, {-t, h}, {-h, -t}};
      hole.push_back(q[side]);
    }
  std::reverse(hole.begin(), hole.end());
  const Road road{{Ring{{10.0, -10.0}, {10.0, 10.0}, {-10.0, 10.0}, {-10.0, -10.0}}, hole}};
  ASSERT_TRUE(validate(road).valid);
  const Comparison c = compare(road, preview(road, {3}));
  EXPECT_FALSE(c.previewSimple);

  const Road circle{{regularPolygon(64, 10.0)}};
  EXPECT_TRUE(compare(circle, preview(circle, {3})).previewSimple);
}

}  // namespace
}  // namespace roadloop::geometry
