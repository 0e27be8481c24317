// The viewer without a window: every key of SPEC section 6 and the mouse edits, as the App
// turns them into document commands (the window test checks the same through X).

#include "app.hpp"

#include "roadloop/geometry/validate.hpp"
#include "roadloop/render/draw_list.hpp"
#include "roadloop/scene/io.hpp"
#include "support/figures.hpp"
#include "support/previews.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>

namespace roadloop::viewer {
namespace {

class AppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("roadloop-app-test-" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "oval.json").string();
    std::filesystem::copy_file(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/oval.json", path_);
    app_.open(path_);
    app_.setWindowSize(900, 680, 900);
    app_.fitView();
    app_.updateDerived();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void key(int k, int mods = 0) { app_.onKey(k, mods, false, false); }
  glm::dvec2 pixel(glm::dvec2 world) const { return app_.view().toPixel(world); }
  void press(glm::dvec2 at) {
    app_.onCursor(at);
    app_.onMouseButton(GLFW_MOUSE_BUTTON_LEFT, true, 0, false);
  }
  void release() { app_.onMouseButton(GLFW_MOUSE_BUTTON_LEFT, false, 0, false); }
  void drag(glm::dvec2 from, glm::dvec2 to) {
    press(from);
    for (int i = 1; i <= 4; ++i) app_.onCursor(from + (to - from) * (i / 4.0));
    release();
  }
  const scene::Scene& scene() const { return app_.doc().scene(); }
  std::set<anim::Mode> modes() const {
    std::set<anim::Mode> m;
    for (const auto& car : scene().cars) {
      for (const auto& k : car.track.keyframes) m.insert(k.mode);
    }
    return m;
  }

  std::filesystem::path dir_;
  std::string path_;
  App app_;
};

TEST_F(AppTest, ModeKeysSetEveryKeyframeOrTheSelectedOne) {
  key(GLFW_KEY_1);
  EXPECT_EQ(modes(), std::set<anim::Mode>{anim::Mode::Bezier});
  key(GLFW_KEY_2);
  EXPECT_EQ(modes(), std::set<anim::Mode>{anim::Mode::Circular});
  key(GLFW_KEY_0);
  EXPECT_EQ(modes(), std::set<anim::Mode>{anim::Mode::Linear});
  app_.selectCar(1);
  app_.selectKeyframe(2);
  ASSERT_EQ(app_.selectedKeyframe(), 2);
  key(GLFW_KEY_2);
  EXPECT_EQ(scene().cars[1].track.keyframes[2].mode, anim::Mode::Circular);
  EXPECT_EQ(scene().cars[1].track.keyframes[1].mode, anim::Mode::Linear);
  EXPECT_EQ(scene().cars[0].track.keyframes[2].mode, anim::Mode::Linear);
  key(GLFW_KEY_ESCAPE);
  EXPECT_EQ(app_.selectedCar(), -1);
}

TEST_F(AppTest, ShiftDigitsShowCarsAndDigitsSetKeyframes) {
  key(GLFW_KEY_1, GLFW_MOD_SHIFT);
  EXPECT_EQ(scene::carsShown(scene()), 1u);
  key(GLFW_KEY_6, GLFW_MOD_SHIFT);
  EXPECT_EQ(scene::carsShown(scene()), 6u);
  EXPECT_EQ(scene().settings->carsShown, 6);
  for (int n = 3; n <= 6; ++n) {
    key(GLFW_KEY_0 + n);
    for (const auto& car : scene().cars) EXPECT_EQ(car.track.keyframes.size(), std::size_t(n));
  }
  key(GLFW_KEY_KP_4);
  for (const auto& car : scene().cars) EXPECT_EQ(car.track.keyframes.size(), 4u);
}

TEST_F(AppTest, ToggleKeys) {
  EXPECT_FALSE(app_.roadEditor());
  key(GLFW_KEY_R);
  EXPECT_TRUE(app_.roadEditor());
  key(GLFW_KEY_SPACE);
  EXPECT_TRUE(app_.playing());
  app_.advance(0.5);
  EXPECT_DOUBLE_EQ(app_.time(), 0.5);
  key(GLFW_KEY_SPACE);
  EXPECT_FALSE(app_.playing());
  key(GLFW_KEY_P);
  EXPECT_FALSE(app_.showPreview());
  key(GLFW_KEY_C);
  EXPECT_TRUE(app_.showComparison());
  EXPECT_TRUE(app_.showPreview());
  app_.updateDerived();
  ASSERT_TRUE(app_.pipeline().comparison().has_value());
  EXPECT_GT(app_.pipeline().comparison()->hausdorff, 0.0);
  key(GLFW_KEY_F1);
  EXPECT_TRUE(app_.showHelp());
  key(GLFW_KEY_SLASH, GLFW_MOD_SHIFT);
  EXPECT_FALSE(app_.showHelp());
  const int level = scene::previewLevel(scene());
  key(GLFW_KEY_RIGHT_BRACKET);
  EXPECT_EQ(scene::previewLevel(scene()), level + 1);
  key(GLFW_KEY_LEFT_BRACKET);
  EXPECT_EQ(scene::previewLevel(scene()), level);
}

TEST_F(AppTest, KeysAreIgnoredWhileTheUiHasTheKeyboard) {
  app_.onKey(GLFW_KEY_1, 0, false, true);
  app_.onKey(GLFW_KEY_R, 0, false, true);
  EXPECT_FALSE(app_.doc().dirty());
  EXPECT_FALSE(app_.roadEditor());
}

TEST_F(AppTest, SaveLoadResetUndoRedo) {
  const scene::Scene loaded = scene();
  key(GLFW_KEY_5);
  key(GLFW_KEY_S);
  EXPECT_FALSE(app_.doc().dirty());
  EXPECT_EQ(scene::loadScene(path_), scene());
  key(GLFW_KEY_H);
  EXPECT_EQ(scene(), loaded);
  key(GLFW_KEY_L);
  EXPECT_EQ(scene().cars[0].track.keyframes.size(), 5u);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  EXPECT_EQ(scene(), loaded);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL | GLFW_MOD_SHIFT);
  EXPECT_EQ(scene().cars[0].track.keyframes.size(), 5u);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  key(GLFW_KEY_Y, GLFW_MOD_CONTROL);
  EXPECT_EQ(scene().cars[0].track.keyframes.size(), 5u);
}

TEST_F(AppTest, QuittingWithUnsavedChangesAsks) {
  app_.requestQuit();
  EXPECT_TRUE(app_.quit());  // nothing to save
  app_.keepRunning();
  key(GLFW_KEY_4);
  key(GLFW_KEY_Q, GLFW_MOD_CONTROL);
  EXPECT_TRUE(app_.askingToQuit());
  EXPECT_FALSE(app_.quit());
  key(GLFW_KEY_ESCAPE);
  EXPECT_FALSE(app_.askingToQuit());
  EXPECT_FALSE(app_.quit());
  key(GLFW_KEY_Q, GLFW_MOD_CONTROL);
  key(GLFW_KEY_D);
  EXPECT_TRUE(app_.quit());
  EXPECT_NE(scene::loadScene(path_), scene());  // discarded
  app_.keepRunning();
  key(GLFW_KEY_Q, GLFW_MOD_CONTROL);
  key(GLFW_KEY_S);
  EXPECT_TRUE(app_.quit());
  EXPECT_EQ(scene::loadScene(path_), scene());  // saved
}

TEST_F(AppTest, AutosaveFollowsUnsavedChangesAndGoesOnSave) {
  const std::string autosave = (dir_ / ".oval.json.autosave").string();
  EXPECT_FALSE(app_.autosaveOffer());
  key(GLFW_KEY_5);
  app_.tickAutosave(10.0);
  EXPECT_FALSE(std::filesystem::exists(autosave));  // a change settles first
  app_.tickAutosave(12.0);
  ASSERT_TRUE(std::filesystem::exists(autosave));
  EXPECT_EQ(scene::loadAutosave(autosave), scene());
  key(GLFW_KEY_S);
  EXPECT_FALSE(std::filesystem::exists(autosave));
  // Ctrl+S saves too, and quitting with nothing unsaved leaves no autosave.
  key(GLFW_KEY_4);
  app_.tickAutosave(30.0);
  app_.tickAutosave(33.0);
  ASSERT_TRUE(std::filesystem::exists(autosave));
  key(GLFW_KEY_S, GLFW_MOD_CONTROL);
  EXPECT_FALSE(std::filesystem::exists(autosave));
  EXPECT_FALSE(app_.doc().dirty());
  key(GLFW_KEY_3);
  app_.tickAutosave(50.0);
  app_.tickAutosave(53.0);
  ASSERT_TRUE(std::filesystem::exists(autosave));
  app_.requestQuit();
  ASSERT_TRUE(app_.askingToQuit());
  key(GLFW_KEY_D);  // discard: the changes go, and so does their autosave
  EXPECT_TRUE(app_.quit());
  EXPECT_FALSE(std::filesystem::exists(autosave));
}

TEST_F(AppTest, ANewerAutosaveIsOfferedAndRestoredOrDiscarded) {
  const std::string autosave = (dir_ / ".oval.json.autosave").string();
  key(GLFW_KEY_6);
  const scene::Scene edited = scene();
  ASSERT_TRUE(app_.writeAutosaveNow());
  const scene::Scene original = scene::loadScene(path_);
  // The file's clock ticks coarsely: make the scene file clearly older than its autosave.
  const auto setSceneAge = [&](int seconds) {
    std::filesystem::last_write_time(
        path_, std::filesystem::file_time_type::clock::now() - std::chrono::seconds(seconds));
  };
  setSceneAge(30);

  // Reopened: the offer is open and every other key or click waits for it.
  App again;
  again.open(path_);
  ASSERT_EQ(again.autosaveOffer(), autosave);
  EXPECT_EQ(again.doc().scene(), original);
  again.onKey(GLFW_KEY_4, 0, false, false);
  EXPECT_EQ(again.doc().scene(), original);
  again.tickAutosave(100.0);
  again.tickAutosave(200.0);
  EXPECT_EQ(scene::loadAutosave(autosave), edited);  // untouched while offered
  again.onKey(GLFW_KEY_R, 0, false, false);
  EXPECT_FALSE(again.autosaveOffer());
  EXPECT_EQ(again.doc().scene(), edited);
  EXPECT_TRUE(again.doc().dirty());
  EXPECT_FALSE(again.roadEditor());  // R answered the question; it did not toggle the editor
  ASSERT_TRUE(again.edit().undo());  // restoring is one undo step
  EXPECT_EQ(again.doc().scene(), original);

  // Discard removes the file; an autosave older than the scene file is not offered.
  App third;
  third.open(path_);
  ASSERT_TRUE(third.autosaveOffer());
  third.onKey(GLFW_KEY_D, 0, false, false);
  EXPECT_FALSE(third.autosaveOffer());
  EXPECT_FALSE(std::filesystem::exists(autosave));
  ASSERT_TRUE(app_.edit().moveKeyframe(0, 0, {1.0, 2.0}));
  ASSERT_TRUE(app_.writeAutosaveNow());
  setSceneAge(-30);  // saved by another program after the autosave
  App fourth;
  fourth.open(path_);
  EXPECT_FALSE(fourth.autosaveOffer());
  EXPECT_TRUE(std::filesystem::exists(autosave));  // not offered, not deleted either
  // Quitting with the offer unanswered keeps the autosave.
  setSceneAge(30);
  App fifth;
  fifth.open(path_);
  ASSERT_TRUE(fifth.autosaveOffer());
  fifth.requestQuit();
  EXPECT_TRUE(fifth.quit());
  EXPECT_TRUE(std::filesystem::exists(autosave));
}

TEST_F(AppTest, RoadEditorDragsInsertsAndDeletes) {
  const geometry::Ring loop = scene().road.rings[0];
  // Locked: dragging a vertex pans instead.
  drag(pixel(loop[0]), pixel(loop[0]) + glm::dvec2(20, 0));
  EXPECT_EQ(scene().road.rings[0], loop);
  app_.fitView();
  key(GLFW_KEY_R);
  const glm::dvec2 target = pixel(loop[0]) + glm::dvec2(30, -10);
  drag(pixel(loop[0]), target);
  EXPECT_NEAR(glm::distance(scene().road.rings[0][0], app_.view().toWorld(target)), 0.0, 1e-9);
  EXPECT_EQ(scene().road.rings[0].size(), loop.size());
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);  // the whole drag is one step
  EXPECT_EQ(scene().road.rings[0], loop);
  // Click the middle of edge 5: a vertex there, after vertex 5.
  const glm::dvec2 middle = 0.5 * (loop[5] + loop[6]);
  press(pixel(middle));
  release();
  ASSERT_EQ(scene().road.rings[0].size(), loop.size() + 1);
  EXPECT_NEAR(glm::distance(scene().road.rings[0][6], middle), 0.0, 1e-6);
  // Off the window: deleted.
  drag(pixel(loop[20]), glm::dvec2(-40, 300));
  EXPECT_EQ(scene().road.rings[0].size(), loop.size());
  for (const glm::dvec2& p : scene().road.rings[0]) EXPECT_NE(p, loop[20]);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  EXPECT_EQ(scene().road.rings[0].size(), loop.size() + 1);
}

