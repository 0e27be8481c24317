// The viewer's derived-data pipeline and SPEC section 7 in the viewer: the road checks it runs
// after an edit agree with the per-frame body flags at every sample time; a finding jumps to
// its car and time; the curvature comb and the checks' marks in the draw list; big checks wait
// to be asked for; undo and redo of a drag and corner edits follow the document's one changed
// vertex incrementally, to what a fresh derive() gives.

#include "pipeline.hpp"
#include "app.hpp"

#include "roadloop/render/draw_list.hpp"
#include "roadloop/scene/document.hpp"
#include "support/figures.hpp"
#include "support/previews.hpp"
#include "support/scenes.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>

namespace roadloop::viewer {
namespace {

using anim::Keyframe;
using roadloop::test::car;
using roadloop::test::key;

// A 100 x 100 square road; car 0 and car 1 drive head on along y = 0 and pass through each
// other; car 2 drives along y = 48, its body (width 6) half over the edge y = 50 from the
// start; car 3 stays alone in a corner.
scene::Scene crowdedScene() {
  scene::Scene s;
  s.road.rings = {{{-50, -50}, {50, -50}, {50, 50}, {-50, 50}}};
  s.cars = {
      car({key({-40, 0}, 0, 0, anim::Mode::Linear, 2), key({40, 0}, 180, 0, anim::Mode::Linear, 2)},
          true, glm::dvec2{4.0, 2.0}),
      car({key({40, 0}, 180, 0, anim::Mode::Linear, 2), key({-40, 0}, 0, 0, anim::Mode::Linear, 2)},
          true, glm::dvec2{4.0, 2.0}),
      car({key({-40, 48}, 0, 0, anim::Mode::Linear, 1.5),
           key({40, 48}, 180, 0, anim::Mode::Linear, 1.5)},
          true, glm::dvec2{4.0, 6.0}),
      car({key({-45, -45}, 0, 0, anim::Mode::Linear, 1),
           key({-44, -45}, 0, 0, anim::Mode::Linear, 1)},
          true, glm::dvec2{2.0, 1.0})};
  s.settings.emplace();
  s.settings->carsShown = 4;
  return s;
}

bool within(const std::vector<std::pair<double, double>>& intervals, double t) {
  for (const auto& [t0, t1] : intervals)
    if (t >= t0 && t <= t1) return true;
  return false;
}

TEST(Pipeline, BackgroundChecksGiveWhatTheFrameWouldAndDropStaleResults) {
  // The viewer runs the checks on a worker: update() returns at once. The document is edited
  // before the first run's result is collected, so that result is of an older document: it
  // must never be shown; the checks run again and give what synchronous checks of the edited
  // document give.
  scene::Scene s = crowdedScene();
  Pipeline old;
  old.update(s, 1, {});
  ASSERT_TRUE(old.checks());

  Pipeline pipeline;
  pipeline.setBackgroundChecks(true);
  pipeline.update(s, 1, {});
  ASSERT_TRUE(pipeline.checksRunning());  // launched, not run in the call
  EXPECT_FALSE(pipeline.checks());
  s.cars[3].track.keyframes[0].position = {-30, -30};  // edited while the worker runs
  s.cars[3].track.keyframes[1].position = {-29, -30};
  Pipeline expected;
  expected.update(s, 1, {});
  ASSERT_TRUE(expected.checks());
  ASSERT_NE(expected.checks()->cars, old.checks()->cars);  // car 3's clearance moved

  const auto start = std::chrono::steady_clock::now();
  do {
    pipeline.update(s, 2, {});
    if (pipeline.checks()) {
      EXPECT_EQ(pipeline.checks()->cars, expected.checks()->cars);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  } while ((pipeline.checksRunning() || !pipeline.checks()) &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(60));
  ASSERT_TRUE(pipeline.checks()) << pipeline.checksNote();
  EXPECT_FALSE(pipeline.checksRunning());
  EXPECT_EQ(pipeline.checks()->findings, expected.checks()->findings);
  EXPECT_EQ(pipeline.checks()->cars, expected.checks()->cars);
}

TEST(Pipeline, ChecksAgreeWithTheFrameFlagsAtEverySample) {
  const scene::Scene s = crowdedScene();
  Pipeline pipeline;
  pipeline.update(s, 1, {});
  ASSERT_TRUE(pipeline.checks().has_value()) << pipeline.checksNote();
  const scene::CheckResult& r = *pipeline.checks();
  ASSERT_TRUE(r.validation.valid);
  std::vector<std::vector<std::pair<double, double>>> off(4), hits(4);
  for (const scene::Finding& f : r.findings) {
    if (f.kind == scene::Finding::Kind::BodyOffRoad) {
      off[f.car] = f.intervals;
    } else {
      hits[f.car].insert(hits[f.car].end(), f.intervals.begin(), f.intervals.end());
      hits[f.other].insert(hits[f.other].end(), f.intervals.begin(), f.intervals.end());
    }
  }
  // The scene was built for these: 0 and 1 collide, 2 leaves the road, 3 does neither.
  EXPECT_FALSE(hits[0].empty());
  EXPECT_FALSE(hits[1].empty());
  EXPECT_FALSE(off[2].empty());
  EXPECT_TRUE(off[3].empty() && hits[3].empty());
  int collidingSamples = 0;
  for (std::uint64_t k = 0; k < r.samplesPerCar; ++k) {
    const double t = static_cast<double>(k) / 60.0;
    std::vector<anim::Pose> poses;
    for (const auto& timeline : pipeline.derived().timelines) poses.push_back(timeline->at(t).pose);
    const BodyFlags flags =
        bodyFlags(s, pipeline.derived(), pipeline.locator(), poses, pipeline.defaultCarSize());
    for (std::size_t c = 0; c < 4; ++c) {
      EXPECT_EQ(flags.offRoad[c], within(off[c], t)) << "car " << c << " at sample " << k;
      EXPECT_EQ(flags.colliding[c], within(hits[c], t)) << "car " << c << " at sample " << k;
    }
    collidingSamples += flags.colliding[0] ? 1 : 0;
  }
  EXPECT_GT(collidingSamples, 0);
}

TEST(Pipeline, NothingIsRedoneWithoutAChangeAndACarChangeRedoesTheChecks) {
  scene::Scene s = crowdedScene();
  Pipeline pipeline;
  pipeline.update(s, 1, {});
  const std::uint64_t v = pipeline.version();
  pipeline.update(s, 1, {});  // same revision, same inputs: nothing to do
  EXPECT_EQ(pipeline.version(), v);
  // A car moved away: the checks are redone and the collision is gone.
  s.cars[1].track.keyframes[0].position = {40, -20};
  s.cars[1].track.keyframes[1].position = {-40, -20};
  pipeline.update(s, 2, {});
  EXPECT_GT(pipeline.version(), v);
  ASSERT_TRUE(pipeline.checks());
  for (const scene::Finding& f : pipeline.checks()->findings)
    EXPECT_NE(f.kind, scene::Finding::Kind::Collision);
}

TEST(Pipeline, BigChecksWaitUntilAsked) {
  scene::Scene s = crowdedScene();
  // 4 cars x 4 s: 960 samples; a car of 3000 s makes it 4 x 180 000 body samples.
  s.cars[3].track.keyframes[0].duration = 1500;
  s.cars[3].track.keyframes[1].duration = 1500;
  Pipeline pipeline;
  pipeline.update(s, 1, {});
  EXPECT_FALSE(pipeline.checks().has_value());
  EXPECT_NE(pipeline.checksNote().find("Run checks"), std::string::npos) << pipeline.checksNote();
  pipeline.requestChecks();
  pipeline.update(s, 1, {});
  ASSERT_TRUE(pipeline.checks().has_value()) << pipeline.checksNote();
  EXPECT_EQ(pipeline.checks()->samplesPerCar, 180000u);
  // The next edit does not run them again by itself.
  s.cars[0].track.keyframes[0].position.y = 1;
  pipeline.update(s, 2, {});
  EXPECT_FALSE(pipeline.checks().has_value());
}

TEST(Pipeline, AFindingJumpsToItsCarAndTimeAndTheCarIsDrawnInWarning) {
  App app;
  app.setDocument(scene::Document(crowdedScene()));
  app.updateDerived();
  ASSERT_TRUE(app.pipeline().checks());
  const scene::Finding* collision = nullptr;
  for (const scene::Finding& f : app.pipeline().checks()->findings)
    if (f.kind == scene::Finding::Kind::Collision) collision = &f;
  ASSERT_NE(collision, nullptr);
  app.setPlaying(true);
  app.showFinding(collision->car, collision->intervals.front().first);
  EXPECT_FALSE(app.playing());
  EXPECT_EQ(app.selectedCar(), static_cast<int>(collision->car));
  EXPECT_DOUBLE_EQ(app.time(), collision->intervals.front().first);
  const render::DrawList& cars = app.carLayer();
  EXPECT_TRUE(app.bodyFlagsNow().colliding.at(collision->car));
  EXPECT_TRUE(app.bodyFlagsNow().colliding.at(collision->other));
  int warned = 0;
  for (const render::CarInstance& c : cars.cars)
    if (c.part == render::Part::Car && c.offRoad) ++warned;
  EXPECT_GE(warned, 2);
  // Car 3 alone in its corner is not flagged.
  EXPECT_FALSE(app.bodyFlagsNow().colliding.at(3));
  EXPECT_FALSE(app.bodyFlagsNow().offRoad.at(3));
}

TEST(Pipeline, TheKeyKTogglesTheCombAndTheChecksMarkTheirPoints) {
  App app;
  app.setDocument(scene::Document(crowdedScene()));
  app.updateDerived();
  const auto count = [](const render::DrawList& list, render::Part part) {
    std::size_t n = 0;
    for (const auto& l : list.polylines) n += l.part == part ? 1 : 0;
    for (const auto& m : list.markers) n += m.part == part ? 1 : 0;
    return n;
  };
  EXPECT_EQ(count(app.sceneLayer(), render::Part::Comb), 0u);
  app.onKey(GLFW_KEY_K, 0, false, false);
  EXPECT_TRUE(app.showComb());
  EXPECT_GT(count(app.sceneLayer(), render::Part::Comb), 0u);
  app.onKey(GLFW_KEY_K, 0, false, false);
  EXPECT_EQ(count(app.sceneLayer(), render::Part::Comb), 0u);
  // One cross per ring at its least radius, one ring at the least clearance.
  const render::DrawList& layer = app.sceneLayer();
  const scene::CheckResult& r = *app.pipeline().checks();
  std::size_t crosses = 0, rings = 0;
  for (const render::Marker& m : layer.markers) {
    if (m.part != render::Part::Check) continue;
    if (m.shape == render::Marker::Shape::Cross) {
      ++crosses;
      EXPECT_NEAR(m.position.x, r.rings.at(0).point.x, 1e-4);
      EXPECT_NEAR(m.position.y, r.rings.at(0).point.y, 1e-4);
    } else {
      ++rings;
    }
  }
  EXPECT_EQ(crosses, r.rings.size());
  EXPECT_EQ(rings, 1u);
}

// The key x on the vertex under the cursor makes it a corner: the preview then passes through
// it exactly (SPEC section 7, sharpness >= 10), undo makes it smooth again, and deleting a
// vertex before the selected one keeps the selection on its vertex.
TEST(Pipeline, TheKeyXMakesTheVertexUnderTheCursorACorner) {
  App app;
  scene::Scene s;
  s.road.rings = {{{0, 0}, {40, 0}, {40, 30}, {20, 45}, {0, 30}}};
  app.setDocument(scene::Document(s));
  app.setWindowSize(800, 600, 800);
  app.fitView();
  app.updateDerived();
  const int level = app.pipeline().derived().floatPreview.level;
  const std::size_t at = 2u << level;  // the preview point at vertex 2's parameter
  EXPECT_GT(glm::distance(app.pipeline().derived().floatPreview.rings[0][at], glm::vec2(40, 30)),
            1.0f);
  app.onKey(GLFW_KEY_X, 0, false, false);  // road editor off: nothing but a hint
  EXPECT_EQ(app.doc().sharpness(0, 2), 0.0);
  app.onKey(GLFW_KEY_R, 0, false, false);
  app.onCursor(app.view().toPixel({40, 30}));
  app.onKey(GLFW_KEY_X, 0, false, false);
  EXPECT_EQ(app.doc().sharpness(0, 2), 10.0);
  app.updateDerived();
  EXPECT_EQ(app.pipeline().derived().floatPreview.rings[0][at], glm::vec2(40, 30));
  // Drawn as a square among the vertex discs.
  std::size_t squares = 0;
  for (const render::Marker& m : app.sceneLayer().markers)
    squares += m.part == render::Part::Vertex && m.shape == render::Marker::Shape::Square;
  EXPECT_EQ(squares, 1u);
  app.run(Command::Undo);
  EXPECT_EQ(app.doc().sharpness(0, 2), 0.0);
  app.run(Command::Redo);
  EXPECT_EQ(app.doc().sharpness(0, 2), 10.0);
  // The slider: a gesture of several values is one undo step.
  ASSERT_TRUE(app.selectedVertex().has_value());
  app.edit().beginGesture();
  for (double v : {8.0, 5.0, 2.5}) app.setSelectedSharpness(v);
  app.edit().endGesture();
  EXPECT_EQ(app.doc().sharpness(0, 2), 2.5);
  app.run(Command::Undo);
  EXPECT_EQ(app.doc().sharpness(0, 2), 10.0);
  // Deleting vertex 0 moves the corner and the selection to index 1.
  app.onCursor(app.view().toPixel({0, 0}));
  app.run(Command::DeleteVertex);
  ASSERT_TRUE(app.selectedVertex().has_value());
  EXPECT_EQ(app.selectedVertex()->index, 1);
  EXPECT_EQ(app.doc().sharpness(0, 1), 10.0);
}

// A jittered ring of n points round the origin (counter-clockwise or clockwise).
geometry::Ring jitteredRing(double radius, int n, bool ccw, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.95, 1.05);
  geometry::Ring r;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n * (ccw ? 1.0 : -1.0);
    r.push_back(radius * jitter(rng) * glm::dvec2(std::cos(a), std::sin(a)));
  }
  return r;
}

/// update() as the viewer calls it after an edit: with what the document says it changed.
void updateFromDocument(Pipeline& pipeline, const scene::Document& doc) {
  PipelineInputs in;
  in.movedVertex = doc.movedVertex();
  in.presenceChange = doc.presenceChange();
  pipeline.update(doc.scene(), doc.revision(), in);
}

/// The pipeline's road part and checks equal a fresh derive() and checkRoad() of the scene
/// (the preview bit for bit: the same stencils applied to the same points, kept in floats
/// alone, as the viewer without its curvature comb keeps it).
void expectFresh(const Pipeline& pipeline, const scene::Scene& s) {
  const scene::Derived fresh = scene::derive(s, scene::previewLevel(s));
  const scene::Derived& d = pipeline.derived();
  EXPECT_EQ(d.validation.valid, fresh.validation.valid);
  EXPECT_EQ(d.validation.problems, fresh.validation.problems);
  EXPECT_TRUE(roadloop::test::figuresAgree(s.road, d.validation, fresh.validation));
  EXPECT_EQ(d.triangulation.triangles.size(), fresh.triangulation.triangles.size());
  EXPECT_NEAR(d.triangulation.area, fresh.triangulation.area, 1e-9 * fresh.triangulation.area);
  EXPECT_TRUE(d.preview.rings.empty());
  EXPECT_EQ(d.floatPreview, roadloop::test::inFloat(fresh.preview));
  ASSERT_TRUE(pipeline.checks()) << pipeline.checksNote();
  EXPECT_EQ(pipeline.checks()->rings, scene::checkRoad(s).rings);
}

/// After an edit the document names: update() follows it incrementally, without comparing
/// the roads, to what a fresh derive() gives; the default car size follows the bounds.
void expectIncremental(Pipeline& pipeline, const scene::Document& doc, const char* what) {
  SCOPED_TRACE(what);
  const std::uint64_t compared = pipeline.roadComparisons();
  updateFromDocument(pipeline, doc);
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Incremental);
  EXPECT_EQ(pipeline.roadComparisons(), compared) << "the document named the vertex";
  expectFresh(pipeline, doc.scene());
  EXPECT_EQ(pipeline.defaultCarSize(), scene::defaultCarSize(doc.scene()));
}

