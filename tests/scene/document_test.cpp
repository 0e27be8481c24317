// The viewer's document: every edit command, its refusals, undo/redo (one step per command or
// gesture), dirty tracking against the file, reload and reset.

#include "roadloop/scene/document.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/scene/io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <string>

namespace roadloop::scene {
namespace {

using anim::Mode;

Scene square() {
  Scene s;
  s.road.rings.push_back({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  Car car;
  car.color = "#d03030";
  for (int i = 0; i < 3; ++i) {
    anim::Keyframe k;
    k.position = {2.0 + 3.0 * i, 2.0 + i};
    k.headingDeg = 30.0 * i;
    k.speed = 1.0 + i;
    k.mode = Mode::Linear;
    k.duration = 1.0 + i;
    car.track.keyframes.push_back(k);
  }
  s.cars.push_back(car);
  return s;
}

/// n points evenly round a circle of radius r about the origin.
geometry::Ring circle(int n, double r) {
  geometry::Ring ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    ring.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return ring;
}

std::string ovalPath() {
  return std::string(ROADLOOP_SOURCE_DIR) + "/scenes/oval.json";
}

class DocumentFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("roadloop-document-test-" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST(Document, StartsCleanWithoutHistory) {
  Document doc(square());
  EXPECT_FALSE(doc.dirty());
  EXPECT_FALSE(doc.canUndo());
  EXPECT_FALSE(doc.canRedo());
  EXPECT_EQ(doc.scene(), square());
  EXPECT_EQ(doc.asLoaded(), square());
}

TEST(Document, MoveVertexUndoRedo) {
  Document doc(square());
  const auto r0 = doc.revision();
  ASSERT_TRUE(doc.moveVertex(0, 1, {12, -1}));
  EXPECT_EQ(doc.scene().road.rings[0][1], glm::dvec2(12, -1));
  EXPECT_GT(doc.revision(), r0);
  EXPECT_TRUE(doc.dirty());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), square());
  EXPECT_FALSE(doc.dirty());
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.scene().road.rings[0][1], glm::dvec2(12, -1));
  EXPECT_TRUE(doc.dirty());
  EXPECT_FALSE(doc.redo());
}

TEST(Document, MovedVertexNamesOnlyAMoveThatMadeTheCurrentRevision) {
  Document d(square());
  EXPECT_FALSE(d.movedVertex());
  ASSERT_TRUE(d.moveVertex(0, 2, {11, 11}));
  ASSERT_TRUE(d.movedVertex());
  EXPECT_EQ(*d.movedVertex(), (std::array<int, 2>{0, 2}));
  ASSERT_TRUE(d.moveVertex(0, 1, {10, -1}));
  EXPECT_EQ(*d.movedVertex(), (std::array<int, 2>{0, 1}));
  EXPECT_FALSE(d.moveVertex(0, 1, {10, -1}));  // no change: still the last move's revision
  EXPECT_EQ(*d.movedVertex(), (std::array<int, 2>{0, 1}));
  ASSERT_TRUE(d.insertVertex(0, 0, {5, -1}));  // any other change: none
  EXPECT_FALSE(d.movedVertex());
  ASSERT_TRUE(d.moveVertex(0, 0, {-1, -1}));
  ASSERT_TRUE(d.undo());  // undo and redo of a one-vertex step change that vertex alone
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(d.scene().road.rings[0][0], glm::dvec2(0, 0));
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 0}));
  ASSERT_TRUE(d.undo());
  ASSERT_TRUE(d.undo());  // the insert: the ring's size changed
  EXPECT_FALSE(d.movedVertex());
  ASSERT_TRUE(d.redo());
  EXPECT_FALSE(d.movedVertex());
  // A corner set, undone and redone: its vertex.
  ASSERT_TRUE(d.setSharpness(0, 3, 10.0));
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 3}));
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 3}));
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 3}));
  ASSERT_TRUE(d.moveKeyframe(0, 0, {3, 3}));  // not the road: none
  EXPECT_FALSE(d.movedVertex());
  // A drag that also sets the dragged vertex's corner is one vertex; one over two is not.
  d.beginGesture();
  ASSERT_TRUE(d.moveVertex(0, 1, {9, -2}));
  ASSERT_TRUE(d.setSharpness(0, 1, 2.0));
  ASSERT_TRUE(d.moveKeyframe(0, 1, {4, 4}));
  d.endGesture();
  ASSERT_TRUE(d.undo());
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 1}));
  ASSERT_TRUE(d.redo());
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 1}));
  d.beginGesture();
  ASSERT_TRUE(d.moveVertex(0, 1, {9, -3}));
  ASSERT_TRUE(d.moveVertex(0, 2, {11, 12}));
  d.endGesture();
  ASSERT_TRUE(d.undo());
  EXPECT_FALSE(d.movedVertex());
  ASSERT_TRUE(d.redo());
  EXPECT_FALSE(d.movedVertex());
  // A drag back to where it started changes nothing: it may name its vertex.
  const geometry::Road before = d.scene().road;
  d.beginGesture();
  ASSERT_TRUE(d.moveVertex(0, 2, {13, 13}));
  ASSERT_TRUE(d.moveVertex(0, 2, {11, 12}));
  const std::uint64_t revision = d.revision();
  d.endGesture();
  EXPECT_EQ(d.revision(), revision + 1);
  EXPECT_EQ(d.movedVertex(), (std::array<int, 2>{0, 2}));
  EXPECT_EQ(d.scene().road, before);
}