TEST_F(AppTest, DeletingBelowThreeVerticesPutsTheVertexBack) {
  scene::Scene s = scene();
  s.road.rings[0] = {{-100, -60}, {100, -60}, {0, 60}};
  app_.edit().replaceScene(s);
  app_.fitView();
  key(GLFW_KEY_R);
  drag(pixel({0, 60}), glm::dvec2(450, -50));
  EXPECT_EQ(scene().road.rings[0], s.road.rings[0]);
}

TEST_F(AppTest, CarsAreSelectedThenTheirKeyframesDraggedAndTurned) {
  const scene::Car car = scene().cars[0];
  const glm::dvec2 k0 = car.track.keyframes[0].position;
  const glm::dvec2 k1 = car.track.keyframes[1].position;
  press(pixel(k0));
  release();
  EXPECT_EQ(app_.selectedCar(), 0);
  EXPECT_FALSE(app_.doc().dirty());  // selecting changes nothing
  const glm::dvec2 target = pixel(k1) + glm::dvec2(15, 10);
  drag(pixel(k1), target);
  EXPECT_EQ(app_.selectedKeyframe(), 1);
  const glm::dvec2 moved = scene().cars[0].track.keyframes[1].position;
  EXPECT_NEAR(glm::distance(moved, app_.view().toWorld(target)), 0.0, 1e-9);
  EXPECT_EQ(scene().cars[0].track.keyframes[0], car.track.keyframes[0]);
  // The heading dot: drag it a quarter turn round the keyframe.
  const double h = scene().cars[0].track.keyframes[1].headingDeg;
  const glm::dvec2 tip = headingHandle(scene(), 0, 1);
  const glm::dvec2 arm = tip - moved;
  drag(pixel(tip), pixel(moved + glm::dvec2(-arm.y, arm.x)));
  EXPECT_NEAR(scene().cars[0].track.keyframes[1].headingDeg, h + 90.0, 1e-6);
  // Clicking empty space deselects.
  press(glm::dvec2(890, 670));
  release();
  EXPECT_EQ(app_.selectedCar(), -1);
}