TEST(Pipeline, UndoRedoOfADragAndCornerEditsAreIncremental) {
  // The viewer's loop without App: an edit, then update() with the document's movedVertex().
  // Every one-vertex change below (a drag step, a corner, the undo and redo of each) must be
  // followed incrementally and end equal to a fresh derive(); the checks' least radius
  // follows the corners (0 at a corner of sharpness 10).
  scene::Scene s;
  s.road.rings = {jitteredRing(50, 150, true, 1), jitteredRing(12, 30, false, 2)};
  s.cars = {
      car({key({30, 0}, 90, 5), key({0, 30}, 180, 5), key({-30, 0}, 270, 5), key({0, -30}, 0, 5)})};
  scene::Document doc(s);
  Pipeline pipeline;
  const auto update = [&] { updateFromDocument(pipeline, doc); };
  update();
  ASSERT_TRUE(pipeline.derived().validation.valid);
  expectFresh(pipeline, doc.scene());
  const auto incremental = [&](const char* what) { expectIncremental(pipeline, doc, what); };

  // A drag of vertex 17 outwards, one step of the gesture per update, then undo and redo.
  const glm::dvec2 v = doc.scene().road.rings[0][17];
  doc.beginGesture();
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(doc.moveVertex(0, 17, v * (1.0 + 0.01 * i)));
    incremental("drag step");
  }
  doc.endGesture();
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene().road.rings[0][17], v);
  incremental("undo of the drag");
  ASSERT_TRUE(doc.redo());
  incremental("redo of the drag");

  // A corner at vertex 40: the preview passes through it and the least radius is 0 there.
  const std::size_t per = std::size_t{1} << pipeline.derived().floatPreview.level;
  ASSERT_TRUE(doc.setSharpness(0, 40, 10.0));
  incremental("corner");
  EXPECT_EQ(pipeline.derived().floatPreview.rings[0][40 * per],
            glm::vec2(doc.scene().road.rings[0][40]));
  EXPECT_EQ(pipeline.checks()->rings.at(0).radius, 0.0);
  ASSERT_TRUE(doc.undo());
  incremental("undo of the corner");
  EXPECT_GT(pipeline.checks()->rings.at(0).radius, 0.0);
  ASSERT_TRUE(doc.redo());
  incremental("redo of the corner");
  EXPECT_EQ(pipeline.checks()->rings.at(0).radius, 0.0);

  // A slider drag over a hole's vertex: each value one update, the whole one undo step.
  doc.beginGesture();
  for (double value : {1.0, 4.5, 7.25}) {
    ASSERT_TRUE(doc.setSharpness(1, 3, value));
    incremental("slider");
  }
  doc.endGesture();
  ASSERT_TRUE(doc.undo());
  incremental("undo of the slider");
  EXPECT_EQ(doc.scene().road.corners.size(), 1u);

  // The corner dragged with its vertex (one gesture, one vertex): undo is still incremental.
  doc.beginGesture();
  ASSERT_TRUE(doc.moveVertex(0, 40, doc.scene().road.rings[0][40] * 0.98));
  incremental("drag of a corner");
  ASSERT_TRUE(doc.setSharpness(0, 40, 3.0));
  incremental("its sharpness");
  doc.endGesture();
  ASSERT_TRUE(doc.undo());
  incremental("undo of both");
  EXPECT_EQ(doc.sharpness(0, 40), 10.0);
}

