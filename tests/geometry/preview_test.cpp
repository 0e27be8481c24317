// The preview against the closed uniform cubic B-spline evaluated directly, and against
// OpenSubdiv's stencils on the full ribbon of the same ring.
#include "roadloop/geometry/preview.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace roadloop::geometry {
namespace {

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
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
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

// --- Corners (SPEC section 7) ---------------------------------------------------------------

/// Sdc's semi-sharp rules on a closed curve, written out for the tests (OpenSubdiv's Catmark
/// on a boundary: edge points are midpoints; a vertex of sharpness s gets the Corner rule (stays
/// put) for s >= 1, the Crease rule (P- + 6P + P+) / 8 for s = 0, and s Corner + (1 - s)
/// Crease between; its sharpness drops by 1 per level, 10 is infinite).
struct SharpCurve {
  Ring points;
  std::vector<double> sharpness;  // one per point, OpenSubdiv's float values

  SharpCurve refined() const {
    const std::size_t n = points.size();
    SharpCurve out{Ring(2 * n), std::vector<double>(2 * n, 0.0)};
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec2 a = points[(i + n - 1) % n], b = points[i], c = points[(i + 1) % n];
      const glm::dvec2 crease = (a + 6.0 * b + c) / 8.0;
      const double s = sharpness[i];
      out.points[2 * i] = s >= 1.0 ? b : s > 0.0 ? s * b + (1.0 - s) * crease : crease;
      out.sharpness[2 * i] = s >= 10.0 ? 10.0 : std::max(0.0, s - 1.0);
      out.points[2 * i + 1] = (b + c) / 2.0;
    }
    return out;
  }
};

/// OpenSubdiv's sharpness: a float.
double asFloat(double s) {
  return static_cast<double>(static_cast<float>(s));
}

/// The limit curve of `ring` with finite sharpness (< 10) at parameter t: refined by the rules
/// above until every sharpness is spent, then the uniform B-spline of the refined polygon.
glm::dvec2 semiSharpLimit(const Ring& ring, const std::vector<double>& sharpness, double t) {
  SharpCurve c{ring, {}};
  double most = 0.0;
  for (double s : sharpness) {
    c.sharpness.push_back(asFloat(s));
    most = std::max(most, asFloat(s));
  }
  const int levels = static_cast<int>(std::ceil(most));
  for (int k = 0; k < levels; ++k) c = c.refined();
  return bspline(c.points, t * std::ldexp(1.0, levels));
}

/// The closed form of an infinitely sharp corner at v claimed in preview.cpp: spans v-1 and v are
/// the uniform B-spline with the neighbour across v replaced by the phantom point 2 P_v - P_(v+-1).
glm::dvec2 phantomSpan(const Ring& ring, std::size_t i, double u, const std::vector<bool>& corner) {
  const std::size_t n = ring.size();
  glm::dvec2 p0 = ring[(i + n - 1) % n], p1 = ring[i], p2 = ring[(i + 1) % n],
             p3 = ring[(i + 2) % n];
  if (corner[i]) p0 = 2.0 * p1 - p2;
  if (corner[(i + 1) % n]) p3 = 2.0 * p2 - p1;
  const double b0 = (1 - u) * (1 - u) * (1 - u) / 6;
  const double b1 = (3 * u * u * u - 6 * u * u + 4) / 6;
  const double b2 = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6;
  const double b3 = u * u * u / 6;
  return b0 * p0 + b1 * p1 + b2 * p2 + b3 * p3;
}

std::vector<double> sharpnessOf(const Road& road, std::size_t ring) {
  std::vector<double> s(road.rings[ring].size(), 0.0);
  for (const Corner& c : road.corners)
    if (c.ring == ring) s[c.vertex] = c.sharpness;
  return s;
}

double maxDifference(const Ring& a, const Ring& b) {
  double worst = 0.0;
  for (std::size_t m = 0; m < std::min(a.size(), b.size()); ++m)
    worst = std::max({worst, std::abs(a[m].x - b[m].x), std::abs(a[m].y - b[m].y)});
  return a.size() == b.size() ? worst : std::numeric_limits<double>::infinity();
}