TEST(Document, PresenceChangeNamesAnInsertOrDeleteGestureAndItsUndo) {
  using Change = Document::VertexPresenceChange;
  const auto is = [](const std::optional<Change>& c, int ring, int index, bool inserted) {
    return c && c->ring == ring && c->index == index && c->inserted == inserted;
  };
  Document d(square());
  ASSERT_TRUE(d.insertVertex(0, 1, {10, 5}));
  EXPECT_TRUE(is(d.presenceChange(), 0, 2, true));
  EXPECT_FALSE(d.movedVertex());
  ASSERT_TRUE(d.moveVertex(0, 2, {11, 5}));  // any other change: none
  EXPECT_FALSE(d.presenceChange());
  // A click on an edge and a drag of the new vertex (with a corner): one vertex in or out.
  d.beginGesture();
  ASSERT_TRUE(d.insertVertex(0, 0, {5, 0}));
  ASSERT_TRUE(d.moveVertex(0, 1, {5, -1}));
  ASSERT_TRUE(d.setSharpness(0, 1, 4.0));
  ASSERT_TRUE(d.moveVertex(0, 1, {5, -2}));
  d.endGesture();
  ASSERT_TRUE(d.undo());
  EXPECT_TRUE(is(d.presenceChange(), 0, 1, false));
  ASSERT_TRUE(d.redo());
  EXPECT_TRUE(is(d.presenceChange(), 0, 1, true));
  EXPECT_EQ(d.scene().road.rings[0][1], glm::dvec2(5, -2));
  EXPECT_EQ(d.sharpness(0, 1), 4.0);
  // A vertex dragged, then off the window: deleted.
  d.beginGesture();
  ASSERT_TRUE(d.moveVertex(0, 3, {12, 6}));
  ASSERT_TRUE(d.deleteVertex(0, 3));
  d.endGesture();
  ASSERT_TRUE(d.undo());
  EXPECT_TRUE(is(d.presenceChange(), 0, 3, true));
  ASSERT_TRUE(d.redo());
  EXPECT_TRUE(is(d.presenceChange(), 0, 3, false));
  // A vertex moved and then another one inserted in its place: two vertices, none named.
  d.beginGesture();
  ASSERT_TRUE(d.moveVertex(0, 2, {10, 9}));
  ASSERT_TRUE(d.insertVertex(0, 1, {10, 8}));  // the new vertex 2, the moved one now 3
  d.endGesture();
  ASSERT_TRUE(d.undo());
  EXPECT_FALSE(d.presenceChange());
  EXPECT_FALSE(d.movedVertex());
  ASSERT_TRUE(d.redo());
  EXPECT_FALSE(d.presenceChange());
  // Two vertices inserted in one gesture: none.
  d.beginGesture();
  ASSERT_TRUE(d.insertVertex(0, 0, {3, 0}));
  ASSERT_TRUE(d.insertVertex(0, 0, {2, 0}));
  d.endGesture();
  ASSERT_TRUE(d.undo());
  EXPECT_FALSE(d.presenceChange());
}

TEST(Document, RefusedEditsChangeNothing) {
  Document doc(square());
  const auto r0 = doc.revision();
  EXPECT_FALSE(doc.moveVertex(1, 0, {1, 1}));
  EXPECT_FALSE(doc.moveVertex(0, 4, {1, 1}));
  EXPECT_FALSE(doc.moveVertex(0, 0, {0, 0}));  // same place
  EXPECT_FALSE(doc.moveVertex(0, 0, {NAN, 0}));
  EXPECT_FALSE(doc.insertVertex(0, 4, {1, 1}));
  EXPECT_FALSE(doc.moveKeyframe(1, 0, {1, 1}));
  EXPECT_FALSE(doc.moveKeyframe(0, 3, {1, 1}));
  EXPECT_FALSE(doc.setSpeed(0, 0, -1.0));
  EXPECT_FALSE(doc.setDuration(0, 0, 0.0));
  EXPECT_FALSE(doc.setHeading(0, 0, INFINITY));
  EXPECT_FALSE(doc.setCarsShown(0));
  EXPECT_FALSE(doc.setCarsShown(7));
  EXPECT_FALSE(doc.setKeyframeCount(2));
  EXPECT_FALSE(doc.setKeyframeCount(7));
  EXPECT_FALSE(doc.setKeyframeCount(3));  // already 3
  EXPECT_FALSE(doc.setPreviewLevel(7));
  EXPECT_FALSE(doc.setMode(0, 0, Mode::Linear));  // already linear
  EXPECT_EQ(doc.revision(), r0);
  EXPECT_FALSE(doc.canUndo());
  EXPECT_FALSE(doc.dirty());
}

TEST(Document, InsertVertexGoesAfterTheEdgeStart) {
  Document doc(square());
  ASSERT_TRUE(doc.insertVertex(0, 3, {0, 5}));  // the closing edge, vertex 3 -> vertex 0
  ASSERT_EQ(doc.scene().road.rings[0].size(), 5u);
  EXPECT_EQ(doc.scene().road.rings[0][4], glm::dvec2(0, 5));
  ASSERT_TRUE(doc.insertVertex(0, 0, {5, 0}));
  EXPECT_EQ(doc.scene().road.rings[0][1], glm::dvec2(5, 0));
  EXPECT_EQ(doc.scene().road.rings[0].size(), 6u);
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), square());
}

TEST(Document, DeleteVertexKeepsThree) {
  Document doc(square());
  ASSERT_TRUE(doc.deleteVertex(0, 2));
  EXPECT_EQ(doc.scene().road.rings[0], (geometry::Ring{{0, 0}, {10, 0}, {0, 10}}));
  EXPECT_FALSE(doc.deleteVertex(0, 0));
  EXPECT_EQ(doc.scene().road.rings[0].size(), 3u);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), square());
}

TEST(Document, HolesAreEditedLikeTheLoop) {
  Scene s = square();
  s.road.rings.push_back({{4, 4}, {4, 6}, {6, 6}, {6, 4}});
  Document doc(s);
  ASSERT_TRUE(doc.moveVertex(1, 0, {3, 3}));
  ASSERT_TRUE(doc.insertVertex(1, 1, {5, 7}));
  ASSERT_TRUE(doc.deleteVertex(1, 3));
  EXPECT_EQ(doc.scene().road.rings[1], (geometry::Ring{{3, 3}, {4, 6}, {5, 7}, {6, 4}}));
  EXPECT_EQ(doc.scene().road.rings[0], s.road.rings[0]);
}

TEST(Document, KeyframeFields) {
  Document doc(square());
  ASSERT_TRUE(doc.moveKeyframe(0, 1, {7, 7}));
  ASSERT_TRUE(doc.setHeading(0, 1, 400.0));
  ASSERT_TRUE(doc.setSpeed(0, 1, 0.0));
  ASSERT_TRUE(doc.setDuration(0, 1, 0.25));
  const anim::Keyframe& k = doc.scene().cars[0].track.keyframes[1];
  EXPECT_EQ(k.position, glm::dvec2(7, 7));
  EXPECT_EQ(k.headingDeg, 400.0);
  EXPECT_EQ(k.speed, 0.0);
  EXPECT_EQ(k.duration, 0.25);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), square());
  EXPECT_FALSE(doc.undo());
}

TEST(Document, SetModeOneKeyframeOneCarOrAll) {
  Scene s = square();
  s.cars.push_back(s.cars[0]);
  Document doc(s);
  ASSERT_TRUE(doc.setMode(0, 1, Mode::Bezier));
  EXPECT_EQ(doc.scene().cars[0].track.keyframes[1].mode, Mode::Bezier);
  EXPECT_EQ(doc.scene().cars[0].track.keyframes[0].mode, Mode::Linear);
  EXPECT_EQ(doc.scene().cars[1].track.keyframes[1].mode, Mode::Linear);
  ASSERT_TRUE(doc.setMode(1, -1, Mode::Circular));
  for (const auto& k : doc.scene().cars[1].track.keyframes) EXPECT_EQ(k.mode, Mode::Circular);
  ASSERT_TRUE(doc.setMode(-1, -1, Mode::Bezier));
  for (const auto& car : doc.scene().cars) {
    for (const auto& k : car.track.keyframes) EXPECT_EQ(k.mode, Mode::Bezier);
  }
  EXPECT_FALSE(doc.setMode(-1, -1, Mode::Bezier));
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), s);
}