TEST(Pipeline, InsertsDeletesAndTheirUndoAreIncremental) {
  // Vertices inserted and deleted through the document, with corners after them (renumbered)
  // and on the deleted vertex (back on undo), and undone and redone: each followed
  // incrementally (no comparison of the roads) and equal to a fresh derive(). A change the
  // pipeline did not see the revision before of is found by comparing, and redone whole.
  scene::Scene s;
  s.road.rings = {jitteredRing(60, 150, true, 4), jitteredRing(10, 30, false, 5)};
  s.road.corners = {{0, 20, 10.0}, {0, 41, 3.5}, {1, 7, 2.0}};
  s.cars = {
      car({key({60, 0}, 90, 5), key({0, 60}, 180, 5), key({-60, 0}, 270, 5), key({0, -60}, 0, 5)})};
  scene::Document doc(s);
  Pipeline pipeline;
  const auto update = [&] { updateFromDocument(pipeline, doc); };
  update();
  ASSERT_TRUE(pipeline.derived().validation.valid);
  const auto incremental = [&](const char* what) { expectIncremental(pipeline, doc, what); };
  const auto ring0 = [&]() -> const geometry::Ring& { return doc.scene().road.rings[0]; };
  // A click on edge 10 of the loop, a little outside it.
  ASSERT_TRUE(doc.insertVertex(0, 10, 0.5 * (ring0()[10] + ring0()[11]) * 1.02));
  incremental("insert");
  EXPECT_EQ(doc.sharpness(0, 21), 10.0);  // the corner after it moved up one
  ASSERT_TRUE(
      doc.insertVertex(1, 9, 0.5 * (doc.scene().road.rings[1][9] + doc.scene().road.rings[1][0])));
  incremental("insert at a hole's end");
  ASSERT_TRUE(doc.deleteVertex(0, 21));  // the cornered vertex
  incremental("delete of a corner");
  EXPECT_EQ(doc.scene().road.corners.size(), 2u);
  ASSERT_TRUE(doc.deleteVertex(0, 0));
  incremental("delete of vertex 0");
  // The vertex farthest right deleted, and one inserted beyond the bounds: they change.
  const auto right = std::max_element(ring0().begin(), ring0().end(),
                                      [](glm::dvec2 a, glm::dvec2 b) { return a.x < b.x; });
  const int extreme = static_cast<int>(right - ring0().begin());
  const double widthBefore = pipeline.defaultCarSize().x;
  ASSERT_TRUE(doc.deleteVertex(0, extreme));
  incremental("delete of the rightmost vertex");
  ASSERT_TRUE(doc.insertVertex(0, 30, 0.5 * (ring0()[30] + ring0()[31]) * 1.1));
  incremental("insert beyond the bounds");
  EXPECT_NE(pipeline.defaultCarSize().x, widthBefore);
  ASSERT_TRUE(doc.undo());
  incremental("undo");
  ASSERT_TRUE(doc.undo());
  incremental("undo");
  for (int undo = 0; undo < 4; ++undo) {
    ASSERT_TRUE(doc.undo());
    incremental("undo");
  }
  EXPECT_EQ(doc.scene(), s);
  for (int redo = 0; redo < 4; ++redo) {
    ASSERT_TRUE(doc.redo());
    incremental("redo");
  }
  // A click on an edge and a drag of the new vertex (one gesture), and a vertex dragged off
  // the window (moves, then its delete): their undo and redo are one vertex in or out too.
  doc.beginGesture();
  ASSERT_TRUE(doc.insertVertex(0, 44, 0.5 * (ring0()[44] + ring0()[45])));
  incremental("the click");
  for (int step = 1; step <= 3; ++step) {
    ASSERT_TRUE(doc.moveVertex(0, 45, ring0()[45] * 1.01));
    incremental("its drag");
  }
  doc.endGesture();
  ASSERT_TRUE(doc.undo());
  incremental("undo of the click and drag");
  ASSERT_TRUE(doc.redo());
  incremental("redo of the click and drag");
  doc.beginGesture();
  ASSERT_TRUE(doc.moveVertex(0, 12, ring0()[12] * 1.01));
  incremental("a drag");
  ASSERT_TRUE(doc.deleteVertex(0, 12));
  incremental("off the window");
  doc.endGesture();
  ASSERT_TRUE(doc.undo());
  incremental("undo of the drag off the window");
  ASSERT_TRUE(doc.redo());
  incremental("redo of the drag off the window");
  // Two changes, one update: compared and redone whole, to the same result.
  ASSERT_TRUE(doc.insertVertex(0, 30, 0.5 * (ring0()[30] + ring0()[31])));
  ASSERT_TRUE(doc.deleteVertex(0, 5));
  const std::uint64_t compared = pipeline.roadComparisons();
  update();
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Full);
  EXPECT_EQ(pipeline.roadComparisons(), compared + 1);
  expectFresh(pipeline, doc.scene());
  // An insert that makes the road cross: followed by validate(), and its undo too.
  ASSERT_TRUE(doc.insertVertex(0, 3, {0.0, 0.0}));  // the loop's centre: inside the hole
  update();
  EXPECT_FALSE(pipeline.derived().validation.valid);
  expectFresh(pipeline, doc.scene());
  ASSERT_TRUE(doc.undo());
  update();
  EXPECT_TRUE(pipeline.derived().validation.valid);
  expectFresh(pipeline, doc.scene());
}

