// SPEC section 7's checks on scenes with closed-form answers: a body crossing the boundary, two
// bodies meeting head on, bodies exactly touching, clearance in a square; the broad phase
// agrees with all pairs; the options and the 10^9-sample limit.
#include "roadloop/scene/road_check.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/bodies.hpp"
#include "roadloop/geometry/locate.hpp"
#include "support/distances.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace roadloop::scene {
namespace {

using anim::Keyframe;
using anim::Mode;
using geometry::Ring;
using geometry::Road;
using roadloop::test::car;
using roadloop::test::key;
using roadloop::test::scene;

const Ring kBig{{-100, -100}, {100, -100}, {100, 100}, {-100, 100}};

double sampleTime(std::uint64_t k, double rate = 60.0) {
  return static_cast<double>(k) / rate;
}

// At 8 Hz the sample times k / 8 and these linear poses are exact in doubles, so touching
// happens exactly at a sample.
// SPEC section 7 refuses more than 10^9 body samples, cars x samples: without a car there is
// none, whatever the horizon (FUZZING.md finding 22); with one car the same horizon is refused.
TEST(RoadCheck, WithoutCarsNothingIsSampledAndNoHorizonIsTooLong) {
  Scene s = scene(Road{{kBig}}, {});
  CheckOptions options;
  for (const double until : {1.0, 1e6, 1e300}) {
    options.until = until;
    double horizon = 0.0;
    EXPECT_EQ(checkSamples(s, options, &horizon), 0u) << until;
    EXPECT_EQ(horizon, until);
    const CheckResult r = checkRoad(s, options);
    EXPECT_EQ(r.samplesPerCar, 0u);
    EXPECT_TRUE(r.findings.empty());
    EXPECT_TRUE(r.cars.empty());
    ASSERT_EQ(r.rings.size(), 1u);  // the rings are still measured
  }
  s.cars.push_back(car({key({0, 0}), key({10, 0})}, true, {4.0, 2.0}));
  options.until = 1e300;
  EXPECT_THROW(checkSamples(s, options, nullptr), CheckError);
  options.until = 1.0;
  EXPECT_EQ(checkSamples(s, options, nullptr), 60u);
}

TEST(RoadCheck, ABodyLeavesWhenItsFrontCrossesTheEdge) {
  // A 4 x 2 car from x = 0 to x = 16 in 2 s, facing +x, in the square |x| <= 10: at sample k
  // its centre is at x = k, so its front x + 2 touches the edge at k = 8 (road) and is past it
  // from k = 9 to the last sample, 15.
  const Ring square{{-10, -10}, {10, -10}, {10, 10}, {-10, 10}};
  const Scene s =
      scene(Road{{square}},
            {car({key({0, 0}, 0, 0, Mode::Linear, 2.0), key({16, 0}, 0)}, false, {4.0, 2.0})});
  CheckOptions options;
  options.rateHz = 8.0;
  const CheckResult r = checkRoad(s, options);
  ASSERT_TRUE(r.validation.valid);
  EXPECT_EQ(r.horizon, 2.0);
  EXPECT_EQ(r.samplesPerCar, 16u);
  ASSERT_EQ(r.findings.size(), 1u);
  EXPECT_EQ(r.findings[0].kind, Finding::Kind::BodyOffRoad);
  ASSERT_EQ(r.findings[0].intervals.size(), 1u);
  EXPECT_EQ(r.findings[0].intervals[0].first, sampleTime(9, 8.0));
  EXPECT_EQ(r.findings[0].intervals[0].second, sampleTime(15, 8.0));
  // Clearance: the least over the on-road samples is 0 (touching) at k = 8, at x = 10.
  ASSERT_TRUE(r.cars[0].distance);
  EXPECT_EQ(*r.cars[0].distance, 0.0);
  EXPECT_EQ(r.cars[0].time, 1.0);
  EXPECT_EQ(r.cars[0].point.x, 10.0);
}

TEST(RoadCheck, HeadOnBodiesCollideFromTheSampleAfterTheyTouch) {
  // Two 4 x 2 cars on y = 0 from x = -16 and x = 16 towards each other at 8 units/s (sample k
  // at x = -16 + k and 16 - k): the gap between their fronts is 28 - 2k, so they touch at
  // k = 14, overlap from 15, and touch again, passed through, at k = 18 (gap -8).
  const Scene s = scene(
      Road{{kBig}},
      {car({key({-16, 0}, 0, 0, Mode::Linear, 4.0), key({16, 0}, 0)}, false, {4.0, 2.0}),
       car({key({16, 0}, 180, 0, Mode::Linear, 4.0), key({-16, 0}, 180)}, false, {4.0, 2.0})});
  CheckOptions options;
  options.rateHz = 8.0;
  const CheckResult r = checkRoad(s, options);
  ASSERT_EQ(r.findings.size(), 1u);
  const Finding& f = r.findings[0];
  EXPECT_EQ(f.kind, Finding::Kind::Collision);
  EXPECT_EQ(f.car, 0u);
  EXPECT_EQ(f.other, 1u);
  ASSERT_EQ(f.intervals.size(), 1u);
  EXPECT_EQ(f.intervals[0].first, sampleTime(15, 8.0));
  EXPECT_EQ(f.intervals[0].second, sampleTime(17, 8.0));
}

TEST(RoadCheck, TouchingBodiesDoNotCollide) {
  // Side by side, exactly touching along their long sides, driving together.
  const Scene s =
      scene(Road{{kBig}},
            {car({key({0, 0}, 0, 0, Mode::Linear, 1.0), key({10, 0}, 0)}, false, {4.0, 2.0}),
             car({key({0, 2}, 0, 0, Mode::Linear, 1.0), key({10, 2}, 0)}, false, {4.0, 2.0}),
             car({key({4, 4}, 0, 0, Mode::Linear, 1.0), key({14, 4}, 0)}, false, {4.0, 2.0})});
  const CheckResult r = checkRoad(s);
  EXPECT_TRUE(r.findings.empty());
}

TEST(RoadCheck, ClearanceInARingRoad) {
  // A car parked (two equal keyframes) in the middle of the corridor between a 200-square and
  // a 100-square hole: 25 from each boundary on its sides, less half its width.
  const Ring hole{{-50, -50}, {-50, 50}, {50, 50}, {50, -50}};
  const Scene s =
      scene(Road{{kBig, hole}},
            {car({key({0, 75}, 0, 0, Mode::Linear, 1.0), key({0, 75}, 0)}, true, {10.0, 4.0})});
  const CheckResult r = checkRoad(s);
  ASSERT_TRUE(r.validation.valid);
  EXPECT_TRUE(r.findings.empty());
  ASSERT_TRUE(r.cars[0].distance);
  EXPECT_DOUBLE_EQ(*r.cars[0].distance, 23.0);
  EXPECT_EQ(r.cars[0].time, 0.0);
  EXPECT_TRUE(r.cars[0].point.y == 100.0 || r.cars[0].point.y == 50.0);
  ASSERT_EQ(r.rings.size(), 2u);
  // A square's B-spline: least radius (s sqrt 2 / 2)^3 / s^2 ... for side s = 200: the unit
  // square's (sqrt 2 / 2)^3 scaled by 200.
  EXPECT_NEAR(r.rings[0].radius, 200.0 * std::pow(std::sqrt(2.0) / 2.0, 3), 1e-6);
}

TEST(RoadCheck, BroadPhaseFindsWhatAllPairsFind) {
  // 300 cars on random straight runs in a big square: the findings equal an all-pairs check
  // at every sample.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pos(-90.0, 90.0), heading(0.0, 360.0);
  std::vector<Car> cars;
  for (int i = 0; i < 300; ++i) {
    cars.push_back(car({key({pos(rng), pos(rng)}, heading(rng), 0, Mode::Linear, 2.0),
                        key({pos(rng), pos(rng)}, heading(rng))},
                       false, {6.0, 3.0}));
  }
  const Scene s = scene(Road{{kBig}}, cars);
  CheckOptions options;
  options.rateHz = 10.0;
  const CheckResult r = checkRoad(s, options);
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<double, double>>> want;
  std::vector<anim::Timeline> timelines;
  for (const Car& c : cars) timelines.emplace_back(c.track);
  std::map<std::pair<std::size_t, std::size_t>, std::uint64_t> last;
  for (std::uint64_t k = 0; k < r.samplesPerCar; ++k) {
    const double t = sampleTime(k, 10.0);
    std::vector<geometry::Quad> q;
    for (std::size_t i = 0; i < cars.size(); ++i) {
      const anim::Pose p = timelines[i].at(t).pose;
      q.push_back(geometry::bodyRectangle(p.position, p.headingDeg, *cars[i].size));
    }
    for (std::size_t i = 0; i < cars.size(); ++i) {
      for (std::size_t j = i + 1; j < cars.size(); ++j) {
        if (!geometry::interiorsIntersect(q[i], q[j])) continue;
        auto& runs = want[{i, j}];
        if (!runs.empty() && last[{i, j}] + 1 == k) {
          runs.back().second = t;
        } else {
          runs.push_back({t, t});
        }
        last[{i, j}] = k;
      }
    }
  }
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<double, double>>> got;
  std::pair<std::size_t, std::size_t> previous{0, 0};
  for (const Finding& f : r.findings) {
    if (f.kind != Finding::Kind::Collision) continue;
    EXPECT_LT(f.car, f.other);
    EXPECT_LE(previous, std::pair(f.car, f.other));  // sorted
    previous = {f.car, f.other};
    got[{f.car, f.other}] = f.intervals;
  }
  EXPECT_GT(want.size(), 20u);
  EXPECT_EQ(got, want);
}

TEST(RoadCheck, ClearanceEqualsAllEdgesAndDoesNotDependOnThreads) {
  // 60 cars wandering on a 3000-vertex ring road (a circle of radius 100 less a circle of
  // radius 40): every car's least clearance equals the least over all its on-road samples of
  // the distance from its body to every edge (the search's cutoffs and skipped samples lose
  // nothing), and one, two or three threads give the same result.
  Ring outer, inner;
  for (int i = 0; i < 2000; ++i) {
    const double a = 2.0 * M_PI * i / 2000.0;
    outer.push_back({100.0 * std::cos(a), 100.0 * std::sin(a)});
  }
  for (int i = 0; i < 1000; ++i) {
    const double a = -2.0 * M_PI * i / 1000.0;
    inner.push_back({40.0 * std::cos(a), 40.0 * std::sin(a)});
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> radius(35.0, 105.0), angle(0.0, 2.0 * M_PI),
      heading(0.0, 360.0), jitter(-8.0, 8.0);
  std::vector<Car> cars;
  for (int i = 0; i < 60; ++i) {
    const double r = radius(rng), a = angle(rng);
    const glm::dvec2 home(r * std::cos(a), r * std::sin(a));
    std::vector<Keyframe> keys;
    for (int k = 0; k < 4; ++k)
      keys.push_back(
          key(home + glm::dvec2(jitter(rng), jitter(rng)), heading(rng), 0, Mode::Linear, 0.5));
    keys[static_cast<std::size_t>(i % 4)].mode = static_cast<Mode>(i % 3);
    cars.push_back(car(keys, true, {4.0, 1.8}));
  }
  const Scene s = scene(Road{{outer, inner}}, cars);
  CheckOptions options;
  options.rateHz = 20.0;
  options.threads = 1;
  const CheckResult one = checkRoad(s, options);
  ASSERT_TRUE(one.validation.valid);
  for (const unsigned threads : {2u, 3u}) {
    options.threads = threads;
    const CheckResult r = checkRoad(s, options);
    EXPECT_EQ(r.findings, one.findings) << threads << " threads";
    EXPECT_EQ(r.cars, one.cars) << threads << " threads";
    EXPECT_EQ(r.rings, one.rings) << threads << " threads";
  }
  EXPECT_FALSE(one.findings.empty());  // some bodies leave the road, some meet

  const geometry::RoadLocator locator(s.road);
  std::size_t measured = 0;
  for (std::size_t c = 0; c < cars.size(); ++c) {
    const anim::Timeline timeline(cars[c].track);
    long double least = std::numeric_limits<long double>::infinity();
    for (std::uint64_t k = 0; k < one.samplesPerCar; ++k) {
      const anim::Pose p = timeline.at(sampleTime(k, 20.0)).pose;
      const geometry::Quad q = geometry::bodyRectangle(p.position, p.headingDeg, *cars[c].size);
      if (!locator.containsQuad(q)) continue;
      for (const Ring& ring : s.road.rings)
        for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
          for (std::size_t e = 0; e < 4; ++e)
            least = std::min(least,
                             test::segmentSegmentDistance(ring[j], ring[i], q[e], q[(e + 1) % 4]));
    }
    if (std::isinf(least)) {
      EXPECT_FALSE(one.cars[c].distance) << "car " << c;
      continue;
    }
    ASSERT_TRUE(one.cars[c].distance) << "car " << c;
    EXPECT_NEAR(*one.cars[c].distance, static_cast<double>(least),
                1e-9 * (1.0 + static_cast<double>(least)))
        << "car " << c;
    ++measured;
  }
  EXPECT_GT(measured, 40u);
}

TEST(RoadCheck, OptionsAndTheSampleLimit) {
  const Scene s = scene(
      Road{{kBig}}, {car({key({0, 0}, 0, 0, Mode::Linear, 1.5), key({10, 0}, 0)}, true, {4, 2})});
  CheckOptions o;
  EXPECT_EQ(checkSamples(s, o, nullptr), 150u);  // closed: period 1.5 + 1 s at 60 Hz
  o.rateHz = 7.0;
  o.until = 1.0;
  EXPECT_EQ(checkSamples(s, o, nullptr), 7u);  // 0 .. 6/7 < 1
  for (double bad : {0.0, -1.0, 1e4 + 1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    CheckOptions b;
    b.rateHz = bad;
    EXPECT_THROW(checkSamples(s, b, nullptr), CheckError) << bad;
  }
  for (double bad : {0.0, -2.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    CheckOptions b;
    b.until = bad;
    EXPECT_THROW(checkSamples(s, b, nullptr), CheckError) << bad;
  }
  CheckOptions huge;
  huge.rateHz = 1e4;
  huge.until = 1e5 + 1;  // 1.00001e9 samples of one car
  try {
    checkSamples(s, huge, nullptr);
    FAIL() << "no error";
  } catch (const CheckError& e) {
    EXPECT_NE(std::string(e.what()).find("lower --rate or --until"), std::string::npos);
  }
  huge.until = 1e5;  // exactly 10^9: allowed
  EXPECT_EQ(checkSamples(s, huge, nullptr), 1'000'000'000u);
}

}  // namespace
}  // namespace roadloop::scene
