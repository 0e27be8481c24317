// Known traps of the libraries under the geometry: CGAL preconditions (repeated and NaN points,
// orientation of a non-simple polygon, a triangulation of dimension < 2) and OpenSubdiv given
// too-short rings or out-of-range indices. Each must give a defined answer or a documented
// exception, never a crash, an assertion or undefined behaviour (the asan preset checks UB).
#include "roadloop/geometry/compare.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace {

using namespace roadloop::geometry;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Ring square(double lo, double hi) {
  return {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
}

bool has(const Validation& v, ProblemKind kind) {
  return std::any_of(v.problems.begin(), v.problems.end(),
                     [&](const Problem& p) { return p.kind == kind; });
}

bool defined(Orientation o) {
  return o == Orientation::CounterClockwise || o == Orientation::Clockwise ||
         o == Orientation::Degenerate;
}

TEST(Traps, ValidateRepeatedPoints) {
  const Validation consecutive = validate({{{{0, 0}, {0, 0}, {4, 0}, {4, 4}}}});
  EXPECT_FALSE(consecutive.valid);
  EXPECT_TRUE(has(consecutive, ProblemKind::DuplicateVertex));

  const Validation closing = validate({{{{0, 0}, {4, 0}, {4, 4}, {0, 0}}}});  // first repeated
  EXPECT_FALSE(closing.valid);
  EXPECT_TRUE(has(closing, ProblemKind::DuplicateVertex));

  const Validation pinched = validate({{{{0, 0}, {4, 0}, {2, 2}, {4, 4}, {0, 4}, {2, 2}}}});
  EXPECT_FALSE(pinched.valid);

  const Validation allSame = validate({{{{1, 1}, {1, 1}, {1, 1}, {1, 1}}}});
  EXPECT_FALSE(allSame.valid);
  EXPECT_TRUE(has(allSame, ProblemKind::TooFewVertices));
  EXPECT_TRUE(defined(allSame.orientation));

  Road hole{{square(0, 8), {{2, 2}, {2, 2}, {4, 2}, {4, 4}}}};
  const Validation holeRepeat = validate(hole);
  EXPECT_FALSE(holeRepeat.valid);
  EXPECT_TRUE(has(holeRepeat, ProblemKind::DuplicateVertex));
}

TEST(Traps, ValidateNaNAndInfinitePoints) {
  for (const double bad : {kNaN, -kNaN, kInf, -kInf}) {
    const Validation v = validate({{{{0, 0}, {4, 0}, {bad, 4}, {0, 4}}}});
    EXPECT_FALSE(v.valid);
    ASSERT_TRUE(has(v, ProblemKind::NonFinite));
    const auto it = std::find_if(v.problems.begin(), v.problems.end(),
                                 [](const Problem& p) { return p.kind == ProblemKind::NonFinite; });
    ASSERT_EQ(it->indices.size(), 1u);
    EXPECT_EQ(it->indices[0], 2);
    EXPECT_TRUE(defined(v.orientation));
  }
  const Validation allNaN = validate({{{{kNaN, kNaN}, {kNaN, kNaN}, {kNaN, kNaN}}}});
  EXPECT_FALSE(allNaN.valid);
  EXPECT_TRUE(has(allNaN, ProblemKind::NonFinite));

  const Validation nanHole = validate({{square(0, 8), {{2, 2}, {kNaN, 2}, {4, 4}}}});
  EXPECT_FALSE(nanHole.valid);
  EXPECT_TRUE(has(nanHole, ProblemKind::NonFinite));

  // With maxProblems the verdict stays exact.
  const Validation capped = validate({{{{kNaN, 0}, {kNaN, 0}, {0, 0}, {0, 0}}}}, {1});
  EXPECT_FALSE(capped.valid);
  EXPECT_EQ(capped.problems.size(), 1u);
}

TEST(Traps, OrientationOfNonSimplePolygonsIsDefined) {
  const Ring bowtie{{0, 0}, {4, 4}, {4, 0}, {0, 4}};  // signed area exactly 0
  EXPECT_EQ(orientation(bowtie), Orientation::Degenerate);
  const Ring figureEight{{-60, -30}, {0, 0},   {60, 30},  {90, 0},
                         {60, -30},  {0, 0.5}, {-60, 30}, {-90, 0}};
  const Ring spike{{0, 0}, {8, 0}, {4, 4}, {4, 8}, {4, 4}};
  const Ring collinear{{0, 0}, {1, 0}, {2, 0}};
  const Ring withNaN{{0, 0}, {kNaN, 0}, {1, 1}};
  const Ring doubleLoop{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}, {4, 0}, {4, 4}, {0, 4}};
  for (const Ring& r : {bowtie, figureEight, spike, collinear, withNaN, doubleLoop, Ring{}}) {
    EXPECT_TRUE(defined(orientation(r)));
    const Validation v = validate({{r}});
    EXPECT_FALSE(v.valid);
    EXPECT_TRUE(defined(v.orientation));
  }
  EXPECT_EQ(orientation(collinear), Orientation::Degenerate);
  EXPECT_EQ(orientation(Ring{}), Orientation::Degenerate);
}

