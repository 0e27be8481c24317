// Car bodies (SPEC section 7): the rectangle of a pose, interiors meeting (touching is not a
// collision), a body on the road, and its distance to the boundary; GEOS (shapely) is the
// independent oracle, with a closed form for the B-spline's least radius of curvature.
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/curvature.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/geometry/validate.hpp"

#include "support/distances.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

namespace roadloop::geometry {
namespace {

std::string wkt(const Quad& q) {
  std::ostringstream s;
  s.precision(17);
  s << "POLYGON ((";
  for (int i = 0; i <= 4; ++i) s << (i ? ", " : "") << q[i % 4].x << " " << q[i % 4].y;
  s << "))";
  return s.str();
}

std::string wkt(const Road& road) {
  std::ostringstream s;
  s.precision(17);
  s << "POLYGON (";
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    s << (k ? ", " : "") << "(";
    const Ring& r = road.rings[k];
    for (std::size_t i = 0; i <= r.size(); ++i)
      s << (i ? ", " : "") << r[i % r.size()].x << " " << r[i % r.size()].y;
    s << ")";
  }
  s << ")";
  return s.str();
}

/// Runs `script` (python, reading argv[1], printing one line per input line) over `lines`.
std::vector<std::string> shapely(const std::string& script, const std::vector<std::string>& lines) {
  // Named after the test: ctest runs the tests of this file in parallel processes.
  const std::string stem = ::testing::TempDir() + "roadloop_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string in = stem + "_in.txt";
  const std::string out = stem + "_out.txt";
  {
    std::ofstream f(in);
    for (const std::string& l : lines) f << l << "\n";
  }
  const std::string py = stem + ".py";
  {
    std::ofstream f(py);
    f << "import sys\nfrom shapely import wkt\n" << script;
  }
  const std::string cmd = "/usr/bin/python3 " + py + " " + in + " > " + out;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::vector<std::string> result;
  std::ifstream f(out);
  for (std::string l; std::getline(f, l);) result.push_back(l);
  return result;
}

bool haveShapely() {
  return std::system("/usr/bin/python3 -c 'import shapely' 2>/dev/null") == 0;
}

TEST(Bodies, RectangleCornersAreCounterClockwiseAroundThePose) {
  const Quad q = bodyRectangle({10.0, 5.0}, 90.0, {4.0, 2.0});
  // Facing +y: front at y = 7, width along x.
  EXPECT_NEAR(q[0].x, 11.0, 1e-12);
  EXPECT_NEAR(q[0].y, 7.0, 1e-12);
  EXPECT_NEAR(q[1].x, 9.0, 1e-12);
  EXPECT_NEAR(q[2].y, 3.0, 1e-12);
  double area = 0.0;
  for (int i = 0; i < 4; ++i) area += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
  EXPECT_NEAR(0.5 * area, 8.0, 1e-12);
  // A heading of 1e300 degrees is a direction like any other.
  const Quad huge = bodyRectangle({0.0, 0.0}, 1e300, {4.0, 2.0});
  for (const glm::dvec2& c : huge) EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y));
}

TEST(Bodies, TouchingIsNotACollision) {
  const Quad a = bodyRectangle({0, 0}, 0, {4, 2});
  EXPECT_FALSE(interiorsIntersect(a, bodyRectangle({4, 0}, 0, {4, 2})));  // side by side
  EXPECT_FALSE(interiorsIntersect(a, bodyRectangle({4, 2}, 0, {4, 2})));  // corner to corner
  EXPECT_TRUE(interiorsIntersect(a, bodyRectangle({3.999, 0}, 0, {4, 2})));
  EXPECT_TRUE(interiorsIntersect(a, a));
  EXPECT_TRUE(interiorsIntersect(a, bodyRectangle({0, 0}, 90, {4, 2})));  // a cross
  EXPECT_FALSE(interiorsIntersect(a, bodyRectangle({10, 10}, 33, {4, 2})));
}