TEST_F(AppTest, WheelZoomsAroundTheCursor) {
  const glm::dvec2 at{700, 200};
  app_.onCursor(at);
  const glm::dvec2 before = app_.view().toWorld(at);
  const double upp = app_.view().camera.unitsPerPixel;
  app_.onScroll(2.0, false);
  EXPECT_LT(app_.view().camera.unitsPerPixel, upp);
  const glm::dvec2 after = app_.view().toWorld(at);
  EXPECT_NEAR(after.x, before.x, 1e-9);
  EXPECT_NEAR(after.y, before.y, 1e-9);
  app_.onScroll(1.0, true);  // over a panel: ignored
  EXPECT_NEAR(app_.view().toWorld(at).x, before.x, 1e-9);
}

TEST_F(AppTest, SelectionSurvivesFewerCarsAndKeyframes) {
  app_.selectCar(2);
  app_.selectKeyframe(4);
  ASSERT_EQ(app_.selectedCar(), 2);
  ASSERT_EQ(app_.selectedKeyframe(), 4);
  key(GLFW_KEY_1, GLFW_MOD_SHIFT);
  EXPECT_EQ(app_.selectedCar(), -1);
  EXPECT_EQ(app_.selectedKeyframe(), -1);
  const render::DrawList list = app_.drawList();
  EXPECT_FALSE(list.cars.empty());
}

