#include "roadloop/anim/validation.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace roadloop::anim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Track validTrack() {
  Track track;
  track.keyframes.resize(3);
  track.keyframes[1].position = {10.0, 0.0};
  track.keyframes[2].position = {0.0, 10.0};
  return track;
}

std::vector<TrackProblem> one(std::string path, std::string message) {
  return {{std::move(path), std::move(message)}};
}

TEST(TimelineValidation, AcceptsValidTracks) {
  Track track = validTrack();
  EXPECT_TRUE(validateTrack(track).empty());
  track.keyframes[0].headingDeg = 1e300;  // any finite heading
  track.keyframes[1].speed = 0.0;
  track.keyframes[2].position = {-1e15, 1e15};
  track.keyframes[2].duration = 1e-300;
  track.closed = false;
  EXPECT_TRUE(validateTrack(track).empty());
}

TEST(TimelineValidation, RejectsFewerThanTwoKeyframes) {
  Track track;
  EXPECT_EQ(validateTrack(track), one("keyframes", "a car needs at least 2 keyframes, has 0"));
  track.keyframes.resize(1);
  EXPECT_EQ(validateTrack(track), one("keyframes", "a car needs at least 2 keyframes, has 1"));
}

TEST(TimelineValidation, RejectsNaNAndInfinity) {
  Track track = validTrack();
  track.keyframes[1].position.y = kNaN;
  EXPECT_EQ(validateTrack(track), one("keyframes[1].position[1]", "must be a finite number"));
  track = validTrack();
  track.keyframes[2].headingDeg = kInf;
  EXPECT_EQ(validateTrack(track), one("keyframes[2].heading_deg", "must be a finite number"));
  track = validTrack();
  track.keyframes[0].speed = kNaN;
  EXPECT_EQ(validateTrack(track), one("keyframes[0].speed", "must be a finite number"));
  track = validTrack();
  track.keyframes[0].duration = kNaN;
  EXPECT_EQ(validateTrack(track), one("keyframes[0].duration", "must be a finite number"));
}

TEST(TimelineValidation, RejectsNegativeSpeed) {
  Track track = validTrack();
  track.keyframes[2].speed = -1e-9;
  EXPECT_EQ(validateTrack(track), one("keyframes[2].speed", "must be >= 0"));
}

TEST(TimelineValidation, RejectsNonPositiveDuration) {
  Track track = validTrack();
  track.keyframes[2].duration = 0.0;
  EXPECT_EQ(validateTrack(track), one("keyframes[2].duration", "must be > 0"));
  track.keyframes[2].duration = -2.0;
  EXPECT_EQ(validateTrack(track), one("keyframes[2].duration", "must be > 0"));
  // Even the unused duration of an open track's last keyframe: the file rule is per keyframe.
  track.closed = false;
  EXPECT_EQ(validateTrack(track), one("keyframes[2].duration", "must be > 0"));
}

TEST(TimelineValidation, RejectsMagnitudesAbove1e15) {
  Track track = validTrack();
  track.keyframes[0].position.x = 1.5e15;
  track.keyframes[1].speed = 2e15;
  track.keyframes[2].duration = 1e16;
  const std::vector<TrackProblem> expected = {
      {"keyframes[0].position[0]", "must be at most 1e15 in magnitude"},
      {"keyframes[1].speed", "must be at most 1e15 in magnitude"},
      {"keyframes[2].duration", "must be at most 1e15 in magnitude"}};
  EXPECT_EQ(validateTrack(track), expected);
}

TEST(TimelineValidation, ReportsEveryProblemInOrder) {
  Track track = validTrack();
  track.keyframes[0].duration = 0.0;
  track.keyframes[0].speed = -1.0;
  track.keyframes[1].mode = static_cast<Mode>(7);
  const auto problems = validateTrack(track);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].path, "keyframes[0].speed");
  EXPECT_EQ(problems[1].path, "keyframes[0].duration");
  EXPECT_EQ(problems[2].path, "keyframes[1].mode");
  EXPECT_EQ(describe(problems[1]), "keyframes[0].duration: must be > 0");
}

}  // namespace
}  // namespace roadloop::anim