TEST(Pipeline, AnUndoneDeleteOfANonFiniteVertexIsFollowed) {
  // A file's NaN vertex deleted (the road becomes valid) and the delete undone: the document
  // inserts the NaN again, which LiveRoad refuses to take incrementally; the pipeline must
  // notice and redo the road, not go on with a road that lacks the vertex.
  scene::Scene s;
  s.road.rings = {jitteredRing(100, 40, true, 8)};
  s.road.rings[0][5] = {std::nan(""), 0.0};
  scene::Document doc(s);
  Pipeline pipeline;
  const auto update = [&] {
    updateFromDocument(pipeline, doc);
    const scene::Derived fresh = scene::derive(doc.scene(), scene::previewLevel(doc.scene()));
    EXPECT_EQ(pipeline.derived().validation.valid, fresh.validation.valid);
    EXPECT_EQ(pipeline.derived().validation.problems, fresh.validation.problems);
    EXPECT_EQ(pipeline.derived().validation.vertices, fresh.validation.vertices);
  };
  update();
  EXPECT_FALSE(pipeline.derived().validation.valid);
  ASSERT_TRUE(doc.deleteVertex(0, 5));
  update();
  EXPECT_TRUE(pipeline.derived().validation.valid);
  ASSERT_TRUE(doc.undo());
  update();
  EXPECT_FALSE(pipeline.derived().validation.valid);
  ASSERT_TRUE(doc.redo());
  update();
  EXPECT_TRUE(pipeline.derived().validation.valid);
}