/// The derived data the app holds equals what scene::derive() computes from scratch.
void expectDerivedFresh(App& app) {
  app.updateDerived();
  const scene::Derived fresh =
      scene::derive(app.doc().scene(), scene::previewLevel(app.doc().scene()), app.showPreview());
  EXPECT_EQ(app.pipeline().derived().validation.valid, fresh.validation.valid);
  EXPECT_EQ(app.pipeline().derived().validation.problems, fresh.validation.problems);
  EXPECT_TRUE(roadloop::test::figuresAgree(app.doc().scene().road,
                                           app.pipeline().derived().validation, fresh.validation));
  EXPECT_EQ(app.pipeline().derived().validation.orientation, fresh.validation.orientation);
  EXPECT_EQ(app.pipeline().derived().triangulation.triangles.size(),
            fresh.triangulation.triangles.size());
  EXPECT_NEAR(app.pipeline().derived().triangulation.area, fresh.triangulation.area,
              1e-9 * std::abs(fresh.triangulation.area) + 1e-12);
  // The preview once: in doubles while the curvature comb is drawn, else in floats (the
  // fresh one's points rounded: the same stencils applied to the same points).
  if (app.showComb() && app.showPreview()) {
    EXPECT_TRUE(app.pipeline().derived().floatPreview.rings.empty());
    EXPECT_EQ(app.pipeline().derived().preview, fresh.preview);
  } else {
    EXPECT_TRUE(app.pipeline().derived().preview.rings.empty());
    EXPECT_EQ(app.pipeline().derived().floatPreview, roadloop::test::inFloat(fresh.preview));
  }
  EXPECT_EQ(app.pipeline().derived().trajectories, fresh.trajectories);
}

TEST_F(AppTest, AVertexDragUpdatesDerivedDataIncrementally) {
  key(GLFW_KEY_R);
  const geometry::Ring loop = scene().road.rings[0];
  const std::uint64_t before = app_.pipeline().version();
  press(pixel(loop[3]));
  ASSERT_EQ(app_.drag().kind, Drag::Kind::Vertex);
  for (int i = 1; i <= 6; ++i) {
    app_.onCursor(pixel(loop[3]) + glm::dvec2(3.0 * i, -2.0 * i));
    app_.updateDerived();
    EXPECT_EQ(app_.pipeline().lastUpdate(), geometry::LiveUpdate::Incremental);
    expectDerivedFresh(app_);
  }
  EXPECT_GT(app_.pipeline().version(), before);
  // Across the road: invalid (a full update), the crossing listed and drawn.
  app_.onCursor(pixel(loop[30]) + glm::dvec2(0, 40));
  app_.updateDerived();
  EXPECT_FALSE(app_.pipeline().derived().validation.valid);
  expectDerivedFresh(app_);
  const render::DrawList& layer = app_.sceneLayer();
  EXPECT_FALSE(layer.markers.empty());  // the problem points
  release();
  // Undo of the drag: the document names the vertex it puts back, the pipeline follows it as
  // a drag step (no road comparison), and everything is equal to a fresh derive again.
  const std::uint64_t comparisons = app_.pipeline().roadComparisons();
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  EXPECT_EQ(scene().road.rings[0], loop);
  expectDerivedFresh(app_);
  EXPECT_EQ(app_.pipeline().roadComparisons(), comparisons);
  EXPECT_TRUE(app_.pipeline().derived().validation.valid);
  // Cars edited, road alone: the road's part stays, the cars' part follows.
  app_.selectCar(0);
  key(GLFW_KEY_2);
  expectDerivedFresh(app_);
  // Preview level and preview off / on: the preview alone is re-evaluated.
  const int level = scene::previewLevel(scene());
  key(GLFW_KEY_RIGHT_BRACKET);
  EXPECT_EQ(scene::previewLevel(scene()), level + 1);
  expectDerivedFresh(app_);
  EXPECT_EQ(app_.pipeline().derived().floatPreview.level, level + 1);
  key(GLFW_KEY_P);
  expectDerivedFresh(app_);
  EXPECT_TRUE(app_.pipeline().derived().floatPreview.rings.empty());
  key(GLFW_KEY_P);
  expectDerivedFresh(app_);
  EXPECT_FALSE(app_.pipeline().derived().floatPreview.rings.empty());
  // The curvature comb on: the preview in doubles (its teeth measured from them); off: in
  // floats again. Each time the preview alone is evaluated again.
  key(GLFW_KEY_K);
  ASSERT_TRUE(app_.showComb());
  expectDerivedFresh(app_);
  EXPECT_FALSE(app_.pipeline().derived().preview.rings.empty());
  key(GLFW_KEY_K);
  expectDerivedFresh(app_);
  EXPECT_FALSE(app_.pipeline().derived().floatPreview.rings.empty());
}

