// The preview against the closed uniform cubic B-spline evaluated directly, and against
// OpenSubdiv's stencils on the full ribbon of the same ring.
#include "roadloop/geometry/preview.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace roadloop::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The closed uniform cubic B-spline of `ring` at parameter t (0 <= t < n), from its basis.
glm::dvec2 bspline(const Ring& ring, double t) {
  const std::size_t n = ring.size();
  const double fl = std::floor(t);
  const double u = t - fl;
  const std::size_t i = static_cast<std::size_t>(fl) % n;
  const double b0 = (1 - u) * (1 - u) * (1 - u) / 6;
  const double b1 = (3 * u * u * u - 6 * u * u + 4) / 6;
  const double b2 = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6;
  const double b3 = u * u * u / 6;
  return b0 * ring[(i + n - 1) % n] + b1 * ring[i] + b2 * ring[(i + 1) % n] +
         b3 * ring[(i + 2) % n];
}

/// A star-ish random ring around `centre` (any ring works for the B-spline; this one is simple).
Ring randomRing(std::size_t n, std::mt19937& rng, glm::dvec2 centre = {0.0, 0.0},
                double radius = 10.0) {
  std::uniform_real_distribution<double> jitter(0.6, 1.0);
  Ring r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * kPi * static_cast<double>(i) / static_cast<double>(n);
    r[i] = centre + radius * jitter(rng) * glm::dvec2(std::cos(a), std::sin(a));
  }
  return r;
}

double maxDeviationFromBSpline(const Ring& ring, const Ring& out, int level) {
  const double perSpan = std::ldexp(1.0, level);
  double worst = 0.0;
  for (std::size_t m = 0; m < out.size(); ++m) {
    const glm::dvec2 d = out[m] - bspline(ring, static_cast<double>(m) / perSpan);
    worst = std::max({worst, std::abs(d.x), std::abs(d.y)});
  }
  return worst;
}

TEST(Preview, EqualsClosedCubicBSplineAtEveryLevel) {
  std::mt19937 rng(1);
  for (std::size_t n : {3u, 4u, 5u, 7u, 16u, 257u}) {
    const Road road{{randomRing(n, rng, {100.0, -50.0})}};
    for (int level = 0; level <= kMaxPreviewLevel; ++level) {
      const Preview p = preview(road, {level});
      ASSERT_EQ(p.level, level);
      ASSERT_EQ(p.rings.size(), 1u);
      ASSERT_EQ(p.rings[0].size(), n << level) << "n " << n << " level " << level;
      EXPECT_LT(maxDeviationFromBSpline(road.rings[0], p.rings[0], level), 1e-12)
          << "n " << n << " level " << level;
    }
  }
}

// A lone n-gon face stops at 65 535 vertices in OpenSubdiv; the preview must not.
TEST(Preview, RingBeyondOpenSubdivFaceLimit) {
  std::mt19937 rng(2);
  const Road road{{randomRing(70000, rng, {0.0, 0.0}, 1000.0)}};
  for (int level = 0; level <= kMaxPreviewLevel; ++level) {
    const Preview p = preview(road, {level});
    ASSERT_EQ(p.rings[0].size(), std::size_t{70000} << level);
    EXPECT_LT(maxDeviationFromBSpline(road.rings[0], p.rings[0], level), 1e-10) << level;
  }
}

// The per-span stencil is OpenSubdiv's own result on the whole ring, not just the textbook curve.
TEST(Preview, EqualsOpenSubdivOnTheFullRibbon) {
  std::mt19937 rng(3);
  for (std::size_t n : {3u, 4u, 5u, 9u, 100u}) {
    const Ring ring = randomRing(n, rng, {-20.0, 30.0});
    for (int level = 0; level <= kMaxPreviewLevel; ++level) {
      const Ring full = detail::previewRingOnFullRibbon(ring, level);
      const Preview p = preview(Road{{ring}}, {level});
      ASSERT_EQ(full.size(), p.rings[0].size());
      for (std::size_t m = 0; m < full.size(); ++m) {
        ASSERT_NEAR(full[m].x, p.rings[0][m].x, 1e-12) << "n " << n << " level " << level;
        ASSERT_NEAR(full[m].y, p.rings[0][m].y, 1e-12) << "n " << n << " level " << level;
      }
    }
  }
  const Ring big = randomRing(70000, rng, {0.0, 0.0}, 1000.0);
  const Ring full = detail::previewRingOnFullRibbon(big, 1);
  const Preview p = preview(Road{{big}}, {1});
  ASSERT_EQ(full.size(), p.rings[0].size());
  double worst = 0.0;
  for (std::size_t m = 0; m < full.size(); ++m)
    worst = std::max(
        {worst, std::abs(full[m].x - p.rings[0][m].x), std::abs(full[m].y - p.rings[0][m].y)});
  EXPECT_LT(worst, 1e-9);
}

