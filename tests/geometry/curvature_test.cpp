// The least radius of curvature with corners (SPEC section 7) against a dense reference built
// without OpenSubdiv: Sdc's semi-sharp curve rules written out, refined until every sharpness is
// spent, then the uniform B-spline of the refined polygon sampled densely and refined.
#include "roadloop/geometry/curvature.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace roadloop::geometry {
namespace {

Ring randomRing(std::size_t n, std::mt19937& rng, double radius = 10.0) {
  std::uniform_real_distribution<double> jitter(0.6, 1.0);
  Ring r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    r[i] = radius * jitter(rng) * glm::dvec2(std::cos(a), std::sin(a));
  }
  return r;
}

// Catmark's boundary rules: edge points are midpoints; a vertex of sharpness s keeps its place
// for s >= 1, takes (P- + 6P + P+) / 8 for s = 0 and s P + (1 - s) crease between; s drops by 1.
void refine(Ring& points, std::vector<double>& sharpness) {
  const std::size_t n = points.size();
  Ring out(2 * n);
  std::vector<double> s2(2 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = points[(i + n - 1) % n], b = points[i], c = points[(i + 1) % n];
    const glm::dvec2 crease = (a + 6.0 * b + c) / 8.0;
    const double s = sharpness[i];
    out[2 * i] = s >= 1.0 ? b : s * b + (1.0 - s) * crease;
    s2[2 * i] = std::max(0.0, s - 1.0);
    out[2 * i + 1] = (b + c) / 2.0;
  }
  points = std::move(out);
  sharpness = std::move(s2);
}

// |B'|^3 / |B' x B''| of the uniform cubic B-spline segment p0..p3 at t.
double radiusAt(const glm::dvec2* p, double t) {
  const double s = 1.0 - t, t2 = t * t;
  const glm::dvec2 d1 =
      0.5 * (-s * s * p[0] + (3 * t2 - 4 * t) * p[1] + (-3 * t2 + 2 * t + 1) * p[2] + t2 * p[3]);
  const glm::dvec2 d2 = s * p[0] + (3 * t - 2) * p[1] + (1 - 3 * t) * p[2] + t * p[3];
  const double cross = std::abs(d1.x * d2.y - d1.y * d2.x);
  const double speed = glm::length(d1);
  return cross == 0.0 ? std::numeric_limits<double>::infinity() : speed * speed * speed / cross;
}

// The reference: finite sharpness only (< 10), OpenSubdiv's float values.
double referenceMinRadius(const Ring& ring, std::vector<double> sharpness) {
  double most = 0.0;
  for (double& s : sharpness) {
    s = static_cast<double>(static_cast<float>(s));
    most = std::max(most, s);
  }
  Ring points = ring;
  for (int k = 0; k < static_cast<int>(std::ceil(most)); ++k) refine(points, sharpness);
  const std::size_t n = points.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 p[4] = {points[(i + n - 1) % n], points[i], points[(i + 1) % n],
                             points[(i + 2) % n]};
    constexpr int kDense = 64;
    int at = 0;
    double low = std::numeric_limits<double>::infinity();
    for (int k = 0; k <= kDense; ++k) {
      const double r = radiusAt(p, double(k) / kDense);
      if (r < low) low = r, at = k;
    }
    // Ternary refinement around the densest sample's minimum.
    double a = std::max(0.0, (at - 1.0) / kDense), b = std::min(1.0, (at + 1.0) / kDense);
    for (int it = 0; it < 200; ++it) {
      const double c = a + (b - a) / 3, d = b - (b - a) / 3;
      if (radiusAt(p, c) < radiusAt(p, d))
        b = d;
      else
        a = c;
    }
    best = std::min({best, low, radiusAt(p, 0.5 * (a + b))});
  }
  return best;
}