/// The scene layer as a build from scratch gives it, from the pipeline's data as they are.
/// The layer as it is now, with its own copy of every array (the preview's lines and the fill
/// share the pipeline's rings and triangles, which later edits change in place).
render::DrawList owned(const render::DrawList& layer) {
  render::DrawList copy = layer;
  render::ownArrays(copy);
  return copy;
}
std::vector<render::Polyline> ownedLines(const render::DrawList& layer) {
  return owned(layer).polylines;
}

void expectLayerFresh(App& app, const std::string& what) {
  app.updateDerived();
  const render::DrawList& layer = app.sceneLayer();
  render::DrawList fresh;
  render::buildDrawList(app.doc().scene(), app.pipeline().derived(), app.sceneLayerOptions(), fresh,
                        render::Layers::Scene);
  EXPECT_TRUE(layer == fresh) << what;
}

/// A smooth star of n vertices (radius about 1000) with a hole of m, and a car: a road large
/// enough that the viewer holds its checks back during a drag.
scene::Scene bigStar(std::size_t n, std::size_t m) {
  scene::Scene s;
  geometry::Ring loop, hole;
  for (std::size_t i = 0; i < n; ++i) {
    // From 0.3 rad on, so that vertex 0 is not on the road's bounds (moving a vertex there
    // changes the default car size, and the keyframes' outlines with it).
    const double t = 0.3 + 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    const double r = 1000.0 * (1.0 + 0.4 * std::cos(5.0 * t));
    loop.push_back({r * std::cos(t), r * std::sin(t)});
  }
  for (std::size_t i = 0; i < m; ++i) {
    const double t = -2.0 * M_PI * static_cast<double>(i) / static_cast<double>(m);
    hole.push_back({250.0 * std::cos(t), 250.0 * std::sin(t)});
  }
  s.road.rings = {loop, hole};
  scene::Car car;
  for (int k = 0; k < 4; ++k) {
    const double t = M_PI / 2.0 * k;
    car.track.keyframes.push_back({{600.0 * std::cos(t), 600.0 * std::sin(t)},
                                   t * 180.0 / M_PI + 90.0,
                                   20.0,
                                   anim::Mode::Linear,
                                   2.0});
  }
  s.cars.push_back(car);
  return s;
}