TEST(Document, SetCarsShownWritesTheSettingAndAddsCars) {
  Document doc(square());
  ASSERT_TRUE(doc.setCarsShown(1));
  ASSERT_TRUE(doc.scene().settings.has_value());
  EXPECT_EQ(doc.scene().settings->carsShown, 1);
  EXPECT_EQ(doc.scene().cars.size(), 1u);
  EXPECT_FALSE(doc.setCarsShown(1));
  ASSERT_TRUE(doc.setCarsShown(4));
  EXPECT_EQ(doc.scene().settings->carsShown, 4);
  ASSERT_EQ(doc.scene().cars.size(), 4u);
  EXPECT_EQ(carsShown(doc.scene()), 4u);
  // The copies drive the same closed path, started one keyframe later, in distinct colours.
  const auto& original = doc.scene().cars[0].track.keyframes;
  const auto& copy = doc.scene().cars[1].track.keyframes;
  ASSERT_EQ(copy.size(), original.size());
  EXPECT_EQ(copy[0], original[1]);
  EXPECT_EQ(copy[2], original[0]);
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = i + 1; j < 4; ++j) {
      EXPECT_NE(doc.scene().cars[i].color, doc.scene().cars[j].color);
    }
  }
  // Fewer again keeps the cars in the file, only shows fewer.
  ASSERT_TRUE(doc.setCarsShown(2));
  EXPECT_EQ(doc.scene().cars.size(), 4u);
  EXPECT_EQ(carsShown(doc.scene()), 2u);
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), square());
}

TEST(Document, SetCarsShownWithoutCarsDrivesRoundTheLoop) {
  Scene s = square();
  s.cars.clear();
  Document doc(s);
  ASSERT_TRUE(doc.setCarsShown(2));
  ASSERT_EQ(doc.scene().cars.size(), 2u);
  for (const auto& k : doc.scene().cars[0].track.keyframes) {
    EXPECT_GT(k.position.x, 0.0);
    EXPECT_LT(k.position.x, 10.0);
    EXPECT_GT(k.position.y, 0.0);
    EXPECT_LT(k.position.y, 10.0);
    EXPECT_GT(k.speed, 0.0);
  }
}

TEST(Document, KeyframeCountGrowsAlongThePathAndKeepsThePeriod) {
  Document doc(Document::load(ovalPath()).scene());
  const Scene before = doc.scene();
  ASSERT_TRUE(doc.setKeyframeCount(6));
  for (std::size_t c = 0; c < before.cars.size(); ++c) {
    const Car& old = before.cars[c];
    const Car& car = doc.scene().cars[c];
    const std::size_t had = old.track.keyframes.size();
    ASSERT_EQ(car.track.keyframes.size(), 6u);
    // The first keyframes stay (but the split one's duration), the period stays.
    for (std::size_t i = 0; i + 1 < had; ++i)
      EXPECT_EQ(car.track.keyframes[i], old.track.keyframes[i]);
    const anim::Timeline oldTimeline(old.track);
    const anim::Timeline newTimeline(car.track);
    EXPECT_NEAR(newTimeline.period(), oldTimeline.period(), 1e-9 * oldTimeline.period());
    if (old.track.closed) {
      // New keyframes are on the old path at their start times.
      for (std::size_t i = had; i < 6; ++i) {
        const double t = newTimeline.segmentStart(i);
        const glm::dvec2 p = oldTimeline.at(t).pose.position;
        EXPECT_NEAR(car.track.keyframes[i].position.x, p.x, 1e-9 * (1 + std::abs(p.x)));
        EXPECT_NEAR(car.track.keyframes[i].position.y, p.y, 1e-9 * (1 + std::abs(p.y)));
        EXPECT_EQ(car.track.keyframes[i].mode, old.track.keyframes[had - 1].mode);
        EXPECT_GE(car.track.keyframes[i].speed, 0.0);
      }
    }
  }
  ASSERT_TRUE(doc.setKeyframeCount(4));
  for (std::size_t c = 0; c < before.cars.size(); ++c) {
    ASSERT_EQ(doc.scene().cars[c].track.keyframes.size(), 4u);
  }
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), before);
}

TEST(Document, KeyframeCountOfAnOpenCarSplitsTheLastSegment) {
  Scene s = square();
  s.cars[0].track.closed = false;
  Document doc(s);
  ASSERT_TRUE(doc.setKeyframeCount(5));
  const auto& keys = doc.scene().cars[0].track.keyframes;
  ASSERT_EQ(keys.size(), 5u);
  EXPECT_EQ(keys.front(), s.cars[0].track.keyframes.front());
  EXPECT_EQ(keys.back(), s.cars[0].track.keyframes.back());
  // Linear segment from (5, 3) to (8, 4) split in three: on the line, facing along it.
  EXPECT_NEAR(keys[2].position.x, 6.0, 1e-12);
  EXPECT_NEAR(keys[2].position.y, 3.0 + 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(keys[2].headingDeg, std::atan2(1.0, 3.0) * 180.0 / M_PI, 1e-6);
  EXPECT_NEAR(keys[1].duration + keys[2].duration + keys[3].duration, 2.0, 1e-12);
  EXPECT_NEAR(keys[2].speed, 2.0, 1e-12);  // the mean of 1, 2, 3
}

TEST(Document, KeyframeExtraFollowsTheKeyframes) {
  Scene s = square();
  s.cars[0].keyframeExtra = {Extra::object(), Extra::object(), Extra::object()};
  s.cars[0].keyframeExtra[2]["note"] = "x";
  Document doc(s);
  ASSERT_TRUE(doc.setKeyframeCount(5));
  EXPECT_EQ(doc.scene().cars[0].keyframeExtra.size(), 5u);
  EXPECT_EQ(doc.scene().cars[0].keyframeExtra[2]["note"], "x");
  ASSERT_TRUE(doc.setKeyframeCount(3));
  EXPECT_EQ(doc.scene().cars[0].keyframeExtra.size(), 3u);
}

TEST(Document, SetPreviewLevel) {
  Document doc(square());
  ASSERT_TRUE(doc.setPreviewLevel(0));
  EXPECT_EQ(previewLevel(doc.scene()), 0);
  EXPECT_FALSE(doc.setPreviewLevel(0));
  ASSERT_TRUE(doc.setPreviewLevel(6));
  EXPECT_EQ(previewLevel(doc.scene()), 6);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(previewLevel(doc.scene()), 0);
}

TEST(Document, GestureIsOneUndoStep) {
  Document doc(square());
  doc.beginGesture();
  EXPECT_TRUE(doc.inGesture());
  for (int i = 1; i <= 10; ++i) ASSERT_TRUE(doc.moveVertex(0, 2, {10.0 + i, 10.0 + i}));
  ASSERT_TRUE(doc.deleteVertex(0, 0));
  doc.endGesture();
  EXPECT_FALSE(doc.inGesture());
  EXPECT_EQ(doc.scene().road.rings[0].size(), 3u);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), square());
  EXPECT_FALSE(doc.canUndo());
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.scene().road.rings[0][1], glm::dvec2(20, 20));
}