TEST(Pipeline, ALargeRoadsWarningsFollowOnAWorkerAndCatchUpWithEdits) {
  // In the background mode, a road above kLargeRoadVertices gets its locator and the cars'
  // warnings from a worker: update() returns with the old ones (pending), and what arrives
  // equals a synchronous pipeline's, also after changes made while the worker ran.
  scene::Scene s;
  s.road.rings = {jitteredRing(150, 30000, true, 6), jitteredRing(30, 40, false, 7)};
  // Two cars: one always on the road, one crossing the hole (off road for part of its lap).
  s.cars = {car({key({100, 0}, 90, 5), key({0, 100}, 180, 5), key({-100, 0}, 270, 5),
                 key({0, -100}, 0, 5)}),
            car({key({-60, 0}, 0, 5), key({60, 0}, 0, 5), key({0, 80}, 180, 5)})};
  scene::Document doc(s);
  Pipeline pipeline;
  pipeline.setBackgroundChecks(true);
  const auto update = [&] { updateFromDocument(pipeline, doc); };
  const auto settle = [&] {
    const auto start = std::chrono::steady_clock::now();
    do {
      update();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } while (pipeline.warningsPending() &&
             std::chrono::steady_clock::now() - start < std::chrono::seconds(60));
    ASSERT_FALSE(pipeline.warningsPending());
  };
  const auto expectSync = [&](const char* what) {
    SCOPED_TRACE(what);
    Pipeline sync;
    sync.update(doc.scene(), 1, {});
    EXPECT_EQ(pipeline.warnings(), sync.warnings());
    ASSERT_TRUE(pipeline.locator());
    for (const glm::dvec2 p : {glm::dvec2{0, 0}, glm::dvec2{100, 0}, glm::dvec2{149.5, 0}})
      EXPECT_EQ(pipeline.locator()->onRoad(p), sync.locator()->onRoad(p));
  };
  update();
  EXPECT_TRUE(pipeline.warningsPending());  // launched, not built in the call
  settle();
  expectSync("the first");
  ASSERT_FALSE(pipeline.warnings().empty());  // the second car leaves the road
  const std::vector<scene::Warning> first = pipeline.warnings();

  // An insert and a delete in quick succession; then the hole grown so that the first car's
  // path crosses it.
  ASSERT_TRUE(doc.insertVertex(
      0, 100, 0.5 * (doc.scene().road.rings[0][100] + doc.scene().road.rings[0][101])));
  update();
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Incremental);
  EXPECT_TRUE(pipeline.warningsPending());
  EXPECT_EQ(pipeline.warnings(), first);  // the old ones, until the new arrive
  ASSERT_TRUE(doc.deleteVertex(0, 101));
  update();
  settle();
  expectSync("after two edits");
  scene::Scene grown = doc.scene();
  for (glm::dvec2& p : grown.road.rings[1]) p *= 3.5;  // radius ~105: over the first car
  ASSERT_TRUE(doc.replaceScene(grown));
  update();
  settle();
  expectSync("the hole grown");
  EXPECT_NE(pipeline.warnings(), first);
}

