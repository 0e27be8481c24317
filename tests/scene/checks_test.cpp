// checkScene(): off_road intervals against crossing times known in closed form (linear motion
// across a known boundary), cars inside, in a hole, on the boundary; speed_clamped with the factor
// computed here from SPEC's arc length; order, skipping rules, and well-formed intervals on random
// tracks and on every example scene (each 60 Hz sample agrees with the intervals).
#include "roadloop/scene/checks.hpp"

#include "roadloop/anim/validation.hpp"
#include "roadloop/geometry/validate.hpp"
#include "roadloop/scene/io.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

using anim::Keyframe;
using anim::Mode;
using geometry::Ring;
using geometry::Road;
using roadloop::test::car;
using roadloop::test::key;
using roadloop::test::scene;
using Intervals = std::vector<std::pair<double, double>>;

const Ring kSquare{{0, 0}, {10, 0}, {10, 10}, {0, 10}};

/// The off_road intervals checkScene reports for car `index` (empty when none).
Intervals offRoad(const std::vector<Warning>& warnings, std::size_t index) {
  for (const Warning& w : warnings)
    if (w.kind == WarningKind::OffRoad && w.car == index) return w.intervals;
  return {};
}

TEST(Checks, KindNamesAreSpecs) {
  EXPECT_EQ(kindName(WarningKind::OffRoad), "off_road");
  EXPECT_EQ(kindName(WarningKind::SpeedClamped), "speed_clamped");
}

/// Sample k's time, k / 60 s, computed as the check computes it.
double sampleTime(long k) {
  return static_cast<double>(k) / 60.0;
}

/// The first sample time after t and the last one before it (t itself not being one).
double firstSampleAfter(double t) {
  long k = static_cast<long>(std::floor(t * 60.0));
  while (sampleTime(k) <= t) ++k;
  while (k > 0 && sampleTime(k - 1) > t) --k;
  return sampleTime(k);
}
double lastSampleBefore(double t) {
  long k = static_cast<long>(std::ceil(t * 60.0));
  while (sampleTime(k) >= t) --k;
  while (sampleTime(k + 1) < t) ++k;
  return sampleTime(k);
}

TEST(Checks, CarAcrossANotchGetsTheSampleTimesAroundTheCrossings) {
  // A U-shaped loop: the notch 10 < x < 20, y > 5 is not road. The car drives y = 10 from
  // x = 5.3 to 25.3 in 4 s, so it is off road exactly for 0.94 < t < 2.94; the interval's ends
  // are the first and last samples k / 60 inside that (SPEC section 4: no refinement).
  const Ring u{{0, 0}, {30, 0}, {30, 20}, {20, 20}, {20, 5}, {10, 5}, {10, 20}, {0, 20}};
  const Scene s =
      scene(Road{{u}}, {car({key({5.3, 10}, 0, 0, Mode::Linear, 4.0), key({25.3, 10})}, false)});
  const std::vector<Warning> warnings = checkScene(s);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].kind, WarningKind::OffRoad);
  EXPECT_EQ(warnings[0].car, 0u);
  ASSERT_EQ(warnings[0].intervals.size(), 1u);
  const auto [t0, t1] = warnings[0].intervals[0];
  EXPECT_EQ(t0, sampleTime(57));   // 0.94 s is sample 56.4
  EXPECT_EQ(t1, sampleTime(176));  // 2.94 s is sample 176.4
}

TEST(Checks, RandomLinearExitsMatchTheAnalyticTime) {
  // Open tracks from inside the square across its right edge x = 10 to outside: off road from
  // t = T (10 - x0) / (x1 - x0) to the end of the run, sampled at k / 60 up to the end.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> in(1.0, 9.0), out(10.5, 30.0), dur(0.2, 7.0);
  for (int trial = 0; trial < 200; ++trial) {
    const glm::dvec2 p0{in(rng), in(rng)}, p1{out(rng), in(rng)};
    const double T = dur(rng);
    const Scene s = scene(Road{{kSquare}}, {car({key(p0, 0, 0, Mode::Linear, T), key(p1)}, false)});
    const Intervals got = offRoad(checkScene(s), 0);
    ASSERT_EQ(got.size(), 1u) << trial;
    const double exit = T * (10.0 - p0.x) / (p1.x - p0.x);
    EXPECT_EQ(got[0].first, firstSampleAfter(exit)) << trial;
    long last = static_cast<long>(std::floor(T * 60.0));
    while (sampleTime(last + 1) <= T) ++last;
    while (sampleTime(last) > T) --last;
    EXPECT_EQ(got[0].second, sampleTime(last)) << trial;  // the last sample of the run
  }
}