TEST(Document, GestureBackToTheStartLeavesNoStep) {
  Document doc(square());
  doc.beginGesture();
  ASSERT_TRUE(doc.moveVertex(0, 2, {11, 11}));
  ASSERT_TRUE(doc.moveVertex(0, 2, {10, 10}));
  doc.endGesture();
  EXPECT_FALSE(doc.canUndo());
  EXPECT_FALSE(doc.dirty());
  doc.beginGesture();
  doc.endGesture();
  EXPECT_FALSE(doc.canUndo());
}

TEST(Document, NewEditDropsRedo) {
  Document doc(square());
  ASSERT_TRUE(doc.moveVertex(0, 0, {1, 1}));
  ASSERT_TRUE(doc.undo());
  EXPECT_TRUE(doc.canRedo());
  ASSERT_TRUE(doc.moveVertex(0, 0, {2, 2}));
  EXPECT_FALSE(doc.canRedo());
}

TEST(Document, UndoHistoryIsBounded) {
  Document doc(square());
  for (std::size_t i = 0; i < Document::kMaxUndoSteps + 20; ++i) {
    ASSERT_TRUE(doc.moveVertex(0, 0, {0.0, -1.0 - static_cast<double>(i)}));
  }
  std::size_t steps = 0;
  while (doc.undo()) ++steps;
  EXPECT_EQ(steps, Document::kMaxUndoSteps);
}

TEST(Document, UndoHistoryHoldsWhatEachStepChanged) {
  // SPEC section 10: 200 vertex moves on a 10^5-vertex road keep 200 vertices, not 200 roads.
  Scene big;
  big.road.rings.push_back(circle(100000, 1000.0));
  Document doc(big);
  for (int i = 0; i < 199; ++i) ASSERT_TRUE(doc.moveVertex(0, i * 37, {0.5 * i, 0.25 * i}));
  const std::size_t roadBytes = 100000 * sizeof(glm::dvec2);
  EXPECT_LT(doc.historyBytes(), 199u * 512u) << "a step per move, a few hundred bytes each";
  EXPECT_LT(doc.historyBytes() * 20, roadBytes);
  // A drag is one step of one vertex however many moves it makes.
  const std::size_t before = doc.historyBytes();
  doc.beginGesture();
  for (int k = 0; k < 1000; ++k) doc.moveVertex(0, 5, {1.0 + k, 2.0});
  doc.endGesture();
  EXPECT_LT(doc.historyBytes() - before, 512u);
  // Undoing everything (200 steps, all kept) gives the road back exactly.
  while (doc.undo()) {
  }
  EXPECT_EQ(doc.scene(), big);
}

TEST(Document, RandomEditsUndoAndRedoLikeWholeSnapshots) {
  // The reference keeps a whole scene per step; the document keeps exchanges. Both must agree
  // after every command, undo and redo, gestures included.
  std::mt19937 rng(7);
  Document doc(square());
  std::vector<Scene> undo, redo;  // reference history
  Scene gestureStart;
  bool inGesture = false;
  const auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  // Reset, undo and redo end an open gesture first (one step when it changed the scene).
  const auto endGesture = [&]() {
    if (!inGesture) return;
    doc.endGesture();
    inGesture = false;
    if (!(doc.scene() == gestureStart)) {
      undo.push_back(gestureStart);
      redo.clear();
      if (undo.size() > Document::kMaxUndoSteps) undo.erase(undo.begin());
    }
  };
  for (int step = 0; step < 3000; ++step) {
    const Scene before = doc.scene();
    const int what = pick(14);
    bool changed = false;
    const int nv = static_cast<int>(doc.scene().road.rings[0].size());
    const glm::dvec2 p{pick(21) - 10.0, pick(21) - 10.0};
    switch (what) {
      case 0:
      case 1:
        changed = doc.moveVertex(0, pick(nv), p);
        break;
      case 2:
        changed = doc.insertVertex(0, pick(nv), p);
        break;
      case 3:
        changed = doc.deleteVertex(0, pick(nv));
        break;
      case 4:
        changed = doc.moveKeyframe(0, pick(3), p);
        break;
      case 5:
        changed = doc.setSpeed(0, pick(3), pick(4));
        break;
      case 6:
        changed = doc.setCarsShown(1 + pick(3));
        break;
      case 7:
        changed = doc.setKeyframeCount(3 + pick(3));
        break;
      case 8:
        changed = doc.setPreviewLevel(pick(7));
        break;
      case 9:
        changed = doc.replaceScene(pick(2) ? square() : before);
        break;
      case 10:
        endGesture();
        changed = doc.resetToLoaded();
        break;
      case 11:
        if (!inGesture) {
          doc.beginGesture();
          gestureStart = doc.scene();
          inGesture = true;
        } else {
          endGesture();
        }
        break;
      case 12: {
        endGesture();
        const Scene now = doc.scene();
        const bool did = doc.undo();
        ASSERT_EQ(did, !undo.empty()) << step;
        if (did) {
          redo.push_back(now);
          ASSERT_EQ(doc.scene(), undo.back()) << step;
          undo.pop_back();
        }
        break;
      }
      case 13: {
        endGesture();
        const Scene now = doc.scene();
        const bool did = doc.redo();
        ASSERT_EQ(did, !redo.empty()) << step;
        if (did) {
          undo.push_back(now);
          ASSERT_EQ(doc.scene(), redo.back()) << step;
          redo.pop_back();
        }
        break;
      }
    }
    if (changed && !inGesture) {
      undo.push_back(before);
      redo.clear();
      if (undo.size() > Document::kMaxUndoSteps) undo.erase(undo.begin());
    }
  }
}

