// validate(): hand-made tricky roads with known verdicts, a brute-force O(n^2) oracle on
// thousands of random rings on small integer grids, and GEOS (shapely) as a peer oracle
// for roads with holes.
#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>

namespace roadloop::geometry {
namespace {

Road road(std::vector<Ring> rings) {
  return Road{std::move(rings)};
}

std::multiset<std::string> kinds(const Validation& v) {
  std::multiset<std::string> out;
  for (const Problem& p : v.problems) out.insert(std::string(kindName(p.kind)));
  return out;
}

const Ring kSquare{{0, 0}, {10, 0}, {10, 10}, {0, 10}};

TEST(Validate, SquareIsValidWithSummary) {
  const Validation v = validate(road({kSquare}));
  EXPECT_TRUE(v.valid);
  EXPECT_TRUE(v.problems.empty());
  EXPECT_EQ(v.vertices, 4u);
  EXPECT_DOUBLE_EQ(v.area, 100.0);
  EXPECT_DOUBLE_EQ(v.perimeter, 40.0);
  EXPECT_EQ(v.orientation, Orientation::CounterClockwise);
  Ring cw(kSquare.rbegin(), kSquare.rend());
  EXPECT_EQ(validate(road({cw})).orientation, Orientation::Clockwise);
}

TEST(Validate, FigureEightReportsTheCrossingEdgesAndPoint) {
  const Validation v = validate(road({{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}));
  ASSERT_FALSE(v.valid);
  ASSERT_EQ(v.problems.size(), 1u);
  const Problem& p = v.problems[0];
  EXPECT_EQ(p.kind, ProblemKind::SelfIntersection);
  EXPECT_EQ(p.rings, std::vector<int>{0});
  EXPECT_EQ(p.indices, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(p.point.x, 5.0);
  EXPECT_DOUBLE_EQ(p.point.y, 5.0);
  EXPECT_EQ(v.orientation, Orientation::Degenerate);
}

TEST(Validate, CollinearRunIsValid) {
  EXPECT_TRUE(validate(road({{{0, 0}, {5, 0}, {10, 0}, {10, 10}, {5, 10}, {0, 10}}})).valid);
}

TEST(Validate, SpikeOverlapsItsNeighbour) {
  // Vertex 2 goes out to (15, 5) and straight back along the same line.
  const Validation v =
      validate(road({{{0, 0}, {10, 0}, {10, 5}, {15, 5}, {12, 5}, {10, 6}, {10, 10}, {0, 10}}}));
  ASSERT_FALSE(v.valid);
  EXPECT_EQ(kinds(v), std::multiset<std::string>{"self_intersection"});
  EXPECT_EQ(v.problems[0].indices, (std::vector<int>{2, 3}));
}

TEST(Validate, VertexTouchingAnEdgeIsOneSelfIntersection) {
  // Vertex 3 at (5, 0) lies on edge 0 from (0, 0) to (10, 0).
  const Validation v = validate(road({{{0, 0}, {10, 0}, {10, 10}, {5, 0}, {0, 10}}}));
  ASSERT_FALSE(v.valid);
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0].kind, ProblemKind::SelfIntersection);
  EXPECT_EQ(v.problems[0].point, glm::dvec2(5, 0));
}

TEST(Validate, DuplicateVerticesConsecutiveAndNot) {
  const Validation a = validate(road({{{0, 0}, {10, 0}, {10, 0}, {10, 10}, {0, 10}}}));
  ASSERT_EQ(a.problems.size(), 1u);
  EXPECT_EQ(a.problems[0].kind, ProblemKind::DuplicateVertex);
  EXPECT_EQ(a.problems[0].indices, (std::vector<int>{1, 2}));
  // A bow tie pinched at a repeated vertex: one defect, the duplicate.
  const Validation b = validate(road({{{0, 0}, {5, 5}, {10, 0}, {10, 10}, {5, 5}, {0, 10}}}));
  EXPECT_EQ(kinds(b), std::multiset<std::string>{"duplicate_vertex"});
  EXPECT_EQ(b.problems[0].indices, (std::vector<int>{1, 4}));
  EXPECT_EQ(b.problems[0].point, glm::dvec2(5, 5));
}

TEST(Validate, TooFewAndAllCollinear) {
  EXPECT_EQ(kinds(validate(road({{{0, 0}, {1, 1}}}))),
            std::multiset<std::string>{"too_few_vertices"});
  EXPECT_EQ(kinds(validate(road({{{0, 0}, {1, 1}, {0, 0}}}))),
            (std::multiset<std::string>{"duplicate_vertex", "too_few_vertices"}));
  EXPECT_EQ(kinds(validate(road({}))), std::multiset<std::string>{"too_few_vertices"});
  const Validation c = validate(road({{{0, 0}, {1, 0}, {2, 0}}}));
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(kinds(c).count("self_intersection"), kinds(c).size());
  EXPECT_EQ(c.orientation, Orientation::Degenerate);
}

TEST(Validate, NonFiniteIsReportedNotCrashed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Validation v = validate(road({{{0, 0}, {nan, 0}, {10, 10}, {0, inf}}}));
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(kinds(v), (std::multiset<std::string>{"non_finite", "non_finite"}));
}

TEST(Validate, RingRoadIsValid) {
  const Validation v = validate(road({kSquare, {{3, 3}, {7, 3}, {7, 7}, {3, 7}}}));
  EXPECT_TRUE(v.valid);
  EXPECT_DOUBLE_EQ(v.area, 84.0);
  EXPECT_DOUBLE_EQ(v.perimeter, 56.0);
}

TEST(Validate, HoleOutsideAndNested) {
  const Ring far{{20, 20}, {30, 20}, {30, 30}};
  EXPECT_EQ(kinds(validate(road({kSquare, far}))), std::multiset<std::string>{"hole_outside"});
  const Ring big{{1, 1}, {9, 1}, {9, 9}, {1, 9}}, small{{4, 4}, {6, 4}, {6, 6}, {4, 6}};
  const Validation v = validate(road({kSquare, big, small}));
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_EQ(v.problems[0].kind, ProblemKind::HoleOutside);
  EXPECT_EQ(v.problems[0].rings, std::vector<int>{2});
  // The loop inside a hole: the hole is not inside the loop.
  EXPECT_EQ(kinds(validate(road({big, kSquare}))), std::multiset<std::string>{"hole_outside"});
}

TEST(Validate, HoleCrossingTheLoop) {
  const Validation v = validate(road({kSquare, {{5, 5}, {15, 5}, {15, 6}, {5, 6}}}));
  ASSERT_FALSE(v.valid);
  EXPECT_EQ(kinds(v), (std::multiset<std::string>{"hole_crosses_loop", "hole_crosses_loop"}));
  EXPECT_EQ(v.problems[0].rings, (std::vector<int>{0, 1}));
  EXPECT_EQ(v.problems[0].indices[0], 1);  // the loop's right edge
}

TEST(Validate, HoleSharingAnEdgeWithTheLoop) {
  const Validation v = validate(road({kSquare, {{2, 0}, {6, 0}, {4, 4}}}));
  EXPECT_EQ(kinds(v), std::multiset<std::string>{"hole_crosses_loop"});
}

TEST(Validate, HoleTouchingLoopAtOnePointIsValid) {
  EXPECT_TRUE(validate(road({kSquare, {{5, 0}, {7, 4}, {3, 4}}})).valid);
  // Vertex on vertex.
  EXPECT_TRUE(validate(road({kSquare, {{0, 0}, {4, 2}, {2, 4}}})).valid);
}

TEST(Validate, HoleThroughTheLoopAtAVertexCrosses) {
  // The hole's vertex (10, 5) lies on the loop's edge and the hole continues outside.
  const Validation v = validate(road({kSquare, {{8, 4}, {10, 5}, {12, 4}, {10, 8}}}));
  EXPECT_FALSE(v.valid);
  EXPECT_GE(kinds(v).count("hole_crosses_loop"), 1u);
}

TEST(Validate, HoleTouchingLoopTwiceDisconnectsTheInterior) {
  // A diamond hole touching the left and right sides cuts the square in two.
  const Validation v = validate(road({kSquare, {{0, 5}, {5, 3}, {10, 5}, {5, 7}}}));
  EXPECT_EQ(kinds(v), std::multiset<std::string>{"disconnected_interior"});
}

TEST(Validate, ChainOfTouchingHolesDisconnects) {
  const Ring h1{{0, 5}, {3, 4}, {5, 5}, {3, 6}}, h2{{5, 5}, {7, 4}, {10, 5}, {7, 6}};
  EXPECT_EQ(kinds(validate(road({kSquare, h1, h2}))),
            std::multiset<std::string>{"disconnected_interior"});
  // Only one of them touching the loop: still connected.
  const Ring h3{{5, 5}, {7, 4}, {9, 5}, {7, 6}};
  EXPECT_TRUE(validate(road({kSquare, h1, h3})).valid);
}

TEST(Validate, HolesCrossingEachOther) {
  const Ring h1{{2, 2}, {6, 2}, {6, 6}, {2, 6}}, h2{{4, 4}, {8, 4}, {8, 8}, {4, 8}};
  const Validation v = validate(road({kSquare, h1, h2}));
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(kinds(v).count("holes_intersect"), v.problems.size());
  EXPECT_EQ(v.problems[0].rings, (std::vector<int>{1, 2}));
}

TEST(Validate, EveryProblemIsReported) {
  // Two separate crossings in one ring and a duplicate elsewhere.
  const Validation v = validate(road(
      {{{0, 0}, {4, 4}, {4, 0}, {0, 4}, {0, 10}, {10, 10}, {10, 6}, {6, 10}, {6, 6}, {0, 10}}}));
  EXPECT_EQ(kinds(v).count("duplicate_vertex"), 1u);
  EXPECT_GE(kinds(v).count("self_intersection"), 2u);
}

// ---- brute-force oracle on integer grids -------------------------------------------------

using I = long long;
int sgn(I v) {
  return (v > 0) - (v < 0);
}
int orientI(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  return sgn(static_cast<I>(b.x - a.x) * static_cast<I>(c.y - a.y) -
             static_cast<I>(b.y - a.y) * static_cast<I>(c.x - a.x));
}
bool onSegment(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
  return orientI(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}
bool segmentsMeet(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 d) {
  const int o1 = orientI(a, b, c), o2 = orientI(a, b, d), o3 = orientI(c, d, a),
            o4 = orientI(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return onSegment(a, b, c) || onSegment(a, b, d) || onSegment(c, d, a) || onSegment(c, d, b);
}
/// A ring is valid iff its vertices are distinct, >= 3, and edges meet only as neighbours at
/// their shared vertex.
bool oracleRingValid(const Ring& r) {
  const std::size_t n = r.size();
  std::set<std::pair<double, double>> seen;
  for (const auto& p : r) seen.insert({p.x, p.y});
  if (seen.size() != n || n < 3) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const glm::dvec2 a = r[i], b = r[(i + 1) % n], c = r[j], d = r[(j + 1) % n];
      const bool adjacent = (i + 1) % n == j || (j + 1) % n == i;
      if (!adjacent) {
        if (segmentsMeet(a, b, c, d)) return false;
      } else {
        // Neighbours overlap when the far end of one lies on the other.
        const glm::dvec2 shared = (i + 1) % n == j ? b : a;
        const glm::dvec2 p = shared == a ? b : a, q = shared == c ? d : c;
        if (onSegment(shared, p, q) || onSegment(shared, q, p)) return false;
      }
    }
  return true;
}

TEST(ValidateOracle, RandomRingsOnSmallGridsAgreeWithBruteForce) {
  std::mt19937 rng(12345);
  int validCount = 0, total = 0;
  for (int grid : {3, 4, 6, 10}) {
    std::uniform_int_distribution<int> coord(0, grid - 1);
    for (int trial = 0; trial < 1500; ++trial) {
      std::uniform_int_distribution<int> size(3, 9);
      Ring r(static_cast<std::size_t>(size(rng)));
      for (auto& p : r) p = {coord(rng), coord(rng)};
      const bool expected = oracleRingValid(r);
      const Validation v = validate(Road{{r}});
      ++total;
      validCount += expected;
      ASSERT_EQ(v.valid, expected) << "trial " << trial << " grid " << grid;
      if (!expected) {
        ASSERT_FALSE(v.problems.empty());
      }
    }
  }
  // The generator must produce both verdicts, or the test checks nothing.
  EXPECT_GT(validCount, total / 50);
  EXPECT_LT(validCount, total);
}

TEST(ValidateOracle, ProblemsLocatedExactly) {
  // Every reported self-intersection names two edges that really meet at the point.
  std::mt19937 rng(777);
  std::uniform_int_distribution<int> coord(0, 7);
  for (int trial = 0; trial < 2000; ++trial) {
    Ring r(8);
    for (auto& p : r) p = {coord(rng), coord(rng)};
    const Validation v = validate(Road{{r}});
    for (const Problem& p : v.problems) {
      if (p.kind != ProblemKind::SelfIntersection) continue;
      const std::size_t n = r.size(), i = p.indices[0], j = p.indices[1];
      EXPECT_TRUE(segmentsMeet(r[i], r[(i + 1) % n], r[j], r[(j + 1) % n]));
    }
  }
}

TEST(ValidateOracle, LargeStarIsValidAndAJitteredSpikeIsFound) {
  Ring star;
  const int n = 200000;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(0.7, 1.3);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const double rad = 1000.0 * jitter(rng);
    star.push_back({rad * std::cos(a), rad * std::sin(a)});
  }
  EXPECT_TRUE(validate(Road{{star}}).valid);
  // Push one vertex across the centre: its two edges now cross many others.
  star[n / 2] = {1500.0, 0.5};
  const Validation v = validate(Road{{star}});
  EXPECT_FALSE(v.valid);
  EXPECT_GE(v.problems.size(), 2u);
}

// ---- GEOS as a peer oracle for roads with holes ------------------------------------------

std::string wktRing(const Ring& r) {
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i <= r.size(); ++i)
    s << (i ? ", " : "") << r[i % r.size()].x << " " << r[i % r.size()].y;
  s << ")";
  return s.str();
}

TEST(ValidateOracle, RoadsWithHolesAgreeWithGeos) {
  if (std::system("/usr/bin/python3 -c 'import shapely' 2>/dev/null") != 0)
    GTEST_SKIP() << "python3-shapely is not installed";
  std::mt19937 rng(99);
  std::vector<Road> roads;
  std::uniform_int_distribution<int> coord(0, 12), size(3, 5), holes(1, 2);
  while (roads.size() < 3000) {
    Road rd{{{{0, 0}, {12, 0}, {12, 12}, {0, 12}}}};
    const int h = holes(rng);
    for (int k = 0; k < h; ++k) {
      Ring hole(static_cast<std::size_t>(size(rng)));
      for (auto& p : hole) p = {coord(rng), coord(rng)};
      rd.rings.push_back(hole);
    }
    // GEOS tolerates repeated points; we refuse them. Compare only where both agree on that.
    bool repeated = false;
    for (const Ring& r : rd.rings) {
      std::set<std::pair<double, double>> seen;
      for (const auto& p : r) repeated |= !seen.insert({p.x, p.y}).second;
    }
    if (!repeated) roads.push_back(rd);
  }
  const std::string in = ::testing::TempDir() + "roadloop_geos_in.txt";
  const std::string out = ::testing::TempDir() + "roadloop_geos_out.txt";
  {
    std::ofstream f(in);
    for (const Road& rd : roads) {
      f << "POLYGON (";
      for (std::size_t k = 0; k < rd.rings.size(); ++k)
        f << (k ? ", " : "") << wktRing(rd.rings[k]);
      f << ")\n";
    }
  }
  const std::string cmd =
      "/usr/bin/python3 -c \"import sys; from shapely import wkt\n"
      "for line in open(sys.argv[1]): print(int(wkt.loads(line).is_valid))\" " +
      in + " > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream f(out);
  int agree = 0, valid = 0;
  for (std::size_t i = 0; i < roads.size(); ++i) {
    int geos = -1;
    ASSERT_TRUE(f >> geos);
    const Validation v = validate(roads[i]);
    valid += geos;
    if (v.valid == (geos == 1)) {
      ++agree;
    } else {
      ADD_FAILURE() << "road " << i << ": ours " << v.valid << ", GEOS " << geos << ": "
                    << (v.problems.empty() ? "" : v.problems[0].message);
      if (agree + 20 < static_cast<int>(i)) break;
    }
  }
  EXPECT_EQ(agree, static_cast<int>(roads.size()));
  EXPECT_GT(valid, 100);
}

}  // namespace
}  // namespace roadloop::geometry