TEST(PreviewCorners, SharpnessZeroIsTheBSplineBitForBit) {
  std::mt19937 rng(20);
  Road road{{randomRing(30, rng), randomRing(7, rng, {1.0, 0.0}, 3.0)}};
  const Road plain = road;
  road.corners = {{0, 0, 0.0}, {0, 5, 0.0}, {0, 29, 0.0}, {1, 3, 0.0}};
  for (int level = 0; level <= kMaxPreviewLevel; ++level)
    EXPECT_EQ(preview(road, {level}), preview(plain, {level})) << level;
}

// The phantom-point closed form is checked, not assumed: refining with the Corner rule keeps the
// vertex and takes midpoints beside it, and the polygon refined uniformly with the phantom point
// gives the same points on the corner's side at every level (so the same limit there).
TEST(PreviewCorners, CornerRuleEqualsUniformRefinementWithAPhantomPoint) {
  std::mt19937 rng(21);
  const Ring ring = randomRing(9, rng);
  std::vector<double> s(9, 0.0);
  s[4] = 10.0;
  SharpCurve sharp{ring, s};
  // The open polygon phantom, P4, P5, ..., P8, P0 ... refined uniformly (all sharpness 0 on a
  // closed ring long enough that the far end never reaches the corner's side).
  Ring open{2.0 * ring[4] - ring[5]};
  for (std::size_t k = 0; k < 9; ++k) open.push_back(ring[(4 + k) % 9]);
  SharpCurve uniform{open, std::vector<double>(open.size(), 0.0)};
  for (int level = 1; level <= 6; ++level) {
    sharp = sharp.refined();
    uniform = uniform.refined();
    const std::size_t at = std::size_t{4} << level, step = std::size_t{1} << level;
    // From the corner (index 1 << level in `uniform`) over the next two coarse spans.
    for (std::size_t j = 0; j <= 2 * step; ++j) {
      const glm::dvec2 d = sharp.points[at + j] - uniform.points[step + j];
      EXPECT_LT(std::max(std::abs(d.x), std::abs(d.y)), 1e-12) << level << " " << j;
    }
  }
}

TEST(PreviewCorners, InfinitelySharpCornerInterpolatesTheVertex) {
  std::mt19937 rng(22);
  for (std::size_t n : {3u, 4u, 5u, 12u}) {
    Ring ring = randomRing(n, rng, {5.0, -3.0});
    const std::size_t v = n / 2;
    Road road{{ring}, {{0, v, 10.0}}};
    std::vector<bool> corner(n, false);
    corner[v] = true;
    for (int level = 0; level <= kMaxPreviewLevel; ++level) {
      const Preview p = preview(road, {level});
      const std::size_t perSpan = std::size_t{1} << level;
      EXPECT_EQ(p.rings[0][v * perSpan], ring[v]) << n << " " << level;
      for (std::size_t m = 0; m < p.rings[0].size(); ++m) {
        const glm::dvec2 d =
            p.rings[0][m] -
            phantomSpan(ring, m / perSpan, double(m % perSpan) / double(perSpan), corner);
        ASSERT_LT(std::max(std::abs(d.x), std::abs(d.y)), 1e-12) << n << " " << level << " " << m;
      }
    }
    // A corner: the one-sided tangents at v (P_v - P_(v-1) and P_(v+1) - P_v) differ.
    const Preview p = preview(road, {6});
    const glm::dvec2 before = p.rings[0][v * 64] - p.rings[0][v * 64 - 1];
    const glm::dvec2 after = p.rings[0][v * 64 + 1] - p.rings[0][v * 64];
    const double turn = std::abs(before.x * after.y - before.y * after.x) /
                        (glm::length(before) * glm::length(after));
    EXPECT_GT(turn, 0.05) << n;
  }
}

