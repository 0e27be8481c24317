#include "roadloop/anim/timeline.hpp"

#include "anim_test_util.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <limits>

namespace roadloop::anim {
namespace {

using testing::angleGap;
using testing::key;
using testing::KeyframeSource;

// Ends of the interval just before time t, as close as doubles allow and a little further.
double justBefore(double t) {
  return std::nextafter(t, -1.0);
}

TEST(Timeline, SegmentStartsArePrefixSumsAddedLeftToRight) {
  Track track;
  for (double d : {0.1, 0.2, 0.3, 0.4}) {
    track.keyframes.push_back(key({d, 0.0}, 0.0, 0.0, Mode::Linear, d));
  }
  const Timeline closed(track);
  ASSERT_EQ(closed.segmentCount(), 4u);
  EXPECT_EQ(closed.segmentStart(0), 0.0);
  EXPECT_EQ(closed.segmentStart(1), 0.1);
  EXPECT_EQ(closed.segmentStart(2), 0.1 + 0.2);
  EXPECT_EQ(closed.segmentStart(3), 0.1 + 0.2 + 0.3);
  EXPECT_EQ(closed.period(), 0.1 + 0.2 + 0.3 + 0.4);
  track.closed = false;
  const Timeline open(track);
  ASSERT_EQ(open.segmentCount(), 3u);
  EXPECT_EQ(open.period(), 0.1 + 0.2 + 0.3);
  // start_i <= t < start_{i+1}: at 0.1 + 0.2 (not 0.3) segment 2 begins.
  EXPECT_EQ(closed.at(0.1 + 0.2).segment, 2u);
  EXPECT_EQ(closed.at(justBefore(0.1 + 0.2)).segment, 1u);
}

TEST(Timeline, AtEverySegmentStartTheCarIsExactlyAtThatKeyframe) {
  KeyframeSource src(21);
  for (int i = 0; i < 500; ++i) {
    const std::size_t n = 2 + static_cast<std::size_t>(i % 5);
    const Track track = src.track(n, i % 2 == 0);
    const Timeline timeline(track);
    for (std::size_t s = 0; s < timeline.segmentCount(); ++s) {
      const TrackState state = timeline.at(timeline.segmentStart(s));
      EXPECT_EQ(state.segment, s);
      EXPECT_EQ(state.u, 0.0);
      EXPECT_EQ(state.mode, track.keyframes[s].mode);
      EXPECT_EQ(state.pose.position.x, track.keyframes[s].position.x);
      EXPECT_EQ(state.pose.position.y, track.keyframes[s].position.y);
      EXPECT_EQ(state.pose.headingDeg, track.keyframes[s].headingDeg);
    }
  }
}

TEST(Timeline, LongTracksBehaveLikeShortOnes) {
  // Starts of up to 8 segments are stored inline, longer tracks on the heap: check both sides.
  KeyframeSource src(26);
  for (std::size_t n : {8u, 9u, 10u, 40u}) {
    for (bool closed : {true, false}) {
      const Track track = src.track(n, closed);
      const Timeline timeline(track);
      ASSERT_EQ(timeline.segmentCount(), closed ? n : n - 1);
      double start = 0.0;
      for (std::size_t s = 0; s < timeline.segmentCount(); ++s) {
        EXPECT_EQ(timeline.segmentStart(s), start);
        const TrackState state = timeline.at(start);
        EXPECT_EQ(state.segment, s);
        EXPECT_EQ(state.pose.position, track.keyframes[s].position);
        EXPECT_EQ(state.pose.headingDeg, track.keyframes[s].headingDeg);
        start += track.keyframes[s].duration;
      }
      EXPECT_EQ(timeline.period(), start);
      const Timeline copy = timeline;  // copies keep their own starts
      EXPECT_EQ(copy.at(start * 0.37), timeline.at(start * 0.37));
    }
  }
}

TEST(Timeline, PositionIsContinuousAcrossEveryPairOfModes) {
  KeyframeSource src(22);
  const Mode modes[] = {Mode::Linear, Mode::Bezier, Mode::Circular};
  for (int rep = 0; rep < 50; ++rep) {
    for (Mode a : modes) {
      for (Mode b : modes) {
        Track track;
        track.keyframes = {src.next(a), src.next(b), src.next(a)};
        for (auto& k : track.keyframes) k.speed = src.uniform(0.5, 20.0);  // headings below
        const Timeline timeline(track);
        for (std::size_t s = 1; s <= timeline.segmentCount(); ++s) {
          const double t = timeline.segmentStart(s);
          const TrackState before = timeline.at(justBefore(t));
          const TrackState after = timeline.at(s == timeline.segmentCount() ? 0.0 : t);
          const double scale = 1.0 + glm::length(after.pose.position);
          EXPECT_LT(glm::distance(before.pose.position, after.pose.position), 1e-9 * scale * 100)
              << modeName(a) << "->" << modeName(b) << " s=" << s;
          // With non-zero end speeds every mode also arrives facing the keyframe's heading.
          EXPECT_LT(angleGap(before.pose.headingDeg, after.pose.headingDeg), 1e-6)
              << modeName(a) << "->" << modeName(b) << " s=" << s;
        }
      }
    }
  }
}

TEST(Timeline, ClosedTrackRepeatsWithItsPeriod) {
  KeyframeSource src(23);
  const Track track = src.track(5, true);
  const Timeline timeline(track);
  const double period = timeline.period();
  EXPECT_EQ(timeline.at(period), timeline.at(0.0));
  EXPECT_EQ(timeline.at(period).pose.position, track.keyframes[0].position);
  EXPECT_EQ(timeline.at(-period), timeline.at(0.0));
  EXPECT_EQ(timeline.at(7.0 * period), timeline.at(0.0));
  for (double t : {0.3, 1.7, period * 0.5, period - 1e-3}) {
    const TrackState later = timeline.at(t + 3.0 * period);
    const TrackState now = timeline.at(t);
    EXPECT_EQ(later.segment, now.segment);
    EXPECT_LT(glm::distance(later.pose.position, now.pose.position), 1e-9);
    // Negative t: fmod, then add the period.
    const TrackState before = timeline.at(t - period);
    EXPECT_EQ(before.segment, now.segment);
    EXPECT_LT(glm::distance(before.pose.position, now.pose.position), 1e-9);
  }
  // A negative time within rounding of zero is time zero, not past the end.
  EXPECT_EQ(timeline.at(-1e-300), timeline.at(0.0));
  EXPECT_EQ(timeline.at(std::numeric_limits<double>::quiet_NaN()), timeline.at(0.0));
  EXPECT_EQ(timeline.at(std::numeric_limits<double>::infinity()), timeline.at(0.0));
}

TEST(Timeline, LastClosedSegmentDrivesBackToKeyframeZero) {
  Track track;
  track.keyframes = {key({0.0, 0.0}, 0.0, 1.0, Mode::Linear, 1.0),
                     key({10.0, 0.0}, 90.0, 1.0, Mode::Linear, 2.0)};
  const Timeline timeline(track);
  ASSERT_EQ(timeline.segmentCount(), 2u);
  EXPECT_EQ(timeline.period(), 3.0);
  const TrackState back = timeline.at(2.0);  // halfway through segment 1
  EXPECT_EQ(back.segment, 1u);
  EXPECT_EQ(back.u, 0.5);
  EXPECT_DOUBLE_EQ(back.pose.position.x, 5.0);
  EXPECT_DOUBLE_EQ(back.pose.headingDeg, 45.0);  // 90 + 0.5 * wrap(0 - 90)
}

TEST(Timeline, OpenTrackHoldsItsLastPose) {
  Track track;
  track.closed = false;
  track.keyframes = {key({0.0, 0.0}, 0.0, 2.0, Mode::Bezier, 1.0),
                     key({5.0, 5.0}, 90.0, 2.0, Mode::Circular, 1.5),
                     key({0.0, 10.0}, 180.0 + 720.0, 2.0, Mode::Linear, 99.0)};
  const Timeline timeline(track);
  ASSERT_EQ(timeline.segmentCount(), 2u);
  EXPECT_EQ(timeline.period(), 2.5);
  for (double t : {2.5, 3.0, 1e9, std::numeric_limits<double>::infinity()}) {
    const TrackState held = timeline.at(t);
    EXPECT_EQ(held.segment, 1u);
    EXPECT_EQ(held.u, 1.0);
    EXPECT_EQ(held.mode, Mode::Circular);
    EXPECT_EQ(held.pose.position, track.keyframes[2].position);
    EXPECT_LT(angleGap(held.pose.headingDeg, track.keyframes[2].headingDeg), 1e-9);
  }
  // Before the start it holds keyframe 0.
  for (double t : {-1.0, -1e9, std::numeric_limits<double>::quiet_NaN()}) {
    const TrackState early = timeline.at(t);
    EXPECT_EQ(early.segment, 0u);
    EXPECT_EQ(early.u, 0.0);
    EXPECT_EQ(early.pose.position, track.keyframes[0].position);
    EXPECT_EQ(early.pose.headingDeg, 0.0);
  }
  // The open track never drives back: just before its end it is in segment 1.
  EXPECT_EQ(timeline.at(justBefore(2.5)).segment, 1u);
}

TEST(Timeline, HugeHeadingsStayExactAtKeyframesAndTurnTheShortWay) {
  Track track;
  track.keyframes = {key({0.0, 0.0}, 720.0 + 10.0, 1.0, Mode::Linear, 1.0),
                     key({1.0, 0.0}, -10.0, 1.0, Mode::Circular, 1.0),
                     key({2.0, 1.0}, 3600.0 + 30.0, 1.0, Mode::Bezier, 1.0)};
  const Timeline timeline(track);
  EXPECT_EQ(timeline.at(0.0).pose.headingDeg, 730.0);
  EXPECT_EQ(timeline.at(1.0).pose.headingDeg, -10.0);
  EXPECT_EQ(timeline.at(2.0).pose.headingDeg, 3630.0);
  EXPECT_DOUBLE_EQ(timeline.at(0.5).pose.headingDeg, 720.0);  // 730 + 0.5 * (-20)
  EXPECT_DOUBLE_EQ(wrapDeg(timeline.at(0.5).pose.headingDeg), 0.0);
}

TEST(Timeline, ReportsClampedCircularSegments) {
  Track track;
  track.keyframes = {key({0.0, 0.0}, 0.0, 10.0, Mode::Circular, 1.0),
                     key({1.0, 0.0}, 0.0, 10.0, Mode::Linear, 1.0),
                     key({2.0, 0.0}, 0.0, 10.0, Mode::Circular, 1.0)};
  // Segment 0: L = 1, a0 + a1 = 20 > 3: factor 3 / 20. Segment 1 is linear: no re-timing.
  // Segment 2 drives 2 back to 0: L = 2, factor 6 / 20.
  const std::vector<SpeedClamp> expected = {{0, 3.0 / 20.0}, {2, 6.0 / 20.0}};
  EXPECT_EQ(speedClamps(track), expected);
  track.closed = false;
  EXPECT_EQ(speedClamps(track), (std::vector<SpeedClamp>{{0, 3.0 / 20.0}}));
  track.keyframes[0].speed = 1.0;
  track.keyframes[1].speed = 2.0;
  EXPECT_TRUE(speedClamps(track).empty());
}

TEST(Timeline, ZeroSpeedsAndCoincidentKeyframes) {
  Track track;
  track.keyframes = {key({1.0, 1.0}, 0.0, 0.0, Mode::Circular, 1.0),
                     key({1.0, 1.0}, 90.0, 0.0, Mode::Bezier, 1.0),
                     key({1.0, 1.0}, 180.0, 0.0, Mode::Linear, 1.0)};
  const Timeline timeline(track);
  for (int j = 0; j <= 300; ++j) {
    const TrackState state = timeline.at(j / 100.0);
    EXPECT_EQ(state.pose.position, track.keyframes[0].position);
    EXPECT_TRUE(std::isfinite(state.pose.headingDeg));
  }
  EXPECT_DOUBLE_EQ(timeline.at(0.5).pose.headingDeg, 45.0);
  EXPECT_DOUBLE_EQ(timeline.at(1.5).pose.headingDeg, 135.0);  // bezier falls back to linear
}

TEST(Timeline, FewerThanTwoKeyframesGiveNoSegments) {
  EXPECT_EQ(Timeline().segmentCount(), 0u);
  EXPECT_EQ(Timeline().at(5.0).pose, Pose{});
  Track one;
  one.keyframes = {key({3.0, 4.0}, 50.0, 1.0, Mode::Bezier, 1.0)};
  const Timeline timeline(one);
  EXPECT_EQ(timeline.segmentCount(), 0u);
  EXPECT_EQ(timeline.period(), 0.0);
  EXPECT_EQ(timeline.at(2.0).pose, (Pose{{3.0, 4.0}, 50.0}));
}

TEST(Timeline, OneOffMatchesTheClass) {
  KeyframeSource src(24);
  const Track track = src.track(6, true);
  const Timeline timeline(track);
  for (double t : {-3.0, 0.0, 0.7, 4.2, 11.0, 100.5}) {
    EXPECT_EQ(evaluateTrack(track, t), timeline.at(t));
  }
}

TEST(Timeline, UStaysInTheUnitIntervalAndMatchesTheSegment) {
  KeyframeSource src(25);
  const Track track = src.track(6, true);
  const Timeline timeline(track);
  for (int j = -1000; j < 3000; ++j) {
    const double t = j * 0.01337;
    const TrackState state = timeline.at(t);
    ASSERT_LT(state.segment, timeline.segmentCount());
    EXPECT_GE(state.u, 0.0);
    EXPECT_LE(state.u, 1.0);
    EXPECT_EQ(state.pose, timeline.segment(state.segment).at(state.u));
  }
}

}  // namespace
}  // namespace roadloop::anim