TEST(Bodies, CollisionsAgreeWithGeos) {
  if (!haveShapely()) FAIL() << "python3-shapely is needed (scripts/install-deps.sh)";
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> c(-6, 6), h(0, 7), s(1, 6);
  std::uniform_real_distribution<double> any(0.0, 360.0);
  std::vector<std::pair<Quad, Quad>> cases;
  std::vector<std::string> lines;
  for (int i = 0; i < 3000; ++i) {
    // Half on exact touching positions (integer centres, quarter turns), half rotated freely.
    const bool exact = i % 2 == 0;
    const auto heading = [&] { return exact ? 90.0 * h(rng) : any(rng); };
    const Quad a = bodyRectangle({c(rng), c(rng)}, heading(), {2.0 * s(rng), 2.0 * s(rng)});
    const Quad b = bodyRectangle({c(rng), c(rng)}, heading(), {2.0 * s(rng), 2.0 * s(rng)});
    cases.push_back({a, b});
    lines.push_back(wkt(a) + ";" + wkt(b));
  }
  const auto out = shapely(
      "for line in open(sys.argv[1]):\n"
      "    a, b = (wkt.loads(p) for p in line.strip().split(';'))\n"
      "    print(int(a.relate_pattern(b, 'T********')))\n",
      lines);
  ASSERT_EQ(out.size(), cases.size());
  int hits = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const bool geos = out[i] == "1";
    hits += geos;
    EXPECT_EQ(interiorsIntersect(cases[i].first, cases[i].second), geos) << lines[i];
  }
  EXPECT_GT(hits, 300);
  EXPECT_LT(hits, 2700);
}

TEST(Bodies, BodiesOnARingRoadAndTheirClearanceAgreeWithGeos) {
  if (!haveShapely()) FAIL() << "python3-shapely is needed (scripts/install-deps.sh)";
  // A ring road with a notch in the loop and a square hole.
  Ring loop, hole;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 64.0;
    const double r = (i % 16 == 3) ? 30.0 : 40.0;
    loop.push_back({r * std::cos(a), r * std::sin(a)});
  }
  hole = {{-10, -10}, {-10, 10}, {10, 10}, {10, -10}};
  const Road road{{loop, hole}};
  ASSERT_TRUE(validate(road).valid);
  const RoadLocator locator(road);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-45.0, 45.0), heading(0.0, 360.0);
  std::uniform_int_distribution<int> grid(-40, 40), quarter(0, 3);
  std::vector<Quad> quads;
  std::vector<std::string> lines;
  for (int i = 0; i < 2000; ++i) {
    // Some exactly on the hole's edges (integer positions, quarter turns).
    const bool exact = i % 3 == 0;
    const Quad q =
        exact ? bodyRectangle({grid(rng) * 0.5, grid(rng) * 0.5}, 90.0 * quarter(rng), {4.0, 2.0})
              : bodyRectangle({pos(rng), pos(rng)}, heading(rng), {6.0, 2.5});
    quads.push_back(q);
    lines.push_back(wkt(q));
  }
  const std::string script = "road = wkt.loads('" + wkt(road) +
                             "')\n"
                             "for line in open(sys.argv[1]):\n"
                             "    q = wkt.loads(line)\n"
                             "    print(int(road.covers(q)), repr(q.distance(road.boundary)))\n";
  const auto out = shapely(script, lines);
  ASSERT_EQ(out.size(), quads.size());
  int inside = 0;
  for (std::size_t i = 0; i < quads.size(); ++i) {
    std::istringstream s(out[i]);
    int covers = 0;
    double distance = 0.0;
    s >> covers >> distance;
    inside += covers;
    EXPECT_EQ(locator.containsQuad(quads[i]), covers == 1) << lines[i];
    const RoadLocator::Nearest n = locator.nearestBoundary(quads[i]);
    EXPECT_NEAR(n.distance, distance, 1e-9 * std::max(1.0, distance)) << lines[i];
    // The point is where the distance is reached: its distance to q's outline is the distance
    // (for a body crossing the boundary both are 0 up to rounding).
    double toQuad = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const glm::dvec2 a = quads[i][k], b = quads[i][(k + 1) % 4], d = b - a;
      const double t = std::clamp(
          ((n.point - a).x * d.x + (n.point - a).y * d.y) / (d.x * d.x + d.y * d.y), 0.0, 1.0);
      toQuad = std::min(toQuad, std::hypot(a.x + t * d.x - n.point.x, a.y + t * d.y - n.point.y));
    }
    bool within = true;
    for (int k = 0; k < 4; ++k) {
      const glm::dvec2 a = quads[i][k], b = quads[i][(k + 1) % 4];
      within = within && (b - a).x * (n.point - a).y - (b - a).y * (n.point - a).x >= 0.0;
    }
    if (within) toQuad = 0.0;
    if (covers == 1) {
      EXPECT_NEAR(toQuad, n.distance, 1e-9 * std::max(1.0, distance)) << lines[i];
    }
    if (distance == 0.0) {
      EXPECT_LT(toQuad, 1e-9) << lines[i];
    }
  }
  EXPECT_GT(inside, 200);
  EXPECT_LT(inside, 1800);
}

