#include "roadloop/anim/trajectory.hpp"

#include "anim_test_util.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace roadloop::anim {
namespace {

using testing::KeyframeSource;

TEST(Trajectory, StartsEachSegmentAtItsKeyframe) {
  KeyframeSource src(31);
  for (int i = 0; i < 100; ++i) {
    const Track track = src.track(2 + static_cast<std::size_t>(i % 5), i % 2 == 0);
    const Trajectory path = trajectory(track);
    const std::size_t segments = track.closed ? track.keyframes.size() : track.keyframes.size() - 1;
    ASSERT_EQ(path.segmentFirst.size(), segments);
    for (std::size_t s = 0; s < segments; ++s) {
      EXPECT_EQ(path.points[path.segmentFirst[s]], track.keyframes[s].position);
    }
    const glm::dvec2 end =
        track.closed ? track.keyframes.front().position : track.keyframes.back().position;
    EXPECT_EQ(path.points.back(), end);
  }
}

TEST(Trajectory, SamplesCurvesAndNotStraightSegments) {
  Track track;
  track.keyframes.resize(3);
  track.keyframes[0].mode = Mode::Linear;
  track.keyframes[1] = {{10.0, 0.0}, 90.0, 2.0, Mode::Circular, 1.0};
  track.keyframes[2] = {{0.0, 10.0}, 180.0, 2.0, Mode::Bezier, 1.0};
  const Trajectory path = trajectory(track, {.samplesPerSegment = 8});
  EXPECT_EQ(path.segmentFirst, (std::vector<std::size_t>{0, 1, 9}));
  EXPECT_EQ(path.points.size(), 1u + 8u + 8u + 1u);
  EXPECT_EQ(trajectory(track).points.size(), 1u + 32u + 32u + 1u);  // the default
}

TEST(Trajectory, CircularPointsLieOnTheArc) {
  Keyframe k0{{0.0, 0.0}, 0.0, 1.0, Mode::Circular, 1.0};
  Keyframe k1{{10.0, 10.0}, 90.0, 1.0, Mode::Circular, 1.0};
  Track track;
  track.keyframes = {k0, k1};
  track.closed = false;
  const Trajectory path = trajectory(track, {.samplesPerSegment = 16});
  const CircularArc arc = circularArc(k0, k1);
  ASSERT_EQ(path.points.size(), 17u);
  for (const glm::dvec2& p : path.points) {
    EXPECT_NEAR(glm::distance(p, arc.centre), arc.radius, 1e-12);
  }
  // Evenly spaced along the arc, whatever the speeds.
  const double step = glm::distance(path.points[0], path.points[1]);
  for (std::size_t i = 1; i + 1 < path.points.size(); ++i) {
    EXPECT_NEAR(glm::distance(path.points[i], path.points[i + 1]), step, 1e-12);
  }
}

TEST(Trajectory, EmptyWithoutSegments) {
  Track track;
  track.keyframes.resize(1);
  const Trajectory path = trajectory(track);
  EXPECT_TRUE(path.points.empty());
  EXPECT_TRUE(path.segmentFirst.empty());
}

}  // namespace
}  // namespace roadloop::anim
