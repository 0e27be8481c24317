// LiveRoad against the from-scratch functions: after every move its validation must equal
// validate() of the moved road, its fill cover the same triangles as triangulate(), its
// preview equal preview(). Random drags on jittered roads with holes exercise both the
// incremental path and the fall-backs; hand-made moves hit the cases the fast path must not
// get wrong (a hole swept over without any crossing, a touch, a fold, an orientation flip).
// Random corner edits, moves and their undo and redo check setSharpness the same way, against a
// road of corners kept apart from LiveRoad's.
#include "roadloop/geometry/live.hpp"
#include "../../geometry/src/live_fill.hpp"
#include "support/figures.hpp"
#include "support/previews.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace {

using roadloop::geometry::Corner;
using roadloop::geometry::LiveOptions;
using roadloop::geometry::LiveResults;
using roadloop::geometry::LiveRoad;
using roadloop::geometry::LiveUpdate;
using roadloop::geometry::Orientation;
using roadloop::geometry::Preview;
using roadloop::geometry::ProblemKind;
using roadloop::geometry::Ring;
using roadloop::geometry::Road;
using roadloop::geometry::Triangulation;
using Tri = std::array<glm::dvec2, 3>;

bool lexLess(const glm::dvec2& a, const glm::dvec2& b) {
  return a.x < b.x || (a.x == b.x && a.y < b.y);
}

/// The triangles as coordinates, each rotated to start at its smallest corner, sorted.
std::vector<Tri> canonical(const Triangulation& t) {
  std::vector<Tri> out;
  for (const auto& ids : t.triangles) {
    Tri tri{t.vertices[ids[0]], t.vertices[ids[1]], t.vertices[ids[2]]};
    const auto m = std::min_element(tri.begin(), tri.end(), lexLess) - tri.begin();
    std::rotate(tri.begin(), tri.begin() + m, tri.end());
    out.push_back(tri);
  }
  std::sort(out.begin(), out.end(), [](const Tri& a, const Tri& b) {
    return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), lexLess);
  });
  return out;
}

/// A jittered circle of n points, counter-clockwise or clockwise.
Ring circle(glm::dvec2 centre, double radius, int n, bool ccw, std::mt19937& rng) {
  std::uniform_real_distribution<double> jitter(0.93, 1.07);
  Ring r;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n * (ccw ? 1.0 : -1.0);
    const double s = radius * jitter(rng);
    r.push_back(centre + s * glm::dvec2(std::cos(a), std::sin(a)));
  }
  return r;
}

/// The preview `out` keeps, in doubles: its float preview widened (exactly) with
/// LiveOptions::previewInFloat, else its preview.
Preview keptPreview(const LiveResults& out, bool inFloat) {
  if (!inFloat) return out.preview;
  Preview p;
  p.level = out.floatPreview.level;
  for (const auto& ring : out.floatPreview.rings) p.rings.emplace_back(ring.begin(), ring.end());
  return p;
}

/// What a LiveRoad keeps of the fresh preview `p`: itself, or (previewInFloat) its points
/// rounded to float, widened back.
Preview asKept(const Preview& p, bool inFloat) {
  if (!inFloat) return p;
  LiveResults rounded;
  rounded.floatPreview = roadloop::test::inFloat(p);
  return keptPreview(rounded, true);
}

/// Checks the live results against the from-scratch functions on the live road.
/// `exactFill`: compare the triangles themselves (no four cocircular points), else the area.
void expectSameAsFresh(const LiveRoad& live, const LiveResults& out, bool exactFill) {
  const Road& road = live.road();
  const auto v = roadloop::geometry::validate(road);
  ASSERT_EQ(out.validation.valid, v.valid);
  ASSERT_EQ(out.validation.problems, v.problems);
  EXPECT_EQ(out.validation.vertices, v.vertices);
  EXPECT_TRUE(roadloop::test::figuresAgree(road, out.validation, v));
  EXPECT_EQ(out.validation.orientation, v.orientation);

  const Triangulation fresh = roadloop::geometry::triangulate(road);
  if (v.valid) {
    // Without LiveOptions::fillVertices the fill lists none: its triangles index the road's.
    Triangulation fill = out.triangulation;
    if (!live.options().fillVertices) {
      ASSERT_TRUE(fill.vertices.empty());
      for (const Ring& ring : road.rings)
        fill.vertices.insert(fill.vertices.end(), ring.begin(), ring.end());
    }
    if (exactFill) {
      ASSERT_EQ(canonical(fill), canonical(fresh));
    } else {
      EXPECT_EQ(out.triangulation.triangles.size(), fresh.triangles.size());
    }
    EXPECT_NEAR(out.triangulation.area, v.area, 1e-9 * std::abs(v.area));
    // The preview in doubles or in floats, never both.
    const bool inFloat = live.options().previewInFloat;
    EXPECT_TRUE(inFloat ? out.preview.rings.empty() : out.floatPreview.rings.empty());
    if (!live.options().preview) {
      EXPECT_TRUE(out.preview.rings.empty());
      EXPECT_TRUE(out.floatPreview.rings.empty());
      return;
    }
    const auto p = roadloop::geometry::preview(road, {live.options().previewLevel});
    if (inFloat) {
      // The same stencils on the same points, rounded once: bit for bit.
      EXPECT_EQ(out.floatPreview, roadloop::test::inFloat(p));
      return;
    }
    ASSERT_EQ(out.preview.rings.size(), p.rings.size());
    for (std::size_t k = 0; k < p.rings.size(); ++k) {
      ASSERT_EQ(out.preview.rings[k].size(), p.rings[k].size());
      for (std::size_t j = 0; j < p.rings[k].size(); ++j) {
        EXPECT_NEAR(out.preview.rings[k][j].x, p.rings[k][j].x, 1e-9);
        EXPECT_NEAR(out.preview.rings[k][j].y, p.rings[k][j].y, 1e-9);
      }
    }
  } else {
    EXPECT_TRUE(out.preview.rings.empty());
    EXPECT_TRUE(out.floatPreview.rings.empty());
    EXPECT_EQ(out.triangulation.triangles.size(), fresh.triangles.size());
  }
}