// The curvature of a closed uniform cubic B-spline, by a brute force of 10^5 samples per span
// on small rings (within 1e-6 relative: the samples bracket the minimum finely enough).
// A lattice road with a notch and three holes, one of them counter-clockwise (the locator
// takes the side of the road from the rings, not from their order), and every flat body (a
// segment: width 0) and every axis-aligned rectangle between its lattice points. Oracles, by
// brute force over the edges: a segment from A to B is on the road iff its ends are, no edge
// crosses it properly, and the midpoint of every piece between lattice points on it is (the
// boundary meets it only at lattice points then, and those midpoints are exact half-integers);
// a rectangle iff all its quarter-lattice points are (any part of a hole or of the outside in a
// lattice rectangle holds one of them, for these rings). Finding 20: a flat body through a hole
// between two of its vertices was on the road.
TEST(Bodies, FlatBodiesAndLatticeRectanglesOnALatticeRoadMatchBruteForce) {
  const Ring loop{{0, 0}, {12, 0}, {12, 12}, {8, 12}, {8, 8}, {4, 8}, {4, 12}, {0, 12}};
  const Ring clockwise{{2, 2}, {2, 4}, {4, 4}, {4, 2}};
  const Ring counterClockwise{{7, 2}, {10, 2}, {10, 5}, {7, 5}};
  const Ring triangle{{2, 6}, {6, 6}, {4, 7}};
  const Road road{{loop, clockwise, counterClockwise, triangle}};
  ASSERT_TRUE(validate(road).valid);
  const RoadLocator locator(road);
  const auto cross = [](glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) {
    const double v = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);  // exact here
    return (v > 0) - (v < 0);
  };
  const auto segmentOracle = [&](glm::dvec2 a, glm::dvec2 b) {
    if (!onRoad(road, a) || !onRoad(road, b)) return false;
    for (const Ring& ring : road.rings)
      for (std::size_t i = 0, prev = ring.size() - 1; i < ring.size(); prev = i++)
        if (cross(a, b, ring[prev]) * cross(a, b, ring[i]) < 0 &&
            cross(ring[prev], ring[i], a) * cross(ring[prev], ring[i], b) < 0)
          return false;
    const int g =
        std::gcd(static_cast<int>(std::abs(b.x - a.x)), static_cast<int>(std::abs(b.y - a.y)));
    const glm::dvec2 step = (b - a) / static_cast<double>(g);
    for (int k = 0; k < g; ++k)
      if (!onRoad(road, a + (k + 0.5) * step)) return false;
    return true;
  };
  int on = 0, off = 0, throughHole = 0;
  for (int x0 = 0; x0 <= 12; ++x0)
    for (int y0 = 0; y0 <= 12; ++y0)
      for (int x1 = 0; x1 <= 12; ++x1)
        for (int y1 = 0; y1 <= 12; ++y1) {
          const glm::dvec2 a(x0, y0), b(x1, y1);
          if (a == b) continue;
          const bool expected = segmentOracle(a, b);
          EXPECT_EQ(locator.containsQuad({a, b, b, a}), expected)
              << "(" << x0 << ", " << y0 << ") - (" << x1 << ", " << y1 << ")";
          (expected ? on : off)++;
          throughHole +=
              !expected && onRoad(road, a) && onRoad(road, b) && !onRoad(road, 0.5 * (a + b));
        }
  EXPECT_GT(on, 2000);
  EXPECT_GT(off, 2000);
  EXPECT_GT(throughHole, 100);  // the case of finding 20 is well represented
  int rectangles = 0, rectanglesOn = 0;
  for (int x0 = 0; x0 < 12; ++x0)
    for (int x1 = x0 + 1; x1 <= std::min(12, x0 + 5); ++x1)
      for (int y0 = 0; y0 < 12; ++y0)
        for (int y1 = y0 + 1; y1 <= std::min(12, y0 + 5); ++y1) {
          bool expected = true;
          for (int i = 4 * x0; i <= 4 * x1 && expected; ++i)
            for (int j = 4 * y0; j <= 4 * y1 && expected; ++j)
              expected = onRoad(road, {i / 4.0, j / 4.0});
          const Quad q{glm::dvec2(x0, y0), glm::dvec2(x1, y0), glm::dvec2(x1, y1),
                       glm::dvec2(x0, y1)};
          EXPECT_EQ(locator.containsQuad(q), expected)
              << "[" << x0 << ", " << x1 << "] x [" << y0 << ", " << y1 << "]";
          ++rectangles;
          rectanglesOn += expected;
        }
  EXPECT_GT(rectanglesOn, 200);
  EXPECT_GT(rectangles - rectanglesOn, 200);
  // The holes exactly: every corner on the boundary, the interior off the road.
  EXPECT_FALSE(locator.containsQuad({glm::dvec2(2, 2), {4, 2}, {4, 4}, {2, 4}}));
  EXPECT_FALSE(locator.containsQuad({glm::dvec2(7, 2), {10, 2}, {10, 5}, {7, 5}}));
}