TEST(Document, TheSceneAsLoadedIsReachedWithoutACopyUntilTheWayIsLonger) {
  // No copy of the loaded scene is kept while the history leads back to it in fewer bytes than
  // a copy: 1 000 vertex moves of a 10^5-vertex road (800 past kMaxUndoSteps) keep a few
  // hundred bytes each; well past a copy's worth, the copy is kept and the way dropped.
  Scene big;
  big.road.rings.push_back(circle(100000, 1000.0));
  big.road.corners.push_back({0, 7, 2.5});
  const std::size_t roadBytes = 100000 * sizeof(glm::dvec2);
  Document doc(big);
  std::size_t most = 0;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(doc.moveVertex(0, (i * 37) % 100000, {0.5 * i, 0.25 * i}));
    most = std::max(most, doc.historyBytes());
  }
  EXPECT_LT(doc.historyBytes(), roadBytes / 2) << "the way back: 1 000 moves";
  EXPECT_EQ(doc.loadedCopyBytes(), 0u) << "no copy";
  EXPECT_EQ(doc.asLoaded(), big);
  for (int i = 0; i < 20000; ++i) {
    ASSERT_TRUE(doc.moveVertex(0, (i * 101) % 100000, {-0.5 * i - 1.0, 0.125 * i}));
    most = std::max(most, doc.historyBytes());
  }
  EXPECT_LE(most, roadBytes + Document::kMaxUndoSteps * 512u) << "never more than a copy";
  EXPECT_LT(doc.historyBytes(), Document::kMaxUndoSteps * 512u) << "the way dropped";
  EXPECT_GE(doc.loadedCopyBytes(), roadBytes) << "the copy kept instead";
  EXPECT_EQ(doc.asLoaded(), big);
  ASSERT_TRUE(doc.resetToLoaded());
  EXPECT_EQ(doc.scene(), big);
  EXPECT_FALSE(doc.dirty());
  EXPECT_EQ(doc.loadedCopyBytes(), 0u) << "the scene is the loaded one again";
}

TEST_F(DocumentFile, SavingFillsTheSettingsButNotTheSceneAsLoaded) {
  // save() writes the settings in effect into the scene without an undo step: the scene as
  // loaded keeps none (the way back through the history would not see the fill).
  const std::string path = (dir_ / "square.json").string();
  Document doc(square(), path);
  ASSERT_TRUE(doc.moveVertex(0, 1, {11, 0}));
  doc.save();
  ASSERT_TRUE(doc.scene().settings);
  EXPECT_EQ(doc.asLoaded(), square());
  ASSERT_TRUE(doc.resetToLoaded());
  EXPECT_EQ(doc.scene(), square());
  EXPECT_FALSE(doc.scene().settings);
  // Saved straight after loading: `h` gives back the scene without them.
  Document again(square(), path);
  again.save();
  ASSERT_TRUE(again.resetToLoaded());
  EXPECT_EQ(again.scene(), square());
  // A scene whose settings are complete is saved without a copy of the loaded one.
  Scene set = square();
  set.settings = Settings{};
  set.settings->carsShown = 1;
  set.settings->previewLevel = 3;
  Document full(set, path);
  ASSERT_TRUE(full.moveVertex(0, 1, {11, 0}));
  full.save();
  EXPECT_EQ(full.loadedCopyBytes(), 0u);
  EXPECT_EQ(full.asLoaded(), set);
}

TEST_F(DocumentFile, RandomEditsReloadsAndResetsReachTheSceneAsLoaded) {
  // The reference keeps the loaded scene itself; the document walks its history to it. Reset
  // must give it back after any mix of edits, undo, redo, gestures, saves and reloads (with
  // undo past a reload and an edit that then clears the way ahead). On a road small enough to
  // keep a copy at once, and on one whose way back is kept through more than a hundred steps
  // dropped beyond kMaxUndoSteps before a copy outweighs it (resets and reloads are rare, so
  // the loaded scene gets that far behind).
  for (const int n : {4, 3000}) {
    SCOPED_TRACE(n);
    Scene start = square();
    start.road.rings[0] = circle(n, 10.0);
    start.road.corners.push_back({0, 1, 3.0});
    const std::string path = (dir_ / ("road" + std::to_string(n) + ".json")).string();
    saveScene(start, path);
    Document doc = Document::load(path);
    Scene loaded = doc.scene();
    std::mt19937 rng(11 + n);
    const auto pick = [&](int k) { return std::uniform_int_distribution<int>(0, k - 1)(rng); };
    int resets = 0, reloads = 0, undoneReloads = 0, saves = 0, deepWalks = 0;
    int changes = 0;  // commands that changed the scene since it was loaded or reset
    for (int step = 0; step < 12000; ++step) {
      const int nv = static_cast<int>(doc.scene().road.rings[0].size());
      const glm::dvec2 p{pick(21) - 10.0, pick(21) - 10.0};
      bool changed = false;
      switch (pick(16)) {
        case 0:
        case 1:
        case 2:
          changed = doc.moveVertex(0, pick(nv), p);
          break;
        case 3:
          changed = doc.insertVertex(0, pick(nv), p);
          break;
        case 4:
          changed = doc.deleteVertex(0, pick(nv));
          break;
        case 5:
          changed = doc.setSharpness(0, pick(nv), pick(3));
          break;
        case 6:
          changed = doc.moveKeyframe(0, pick(3), p);
          break;
        case 7:
          changed = doc.setPreviewLevel(pick(7));
          break;
        case 8:
          if (pick(8) == 0) changed = doc.replaceScene(pick(2) ? square() : loaded);
          break;
        case 9:
          if (doc.inGesture()) {
            doc.endGesture();
          } else {
            doc.beginGesture();
          }
          break;
        case 10:
        case 11:
          doc.undo();
          break;
        case 12:
          doc.redo();
          break;
        case 13:
          if (pick(25) == 0) {
            const bool differed = !(doc.scene() == loaded);
            ASSERT_EQ(doc.resetToLoaded(), differed) << step;
            resets += differed;
            changes = 0;
            ASSERT_EQ(doc.scene(), loaded) << step;
          }
          break;
        case 14:
          if (pick(40) == 0) {
            doc.save();
            doc.reload();
            loaded = doc.scene();
            changes = 0;
            ++reloads;
            // Sometimes straight back past it, and on with an edit (redo is cleared).
            if (pick(2) == 0 && doc.undo()) {
              ++undoneReloads;
              doc.moveKeyframe(0, 0, p);
            }
          } else if (pick(40) == 0) {
            doc.save();  // the loaded scene stays
            ++saves;
          }
          break;
        case 15:
          deepWalks += changes > static_cast<int>(Document::kMaxUndoSteps) + 20 &&
                       doc.loadedCopyBytes() == 0;
          ASSERT_EQ(doc.asLoaded(), loaded) << step;
          break;
      }
      changes += changed;
    }
    if (doc.inGesture()) doc.endGesture();
    EXPECT_EQ(doc.asLoaded(), loaded);
    std::printf(
        "n %d: %d resets, %d reloads (%d undone), %d saves, %d walks past the undo limit; "
        "history %zu bytes\n",
        n, resets, reloads, undoneReloads, saves, deepWalks, doc.historyBytes());
    EXPECT_GT(resets, 8);
    EXPECT_GT(undoneReloads, 3);
    if (n > 1000) {
      EXPECT_GT(deepWalks, 20);
    }
  }
}

