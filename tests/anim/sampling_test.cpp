#include "roadloop/anim/sampling.hpp"

#include "anim_test_util.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace roadloop::anim {
namespace {

using testing::KeyframeSource;

Track squareTrack(bool closed, double duration) {
  Track track;
  track.closed = closed;
  const glm::dvec2 corners[] = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}};
  for (int i = 0; i < 4; ++i) {
    track.keyframes.push_back({corners[i], 90.0 * i, 5.0, static_cast<Mode>(i % 3), duration});
  }
  return track;
}

// The count by brute force: k = 0, 1, ... while k / hz < limit.
std::uint64_t bruteCount(double hz, double limit) {
  std::uint64_t k = 0;
  while (static_cast<double>(k) / hz < limit) ++k;
  return k;
}

TEST(Sample, RowsAtKOverHzWhileBeforeThePeriod) {
  const Track track = squareTrack(true, 0.25);
  const Timeline timeline(track);
  const std::vector<SampleRow> rows = sample(track);  // 60 Hz, period 1 s
  ASSERT_EQ(rows.size(), 60u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = static_cast<double>(k) / 60.0;
    EXPECT_EQ(rows[k].time, t);
    const TrackState state = timeline.at(t);
    EXPECT_EQ(rows[k].pose, state.pose);
    EXPECT_EQ(rows[k].segment, state.segment);
    EXPECT_EQ(rows[k].mode, state.mode);
    EXPECT_EQ(rows[k].u, state.u);
  }
  EXPECT_EQ(rows[15].segment, 1u);  // t = 0.25 exactly: keyframe 1
  EXPECT_EQ(rows[15].pose.position, track.keyframes[1].position);
}

TEST(Sample, CountsLikeTheDivision) {
  KeyframeSource src(41);
  for (int i = 0; i < 2000; ++i) {
    const double hz = i % 3 == 0 ? 60.0 : src.uniform(0.5, 200.0);
    const double limit = i % 5 == 0 ? 0.1 + 0.2 : src.uniform(0.0, 20.0);
    const Timeline timeline(squareTrack(true, 1.0));
    EXPECT_EQ(sampleCount(timeline, {hz, limit}), bruteCount(hz, limit)) << hz << " " << limit;
  }
  // 0.1 + 0.2 > 0.3, so at 10 Hz t = 0.3 is still inside.
  EXPECT_EQ(sampleCount(Timeline(squareTrack(true, 1.0)), {10.0, 0.1 + 0.2}), 4u);
}

TEST(Sample, DurationRepeatsClosedAndHoldsOpenTracks) {
  const Track closed = squareTrack(true, 0.5);
  const auto rows = sample(closed, {.rateHz = 4.0, .durationS = 5.0});
  ASSERT_EQ(rows.size(), 20u);
  EXPECT_EQ(rows[8].time, 2.0);
  EXPECT_EQ(rows[8].pose, rows[0].pose);  // period 2 s
  const Track open = squareTrack(false, 0.5);
  const auto held = sample(open, {.rateHz = 4.0, .durationS = 5.0});
  ASSERT_EQ(held.size(), 20u);
  for (std::size_t k = 6; k < held.size(); ++k) {  // from t = 1.5 on, the end
    EXPECT_EQ(held[k].segment, 2u);
    EXPECT_EQ(held[k].u, 1.0);
    EXPECT_EQ(held[k].pose.position, open.keyframes[3].position);
  }
  EXPECT_EQ(sample(open).size(), 90u);  // without a duration: the 1.5 s run at 60 Hz
}

TEST(Sample, BadOptionsGiveNoRows) {
  const Timeline timeline(squareTrack(true, 1.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sampleCount(timeline, {0.0, {}}), 0u);
  EXPECT_EQ(sampleCount(timeline, {-60.0, {}}), 0u);
  EXPECT_EQ(sampleCount(timeline, {nan, {}}), 0u);
  EXPECT_EQ(sampleCount(timeline, {inf, {}}), 0u);
  EXPECT_EQ(sampleCount(timeline, {60.0, 0.0}), 0u);
  EXPECT_EQ(sampleCount(timeline, {60.0, -1.0}), 0u);
  EXPECT_EQ(sampleCount(timeline, {60.0, nan}), 0u);
  EXPECT_TRUE(sample(timeline, {0.0, {}}).empty());
  EXPECT_EQ(sampleCount(Timeline(), {}), 0u);
}

TEST(Sample, HugeCountsAreReportedNotSampled) {
  const Timeline timeline(squareTrack(true, 1e15));
  EXPECT_GT(sampleCount(timeline, {}), 10'000'000u);
  EXPECT_EQ(sampleCount(timeline, {60.0, std::numeric_limits<double>::infinity()}),
            std::numeric_limits<std::uint64_t>::max());
}

}  // namespace
}  // namespace roadloop::anim