TEST(Checks, ClosedTrackOutsideTheLoopAndBack) {
  // Out to x = 15 in 2 s and back in 2 s: off road for 1 < t < 3 of the 4 s period; at t = 1
  // and t = 3 it is on the edge, which is road.
  const Scene s =
      scene(Road{{kSquare}},
            {car({key({5, 5}, 0, 0, Mode::Linear, 2.0), key({15, 5}, 0, 0, Mode::Linear, 2.0)})});
  const Intervals got = offRoad(checkScene(s), 0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].first, sampleTime(61));
  EXPECT_EQ(got[0].second, sampleTime(179));
  EXPECT_EQ(got[0].first, firstSampleAfter(1.0));
  EXPECT_EQ(got[0].second, lastSampleBefore(3.0));
}

TEST(Checks, OffRoadAcrossTheWrapOfAClosedTrackIsTwoIntervals) {
  // Starts outside: off for t < 1 and for t > 3 of the period 4; the wrap is not merged.
  const Scene s =
      scene(Road{{kSquare}},
            {car({key({15, 5}, 0, 0, Mode::Linear, 2.0), key({5, 5}, 0, 0, Mode::Linear, 2.0)})});
  const Intervals got = offRoad(checkScene(s), 0);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, 0.0);
  EXPECT_EQ(got[0].second, sampleTime(59));
  EXPECT_EQ(got[1].first, sampleTime(181));
  EXPECT_EQ(got[1].second, sampleTime(239));  // the last sample below the period 4
}

TEST(Checks, CarWhollyInsideGetsNoWarnings) {
  // All three modes, well inside an oval; speeds small enough that nothing is clamped.
  Ring oval;
  for (int i = 0; i < 48; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 48;
    oval.push_back({100.0 * std::cos(t), 60.0 * std::sin(t)});
  }
  std::vector<Car> cars;
  for (Mode mode : {Mode::Linear, Mode::Bezier, Mode::Circular}) {
    std::vector<Keyframe> keys;
    for (int i = 0; i < 5; ++i) {
      const double t = 2.0 * std::numbers::pi * i / 5;
      const double heading = t * 180.0 / std::numbers::pi + 90.0;
      keys.push_back(key({50.0 * std::cos(t), 25.0 * std::sin(t)}, heading, 20.0, mode, 1.5));
    }
    cars.push_back(car(keys));
  }
  EXPECT_TRUE(checkScene(scene(Road{{oval}}, cars)).empty());
}

TEST(Checks, CarInARingRoadsHoleIsOffForTheWholePeriod) {
  const Ring hole{{-5, -5}, {-5, 5}, {5, 5}, {5, -5}};
  const Ring loop{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}};
  const Scene s =
      scene(Road{{loop, hole}}, {car({key({-2, -2}), key({2, -2}), key({2, 2}), key({-2, 2})})});
  ASSERT_TRUE(geometry::validate(s.road).valid);
  const std::vector<Warning> warnings = checkScene(s);
  ASSERT_EQ(warnings.size(), 1u);
  ASSERT_EQ(warnings[0].intervals.size(), 1u);
  EXPECT_EQ(warnings[0].intervals[0].first, 0.0);
  EXPECT_EQ(warnings[0].intervals[0].second, 239.0 / 60.0);  // last sample below the period 4
}

TEST(Checks, BoundaryCountsAsRoad) {
  // Exactly along the loop's bottom and right edges, and along a hole's edge.
  const Ring hole{{3, 3}, {3, 7}, {7, 7}, {7, 3}};
  const Scene s =
      scene(Road{{kSquare, hole}},
            {car({key({0, 0}, 0, 0, Mode::Linear, 1.3), key({10, 0}, 0, 0, Mode::Linear, 0.7),
                  key({10, 10}, 0, 0, Mode::Linear, 2.0)},
                 false),
             car({key({3, 3}, 0, 0, Mode::Linear, 0.9), key({3, 7}, 0, 0, Mode::Linear, 1.1),
                  key({7, 7}), key({7, 3})}),
             car({key({0, 0}), key({10, 0})})});  // closed: back along the same edge
  ASSERT_TRUE(geometry::validate(s.road).valid);
  EXPECT_TRUE(checkScene(s).empty());
}