TEST_F(AppTest, DragStepsPatchTheSceneLayerToWhatABuildGives) {
  // On a big road (checks held back while dragging) drag steps patch the layer (the fill,
  // the control point, the preview spans) instead of building it again, and each patched
  // layer equals a build: at the loop's first and last vertices (the preview spans wrap
  // around) and a hole's, with the preview on and off. The comb, a crossing and a small road
  // (its checks change the layer at every step) go to a build.
  app_.setDocument(scene::Document(bigStar(24000, 1200)));
  app_.setWindowSize(900, 680, 900);
  key(GLFW_KEY_R);
  ASSERT_TRUE(app_.roadEditor());
  std::uint64_t expected = 0;
  auto dragVertex = [&](std::size_t ring, std::size_t index, glm::dvec2 step, int steps,
                        bool patched) {
    const geometry::Ring& r = scene().road.rings[ring];
    const glm::dvec2 v = r[index];
    app_.zoomTo(v, glm::length(r[(index + 1) % r.size()] - v) / 6.0);  // edges ~6 px
    app_.updateDerived();
    (void)app_.sceneLayer();
    expected = app_.sceneLayerPatches();
    const glm::dvec2 at = pixel(v);
    press(at);
    ASSERT_EQ(app_.drag().kind, Drag::Kind::Vertex) << ring << ":" << index;
    ASSERT_EQ(app_.drag().ring, static_cast<int>(ring));
    ASSERT_EQ(app_.drag().index, static_cast<int>(index));
    for (int i = 1; i <= steps; ++i) {
      const std::vector<render::Polyline> linesBefore = ownedLines(app_.sceneLayer());
      const std::vector<render::TriangleBatch> fillBefore = owned(app_.sceneLayer()).triangles;
      const std::uint64_t versionBefore = app_.sceneLayerVersion();
      app_.onCursor(at + static_cast<double>(i) * step);
      app_.updateDerived();
      const std::string what =
          std::to_string(ring) + ":" + std::to_string(index) + " step " + std::to_string(i);
      // A patch names the lines' points it rewrote (the renderer measures only those again):
      // every point that differs from the layer before is named.
      const App::SceneLayerChange change = app_.sceneLayerChange();
      if (patched) {
        EXPECT_EQ(change.since, versionBefore) << what;
        const std::vector<render::Polyline>& lines = app_.sceneLayer().polylines;
        ASSERT_EQ(lines.size(), linesBefore.size()) << what;
        std::size_t differing = 0;
        for (std::size_t k = 0; k < lines.size(); ++k) {
          const std::vector<glm::vec2>&now = lines[k].pointList(), &was = linesBefore[k].points;
          ASSERT_EQ(now.size(), was.size()) << what;
          for (std::size_t j = 0; j < now.size(); ++j) {
            if (now[j] == was[j]) continue;
            ++differing;
            EXPECT_TRUE(std::any_of(change.lines.begin(), change.lines.end(),
                                    [&](const render::LineChange& c) {
                                      return c.line == k && c.first <= j && j <= c.last;
                                    }))
                << what << ": point " << j << " of line " << k << " changed unnamed";
          }
        }
        EXPECT_GT(differing, 0u) << what;
        // And the fill's vertices and triangles, when the patch names them.
        const std::vector<render::TriangleBatch>& fill = app_.sceneLayer().triangles;
        ASSERT_TRUE(change.fill != nullptr);
        EXPECT_TRUE(change.fill->named) << what;
        if (change.fill->named) {
          ASSERT_EQ(fill.size(), 1u);
          ASSERT_EQ(fillBefore.size(), 1u);
          const auto named = [](const std::vector<std::uint32_t>& list, std::size_t k) {
            return std::find(list.begin(), list.end(), k) != list.end();
          };
          ASSERT_EQ(fill[0].vertices.size(), fillBefore[0].vertices.size());
          for (std::size_t f = 0; f < fill[0].vertices.size(); ++f) {
            if (fill[0].vertices[f] != fillBefore[0].vertices[f]) {
              EXPECT_TRUE(named(change.fill->vertices, f)) << what << ": fill vertex " << f;
            }
          }
          const std::span<const std::uint32_t> now = fill[0].indexList();
          ASSERT_EQ(now.size(), fillBefore[0].indices.size());
          for (std::size_t k = 0; k < now.size(); ++k) {
            if (now[k] != fillBefore[0].indices[k]) {
              EXPECT_TRUE(named(change.fill->triangles, k / 3)) << what << ": fill index " << k;
            }
          }
        }
      } else {
        EXPECT_EQ(change.since, 0u) << what;
      }
      expectLayerFresh(app_, what);
      EXPECT_EQ(app_.pipeline().lastUpdate(), geometry::LiveUpdate::Incremental) << what;
      if (patched) ++expected;
      EXPECT_EQ(app_.sceneLayerPatches(), expected) << what;
    }
    release();
    expectLayerFresh(app_, "after the release");
  };
  const std::size_t n = scene().road.rings[0].size();
  app_.updateDerived();
  dragVertex(0, 3000, {1.0, -1.0}, 4, true);
  dragVertex(0, 0, {-1.0, 1.0}, 4, true);
  dragVertex(0, n - 1, {1.0, 1.0}, 3, true);
  dragVertex(1, 7, {1.0, 0.0}, 3, true);
  key(GLFW_KEY_P);  // the preview off
  ASSERT_FALSE(app_.showPreview());
  dragVertex(0, 5000, {1.0, -1.0}, 3, true);
  key(GLFW_KEY_P);
  key(GLFW_KEY_K, GLFW_MOD_SHIFT);  // the comb: built again each step
  dragVertex(0, 7000, {1.0, 1.0}, 2, false);
  key(GLFW_KEY_K, GLFW_MOD_SHIFT);
  // Undo goes through the same path: the document names the vertex it puts back.
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  expectLayerFresh(app_, "after an undo");
  // Across the road: invalid, the crossing drawn, built again.
  press(pixel(scene().road.rings[0][9000]));
  ASSERT_EQ(app_.drag().kind, Drag::Kind::Vertex);
  app_.onCursor(pixel({0.0, 0.0}));
  expectLayerFresh(app_, "across the road");
  EXPECT_FALSE(app_.pipeline().derived().validation.valid);
  release();
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  expectLayerFresh(app_, "the crossing undone");
  EXPECT_TRUE(app_.pipeline().derived().validation.valid);

  // A small road: every step built, every step equal.
  app_.open(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/ring_road.json");
  app_.setWindowSize(900, 680, 900);
  app_.fitView();
  if (!app_.roadEditor()) key(GLFW_KEY_R);
  dragVertex(1, 2, {1.0, 1.0}, 3, false);
}

TEST_F(AppTest, InsertsAndDeletesPatchTheSceneLayerToWhatABuildGives) {
  // On a big road an inserted or deleted vertex patches the layer (the vertex in or out of the
  // fill, the control line and the preview, the fill's indices, the preview's spans around it)
  // and each patched layer equals a build: inside a ring, at the loop's ends (the preview
  // spans wrap around), in a hole, with the preview on and off, and for undo and redo. A small
  // road (vertex markers) and a crossing go to a build.
  app_.setDocument(scene::Document(bigStar(24000, 1200)));
  app_.setWindowSize(900, 680, 900);
  key(GLFW_KEY_R);
  ASSERT_TRUE(app_.roadEditor());
  app_.updateDerived();
  (void)app_.sceneLayer();
  // The layer's lines and version before each edit: a patch names, for the renderer, each
  // line it changed from the first point that differs (its new size beside it), and leaves
  // the others as they were.
  std::vector<render::Polyline> linesBefore = ownedLines(app_.sceneLayer());
  std::uint64_t versionBefore = app_.sceneLayerVersion();
  const auto expectNamed = [&](const std::string& what) {
    const App::SceneLayerChange change = app_.sceneLayerChange();
    EXPECT_EQ(change.since, versionBefore) << what;
    ASSERT_TRUE(change.fill != nullptr);
    EXPECT_FALSE(change.fill->named) << what << ": every index after the vertex moved";
    const std::vector<render::Polyline>& lines = app_.sceneLayer().polylines;
    ASSERT_EQ(lines.size(), linesBefore.size()) << what;
    std::size_t named = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::vector<glm::vec2>&now = lines[k].pointList(), &was = linesBefore[k].points;
      const auto c = std::find_if(change.lines.begin(), change.lines.end(),
                                  [&](const render::LineChange& l) { return l.line == k; });
      if (c == change.lines.end()) {
        EXPECT_EQ(now, was) << what << ": line " << k << " changed unnamed";
        continue;
      }
      ++named;
      EXPECT_EQ(c->points, now.size()) << what << ": line " << k;
      EXPECT_EQ(c->last + 1, now.size()) << what << ": line " << k;
      ASSERT_LE(c->first, std::min(now.size(), was.size())) << what << ": line " << k;
      for (std::size_t j = 0; j < c->first; ++j)
        ASSERT_EQ(now[j], was[j]) << what << ": point " << j << " of line " << k
                                  << " changed before the named change";
    }
    EXPECT_EQ(named, app_.showPreview() ? 2u : 1u) << what << ": the control line, the preview";
  };
  const auto expectPatched = [&](const std::string& what, bool patched) {
    const std::uint64_t before = app_.sceneLayerPatches();
    expectLayerFresh(app_, what);
    EXPECT_EQ(app_.pipeline().lastUpdate(), geometry::LiveUpdate::Incremental) << what;
    EXPECT_EQ(app_.sceneLayerPatches(), before + (patched ? 1 : 0)) << what;
    if (patched) expectNamed(what);
    linesBefore = ownedLines(app_.sceneLayer());
    versionBefore = app_.sceneLayerVersion();
  };
  const auto insertOn = [&](int ring, int edge, double outwards) {
    const geometry::Ring& r = scene().road.rings[static_cast<std::size_t>(ring)];
    const glm::dvec2 a = r[static_cast<std::size_t>(edge)],
                     b = r[(static_cast<std::size_t>(edge) + 1) % r.size()];
    return app_.edit().insertVertex(ring, edge, 0.5 * (a + b) * outwards);
  };
  const int n = static_cast<int>(scene().road.rings[0].size());
  ASSERT_TRUE(insertOn(0, 3000, 1.0005));
  expectPatched("insert in the loop", true);
  ASSERT_TRUE(insertOn(0, n, 1.0));  // the closing edge: the new vertex is the last one
  expectPatched("insert at the loop's end", true);
  ASSERT_TRUE(app_.edit().deleteVertex(0, 0));
  expectPatched("delete of vertex 0", true);
  ASSERT_TRUE(app_.edit().deleteVertex(1, 7));
  expectPatched("delete in the hole", true);
  ASSERT_TRUE(insertOn(1, 1198, 0.999));
  expectPatched("insert at the hole's end", true);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  expectPatched("undo of the insert", true);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  expectPatched("undo of the delete", true);
  key(GLFW_KEY_Y, GLFW_MOD_CONTROL);
  expectPatched("redo of the delete", true);
  key(GLFW_KEY_P);  // the preview off (a frame, then the insert)
  ASSERT_FALSE(app_.showPreview());
  app_.updateDerived();
  (void)app_.sceneLayer();
  linesBefore = ownedLines(app_.sceneLayer());
  versionBefore = app_.sceneLayerVersion();
  ASSERT_TRUE(insertOn(0, 9000, 1.0005));
  expectPatched("insert without the preview", true);
  key(GLFW_KEY_P);
  // Across the road: invalid, the crossing drawn, built again; and its undo.
  ASSERT_TRUE(app_.edit().insertVertex(0, 12000, {0.0, 0.0}));
  expectLayerFresh(app_, "an insert across the hole");
  EXPECT_FALSE(app_.pipeline().derived().validation.valid);
  key(GLFW_KEY_Z, GLFW_MOD_CONTROL);
  expectLayerFresh(app_, "its undo");
  EXPECT_TRUE(app_.pipeline().derived().validation.valid);

  // A small road: built (its vertex markers), equal all the same.
  app_.open(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/ring_road.json");
  app_.setWindowSize(900, 680, 900);
  app_.fitView();
  if (!app_.roadEditor()) key(GLFW_KEY_R);
  app_.updateDerived();
  (void)app_.sceneLayer();
  ASSERT_TRUE(insertOn(0, 1, 1.0));
  expectPatched("insert on a small road", false);
  ASSERT_TRUE(app_.edit().deleteVertex(0, 2));
  expectPatched("delete on a small road", false);
}

// The scene layer's preview lines and fill show the pipeline's arrays (shareDerived): each
// time those are made again (the comb switching the preview to doubles and back, a new level,
// the preview off and on, a drag step on a big road) the layer is built or patched to what a
// build gives, reading through what it shares (under ASan: never through a freed array).
TEST_F(AppTest, TheSceneLayerFollowsWhereThePreviewIsKept) {
  app_.setDocument(scene::Document(bigStar(24000, 1200)));
  app_.setWindowSize(900, 680, 900);
  app_.fitView();
  key(GLFW_KEY_R);
  const auto previewLines = [&](bool shared) {
    std::size_t lines = 0;
    for (const render::Polyline& line : app_.sceneLayer().polylines) {
      if (line.part != render::Part::Preview) continue;
      ++lines;
      EXPECT_EQ(line.shared != nullptr, shared);
      EXPECT_EQ(line.points.empty(), shared);
    }
    return lines;
  };
  expectLayerFresh(app_, "opened");
  EXPECT_EQ(previewLines(true), 2u);
  ASSERT_EQ(app_.sceneLayer().triangles.size(), 1u);
  EXPECT_EQ(app_.sceneLayer().triangles[0].shared,
            &app_.pipeline().derived().triangulation.triangles);
  key(GLFW_KEY_K);  // the comb: the preview in doubles, the layer's lines copies
  expectLayerFresh(app_, "comb on");
  EXPECT_EQ(previewLines(false), 2u);
  key(GLFW_KEY_RIGHT_BRACKET);
  expectLayerFresh(app_, "comb on, level up");
  key(GLFW_KEY_K);
  expectLayerFresh(app_, "comb off");
  EXPECT_EQ(previewLines(true), 2u);
  key(GLFW_KEY_LEFT_BRACKET);
  expectLayerFresh(app_, "level down");
  key(GLFW_KEY_P);
  expectLayerFresh(app_, "preview off");
  EXPECT_EQ(previewLines(true), 0u);
  key(GLFW_KEY_P);
  expectLayerFresh(app_, "preview on");
  EXPECT_EQ(previewLines(true), 2u);
  // A drag step patches the layer; the shared rings were changed in place.
  const std::uint64_t patches = app_.sceneLayerPatches();
  const geometry::Ring& loop = app_.doc().scene().road.rings[0];
  const glm::dvec2 v = loop[100];
  press(pixel(v));
  ASSERT_EQ(app_.drag().kind, Drag::Kind::Vertex);
  app_.onCursor(pixel(v) + glm::dvec2(2.0, 1.0));
  expectLayerFresh(app_, "drag step");
  EXPECT_EQ(app_.sceneLayerPatches(), patches + 1);
  release();
  expectLayerFresh(app_, "released");
  // A copy for outside the viewer owns its arrays.
  const render::DrawList copy = app_.drawList();
  for (const render::Polyline& line : copy.polylines) EXPECT_EQ(line.shared, nullptr);
  for (const render::TriangleBatch& batch : copy.triangles) EXPECT_EQ(batch.shared, nullptr);
}

TEST_F(AppTest, LayersAreKeptUntilSomethingChanges) {
  // Nothing changed: the same picture. A vertex moved: the kept layer shows it.
  const render::DrawList before = app_.sceneLayer();
  app_.updateDerived();
  EXPECT_EQ(app_.sceneLayer().polylines.size(), before.polylines.size());
  const glm::dvec2 v = scene().road.rings[0][7];
  const glm::vec2 moved(v + glm::dvec2(0.5, 0.25));
  auto shows = [&](const render::DrawList& l) {
    for (const render::Polyline& p : l.polylines)
      if (!p.dashed && std::find(p.points.begin(), p.points.end(), moved) != p.points.end())
        return true;
    return false;
  };
  EXPECT_FALSE(shows(before));
  ASSERT_TRUE(app_.edit().moveVertex(0, 7, glm::dvec2(moved)));
  app_.updateDerived();
  EXPECT_TRUE(shows(app_.sceneLayer()));
  // The cars move with the clock, the scene layer does not change.
  app_.setPlaying(true);
  const render::DrawList cars0 = app_.carLayer();
  app_.advance(0.5);
  const render::DrawList& cars1 = app_.carLayer();
  ASSERT_EQ(cars0.cars.size(), cars1.cars.size());
  ASSERT_FALSE(cars1.cars.empty());
  EXPECT_NE(cars0.cars[0].position, cars1.cars[0].position);
  // Toggling the preview rebuilds the scene layer without the dashed preview lines.
  auto dashed = [](const render::DrawList& l) {
    return std::count_if(l.polylines.begin(), l.polylines.end(),
                         [](const render::Polyline& p) { return p.dashed; });
  };
  EXPECT_GT(dashed(app_.sceneLayer()), 0);
  key(GLFW_KEY_P);
  app_.updateDerived();
  EXPECT_EQ(dashed(app_.sceneLayer()), 0);
}

}  // namespace
}  // namespace roadloop::viewer