/// The distance from quad q to segment ab by brute force: 0 when they meet (an end inside q or
/// a crossing, exact), else the least of the end-to-segment distances in long double.
long double quadSegmentDistance(const Quad& q, glm::dvec2 a, glm::dvec2 b) {
  const auto cross = [](glm::dvec2 o, glm::dvec2 u, glm::dvec2 v) {
    return (static_cast<long double>(u.x) - o.x) * (static_cast<long double>(v.y) - o.y) -
           (static_cast<long double>(u.y) - o.y) * (static_cast<long double>(v.x) - o.x);
  };
  const auto inside = [&](glm::dvec2 p) {
    for (int k = 0; k < 4; ++k)
      if (cross(q[k], q[(k + 1) % 4], p) < 0) return false;
    return true;
  };
  if (inside(a) || inside(b)) return 0.0L;
  long double best = std::numeric_limits<long double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const glm::dvec2 u = q[k], v = q[(k + 1) % 4];
    const long double o1 = cross(u, v, a), o2 = cross(u, v, b), o3 = cross(a, b, u),
                      o4 = cross(a, b, v);
    if (((o1 < 0 && o2 > 0) || (o1 > 0 && o2 < 0)) && ((o3 < 0 && o4 > 0) || (o3 > 0 && o4 < 0)))
      return 0.0L;
    best = std::min(best, test::segmentSegmentDistance(u, v, a, b));
  }
  return best;
}

TEST(Bodies, NearestBoundaryMatchesAllEdgesNearAndFarWithCutoffs) {
  // The search's bounds (boxes, the body's own frame, each node's chord widened by its
  // deviation) lose nothing: on a jittered star with three holes and on a smooth ring road
  // of 6000 vertices (where the chords bound far tighter than the boxes), bodies near the
  // boundary, across it and up to twice the road's size away get the distance of a brute
  // force over every edge; with a cutoff, an answer exactly when the distance is below it.
  Ring star;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 700; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 700.0;
    const double r = 60.0 * (1.0 + 0.3 * unit(rng));
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const Ring h1{{-22, -2}, {-22, 2}, {-18, 2}, {-18, -2}}, h2{{-2, 18}, {-2, 22}, {2, 22}, {2, 18}},
      h3{{18, -7}, {18, -3}, {22, -3}, {22, -7}};
  Ring outer, inner;
  for (int i = 0; i < 4000; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 4000.0;
    outer.push_back({1000.0 * std::cos(a), 1000.0 * std::sin(a)});
  }
  for (int i = 0; i < 2000; ++i) {
    const double a = -2.0 * std::numbers::pi * i / 2000.0;
    inner.push_back({300.0 * std::cos(a), 300.0 * std::sin(a)});
  }
  for (const Road& road : {Road{{star, h1, h2, h3}}, Road{{outer, inner}}}) {
    ASSERT_TRUE(validate(road).valid);
    const RoadLocator locator(road);
    const double size = road.rings[0][0].x;  // about the outer radius
    std::uniform_real_distribution<double> pos(-2.0 * size, 2.0 * size), heading(0.0, 360.0),
        length(0.0, 0.2 * size), scale(0.5, 1.5);
    int meets = 0, cut = 0;
    for (int i = 0; i < 1500; ++i) {
      const Quad q = bodyRectangle({pos(rng), pos(rng)}, heading(rng),
                                   {length(rng), i % 5 == 0 ? 0.0 : 0.3 * length(rng)});
      long double want = std::numeric_limits<long double>::infinity();
      for (const Ring& ring : road.rings)
        for (std::size_t k = 0, j = ring.size() - 1; k < ring.size(); j = k++)
          want = std::min(want, quadSegmentDistance(q, ring[j], ring[k]));
      const double expected = static_cast<double>(want);
      meets += expected == 0.0;
      const RoadLocator::Nearest n = locator.nearestBoundary(q);
      ASSERT_NEAR(n.distance, expected, 1e-9 * std::max(1.0, expected)) << wkt(q);
      EXPECT_NEAR(static_cast<double>(quadSegmentDistance(q, n.point, n.point)), n.distance,
                  1e-9 * std::max(1.0, expected))
          << "the point is not at the distance: " << wkt(q);
      const double cutoff = expected * scale(rng);
      const RoadLocator::Nearest c = locator.nearestBoundary(q, cutoff);
      if (expected < cutoff * (1.0 - 1e-9)) {
        EXPECT_NEAR(c.distance, expected, 1e-9 * std::max(1.0, expected)) << wkt(q);
      } else if (expected > cutoff * (1.0 + 1e-9)) {
        EXPECT_TRUE(std::isinf(c.distance)) << wkt(q) << " cutoff " << cutoff;
        ++cut;
      }
    }
    EXPECT_GT(meets, 20);
    EXPECT_GT(cut, 300);
  }
}