TEST(Checks, ClampedCircularSegmentGivesSpeedClampedWithTheFactor) {
  // A quarter turn from (0, 0) facing +x to (10, 10) facing +y: b = pi / 2, chord 10 sqrt 2,
  // L = |b| |p1 - p0| / (2 |sin(b / 2)|); v0 T + v1 T = 60 > 3 L, so factor = 3 L / 60.
  const double b = std::numbers::pi / 2.0;
  const double L = b * std::hypot(10.0, 10.0) / (2.0 * std::sin(b / 2.0));
  const double factor = 3.0 * L / (30.0 + 30.0);
  ASSERT_LT(factor, 1.0);
  const Ring big{{-100, -100}, {100, -100}, {100, 100}, {-100, 100}};
  const std::vector<Keyframe> clamped{key({0, 0}, 0.0, 30.0, Mode::Circular),
                                      key({10, 10}, 90.0, 30.0)};
  // Car 0 is clamped and also leaves the road (x = 150 is outside); car 1 is clamped only.
  std::vector<Keyframe> leaving = clamped;
  leaving.push_back(key({150, 10}));
  const Scene s = scene(Road{{big}}, {car(leaving), car(clamped)});
  const std::vector<Warning> warnings = checkScene(s);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0].kind, WarningKind::OffRoad);
  EXPECT_EQ(warnings[0].car, 0u);
  for (std::size_t i : {1u, 2u}) {
    EXPECT_EQ(warnings[i].kind, WarningKind::SpeedClamped);
    EXPECT_EQ(warnings[i].car, i - 1);
    EXPECT_EQ(warnings[i].segment, 0u);
    EXPECT_NEAR(warnings[i].factor, factor, 1e-12);
    EXPECT_TRUE(warnings[i].intervals.empty());
  }
}

TEST(Checks, InvalidRoadSkipsOffRoadButNotSpeedClamped) {
  const Ring figureEight{{0, 0}, {10, 10}, {10, 0}, {0, 10}};
  const Scene s = scene(Road{{figureEight}},
                        {car({key({50, 50}), key({60, 50})}),
                         car({key({0, 0}, 0.0, 30.0, Mode::Circular), key({10, 10}, 90.0, 30.0)})});
  ASSERT_FALSE(geometry::validate(s.road).valid);
  const std::vector<Warning> warnings = checkScene(s);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].kind, WarningKind::SpeedClamped);
  EXPECT_EQ(warnings[0].car, 1u);
  EXPECT_TRUE(checkScene(s, nullptr) == warnings);
}

TEST(Checks, InvalidTracksAreSkipped) {
  std::vector<Keyframe> negative{key({50, 50}), key({60, 50})};
  negative[0].duration = -1.0;
  const Scene s = scene(Road{{kSquare}},
                        {car({key({50, 50})}), car(negative), car({key({50, 50}), key({60, 50})})});
  ASSERT_FALSE(anim::validateTrack(s.cars[0].track).empty());
  ASSERT_FALSE(anim::validateTrack(s.cars[1].track).empty());
  const std::vector<Warning> warnings = checkScene(s);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].car, 2u);
}

TEST(Checks, ReusableFormEqualsTheOneOff) {
  const Ring hole{{3, 3}, {3, 7}, {7, 7}, {7, 3}};
  const Scene s =
      scene(Road{{kSquare, hole}},
            {car({key({1, 5}, 0, 0, Mode::Linear, 2.0), key({9, 5}, 0, 0, Mode::Linear, 2.0)})});
  const geometry::RoadLocator locator(s.road);
  const std::vector<Warning> warnings = checkScene(s, &locator);
  EXPECT_EQ(warnings, checkScene(s));
  ASSERT_EQ(offRoad(warnings, 0).size(), 2u);  // through the hole and back
}