TEST(Curvature, WithoutCornersIsTheRingsOwn) {
  std::mt19937 rng(1);
  Road road{{randomRing(20, rng), randomRing(7, rng, 3.0)}, {{0, 4, 0.0}, {1, 2, 0.0}}};
  for (std::size_t k = 0; k < 2; ++k) {
    const MinRadius a = minRadiusOfCurvature(road, k), b = minRadiusOfCurvature(road.rings[k]);
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.parameter, b.parameter);
  }
}

TEST(Curvature, ASharpCornerHasRadiusZeroAtItsVertex) {
  const Road square{{Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}, {{0, 2, 10.0}}};
  const MinRadius m = minRadiusOfCurvature(square, 0);
  EXPECT_EQ(m.radius, 0.0);
  EXPECT_EQ(m.point, glm::dvec2(10, 10));
  EXPECT_EQ(m.parameter, 2.0);
  // Four corners: the first is reported; the sides between them are straight.
  const Road plaza{square.rings, {{0, 0, 10.0}, {0, 1, 10.0}, {0, 2, 10.0}, {0, 3, 10.0}}};
  EXPECT_EQ(minRadiusOfCurvature(plaza, 0).point, glm::dvec2(0, 0));
  // A sharp vertex on a straight run is no corner: the curve goes straight through it.
  const Road straight{{Ring{{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}}}, {{0, 1, 10.0}}};
  EXPECT_GT(minRadiusOfCurvature(straight, 0).radius, 1.0);
  // But a sharp vertex where the ring doubles back is one (a cusp).
  const Road back{{Ring{{0, 0}, {10, 0}, {5, 0}, {5, 5}}}, {{0, 1, 10.0}}};
  EXPECT_EQ(minRadiusOfCurvature(back, 0).radius, 0.0);
}

// Semi-sharp corners: smooth but tight, against the dense reference within 1e-6 relative.
TEST(Curvature, SemiSharpCornersAgreeWithTheDenseReference) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> sharpness(0.0, 9.999);
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t n = 5 + static_cast<std::size_t>(trial % 4);
    Road road{{randomRing(n, rng)}};
    std::vector<double> s(n, 0.0);
    for (std::size_t v = 0; v < n; v += 2 + static_cast<std::size_t>(trial % 2)) {
      s[v] = trial == 0 ? 0.5 : trial == 1 ? 9.999 : sharpness(rng);
      road.corners.push_back({0, v, s[v]});
    }
    const MinRadius got = minRadiusOfCurvature(road, 0);
    const double want = referenceMinRadius(road.rings[0], s);
    EXPECT_GT(got.radius, 0.0) << trial;
    EXPECT_NEAR(got.radius, want, 1e-6 * want) << trial;
    EXPECT_GE(got.radius, want * (1 - 1e-9)) << "below the curve's own minimum, trial " << trial;
  }
}

// Sharper is tighter: at one corner of a square, the least radius falls as s grows toward 10.
TEST(Curvature, SharperIsTighter) {
  const Ring square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  double last = minRadiusOfCurvature(square).radius;
  for (double s : {0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0, 9.9}) {
    const double r = minRadiusOfCurvature(Road{{square}, {{0, 1, s}}}, 0).radius;
    EXPECT_LT(r, last) << s;
    EXPECT_GT(r, 0.0) << s;
    last = r;
  }
  EXPECT_EQ(minRadiusOfCurvature(Road{{square}, {{0, 1, 10.0}}}, 0).radius, 0.0);
}

TEST(Curvature, RejectsBadInput) {
  const Ring square{{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  EXPECT_THROW(minRadiusOfCurvature(Road{{square}}, 1), std::invalid_argument);
  EXPECT_THROW(minRadiusOfCurvature(Road{{square}, {{0, 4, 1.0}}}, 0), std::invalid_argument);
  EXPECT_THROW(minRadiusOfCurvature(Road{{square}, {{0, 1, 11.0}}}, 0), std::invalid_argument);
  EXPECT_THROW(minRadiusOfCurvature(Road{{Ring{{0, 0}, {1, 1}}}}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace roadloop::geometry