TEST(Pipeline, ACornerChangeWithoutTheDocumentsWordIsFoundAndStillIncremental) {
  // Revisions that skip one (the pipeline missed a change) or no movedVertex: the roads are
  // compared, and one changed corner is still followed incrementally; two changed corners,
  // or a corner and a moved vertex elsewhere, are too.
  scene::Scene s;
  s.road.rings = {jitteredRing(50, 80, true, 3)};
  Pipeline pipeline;
  std::uint64_t revision = 1;
  pipeline.update(s, revision, {});
  ASSERT_TRUE(pipeline.derived().validation.valid);
  s.road.corners = {{0, 5, 10.0}};
  pipeline.update(s, revision += 2, {});
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Incremental);
  EXPECT_EQ(pipeline.roadComparisons(), 1u);
  expectFresh(pipeline, s);
  // A corner and a move of another vertex in one change: both followed.
  s.road.corners = {{0, 5, 10.0}, {0, 9, 2.0}};
  s.road.rings[0][30] *= 1.01;
  pipeline.update(s, revision += 2, {});
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Incremental);
  expectFresh(pipeline, s);
  // Two corners at once: the road redone whole, to the same result.
  s.road.corners = {{0, 6, 1.0}, {0, 9, 3.0}};
  pipeline.update(s, revision += 2, {});
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Full);
  expectFresh(pipeline, s);
  // A corner naming a vertex the ring lacks: redone whole (no preview, as derive() has it).
  s.road.corners = {{0, 6, 1.0}, {0, 9, 3.0}, {0, 500, 3.0}};
  pipeline.update(s, revision += 1, {});
  EXPECT_EQ(pipeline.lastUpdate(), geometry::LiveUpdate::Full);
  EXPECT_TRUE(pipeline.derived().preview.rings.empty());
  EXPECT_TRUE(pipeline.derived().floatPreview.rings.empty());
  s.road.corners = {{0, 6, 1.0}, {0, 9, 3.0}};
  pipeline.update(s, revision += 1, {});
  expectFresh(pipeline, s);
}