TEST(Checks, OffRoadNowFlagsEachPose) {
  const geometry::RoadLocator locator(Road{{kSquare}});
  const std::vector<anim::Pose> poses{{{5, 5}, 0}, {{11, 5}, 0}, {{10, 5}, 0}, {{-1, -1}, 0}};
  EXPECT_EQ(offRoadNow(locator, poses), (std::vector<bool>{false, true, false, true}));
  EXPECT_TRUE(offRoadNow(locator, {}).empty());
}

/// Every interval is ordered, disjoint and within [0, period]; its ends are off road; every
/// 60 Hz sample is off road exactly when it lies in an interval.
void expectWellFormed(const geometry::RoadLocator& locator, const anim::Track& track,
                      const Intervals& intervals) {
  const anim::Timeline timeline(track);
  const auto off = [&](double t) { return !locator.onRoad(timeline.at(t).pose.position); };
  const double period = timeline.period();
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const auto [t0, t1] = intervals[i];
    EXPECT_LE(0.0, t0);
    EXPECT_LE(t0, t1);
    EXPECT_LE(t1, period);
    if (i > 0) {
      EXPECT_LT(intervals[i - 1].second, t0);
    }
    EXPECT_TRUE(off(t0)) << t0;
    EXPECT_TRUE(off(t1)) << t1;
  }
  for (std::size_t k = 0; static_cast<double>(k) / 60.0 < period; ++k) {
    const double t = static_cast<double>(k) / 60.0;
    const bool inInterval = std::any_of(intervals.begin(), intervals.end(), [&](const auto& iv) {
      return iv.first <= t && t <= iv.second;
    });
    ASSERT_EQ(off(t), inInterval) << "t = " << t;
  }
}

TEST(Checks, RandomTracksOnARingRoadGiveWellFormedIntervals) {
  Ring outer, inner;
  for (int i = 0; i < 64; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 64;
    outer.push_back({120.0 * std::cos(t), 70.0 * std::sin(t)});
  }
  for (int i = 0; i < 48; ++i) {
    const double t = -2.0 * std::numbers::pi * i / 48;
    inner.push_back({80.0 * std::cos(t), 35.0 * std::sin(t)});
  }
  const Road road{{outer, inner}};
  const geometry::RoadLocator locator(road);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> x(-130, 130), y(-80, 80), h(-180, 180), v(0, 80),
      T(0.3, 3.0);
  std::size_t withIntervals = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Keyframe> keys;
    for (int i = 0; i < 2 + trial % 5; ++i)
      keys.push_back(key({x(rng), y(rng)}, h(rng), v(rng), static_cast<Mode>(i % 3), T(rng)));
    const Scene s = scene(road, {car(keys, trial % 2 == 0)});
    const Intervals intervals = offRoad(checkScene(s, &locator), 0);
    withIntervals += intervals.empty() ? 0 : 1;
    expectWellFormed(locator, s.cars[0].track, intervals);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(withIntervals, 30u);
}

TEST(Checks, ExampleScenesGiveOrderedWellFormedWarnings) {
  std::size_t scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(ROADLOOP_SOURCE_DIR) + "/scenes")) {
    const Scene s = loadScene(entry.path().string());
    ++scenes;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<Warning> warnings = checkScene(s);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    RecordProperty(entry.path().filename().string() + "_ms", std::to_string(ms));
    const bool valid = geometry::validate(s.road).valid;
    for (std::size_t i = 0; i < warnings.size(); ++i) {
      const Warning& w = warnings[i];
      ASSERT_LT(w.car, s.cars.size());
      if (i > 0) {
        const Warning& p = warnings[i - 1];
        EXPECT_TRUE(
            p.car < w.car ||
            (p.car == w.car && (p.kind < w.kind || (p.kind == w.kind && p.segment < w.segment))))
            << entry.path();
      }
      if (w.kind == WarningKind::OffRoad) {
        EXPECT_TRUE(valid);
        EXPECT_FALSE(w.intervals.empty());
        expectWellFormed(geometry::RoadLocator(s.road), s.cars[w.car].track, w.intervals);
      } else {
        EXPECT_GT(w.factor, 0.0);
        EXPECT_LT(w.factor, 1.0);
      }
    }
  }
  EXPECT_GE(scenes, 5u);
}

}  // namespace
}  // namespace roadloop::scene