TEST(LiveRoad, ResetEqualsFreshFunctions) {
  std::mt19937 rng(7);
  Road road{{circle({0, 0}, 100, 60, true, rng), circle({-40, 0}, 15, 12, false, rng),
             circle({40, 0}, 15, 12, false, rng)}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  ASSERT_TRUE(out.validation.valid);
  EXPECT_EQ(live.road(), road);
  expectSameAsFresh(live, out, true);
}

}  // namespace

/// The random edit tests run with LiveOptions' defaults and with the viewer's options (the
/// preview kept in floats, the fill listing no vertices of its own).
/// (Outside the anonymous namespace: the tests deriving from it are not all inside it.)
class LiveRoadEdits : public ::testing::TestWithParam<bool> {};

namespace {

INSTANTIATE_TEST_SUITE_P(DefaultOrViewerOptions, LiveRoadEdits, ::testing::Bool(),
                         [](const auto& test) {
                           return test.param ? "ViewersOptions" : "Defaults";
                         });

TEST_P(LiveRoadEdits, RandomDragsMatchFreshFunctions) {
  std::mt19937 rng(42);
  Road road{{circle({0, 0}, 100, 80, true, rng), circle({-45, 0}, 18, 10, false, rng),
             circle({45, 10}, 14, 9, true, rng), circle({0, -50}, 10, 7, false, rng)}};
  LiveRoad live;
  LiveResults out;
  LiveOptions options;
  options.previewLevel = 2;
  options.previewInFloat = GetParam();
  options.fillVertices = !GetParam();
  live.reset(road, options, out);
  ASSERT_TRUE(out.validation.valid);

  std::uniform_int_distribution<int> pickRing(0, 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int incremental = 0, invalidSeen = 0, listed = 0;
  struct Undo {
    int ring, index;
    glm::dvec2 from;
  };
  std::vector<Undo> sinceValid;  // the moves since the road was last valid
  for (int step = 0; step < 2000; ++step) {
    int ring = pickRing(rng);
    const Ring& r = live.road().rings[static_cast<std::size_t>(ring)];
    int index = std::uniform_int_distribution<int>(0, static_cast<int>(r.size()) - 1)(rng);
    // Steps of up to about an edge's length, now and then a long jump.
    const double reach = unit(rng) < 0.1 ? 60.0 : 5.0 * unit(rng);
    const double angle = 2.0 * std::numbers::pi * unit(rng);
    glm::dvec2 p =
        r[static_cast<std::size_t>(index)] + reach * glm::dvec2(std::cos(angle), std::sin(angle));
    if (out.validation.valid) sinceValid.clear();
    // Mostly, as a user would, take back a move that broke the road.
    if (!sinceValid.empty() && unit(rng) < 0.8) {
      ring = sinceValid.back().ring;
      index = sinceValid.back().index;
      p = sinceValid.back().from;
      sinceValid.pop_back();
    } else {
      sinceValid.push_back(
          {ring, index,
           live.road().rings[static_cast<std::size_t>(ring)][static_cast<std::size_t>(index)]});
    }
    const std::vector<std::array<std::uint32_t, 3>> before = out.triangulation.triangles;
    const LiveUpdate update = live.moveVertex(ring, index, p, out);
    if (update == LiveUpdate::Incremental) ++incremental;
    if (!out.validation.valid) ++invalidSeen;
    // Where the move says which triangles it rewrote, every other one kept its place.
    if (const auto* changed = live.changedTriangles()) {
      ++listed;
      ASSERT_EQ(update, LiveUpdate::Incremental);
      ASSERT_EQ(out.triangulation.triangles.size(), before.size());
      std::vector<char> rewritten(before.size(), 0);
      for (const std::uint32_t t : *changed) {
        ASSERT_LT(t, before.size());
        rewritten[t] = 1;
      }
      for (std::size_t t = 0; t < before.size(); ++t)
        if (!rewritten[t]) {
          ASSERT_EQ(out.triangulation.triangles[t], before[t]) << t;
        }
      EXPECT_LE(changed->size(), 64u);  // a local change
    }
    ASSERT_EQ(live.road().rings[static_cast<std::size_t>(ring)][static_cast<std::size_t>(index)],
              p);
    SCOPED_TRACE("step " + std::to_string(step));
    expectSameAsFresh(live, out, true);
    if (HasFatalFailure()) return;
  }
  // Both paths ran many times.
  std::printf("incremental %d of 2000 (%d with the changed triangles named), invalid after %d\n",
              incremental, listed, invalidSeen);
  EXPECT_GT(incremental, 1000);
  EXPECT_GT(listed, incremental * 9 / 10);
  EXPECT_GT(invalidSeen, 100);
}

TEST(LiveRoad, DragsAlongAValidRoadStayIncremental) {
  std::mt19937 rng(3);
  Road road{{circle({0, 0}, 100, 200, true, rng), circle({0, 0}, 40, 50, false, rng)}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  ASSERT_TRUE(out.validation.valid);
  // A mouse drag: one vertex in small steps outwards and back.
  for (int step = 0; step < 40; ++step) {
    const glm::dvec2 p0 = live.road().rings[0][17];
    const glm::dvec2 p = p0 * (step < 20 ? 1.004 : 1.0 / 1.004);
    EXPECT_EQ(live.moveVertex(0, 17, p, out), LiveUpdate::Incremental);
  }
  expectSameAsFresh(live, out, true);
}

TEST(LiveRoad, SweepingOverAWholeHoleWithoutCrossingMakesItOutside) {
  // The loop's top vertex jumps to just above the bottom: its two new edges cross nothing, but
  // the small hole below the old top is now outside the loop.
  Road road{{{{0, 0}, {10, 0}, {10, 10}, {5, 10}, {0, 10}}, {{4.9, 7.9}, {5.1, 7.9}, {5.0, 8.1}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  ASSERT_TRUE(out.validation.valid);
  live.moveVertex(0, 3, {5, 2}, out);
  EXPECT_FALSE(out.validation.valid);
  ASSERT_FALSE(out.validation.problems.empty());
  EXPECT_EQ(out.validation.problems[0].kind, ProblemKind::HoleOutside);
  expectSameAsFresh(live, out, false);
  // And back: valid again, filled again.
  live.moveVertex(0, 3, {5, 10}, out);
  EXPECT_TRUE(out.validation.valid);
  expectSameAsFresh(live, out, false);
}

TEST(LiveRoad, AHoleDraggedOutOfTheLoopCrossesIt) {
  Road road{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{4, 4}, {4, 6}, {6, 6}, {6, 4}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  live.moveVertex(1, 2, {12, 6}, out);
  EXPECT_FALSE(out.validation.valid);
  expectSameAsFresh(live, out, false);
}

TEST(LiveRoad, FlippingATriangleReportsTheNewOrientation) {
  Road road{{{{0, 0}, {10, 0}, {5, 10}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  EXPECT_EQ(out.validation.orientation, Orientation::CounterClockwise);
  live.moveVertex(0, 2, {5, -10}, out);
  EXPECT_TRUE(out.validation.valid);
  EXPECT_EQ(out.validation.orientation, Orientation::Clockwise);
  expectSameAsFresh(live, out, false);
  EXPECT_NEAR(out.triangulation.area, 50.0, 1e-12);
}

TEST(LiveRoad, TouchesFoldsAndRepeatsAreProblems) {
  const Road square{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 3}, {3, 7}, {7, 7}, {7, 3}}}};
  struct Case {
    const char* name;
    int ring, index;
    glm::dvec2 p;
  };
  const Case cases[] = {
      {"onto the next vertex", 0, 1, {10, 10}},
      {"onto a hole's edge", 0, 2, {5, 7}},
      {"folding back onto the previous edge", 0, 1, {5, 0}},
      {"folding beyond the previous vertex", 0, 1, {-5, 0}},
      {"crossing the opposite edge", 0, 2, {-1, 5}},
      {"onto the vertex after next", 0, 1, {0, 10}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    LiveRoad live;
    LiveResults out;
    live.reset(square, {}, out);
    ASSERT_TRUE(out.validation.valid);
    live.moveVertex(c.ring, c.index, c.p, out);
    EXPECT_FALSE(out.validation.valid);
    expectSameAsFresh(live, out, false);
  }
}

TEST(LiveRoad, AHoleTouchingTheLoopAtOnePointIsValid) {
  // OGC: a hole may touch the loop at a point. The fast path leaves touches to validate().
  const Road square{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 3}, {3, 7}, {7, 7}, {7, 3}}}};
  {
    // The loop's corner onto a hole's corner: one shared point.
    LiveRoad live;
    LiveResults out;
    live.reset(square, {}, out);
    live.moveVertex(0, 2, {7, 7}, out);
    EXPECT_TRUE(out.validation.valid);
    expectSameAsFresh(live, out, false);
    live.moveVertex(1, 2, {6, 6}, out);  // the hole's copy moves away
    EXPECT_TRUE(out.validation.valid);
    expectSameAsFresh(live, out, false);
  }
  for (const glm::dvec2 p : {glm::dvec2(0, 3), glm::dvec2(0, 0)}) {
    LiveRoad live;
    LiveResults out;
    live.reset(square, {}, out);
    live.moveVertex(1, 0, p, out);
    EXPECT_TRUE(out.validation.valid);
    expectSameAsFresh(live, out, false);
    // Moving it away again is a valid road throughout.
    live.moveVertex(1, 0, {2, 2}, out);
    EXPECT_TRUE(out.validation.valid);
    expectSameAsFresh(live, out, false);
  }
}

TEST(LiveRoad, ACollinearVertexStaysValid) {
  // A vertex moved onto the line of its neighbours (a straight angle) is valid.
  Road road{{{{0, 0}, {5, 1}, {10, 0}, {10, 10}, {0, 10}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  EXPECT_EQ(live.moveVertex(0, 1, {5, 0}, out), LiveUpdate::Incremental);
  EXPECT_TRUE(out.validation.valid);
  expectSameAsFresh(live, out, false);
  EXPECT_NEAR(out.triangulation.area, 100.0, 1e-12);
}

TEST(LiveRoad, TheFillSurvivesItsOtherPointsBeingCollinear) {
  // Removing the apex leaves only collinear points in the triangulation.
  Road road{{{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {1.5, 2}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  live.moveVertex(0, 4, {1.5, 3}, out);
  EXPECT_TRUE(out.validation.valid);
  EXPECT_NEAR(out.triangulation.area, 4.5, 1e-12);
  expectSameAsFresh(live, out, false);
}

TEST(LiveRoad, BadMovesChangeNothing) {
  Road road{{{{0, 0}, {10, 0}, {5, 10}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  EXPECT_EQ(live.moveVertex(1, 0, {1, 1}, out), LiveUpdate::Full);
  EXPECT_EQ(live.moveVertex(0, 3, {1, 1}, out), LiveUpdate::Full);
  EXPECT_EQ(live.moveVertex(0, -1, {1, 1}, out), LiveUpdate::Full);
  EXPECT_EQ(live.moveVertex(0, 0, {NAN, 1}, out), LiveUpdate::Full);
  EXPECT_EQ(live.moveVertex(0, 0, {INFINITY, 1}, out), LiveUpdate::Full);
  EXPECT_EQ(live.road(), road);
  expectSameAsFresh(live, out, false);
}

TEST(LiveRoad, AnInvalidStartIsRecomputedUntilValid) {
  // A bow tie: every move is a full update until the road is simple.
  Road road{{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  EXPECT_FALSE(out.validation.valid);
  EXPECT_FALSE(out.triangulation.triangles.empty());  // filled anyway, as the viewer shows it
  EXPECT_EQ(live.moveVertex(0, 1, {10, 10.5}, out), LiveUpdate::Full);
  EXPECT_FALSE(out.validation.valid);
  live.moveVertex(0, 1, {10, 0}, out);  // now a duplicate of vertex 2
  EXPECT_FALSE(out.validation.valid);
  expectSameAsFresh(live, out, false);
  live.moveVertex(0, 2, {10, 10}, out);  // a square
  EXPECT_TRUE(out.validation.valid);
  expectSameAsFresh(live, out, false);
  EXPECT_EQ(live.moveVertex(0, 0, {-1, -1}, out), LiveUpdate::Incremental);
  expectSameAsFresh(live, out, false);
}

TEST(LiveRoad, NewPreviewOptionsReevaluateThePreviewAlone) {
  std::mt19937 rng(9);
  Road road{{circle({0, 0}, 50, 40, true, rng), circle({0, 0}, 20, 12, false, rng)}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  const Triangulation fill = out.triangulation;
  LiveOptions options;
  options.previewLevel = 5;
  live.setOptions(options, out);
  EXPECT_EQ(out.triangulation, fill);
  EXPECT_EQ(out.preview, roadloop::geometry::preview(road, {5}));
  // Into floats and back: the preview alone, held once.
  options.previewInFloat = true;
  live.setOptions(options, out);
  EXPECT_EQ(out.triangulation, fill);
  EXPECT_TRUE(out.preview.rings.empty());
  EXPECT_EQ(out.floatPreview, roadloop::test::inFloat(roadloop::geometry::preview(road, {5})));
  options.previewInFloat = false;
  live.setOptions(options, out);
  EXPECT_TRUE(out.floatPreview.rings.empty());
  EXPECT_EQ(out.preview, roadloop::geometry::preview(road, {5}));
  options.preview = false;
  live.setOptions(options, out);
  EXPECT_TRUE(out.preview.rings.empty());
  // Still incremental afterwards, and still equal to the fresh functions.
  EXPECT_EQ(live.moveVertex(0, 4, road.rings[0][4] * 1.01, out), LiveUpdate::Incremental);
  expectSameAsFresh(live, out, true);
  options.preview = true;
  options.fill = false;
  live.setOptions(options, out);
  EXPECT_TRUE(out.triangulation.triangles.empty());
  EXPECT_EQ(out.preview, roadloop::geometry::preview(live.road(), {5}));
}

TEST(LiveRoad, WithoutFillOrPreviewOnlyValidates) {
  std::mt19937 rng(5);
  Road road{{circle({0, 0}, 10, 30, true, rng)}};
  LiveOptions options;
  options.fill = false;
  options.preview = false;
  LiveRoad live;
  LiveResults out;
  live.reset(road, options, out);
  EXPECT_TRUE(out.validation.valid);
  EXPECT_TRUE(out.triangulation.triangles.empty());
  EXPECT_TRUE(out.preview.rings.empty());
  EXPECT_EQ(live.moveVertex(0, 3, road.rings[0][3] * 1.01, out), LiveUpdate::Incremental);
  EXPECT_TRUE(out.triangulation.triangles.empty());
  EXPECT_TRUE(out.preview.rings.empty());
}

/// Whether two validations say the same (Validation has no ==).
void expectSameValidation(const roadloop::geometry::Validation& a,
                          const roadloop::geometry::Validation& b) {
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.problems, b.problems);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.perimeter, b.perimeter);
  EXPECT_EQ(a.orientation, b.orientation);
}

/// One edit of the random corner test: a vertex's position or its sharpness, before and after.
struct Edit {
  bool corner = false;
  int ring = 0, index = 0;
  glm::dvec2 from{0.0}, to{0.0};     // a move
  double before = 0.0, after = 0.0;  // a corner
};

TEST_P(LiveRoadEdits, RandomCornerEditsUndoAndRedoMatchFreshFunctions) {
  // Corners set, changed and removed at random vertices of a road with holes, between small
  // moves (now and then one that breaks the road), and undone and redone at random as the
  // viewer's undo does: after each, LiveRoad's road equals the road kept here and its results
  // equal the fresh functions', the preview bit for bit. A corner changes only the spans on
  // either side of its vertex.
  std::mt19937 rng(2024);
  Road road{{circle({0, 0}, 100, 70, true, rng), circle({-45, 0}, 18, 11, false, rng),
             circle({45, 10}, 14, 4, false, rng), circle({0, -50}, 10, 3, false, rng)}};
  LiveOptions options;
  options.previewLevel = 3;
  options.previewInFloat = GetParam();
  options.fillVertices = !GetParam();
  LiveRoad live;
  LiveResults out;
  live.reset(road, options, out);
  ASSERT_TRUE(out.validation.valid);

  std::map<std::pair<std::size_t, std::size_t>, double> corners;  // the oracle's corners
  const auto expected = [&] {
    Road r = road;
    for (const auto& [key, s] : corners) r.corners.push_back({key.first, key.second, s});
    return r;
  };
  const auto sharpnessAt = [&](int ring, int index) {
    const auto it = corners.find({static_cast<std::size_t>(ring), static_cast<std::size_t>(index)});
    return it == corners.end() ? 0.0 : it->second;
  };
  std::vector<Edit> history;
  std::size_t done = 0;  // history[0, done) applied; the rest can be redone
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> pickRing(0, 3);
  int cornerEdits = 0, cornerIncremental = 0, undos = 0, redos = 0, invalidSeen = 0;

  const auto apply = [&](const Edit& e, bool forwards) {
    const auto ring = static_cast<std::size_t>(e.ring), index = static_cast<std::size_t>(e.index);
    const Preview before = keptPreview(out, options.previewInFloat);
    const bool valid = out.validation.valid;
    if (!e.corner) {
      road.rings[ring][index] = forwards ? e.to : e.from;
      live.moveVertex(e.ring, e.index, road.rings[ring][index], out);
      return;
    }
    const double s = forwards ? e.after : e.before;
    if (s == 0.0)
      corners.erase({ring, index});
    else
      corners[{ring, index}] = s;
    const LiveUpdate how = live.setSharpness(e.ring, e.index, s, out);
    ++cornerEdits;
    if (how == LiveUpdate::Incremental) ++cornerIncremental;
    // On a valid road: incremental, and only spans index-1 and index changed.
    if (!valid) return;
    EXPECT_EQ(how, LiveUpdate::Incremental);
    const Preview after = keptPreview(out, options.previewInFloat);
    ASSERT_EQ(after.rings.size(), before.rings.size());
    const std::size_t n = road.rings[ring].size(), per = std::size_t{1} << options.previewLevel;
    for (std::size_t k = 0; k < before.rings.size(); ++k) {
      for (std::size_t j = 0; j < before.rings[k].size(); ++j) {
        const std::size_t span = j / per;
        if (k == ring && (span == index || span == (index + n - 1) % n)) continue;
        ASSERT_EQ(after.rings[k][j], before.rings[k][j])
            << "ring " << k << " point " << j << " (corner at " << index << ")";
      }
    }
  };

  for (int step = 0; step < 3000; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const double what = unit(rng);
    // As a user would, mostly take back what broke the road.
    const double undoChance = out.validation.valid ? 0.15 : 0.7;
    if (what < undoChance && done > 0) {
      apply(history[--done], false);
      ++undos;
    } else if (what < undoChance + 0.15 && done < history.size()) {
      apply(history[done++], true);
      ++redos;
    } else {
      Edit e;
      e.ring = pickRing(rng);
      const Ring& r = road.rings[static_cast<std::size_t>(e.ring)];
      e.index = std::uniform_int_distribution<int>(0, static_cast<int>(r.size()) - 1)(rng);
      e.corner = what < 0.8;
      if (e.corner) {
        e.before = sharpnessAt(e.ring, e.index);
        const double pick = unit(rng);
        e.after = pick < 0.3 ? 0.0 : pick < 0.5 ? 10.0 : 10.0 * unit(rng);
      } else {
        e.from = r[static_cast<std::size_t>(e.index)];
        const double reach = unit(rng) < 0.03 ? 60.0 : 2.0 * unit(rng);
        const double angle = 2.0 * std::numbers::pi * unit(rng);
        e.to = e.from + reach * glm::dvec2(std::cos(angle), std::sin(angle));
      }
      history.resize(done);
      history.push_back(e);
      apply(history[done++], true);
    }
    if (HasFatalFailure()) return;
    if (!out.validation.valid) ++invalidSeen;
    ASSERT_EQ(live.road(), expected());
    expectSameAsFresh(live, out, true);
    if (out.validation.valid) {
      ASSERT_EQ(keptPreview(out, options.previewInFloat),
                asKept(roadloop::geometry::preview(live.road(), {options.previewLevel}),
                       options.previewInFloat));
    }
    if (HasFatalFailure()) return;
  }
  std::printf("corner edits %d (%d incremental), undos %d, redos %d, invalid after %d\n",
              cornerEdits, cornerIncremental, undos, redos, invalidSeen);
  EXPECT_GT(cornerEdits, 1500);
  EXPECT_EQ(cornerIncremental, cornerEdits);
  EXPECT_GT(undos, 300);
  EXPECT_GT(redos, 40);
  EXPECT_GT(invalidSeen, 5);
  EXPECT_GT(live.road().corners.size(), 10u);
}

TEST(LiveRoad, SetSharpnessOnAnInvalidRoadOrWithoutPreviewKeepsTheRest) {
  // A bow tie: no preview; the corner is kept and shows once a move makes the road valid.
  Road road{{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  ASSERT_FALSE(out.validation.valid);
  const LiveResults before = out;
  EXPECT_EQ(live.setSharpness(0, 1, 10.0, out), LiveUpdate::Incremental);
  expectSameValidation(out.validation, before.validation);
  EXPECT_EQ(out.triangulation, before.triangulation);
  EXPECT_TRUE(out.preview.rings.empty());
  ASSERT_EQ(live.road().corners, (std::vector<Corner>{{0, 1, 10.0}}));
  live.moveVertex(0, 1, {10, 0}, out);
  live.moveVertex(0, 2, {10, 10}, out);  // a square, its corner at (10, 0)
  ASSERT_TRUE(out.validation.valid);
  expectSameAsFresh(live, out, false);
  EXPECT_EQ(out.preview.rings[0][std::size_t{1} << out.preview.level], glm::dvec2(10, 0));

  // Without a preview only the road's corners change.
  LiveOptions options;
  options.preview = false;
  live.reset(live.road(), options, out);
  const LiveResults square = out;
  EXPECT_EQ(live.setSharpness(0, 3, 2.5, out), LiveUpdate::Incremental);
  expectSameValidation(out.validation, square.validation);
  EXPECT_EQ(out.triangulation, square.triangulation);
  EXPECT_TRUE(out.preview.rings.empty());
  // Switched on, the preview has both corners.
  options.preview = true;
  live.setOptions(options, out);
  EXPECT_EQ(out.preview, roadloop::geometry::preview(live.road()));
  EXPECT_EQ(live.road().corners, (std::vector<Corner>{{0, 1, 10.0}, {0, 3, 2.5}}));
}

TEST(LiveRoad, BadSharpnessChangesNothing) {
  Road road{{{{0, 0}, {10, 0}, {5, 10}}}, {{0, 2, 4.0}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  const LiveResults before = out;
  EXPECT_EQ(live.setSharpness(1, 0, 1.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.setSharpness(0, 3, 1.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.setSharpness(0, -1, 1.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.setSharpness(0, 0, NAN, out), LiveUpdate::Full);
  EXPECT_EQ(live.setSharpness(0, 0, 10.5, out), LiveUpdate::Full);
  EXPECT_EQ(live.setSharpness(0, 0, -0.5, out), LiveUpdate::Full);
  EXPECT_EQ(live.setSharpness(0, 2, 4.0, out), LiveUpdate::Incremental);  // no change
  EXPECT_EQ(live.road(), road);
  EXPECT_EQ(out.preview, before.preview);
  // 0 removes the entry.
  EXPECT_EQ(live.setSharpness(0, 2, 0.0, out), LiveUpdate::Incremental);
  EXPECT_TRUE(live.road().corners.empty());
  EXPECT_EQ(out.preview, roadloop::geometry::preview(Road{road.rings}));
}

TEST(LiveRoad, APreviewRefusedForItsCornersReturnsWhenTheCornerIsMended) {
  // A sharpness above 10 breaks Road's invariant: no preview (preview() refuses it). Setting
  // that vertex's sharpness mends it: the preview is evaluated whole (Full), then one corner
  // changes incrementally again.
  Road road{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}}, {{0, 2, 12.0}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  ASSERT_TRUE(out.validation.valid);
  EXPECT_TRUE(out.preview.rings.empty());
  EXPECT_EQ(live.setSharpness(0, 1, 10.0, out), LiveUpdate::Incremental);  // still refused
  EXPECT_TRUE(out.preview.rings.empty());
  EXPECT_EQ(live.setSharpness(0, 2, 10.0, out), LiveUpdate::Full);
  EXPECT_EQ(out.preview, roadloop::geometry::preview(live.road()));
  EXPECT_EQ(live.setSharpness(0, 3, 1.5, out), LiveUpdate::Incremental);
  EXPECT_EQ(out.preview, roadloop::geometry::preview(live.road()));
  EXPECT_EQ(live.road().corners, (std::vector<Corner>{{0, 1, 10.0}, {0, 2, 10.0}, {0, 3, 1.5}}));
}

}  // namespace

/// The road after inserting p as vertex i of ring k with a corner `sharpness` (0: none), as
/// Document::insertVertex and its undo renumber the corners; kept apart from LiveRoad's code.
void insertInto(Road& road, std::size_t k, std::size_t i, glm::dvec2 p, double sharpness) {
  Ring& r = road.rings[k];
  r.insert(r.begin() + static_cast<std::ptrdiff_t>(i), p);
  for (Corner& c : road.corners)
    if (c.ring == k && c.vertex >= i) ++c.vertex;
  if (sharpness > 0.0) road.corners.push_back({k, i, sharpness});
  std::sort(road.corners.begin(), road.corners.end(), [](const Corner& a, const Corner& b) {
    return std::make_pair(a.ring, a.vertex) < std::make_pair(b.ring, b.vertex);
  });
}

/// The same for deleting vertex i of ring k; returns its corner sharpness (0: none).
double eraseFrom(Road& road, std::size_t k, std::size_t i) {
  Ring& r = road.rings[k];
  r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
  double sharpness = 0.0;
  std::vector<Corner> kept;
  for (Corner c : road.corners) {
    if (c.ring == k && c.vertex == i) {
      sharpness = c.sharpness;
      continue;
    }
    if (c.ring == k && c.vertex > i) --c.vertex;
    kept.push_back(c);
  }
  road.corners = kept;
  return sharpness;
}

TEST_P(LiveRoadEdits, RandomInsertsDeletesAndMovesMatchFreshFunctions) {
  // Vertices inserted near an edge (now and then far off, which breaks the road), deleted and
  // moved at random on a road with holes and corners, and the breaking edits mostly taken back
  // (an insert by deleting it, a delete by inserting the vertex again with its corner, as the
  // viewer's undo does): after each edit LiveRoad's road equals the one kept here, its results
  // equal the fresh functions' (the fill's triangles, the preview bit for bit), and an insert
  // or delete that keeps the road valid is incremental.
  std::mt19937 rng(99);
  Road road{{circle({0, 0}, 100, 90, true, rng), circle({-45, 0}, 18, 12, false, rng),
             circle({45, 10}, 14, 5, true, rng), circle({0, -50}, 10, 4, false, rng)}};
  road.corners = {{0, 3, 10.0}, {0, 40, 2.5}, {1, 0, 10.0}, {1, 11, 4.0}, {3, 2, 1.0}};
  LiveOptions options;
  options.previewLevel = 2;
  options.previewInFloat = GetParam();
  options.fillVertices = !GetParam();
  LiveRoad live;
  LiveResults out;
  live.reset(road, options, out);
  ASSERT_TRUE(out.validation.valid);

  struct Edit {
    enum Kind { Insert, Delete, Move } kind;
    int ring, index;
    glm::dvec2 p, from;
    double sharpness;
  };
  std::vector<Edit> sinceValid;  // the edits since the road was last valid
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> pickRing(0, 3);
  int inserts = 0, deletes = 0, localInserts = 0, localDeletes = 0, invalidSeen = 0;
  // The first flat index of each ring, before an edit.
  const auto flatIndex = [&](int ring, int index) {
    std::uint32_t f = 0;
    for (int k = 0; k < ring; ++k) f += static_cast<std::uint32_t>(road.rings[k].size());
    return f + static_cast<std::uint32_t>(index);
  };
  const auto turnsLeft = [&](int ring) {
    return roadloop::geometry::orientation(road.rings[static_cast<std::size_t>(ring)]) ==
           Orientation::CounterClockwise;
  };
  // A valid road's list of triangles keeps its places under a local insert or delete: all
  // but a few slots hold what they held, their indices from `from` on moved by `delta` (a
  // rebuilt fill lists the triangles in another order). Not when the edit turned its ring
  // inside out: every face beside it changes side, and the list is made anew.
  const auto expectPlacesKept = [&](const std::vector<std::array<std::uint32_t, 3>>& before,
                                    std::uint32_t from, int delta, bool turned) {
    if (turned) return;
    std::size_t kept = 0;
    for (std::size_t t = 0; t < std::min(before.size(), out.triangulation.triangles.size()); ++t) {
      std::array<std::uint32_t, 3> moved = before[t];
      for (std::uint32_t& i : moved)
        if (i >= from) i = static_cast<std::uint32_t>(static_cast<int>(i) + delta);
      kept += moved == out.triangulation.triangles[t];
    }
    EXPECT_GE(kept + 40, before.size());
  };
  const auto insert = [&](int ring, int index, glm::dvec2 p, double sharpness) {
    const bool valid = out.validation.valid;
    const auto before = out.triangulation.triangles;
    const std::uint32_t from = flatIndex(ring, index);
    const bool left = turnsLeft(ring);
    insertInto(road, static_cast<std::size_t>(ring), static_cast<std::size_t>(index), p, sharpness);
    const LiveUpdate how = live.insertVertex(ring, index, p, sharpness, out);
    ++inserts;
    if (how == LiveUpdate::Incremental) {
      ++localInserts;
      expectPlacesKept(before, from, +1, left != turnsLeft(ring));
    }
    // Valid before and after: never a rebuild.
    if (valid && out.validation.valid) {
      EXPECT_EQ(how, LiveUpdate::Incremental);
    }
  };
  const auto erase = [&](int ring, int index) {
    const bool valid = out.validation.valid;
    const bool left = turnsLeft(ring);
    const double sharpness =
        eraseFrom(road, static_cast<std::size_t>(ring), static_cast<std::size_t>(index));
    const glm::dvec2 p =
        live.road().rings[static_cast<std::size_t>(ring)][static_cast<std::size_t>(index)];
    const auto before = out.triangulation.triangles;
    const std::uint32_t from = flatIndex(ring, index);
    const LiveUpdate how = live.deleteVertex(ring, index, out);
    ++deletes;
    if (how == LiveUpdate::Incremental) {
      ++localDeletes;
      expectPlacesKept(before, from, -1, left != turnsLeft(ring));
    }
    if (valid && out.validation.valid) {
      EXPECT_EQ(how, LiveUpdate::Incremental);
    }
    return std::make_pair(p, sharpness);
  };

  for (int step = 0; step < 2500; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    if (out.validation.valid) sinceValid.clear();
    if (!sinceValid.empty() && unit(rng) < 0.8) {
      const Edit e = sinceValid.back();
      sinceValid.pop_back();
      if (e.kind == Edit::Insert) {
        erase(e.ring, e.index);
      } else if (e.kind == Edit::Delete) {
        insert(e.ring, e.index, e.p, e.sharpness);
      } else {
        road.rings[static_cast<std::size_t>(e.ring)][static_cast<std::size_t>(e.index)] = e.from;
        live.moveVertex(e.ring, e.index, e.from, out);
      }
    } else {
      const int ring = pickRing(rng);
      const Ring& r = road.rings[static_cast<std::size_t>(ring)];
      const int n = static_cast<int>(r.size());
      const double what = unit(rng);
      if (what < 0.45 || n <= 3) {
        // A click near edge e (a point on it, pushed sideways a little, or far off).
        const int e = std::uniform_int_distribution<int>(0, n - 1)(rng);
        const glm::dvec2 a = r[static_cast<std::size_t>(e)],
                         b = r[static_cast<std::size_t>((e + 1) % n)];
        const glm::dvec2 d = b - a;
        glm::dvec2 p = a + unit(rng) * d + (unit(rng) - 0.5) * 0.6 * glm::dvec2(-d.y, d.x);
        if (unit(rng) < 0.08) p += 80.0 * glm::dvec2(unit(rng) - 0.5, unit(rng) - 0.5);
        // Most inserts go after vertex e; some at the ring's start (an undone delete of 0).
        const int index = unit(rng) < 0.1 ? 0 : e + 1;
        const double sharpness = unit(rng) < 0.2 ? 10.0 * unit(rng) : 0.0;
        insert(ring, index, p, sharpness);
        sinceValid.push_back({Edit::Insert, ring, index, p, {}, sharpness});
      } else if (what < 0.8) {
        const int index = std::uniform_int_distribution<int>(0, n - 1)(rng);
        const auto [p, sharpness] = erase(ring, index);
        sinceValid.push_back({Edit::Delete, ring, index, p, {}, sharpness});
      } else {
        const int index = std::uniform_int_distribution<int>(0, n - 1)(rng);
        const glm::dvec2 from = r[static_cast<std::size_t>(index)];
        const double angle = 2.0 * std::numbers::pi * unit(rng);
        const glm::dvec2 p = from + 3.0 * unit(rng) * glm::dvec2(std::cos(angle), std::sin(angle));
        road.rings[static_cast<std::size_t>(ring)][static_cast<std::size_t>(index)] = p;
        live.moveVertex(ring, index, p, out);
        sinceValid.push_back({Edit::Move, ring, index, p, from, 0.0});
      }
    }
    if (HasFatalFailure()) return;
    if (!out.validation.valid) ++invalidSeen;
    ASSERT_EQ(live.road(), road);
    expectSameAsFresh(live, out, true);
    if (out.validation.valid) {
      ASSERT_EQ(keptPreview(out, options.previewInFloat),
                asKept(roadloop::geometry::preview(road, {options.previewLevel}),
                       options.previewInFloat));
      // The fill's vertices are the road's, ring by ring (or not listed at all).
      std::vector<glm::dvec2> flat;
      if (options.fillVertices)
        for (const Ring& ring : road.rings) flat.insert(flat.end(), ring.begin(), ring.end());
      ASSERT_EQ(out.triangulation.vertices, flat);
    }
    if (HasFatalFailure()) return;
  }
  std::printf("inserts %d (%d incremental), deletes %d (%d incremental), invalid after %d\n",
              inserts, localInserts, deletes, localDeletes, invalidSeen);
  EXPECT_GT(localInserts, inserts / 2);
  EXPECT_GT(localDeletes, deletes / 2);
  EXPECT_GT(invalidSeen, 50);
}

TEST(LiveRoad, InsertAndDeleteOutOfRangeChangeNothing) {
  std::mt19937 rng(5);
  Road road{{circle({0, 0}, 10, 3, true, rng)}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  const double nan = std::nan("");
  EXPECT_EQ(live.insertVertex(1, 0, {1, 1}, 0.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.insertVertex(0, 4, {1, 1}, 0.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.insertVertex(0, -1, {1, 1}, 0.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.insertVertex(0, 1, {nan, 1}, 0.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.insertVertex(0, 1, {1, 1}, 11.0, out), LiveUpdate::Full);
  EXPECT_EQ(live.deleteVertex(0, 1, out), LiveUpdate::Full);  // three vertices stay three
  EXPECT_EQ(live.deleteVertex(0, 3, out), LiveUpdate::Full);
  EXPECT_EQ(live.road(), road);
  expectSameAsFresh(live, out, true);
}

TEST(LiveRoad, InsertingAcrossOrAroundAnotherRingFallsBackToValidate) {
  // A square loop with a square hole; vertices inserted on the loop's top edge: through the
  // hole's corner and across it, across its middle, just below the edge (valid), and one whose
  // triangle swallows the hole whole without crossing it (the hole is then outside the loop).
  // Each is reported as validate() reports it, and deleting it makes the road valid again.
  Road road{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{4, 4}, {4, 6}, {6, 6}, {6, 4}}}};
  LiveRoad live;
  LiveResults out;
  live.reset(road, {}, out);
  ASSERT_TRUE(out.validation.valid);
  for (const glm::dvec2 p :
       {glm::dvec2{4, 4}, glm::dvec2{5, 5}, glm::dvec2{5, 9.5}, glm::dvec2{5, 1}}) {
    SCOPED_TRACE(std::to_string(p.x) + "," + std::to_string(p.y));
    // Between (10, 10) and (0, 10): the triangle (10, 10), p, (0, 10).
    EXPECT_EQ(live.insertVertex(0, 3, p, 0.0, out),
              p.y > 9 ? LiveUpdate::Incremental : LiveUpdate::Full);
    expectSameAsFresh(live, out, true);
    EXPECT_EQ(out.validation.valid, p.y > 9);
    if (p.y == 1) {
      EXPECT_EQ(out.validation.problems.size(), 1u);
      if (!out.validation.problems.empty()) {
        EXPECT_EQ(out.validation.problems[0].kind, ProblemKind::HoleOutside);
      }
    }
    live.deleteVertex(0, 3, out);
    EXPECT_TRUE(out.validation.valid);
    EXPECT_EQ(live.road(), road);
    expectSameAsFresh(live, out, true);
  }
}

TEST(LiveFill, EdgesThatCrossAreRefusedWithoutReadingOutOfBounds) {
  // LiveFill's own precondition is a valid road (LiveRoad checks it first). Given one whose
  // edges cross anyway, CGAL adds a point where they meet, which has no id: the fill lists
  // nothing and says it is not ready, by a reset, an edit or a move (run under ASan in CI).
  using roadloop::geometry::detail::LiveFill;
  const Road square{{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{3, 4}, {3, 6}, {7, 6}, {7, 4}}}};
  LiveFill fill;
  Triangulation out;
  fill.reset(Road{{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}}}, out);  // a bow tie
  EXPECT_FALSE(fill.ready());
  EXPECT_TRUE(out.triangles.empty());

  // The loop's corner (10, 10) moved into the hole: its edges cross the hole's (at no vertex,
  // where CGAL would split the constraint instead).
  fill.reset(square, out);
  ASSERT_TRUE(fill.ready());
  ASSERT_EQ(out.triangles.size(), 8u + 2u - 2u);
  Road moved = square;
  moved.rings[0][2] = {5, 4.5};
  fill.moveVertex(moved, 0, 2, Orientation::CounterClockwise, out);
  EXPECT_FALSE(fill.ready());
  EXPECT_TRUE(out.triangles.empty());

  // A vertex inserted into the hole, and a delete whose new edge cuts across the hole.
  fill.reset(square, out);
  ASSERT_TRUE(fill.ready());
  Road inserted = square;
  inserted.rings[0].insert(inserted.rings[0].begin() + 3, {5, 4.5});
  fill.insertVertex(inserted, 0, 3, Orientation::CounterClockwise, out);
  EXPECT_FALSE(fill.ready());
  EXPECT_TRUE(out.triangles.empty());
  fill.reset(square, out);
  ASSERT_TRUE(fill.ready());
  // Deleting (10, 0) joins (0, 0) to (10, 10): the diagonal crosses the hole.
  Road cut = square;
  cut.rings[0].erase(cut.rings[0].begin() + 1);
  fill.deleteVertex(cut, 0, 1, Orientation::CounterClockwise, out);
  EXPECT_FALSE(fill.ready());
  EXPECT_TRUE(out.triangles.empty());
}