TEST(Curvature, LeastRadiusMatchesADenseSearch) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    Ring ring;
    const int n = 4 + trial % 5;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      ring.push_back(
          {10.0 * std::cos(a) + 0.3 * coord(rng), 10.0 * std::sin(a) + 0.3 * coord(rng)});
    }
    const MinRadius got = minRadiusOfCurvature(ring);
    double dense = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const glm::dvec2 p0 = ring[(i + n - 1) % n], p1 = ring[i], p2 = ring[(i + 1) % n],
                       p3 = ring[(i + 2) % n];
      for (int k = 0; k <= 100000; ++k) {
        const double t = k / 100000.0, s = 1 - t;
        const glm::dvec2 d1 = 0.5 * (-s * s * p0 + (3 * t * t - 4 * t) * p1 +
                                     (-3 * t * t + 2 * t + 1) * p2 + t * t * p3);
        const glm::dvec2 d2 = s * p0 + (3 * t - 2) * p1 + (1 - 3 * t) * p2 + t * p3;
        const double r = std::pow(std::hypot(d1.x, d1.y), 3) / std::abs(d1.x * d2.y - d1.y * d2.x);
        dense = std::min(dense, r);
      }
    }
    EXPECT_LE(got.radius, dense * (1 + 1e-12)) << trial;
    EXPECT_NEAR(got.radius, dense, 1e-6 * dense) << trial;
  }
}

TEST(Curvature, CircleLikeRingsAndClosedForms) {
  // A square's B-spline: by symmetry its least radius is at a corner's parameter (t = 0 of a
  // span), where B' = (p2 - p0) / 2 and B'' = p0 - 2 p1 + p2: for the unit square's corner
  // (0,0) between (1,0) and (0,1): |B'| = sqrt(2)/2, |B' x B''| = 1, radius = (sqrt 2 / 2)^3.
  const Ring square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const MinRadius r = minRadiusOfCurvature(square);
  EXPECT_NEAR(r.radius, std::pow(std::sqrt(2.0) / 2.0, 3), 1e-9);
  EXPECT_NEAR(r.parameter - std::round(r.parameter), 0.0, 1e-6);
  // The point is the curve's: at a vertex parameter, (p0 + 4 p1 + p2) / 6.
  EXPECT_NEAR(std::abs(r.point.x - 0.5), 1.0 / 3.0, 1e-6);  // (p0 + 4 p1 + p2) / 6 of a corner
  EXPECT_NEAR(std::abs(r.point.y - 0.5), 1.0 / 3.0, 1e-6);
  EXPECT_THROW(minRadiusOfCurvature(Ring{{0, 0}, {1, 1}}), std::invalid_argument);
}

}  // namespace
}  // namespace roadloop::geometry