TEST(PreviewCorners, SquareWithFourSharpCornersIsTheSquare) {
  const Road road{{Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}}},
                  {{0, 0, 10.0}, {0, 1, 10.0}, {0, 2, 10.0}, {0, 3, 10.0}}};
  for (int level = 0; level <= kMaxPreviewLevel; ++level) {
    const Preview p = preview(road, {level});
    const std::size_t perSpan = std::size_t{1} << level;
    for (std::size_t v = 0; v < 4; ++v) EXPECT_EQ(p.rings[0][v * perSpan], road.rings[0][v]);
    for (const glm::dvec2& q : p.rings[0]) {
      const double toEdge =
          std::min({std::abs(q.x), std::abs(q.y), std::abs(q.x - 10.0), std::abs(q.y - 10.0)});
      EXPECT_LT(toEdge, 1e-12) << q.x << " " << q.y;
    }
  }
}

// Semi-sharp corners against the rules written out above and against OpenSubdiv on the ribbon of
// the whole ring with the same sharpness: every point, on rings with several corners, two of
// them on neighbouring vertices, holes included.
TEST(PreviewCorners, EqualsTheRulesAndOpenSubdivOnTheFullRibbon) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> sharpness(0.0, 9.99);
  for (std::size_t n : {3u, 4u, 5u, 11u, 40u}) {
    Road road{{randomRing(n, rng, {10.0, 10.0}, 20.0), randomRing(n, rng, {10.0, 10.0}, 5.0)}};
    for (std::size_t ring = 0; ring < 2; ++ring)
      for (std::size_t v = ring; v < n; v += 3) road.corners.push_back({ring, v, sharpness(rng)});
    road.corners.push_back({1, n - 1, 0.5});
    if (n > 3) road.corners[1].vertex = 1;  // vertices 0 and 1: neighbours
    std::sort(road.corners.begin(), road.corners.end(), [](const Corner& a, const Corner& b) {
      return std::tie(a.ring, a.vertex) < std::tie(b.ring, b.vertex);
    });
    road.corners.erase(std::unique(road.corners.begin(), road.corners.end(),
                                   [](const Corner& a, const Corner& b) {
                                     return a.ring == b.ring && a.vertex == b.vertex;
                                   }),
                       road.corners.end());
    ASSERT_EQ(cornersProblem(road), "");
    for (int level = 0; level <= kMaxPreviewLevel; level += 2) {
      const Preview p = preview(road, {level});
      for (std::size_t ring = 0; ring < 2; ++ring) {
        const std::vector<double> s = sharpnessOf(road, ring);
        const Ring full = detail::previewRingOnFullRibbon(road.rings[ring], level, s);
        EXPECT_LT(maxDifference(full, p.rings[ring]), 1e-11) << n << " " << level << " " << ring;
        Ring rules(p.rings[ring].size());
        for (std::size_t m = 0; m < rules.size(); ++m)
          rules[m] = semiSharpLimit(road.rings[ring], s, double(m) / std::ldexp(1.0, level));
        EXPECT_LT(maxDifference(rules, p.rings[ring]), 1e-11) << n << " " << level << " " << ring;
      }
    }
  }
}

// A corner changes the points of parameter within 1 of its vertex (spans v-1 and v) and no
// others: compared with OpenSubdiv's own refinement of the whole ring (above) this would catch a
// stencil window that is too small, and here against the smooth preview one that is too big.
TEST(PreviewCorners, ChangesOnlyTheSpansBesideTheVertex) {
  std::mt19937 rng(24);
  const std::size_t n = 20;
  const Road plain{{randomRing(n, rng)}};
  for (double s : {0.1, 1.0, 2.5, 9.5, 10.0})
    for (std::size_t v : {std::size_t{0}, std::size_t{7}, n - 1}) {
      Road road = plain;
      road.corners = {{0, v, s}};
      const int level = 4;
      const Preview sharp = preview(road, {level}), smooth = preview(plain, {level});
      const Ring full = detail::previewRingOnFullRibbon(road.rings[0], level, sharpnessOf(road, 0));
      std::size_t changed = 0;
      for (std::size_t m = 0; m < n * 16; ++m) {
        const double t = double(m) / 16.0;
        const double d = std::min(std::abs(t - double(v)), double(n) - std::abs(t - double(v)));
        if (d >= 1.0) {
          EXPECT_EQ(sharp.rings[0][m], smooth.rings[0][m]) << s << " " << v << " " << m;
          EXPECT_LT(glm::length(full[m] - smooth.rings[0][m]), 1e-12) << s << " " << v << " " << m;
        } else if (sharp.rings[0][m] != smooth.rings[0][m]) {
          ++changed;
        }
      }
      EXPECT_EQ(changed, 31u) << s << " " << v;  // all 2 * 16 - 1 points strictly inside
    }
}