TEST(Preview, LevelZeroIsTheLimitPositionOfEachVertex) {
  std::mt19937 rng(4);
  const Ring ring = randomRing(11, rng);
  const Preview p = preview(Road{{ring}}, {0});
  for (int level = 0; level <= kMaxPreviewLevel; ++level) {
    const Preview q = preview(Road{{ring}}, {level});
    for (std::size_t j = 0; j < ring.size(); ++j) {
      const glm::dvec2 limit = (ring[(j + 10) % 11] + 4.0 * ring[j] + ring[(j + 1) % 11]) / 6.0;
      EXPECT_NEAR(q.rings[0][j << level].x, limit.x, 1e-12);
      EXPECT_NEAR(q.rings[0][j << level].y, limit.y, 1e-12);
      EXPECT_NEAR(p.rings[0][j].x, limit.x, 1e-12);
    }
  }
}

TEST(Preview, KeepsEachRingsOwnOrder) {
  std::mt19937 rng(5);
  Ring ccw = randomRing(9, rng);
  Ring cw(ccw.rbegin(), ccw.rend());
  const Preview a = preview(Road{{ccw}}, {2});
  const Preview b = preview(Road{{cw}}, {2});
  EXPECT_GT(signedArea(a.rings[0]), 0.0);
  EXPECT_LT(signedArea(b.rings[0]), 0.0);
  // Both start at the limit of their own vertex 0 and head towards their own vertex 1.
  EXPECT_LT(glm::length(a.rings[0][1] - ccw[1]), glm::length(a.rings[0][1] - ccw[8]));
  EXPECT_LT(glm::length(b.rings[0][1] - cw[1]), glm::length(b.rings[0][1] - cw[8]));
}

TEST(Preview, EachHoleIsItsOwnBSpline) {
  std::mt19937 rng(6);
  Road road{{randomRing(40, rng, {0.0, 0.0}, 100.0), randomRing(5, rng, {30.0, 0.0}, 10.0),
             randomRing(12, rng, {-30.0, 0.0}, 10.0)}};
  std::reverse(road.rings[1].begin(), road.rings[1].end());
  const Preview p = preview(road, {3});
  ASSERT_EQ(p.rings.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(p.rings[k].size(), road.rings[k].size() * 8);
    EXPECT_LT(maxDeviationFromBSpline(road.rings[k], p.rings[k], 3), 1e-12) << k;
  }
}

TEST(Preview, DefaultLevelIsThree) {
  std::mt19937 rng(7);
  const Preview p = preview(Road{{randomRing(6, rng)}});
  EXPECT_EQ(p.level, 3);
  EXPECT_EQ(p.rings[0].size(), 48u);
  EXPECT_EQ(PreviewEvaluator().level(), 3);
}

TEST(PreviewEvaluator, ReevaluatesAfterVerticesMove) {
  std::mt19937 rng(8);
  Road road{{randomRing(300, rng), randomRing(7, rng, {0.0, 0.0}, 2.0)}};
  const PreviewEvaluator evaluator({4});
  Preview out;
  evaluator.evaluate(road, out);
  const glm::dvec2* storage = out.rings[0].data();
  road.rings[0] = randomRing(300, rng);
  evaluator.evaluate(road, out);
  EXPECT_EQ(out, preview(road, {4}));
  EXPECT_EQ(out.rings[0].data(), storage) << "same ring sizes must reuse the storage";
}