// On a regular 64-gon every preview point has the same curvature: each tooth is 6 % of the
// road's diagonal long (the 95th percentile is every value) and points away from the centre.
TEST(CurvatureComb, TeethOfACircleAreEqualAndPointOutwards) {
  scene::Scene s;
  geometry::Ring ring;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 64.0;
    ring.push_back({10.0 * std::cos(a), 10.0 * std::sin(a)});
  }
  s.road.rings = {ring};
  const scene::Derived d = scene::derive(s, 3);
  render::DrawOptions options;
  options.showCurvatureComb = true;
  const render::DrawList list = render::buildDrawList(s, d, options);
  const geometry::Bounds b = geometry::bounds(s.road);
  const double expected = 0.06 * glm::length(b.max - b.min);
  std::size_t teeth = 0, tips = 0;
  for (const render::Polyline& l : list.polylines) {
    if (l.part != render::Part::Comb) continue;
    if (l.closed) {
      ++tips;
      continue;
    }
    ++teeth;
    ASSERT_EQ(l.points.size(), 2u);
    const glm::dvec2 base(l.points[0]), tip(l.points[1]);
    EXPECT_NEAR(glm::distance(base, tip), expected, 0.01 * expected);
    EXPECT_GT(glm::length(tip), glm::length(base));
  }
  EXPECT_EQ(teeth, 64u * 8u);
  EXPECT_EQ(tips, 1u);
}

}  // namespace
}  // namespace roadloop::viewer