// --- corners -----------------------------------------------------------------------------

// The brute-force reference for corners: each ring as a list of (point, sharpness) that edits
// insert into and erase from, the road's corners rebuilt from it by a scan.
struct CornerModel {
  std::vector<std::vector<std::pair<glm::dvec2, double>>> rings;

  explicit CornerModel(const geometry::Road& road) {
    for (const geometry::Ring& r : road.rings) {
      rings.emplace_back();
      for (const glm::dvec2& p : r) rings.back().emplace_back(p, 0.0);
    }
    for (const geometry::Corner& c : road.corners) rings[c.ring][c.vertex].second = c.sharpness;
  }
  geometry::Road road() const {
    geometry::Road out;
    for (std::size_t k = 0; k < rings.size(); ++k) {
      out.rings.emplace_back();
      for (std::size_t i = 0; i < rings[k].size(); ++i) {
        out.rings.back().push_back(rings[k][i].first);
        if (rings[k][i].second != 0.0) out.corners.push_back({k, i, rings[k][i].second});
      }
    }
    return out;
  }
};

Scene squareWithHoleAndCorners() {
  Scene s = square();
  s.road.rings[0] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {-5, 5}};
  s.road.rings.push_back({{3, 3}, {4, 3}, {4, 4}, {3, 4}});
  s.road.corners = {{0, 1, 10.0}, {0, 3, 2.5}, {1, 0, 0.5}, {1, 3, 10.0}};
  return s;
}

TEST(Document, CornersFollowTheirVertices) {
  Document doc(squareWithHoleAndCorners());
  ASSERT_TRUE(doc.insertVertex(0, 0, {5, -1}));  // new vertex 1: the corners after it move on
  EXPECT_EQ(doc.scene().road.corners,
            (std::vector<geometry::Corner>{{0, 2, 10.0}, {0, 4, 2.5}, {1, 0, 0.5}, {1, 3, 10.0}}));
  ASSERT_TRUE(doc.deleteVertex(0, 2));  // a cornered vertex: its entry goes
  EXPECT_EQ(doc.scene().road.corners,
            (std::vector<geometry::Corner>{{0, 3, 2.5}, {1, 0, 0.5}, {1, 3, 10.0}}));
  ASSERT_TRUE(doc.deleteVertex(1, 1));  // a hole's vertex before a corner
  EXPECT_EQ(doc.scene().road.corners,
            (std::vector<geometry::Corner>{{0, 3, 2.5}, {1, 0, 0.5}, {1, 2, 10.0}}));
  ASSERT_TRUE(doc.undo());
  ASSERT_TRUE(doc.undo());  // the deleted corner is back, with its sharpness
  EXPECT_EQ(doc.scene().road.corners,
            (std::vector<geometry::Corner>{{0, 2, 10.0}, {0, 4, 2.5}, {1, 0, 0.5}, {1, 3, 10.0}}));
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), squareWithHoleAndCorners());
  ASSERT_TRUE(doc.redo());
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.scene().road.corners,
            (std::vector<geometry::Corner>{{0, 3, 2.5}, {1, 0, 0.5}, {1, 3, 10.0}}));
}

TEST(Document, SetSharpnessIsOneStepAndASliderDragToo) {
  Document doc(squareWithHoleAndCorners());
  EXPECT_EQ(doc.sharpness(0, 1), 10.0);
  EXPECT_EQ(doc.sharpness(0, 0), 0.0);
  EXPECT_EQ(doc.sharpness(7, 0), 0.0);
  EXPECT_FALSE(doc.setSharpness(0, 1, 10.0));  // no change
  EXPECT_FALSE(doc.setSharpness(0, 9, 1.0));   // no vertex 9
  EXPECT_FALSE(doc.setSharpness(2, 0, 1.0));   // no ring 2
  EXPECT_FALSE(doc.setSharpness(0, 0, 10.5));
  EXPECT_FALSE(doc.setSharpness(0, 0, -1.0));
  EXPECT_FALSE(doc.setSharpness(0, 0, std::nan("")));
  EXPECT_FALSE(doc.setSharpness(0, 0, 0.0));  // already none
  EXPECT_FALSE(doc.canUndo());

  ASSERT_TRUE(doc.setSharpness(0, 0, 4.0));
  EXPECT_EQ(doc.scene().road.corners.front(), (geometry::Corner{0, 0, 4.0}));
  ASSERT_TRUE(doc.setSharpness(0, 1, 0.0));  // 0 clears the entry
  EXPECT_EQ(doc.sharpness(0, 1), 0.0);
  EXPECT_EQ(doc.scene().road.corners.size(), 4u);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.sharpness(0, 1), 10.0);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), squareWithHoleAndCorners());
  EXPECT_FALSE(doc.canUndo());

  // A slider drag: one step, holding one exchange however many values it went through.
  const std::size_t bytes = doc.historyBytes();
  doc.beginGesture();
  for (int k = 1; k <= 100; ++k) ASSERT_TRUE(doc.setSharpness(1, 2, k * 0.1));
  doc.endGesture();
  EXPECT_EQ(doc.sharpness(1, 2), 100 * 0.1);
  const std::size_t oneStep = doc.historyBytes() - bytes;
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), squareWithHoleAndCorners());
  EXPECT_FALSE(doc.canUndo());
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(doc.sharpness(1, 2), 100 * 0.1);
  doc.beginGesture();
  ASSERT_TRUE(doc.setSharpness(1, 2, 3.0));
  EXPECT_EQ(doc.historyBytes() - bytes, oneStep);
  doc.setSharpness(1, 2, 5.0);
  ASSERT_TRUE(doc.setSharpness(1, 2, 100 * 0.1));  // back to the start: no step
  doc.endGesture();
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), squareWithHoleAndCorners());
}