TEST(PreviewEvaluator, UpdateVertexEqualsFullEvaluate) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> move(-3.0, 3.0);
  for (std::size_t n : {3u, 4u, 5u, 6u, 1000u}) {
    for (int level : {0, 3, 6}) {
      Road road{{randomRing(n, rng, {0.0, 0.0}, 50.0), randomRing(n, rng, {0.0, 0.0}, 5.0)}};
      const PreviewEvaluator evaluator({level});
      Preview out;
      evaluator.evaluate(road, out);
      for (int ring : {0, 1})
        for (std::size_t v : {std::size_t{0}, std::size_t{1}, n / 2, n - 2, n - 1}) {
          road.rings[static_cast<std::size_t>(ring)][v] += glm::dvec2(move(rng), move(rng));
          evaluator.updateVertex(road, ring, static_cast<int>(v), out);
          Preview full;
          evaluator.evaluate(road, full);
          ASSERT_EQ(out, full) << "n " << n << " level " << level << " vertex " << v;
        }
    }
  }
}

// Points more than 2 parameter units from the vertex are left alone (and need not change).
TEST(PreviewEvaluator, UpdateVertexTouchesOnlyNearbyPoints) {
  std::mt19937 rng(10);
  const std::size_t n = 50;
  const int level = 2;
  const std::size_t perSpan = 4;
  Road road{{randomRing(n, rng)}};
  const PreviewEvaluator evaluator({level});
  Preview out;
  evaluator.evaluate(road, out);
  const std::size_t v = 1;
  road.rings[0][v] += glm::dvec2(1.0, -2.0);
  Preview poisoned = out;
  const glm::dvec2 nan{std::numeric_limits<double>::quiet_NaN()};
  for (glm::dvec2& p : poisoned.rings[0]) p = nan;
  evaluator.updateVertex(road, 0, static_cast<int>(v), poisoned);
  const Preview full = preview(road, {level});
  for (std::size_t m = 0; m < n * perSpan; ++m) {
    // Cyclic parameter distance from vertex v.
    const double t = static_cast<double>(m) / static_cast<double>(perSpan);
    const double d = std::min(std::abs(t - static_cast<double>(v)),
                              static_cast<double>(n) - std::abs(t - static_cast<double>(v)));
    if (d < 2.0) {
      EXPECT_EQ(poisoned.rings[0][m], full.rings[0][m]) << m;
      EXPECT_NE(out.rings[0][m], full.rings[0][m]) << m;
    } else if (d > 2.0) {
      EXPECT_TRUE(std::isnan(poisoned.rings[0][m].x)) << m;
      EXPECT_EQ(out.rings[0][m], full.rings[0][m]) << m;
    }
  }
}

TEST(Preview, RejectsBadInput) {
  std::mt19937 rng(11);
  const Road good{{randomRing(5, rng)}};
  EXPECT_THROW(preview(good, {-1}), std::invalid_argument);
  EXPECT_THROW(preview(good, {7}), std::invalid_argument);
  EXPECT_THROW(PreviewEvaluator({kMaxPreviewLevel + 1}), std::invalid_argument);
  EXPECT_THROW(detail::previewRingOnFullRibbon(good.rings[0], 7), std::invalid_argument);
  const Road tiny{{randomRing(5, rng), Ring{{0.0, 0.0}, {1.0, 0.0}}}};
  EXPECT_THROW(preview(tiny), std::invalid_argument);
  EXPECT_THROW(preview(Road{{Ring{}}}), std::invalid_argument);
  EXPECT_TRUE(preview(Road{}).rings.empty());

  const PreviewEvaluator evaluator({2});
  Preview out;
  evaluator.evaluate(good, out);
  const Preview before = out;
  EXPECT_THROW(evaluator.evaluate(tiny, out), std::invalid_argument);
  EXPECT_EQ(out, before);
  EXPECT_THROW(evaluator.updateVertex(good, 1, 0, out), std::invalid_argument);
  EXPECT_THROW(evaluator.updateVertex(good, 0, 5, out), std::invalid_argument);
  EXPECT_THROW(evaluator.updateVertex(good, 0, -1, out), std::invalid_argument);
  Preview wrongLevel = preview(good, {3});
  EXPECT_THROW(evaluator.updateVertex(good, 0, 0, wrongLevel), std::invalid_argument);
  const Road bigger{{randomRing(6, rng)}};
  EXPECT_THROW(evaluator.updateVertex(bigger, 0, 0, out), std::invalid_argument);
  EXPECT_EQ(out, before);
}

}  // namespace
}  // namespace roadloop::geometry