TEST(Traps, TriangulateBelowDimensionTwoGivesNoTriangles) {
  const Road cases[] = {
      {},                                                      // no ring
      {{Ring{}}},                                              // an empty ring
      {{{{3, 3}}}},                                            // one point
      {{{{0, 0}, {5, 5}}}},                                    // two points
      {{{{2, 2}, {2, 2}, {2, 2}, {2, 2}}}},                    // all equal
      {{{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {1, 1}}}},            // all collinear, with a repeat
      {{{{0, 0}, {1e15, 0}, {-1e15, 0}}}},                     // collinear, huge
      {{{{0, 0}, {1, 0}, {2, 0}}, {{3, 0}, {4, 0}, {5, 0}}}},  // collinear loop and hole
  };
  for (const Road& road : cases) {
    const Triangulation t = triangulate(road);
    EXPECT_TRUE(t.triangles.empty()) << road.vertexCount() << " vertices";
    EXPECT_EQ(t.area, 0.0);
  }
}

TEST(Traps, TriangulateTinyAndHugeStillCoverTheArea) {
  const Triangulation huge = triangulate({{square(-1e15, 1e15)}});
  EXPECT_EQ(huge.triangles.size(), 2u);
  EXPECT_DOUBLE_EQ(huge.area, 4e30);
  const Triangulation ring = triangulate({{square(-1e15, 1e15), square(-1, 1)}});
  EXPECT_EQ(ring.triangles.size(), 8u);
}

TEST(Traps, PreviewOfShortRingsThrowsInvalidArgument) {
  const Road shortRoads[] = {
      {{Ring{}}},
      {{{{0, 0}}}},
      {{{{0, 0}, {1, 0}}}},
      {{square(0, 8), {{1, 1}, {2, 2}}}},  // a two-point hole
      {{square(0, 8), Ring{}}},
  };
  for (const Road& road : shortRoads) {
    EXPECT_THROW(preview(road), std::invalid_argument);
    PreviewEvaluator evaluator({2});
    Preview out;
    EXPECT_THROW(evaluator.evaluate(road, out), std::invalid_argument);
  }
  EXPECT_NO_THROW(preview(Road{}));  // no ring at all: nothing to smooth
  for (const int level :
       {-1, 7, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()}) {
    EXPECT_THROW(preview({{square(0, 8)}}, {level}), std::invalid_argument);
    EXPECT_THROW(PreviewEvaluator{{level}}, std::invalid_argument);
  }
}

TEST(Traps, PreviewOutOfRangeIndicesAreRefusedNotPassedToOpenSubdiv) {
  const Road road{{square(0, 8), square(2, 4)}};
  const PreviewEvaluator evaluator({2});
  Preview out;
  evaluator.evaluate(road, out);
  const Preview before = out;
  for (const auto& [ring, vertex] : {std::pair{-1, 0}, std::pair{2, 0}, std::pair{0, -1},
                                     std::pair{0, 4}, std::pair{1, 1 << 30}}) {
    EXPECT_THROW(evaluator.updateVertex(road, ring, vertex, out), std::invalid_argument)
        << ring << ", " << vertex;
    EXPECT_EQ(out, before);
  }
  Preview wrongShape = out;
  wrongShape.rings[1].pop_back();
  EXPECT_THROW(evaluator.updateVertex(road, 1, 0, wrongShape), std::invalid_argument);
  Preview wrongLevel = preview(road, {3});
  EXPECT_THROW(evaluator.updateVertex(road, 0, 0, wrongLevel), std::invalid_argument);
}

TEST(Traps, CompareRefusesMismatchedRings) {
  const Road road{{square(0, 8)}};
  const Preview p = preview(road, {1});
  EXPECT_THROW(compare(Road{{square(0, 8), square(2, 4)}}, p), std::invalid_argument);
  Preview empty = p;
  empty.rings[0].clear();
  EXPECT_THROW(compare(road, empty), std::invalid_argument);
}

TEST(Traps, PreviewAndLocatorOfNaNDoNotCrash) {
  const Road road{{{{0, 0}, {kNaN, 0}, {4, 4}, {0, 4}}}};
  const Preview p = preview(road, {1});  // no validity needed: garbage in, garbage out
  EXPECT_EQ(p.rings[0].size(), 8u);
  const RoadLocator locator(road);
  EXPECT_EQ(locator.cellCount(), 0u);
  EXPECT_FALSE(locator.onRoad({1, 1}));
  EXPECT_FALSE(onRoad(road, {1, 1}));
  EXPECT_FALSE(RoadLocator({{square(0, 8)}}).onRoad({kNaN, 1}));
}

}  // namespace