TEST(Document, RandomEditsKeepCornersLikeABruteForceRenumbering) {
  std::mt19937 rng(11);
  const auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  Document doc(squareWithHoleAndCorners());
  CornerModel model(doc.scene().road);
  std::vector<CornerModel> undo, redo;
  CornerModel gestureStart = model;
  bool inGesture = false;
  const auto same = [](const CornerModel& a, const CornerModel& b) { return a.road() == b.road(); };
  const auto endGesture = [&]() {
    if (!inGesture) return;
    doc.endGesture();
    inGesture = false;
    if (!same(model, gestureStart)) {
      undo.push_back(gestureStart);
      redo.clear();
    }
  };
  for (int step = 0; step < 4000; ++step) {
    const CornerModel before = model;
    const int ring = pick(2);
    auto& r = model.rings[static_cast<std::size_t>(ring)];
    const int n = static_cast<int>(r.size());
    const int i = pick(n);
    const glm::dvec2 p{pick(21) - 10.0, pick(21) - 10.0};
    bool changed = false;
    switch (pick(8)) {
      case 0:
        changed = doc.moveVertex(ring, i, p);
        if (changed) r[static_cast<std::size_t>(i)].first = p;
        break;
      case 1:
        changed = doc.insertVertex(ring, i, p);
        if (changed) r.insert(r.begin() + i + 1, {p, 0.0});
        break;
      case 2:
        changed = doc.deleteVertex(ring, i);
        if (changed) r.erase(r.begin() + i);
        break;
      case 3:
      case 4: {
        const double s = pick(3) == 0 ? 0.0 : pick(3) == 0 ? 10.0 : pick(40) * 0.25;
        changed = doc.setSharpness(ring, i, s);
        EXPECT_EQ(changed, r[static_cast<std::size_t>(i)].second != s) << step;
        r[static_cast<std::size_t>(i)].second = s;
        break;
      }
      case 5:
        if (!inGesture) {
          doc.beginGesture();
          gestureStart = model;
          inGesture = true;
        } else {
          endGesture();
        }
        break;
      case 6:
        endGesture();
        ASSERT_EQ(doc.undo(), !undo.empty()) << step;
        if (!undo.empty()) {
          redo.push_back(model);
          model = undo.back();
          undo.pop_back();
        }
        break;
      case 7:
        endGesture();
        ASSERT_EQ(doc.redo(), !redo.empty()) << step;
        if (!redo.empty()) {
          undo.push_back(model);
          model = redo.back();
          redo.pop_back();
        }
        break;
    }
    if (changed && !inGesture) {
      undo.push_back(before);
      redo.clear();
    }
    while (undo.size() > Document::kMaxUndoSteps) undo.erase(undo.begin());
    ASSERT_EQ(doc.scene().road, model.road()) << step;
    ASSERT_EQ(geometry::cornersProblem(doc.scene().road), "") << step;
  }
}

// Whether road b differs from road a in vertex v alone (its position, its corner, both or
// neither): a scan of both roads, independent of the document's exchanges.
::testing::AssertionResult differsAtMostIn(const geometry::Road& a, const geometry::Road& b,
                                           std::array<int, 2> v) {
  if (a.rings.size() != b.rings.size()) return ::testing::AssertionFailure() << "ring count";
  for (std::size_t k = 0; k < a.rings.size(); ++k) {
    if (a.rings[k].size() != b.rings[k].size())
      return ::testing::AssertionFailure() << "ring " << k << " size";
    for (std::size_t i = 0; i < a.rings[k].size(); ++i)
      if (a.rings[k][i] != b.rings[k][i] &&
          std::array<int, 2>{static_cast<int>(k), static_cast<int>(i)} != v)
        return ::testing::AssertionFailure() << "vertex " << k << ":" << i << " moved";
  }
  const auto others = [&](const std::vector<geometry::Corner>& corners) {
    std::vector<geometry::Corner> out;
    for (const geometry::Corner& c : corners)
      if (std::array<int, 2>{static_cast<int>(c.ring), static_cast<int>(c.vertex)} != v)
        out.push_back(c);
    return out;
  };
  if (others(a.corners) != others(b.corners))
    return ::testing::AssertionFailure() << "another corner changed";
  return ::testing::AssertionSuccess();
}

TEST(Document, RandomEditsUndoAndRedoNameTheOneVertexTheyChange) {
  // Whenever movedVertex() names a vertex, the road differs from the one before in that vertex
  // alone (checked by scanning both); and it does name it for every moveVertex and
  // setSharpness, and for the undo and redo of every step whose road edits all touched one
  // vertex (the reference below records which vertices each step's commands touched).
  std::mt19937 rng(5);
  const auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  Document doc(squareWithHoleAndCorners());
  struct Touched {
    std::set<std::array<int, 2>> vertices;
    bool other = false;  // an insert or delete
    std::optional<std::array<int, 2>> one() const {
      if (other || vertices.size() != 1) return std::nullopt;
      return *vertices.begin();
    }
  };
  std::vector<Touched> undo, redo;
  Touched gesture;
  Scene gestureStart;
  bool inGesture = false;
  int named = 0, namedUndoRedo = 0, presenceNamed = 0;
  const auto endGesture = [&]() {
    if (!inGesture) return;
    doc.endGesture();
    inGesture = false;
    if (doc.scene() != gestureStart) {
      undo.push_back(gesture);
      redo.clear();
    }
  };
  for (int step = 0; step < 4000; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const geometry::Road before = doc.scene().road;
    const std::uint64_t revision = doc.revision();
    const int ring = pick(2);
    const int n = static_cast<int>(doc.scene().road.rings[static_cast<std::size_t>(ring)].size());
    const int i = pick(n);
    const glm::dvec2 p{pick(21) - 10.0, pick(21) - 10.0};
    bool changed = false;
    Touched touched;
    std::optional<std::array<int, 2>> expected;  // what movedVertex() must name
    std::optional<bool> presence;  // presenceChange() must name an insert (true) or delete
    switch (pick(10)) {
      case 0:
      case 1:
        changed = doc.moveVertex(ring, i, p);
        touched.vertices.insert({ring, i});
        expected = std::array<int, 2>{ring, i};
        break;
      case 2:
        changed = doc.insertVertex(ring, i, p);
        touched.other = true;
        if (changed) presence = true;
        break;
      case 3:
        changed = doc.deleteVertex(ring, i);
        touched.other = true;
        if (changed) presence = false;
        break;
      case 4:
      case 5:
        changed = doc.setSharpness(ring, i, pick(3) == 0 ? 0.0 : pick(40) * 0.25);
        touched.vertices.insert({ring, i});
        expected = std::array<int, 2>{ring, i};
        break;
      case 6:
        changed = doc.moveKeyframe(0, pick(3), p);  // the cars: not the road
        break;
      case 7:
        if (!inGesture) {
          doc.beginGesture();
          gesture = {};
          gestureStart = doc.scene();
          inGesture = true;
        } else {
          endGesture();
        }
        break;
      case 8:
        endGesture();
        ASSERT_EQ(doc.undo(), !undo.empty());
        if (!undo.empty()) {
          expected = undo.back().one();
          redo.push_back(undo.back());
          undo.pop_back();
          namedUndoRedo += expected ? 1 : 0;
        }
        break;
      case 9:
        endGesture();
        ASSERT_EQ(doc.redo(), !redo.empty());
        if (!redo.empty()) {
          expected = redo.back().one();
          undo.push_back(redo.back());
          redo.pop_back();
          namedUndoRedo += expected ? 1 : 0;
        }
        break;
    }
    if (changed) {
      if (inGesture) {
        gesture.vertices.insert(touched.vertices.begin(), touched.vertices.end());
        gesture.other = gesture.other || touched.other;
      } else {
        undo.push_back(touched);
        redo.clear();
      }
    }
    while (undo.size() > Document::kMaxUndoSteps) undo.erase(undo.begin());
    if (doc.revision() == revision) continue;
    if (const auto v = doc.movedVertex()) {
      ++named;
      ASSERT_TRUE(differsAtMostIn(before, doc.scene().road, *v));
    }
    if (expected) {
      ASSERT_EQ(doc.movedVertex(), expected);
    }
    // presenceChange(): the road with that vertex taken out of the one that has it is the
    // other one; and every insert and delete names its vertex.
    if (const auto c = doc.presenceChange()) {
      ASSERT_FALSE(doc.movedVertex());
      ++presenceNamed;
      const geometry::Road& with = c->inserted ? doc.scene().road : before;
      const geometry::Road& without = c->inserted ? before : doc.scene().road;
      ASSERT_TRUE(c->ring >= 0 && static_cast<std::size_t>(c->ring) < with.rings.size());
      geometry::Road taken = with;
      const auto k = static_cast<std::size_t>(c->ring), at = static_cast<std::size_t>(c->index);
      ASSERT_LT(at, taken.rings[k].size());
      taken.rings[k].erase(taken.rings[k].begin() + static_cast<std::ptrdiff_t>(at));
      std::vector<geometry::Corner> corners;
      for (geometry::Corner corner : taken.corners) {
        if (corner.ring == k && corner.vertex == at) continue;
        if (corner.ring == k && corner.vertex > at) --corner.vertex;
        corners.push_back(corner);
      }
      taken.corners = corners;
      ASSERT_EQ(taken, without);
    }
    if (presence) {
      ASSERT_TRUE(doc.presenceChange());
      EXPECT_EQ(doc.presenceChange()->inserted, *presence);
    }
  }
  std::printf("named %d, of undos and redos %d; inserts and deletes named %d\n", named,
              namedUndoRedo, presenceNamed);
  EXPECT_GT(namedUndoRedo, 100);
  EXPECT_GT(presenceNamed, 300);
}