// As s grows the curve moves toward the vertex: the point at its parameter gets closer, and
// reaches it at 10.
TEST(PreviewCorners, SharperMovesTowardTheVertex) {
  std::mt19937 rng(25);
  const Road plain{{randomRing(9, rng)}};
  const std::size_t v = 4;
  double last = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 40; ++k) {
    Road road = plain;
    road.corners = {{0, v, k * 0.25}};
    const Preview p = preview(road, {3});
    const double d = glm::length(p.rings[0][v * 8] - plain.rings[0][v]);
    if (k < 40)
      EXPECT_LT(d, last) << k * 0.25;
    else
      EXPECT_EQ(d, 0.0);
    last = d;
  }
}

TEST(PreviewCorners, UpdateVertexNearCornersEqualsFullEvaluate) {
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> move(-2.0, 2.0);
  for (std::size_t n : {3u, 4u, 6u, 50u}) {
    for (int level : {0, 2, 5}) {
      Road road{{randomRing(n, rng, {0.0, 0.0}, 50.0)}, {{0, 0, 10.0}, {0, 1, 2.5}}};
      if (n > 4) road.corners.push_back({0, n - 2, 0.7});
      const PreviewEvaluator evaluator({level});
      Preview out;
      evaluator.evaluate(road, out);
      for (std::size_t v = 0; v < n; ++v) {
        road.rings[0][v] += glm::dvec2(move(rng), move(rng));
        evaluator.updateVertex(road, 0, static_cast<int>(v), out);
        Preview full;
        evaluator.evaluate(road, full);
        ASSERT_EQ(out, full) << "n " << n << " level " << level << " vertex " << v;
      }
      // A sharpness changed at a vertex: updateVertex there updates the preview too.
      road.corners[1].sharpness = 7.25;
      evaluator.updateVertex(road, 0, 1, out);
      ASSERT_EQ(out, preview(road, {level})) << n << " " << level;
      road.corners.erase(road.corners.begin());
      evaluator.updateVertex(road, 0, 0, out);
      ASSERT_EQ(out, preview(road, {level})) << n << " " << level;
    }
  }
}

TEST(PreviewCorners, RejectsBadCorners) {
  std::mt19937 rng(27);
  const Road good{{randomRing(5, rng), randomRing(4, rng, {0, 0}, 2.0)}};
  const std::vector<std::vector<Corner>> bad = {
      {{0, 5, 1.0}},               // no vertex 5
      {{2, 0, 1.0}},               // no ring 2
      {{0, 1, -0.5}},              // negative
      {{0, 1, 10.5}},              // above 10
      {{0, 1, std::nan("")}},      // not a number
      {{0, 2, 1.0}, {0, 1, 1.0}},  // out of order
      {{0, 1, 1.0}, {0, 1, 2.0}},  // twice
      {{1, 0, 1.0}, {0, 3, 1.0}},  // rings out of order
  };
  for (const std::vector<Corner>& corners : bad) {
    Road road = good;
    road.corners = corners;
    EXPECT_FALSE(cornersProblem(road).empty());
    EXPECT_THROW(preview(road), std::invalid_argument);
  }
  EXPECT_THROW(detail::previewRingOnFullRibbon(good.rings[0], 2, {1.0, 2.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace roadloop::geometry