TEST_F(DocumentFile, SaveReloadAndReset) {
  const std::string path = (dir_ / "oval.json").string();
  std::filesystem::copy_file(ovalPath(), path);
  Document doc = Document::load(path);
  EXPECT_EQ(doc.path(), path);
  const Scene loaded = doc.scene();
  ASSERT_TRUE(doc.setKeyframeCount(4));
  ASSERT_TRUE(doc.setCarsShown(2));
  ASSERT_TRUE(doc.setMode(-1, -1, Mode::Circular));
  EXPECT_TRUE(doc.dirty());
  doc.save();
  EXPECT_FALSE(doc.dirty());
  const Scene saved = loadScene(path);
  EXPECT_EQ(saved, doc.scene());
  EXPECT_EQ(saved.settings->carsShown, 2);
  for (const auto& car : saved.cars) {
    ASSERT_EQ(car.track.keyframes.size(), 4u);
    for (const auto& k : car.track.keyframes) EXPECT_EQ(k.mode, Mode::Circular);
  }
  // h returns to the scene as loaded, and that is dirty now (the file holds the saved one).
  ASSERT_TRUE(doc.resetToLoaded());
  EXPECT_EQ(doc.scene(), loaded);
  EXPECT_TRUE(doc.dirty());
  EXPECT_FALSE(doc.resetToLoaded());
  // l reads the file back: the saved scene, clean, and it is the new "as loaded".
  doc.reload();
  EXPECT_EQ(doc.scene(), saved);
  EXPECT_EQ(doc.asLoaded(), saved);
  EXPECT_FALSE(doc.dirty());
  // Both were undoable steps.
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.scene(), loaded);
}

TEST_F(DocumentFile, SaveWritesTheSettingsInEffect) {
  // SPEC section 6: `s` writes settings.cars_shown and settings.preview_level always.
  const std::string path = (dir_ / "square.json").string();
  Document doc(square(), path);
  ASSERT_FALSE(doc.scene().settings);
  const std::uint64_t revision = doc.revision();
  doc.save();
  const Scene saved = loadScene(path);
  ASSERT_TRUE(saved.settings);
  EXPECT_EQ(saved.settings->carsShown, 1);
  EXPECT_EQ(saved.settings->previewLevel, 3);
  EXPECT_EQ(saved, doc.scene());
  EXPECT_EQ(doc.revision(), revision);  // the same scene in effect: nothing to redraw or undo
  EXPECT_FALSE(doc.canUndo());
  EXPECT_FALSE(doc.dirty());
  // Values already set are kept as they are.
  ASSERT_TRUE(doc.setPreviewLevel(5));
  doc.save();
  EXPECT_EQ(loadScene(path).settings->previewLevel, 5);
  EXPECT_EQ(loadScene(path).settings->carsShown, 1);
}

TEST_F(DocumentFile, ResetToLoadedWithoutSavingIsClean) {
  const std::string path = (dir_ / "oval.json").string();
  std::filesystem::copy_file(ovalPath(), path);
  Document doc = Document::load(path);
  ASSERT_TRUE(doc.moveVertex(0, 0, {101, 1}));
  EXPECT_TRUE(doc.dirty());
  ASSERT_TRUE(doc.resetToLoaded());
  EXPECT_FALSE(doc.dirty());
}

TEST_F(DocumentFile, FailedSaveAndLoadKeepTheDocument) {
  const std::string path = (dir_ / "missing" / "oval.json").string();
  Document doc(square(), path);
  ASSERT_TRUE(doc.moveVertex(0, 0, {1, 1}));
  EXPECT_THROW(doc.save(), FileError);
  EXPECT_TRUE(doc.dirty());
  const Scene now = doc.scene();
  EXPECT_THROW(doc.reload(), FileError);
  EXPECT_EQ(doc.scene(), now);
  EXPECT_TRUE(doc.dirty());
  Document none(square());
  EXPECT_THROW(none.save(), std::logic_error);
}

}  // namespace
}  // namespace roadloop::scene
