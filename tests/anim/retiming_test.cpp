#include "roadloop/anim/retiming.hpp"

#include "roadloop/anim/interpolate.hpp"

#include "anim_test_util.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace roadloop::anim {
namespace {

using testing::KeyframeSource;

// Monotone within rounding over a fine grid of u.
void expectMonotone(const Retiming& r) {
  double previous = arcParameter(r, 0.0);
  for (int j = 1; j <= 4000; ++j) {
    const double s = arcParameter(r, j / 4000.0);
    EXPECT_GE(s, previous - 1e-15) << "u=" << j / 4000.0;
    previous = s;
  }
}

TEST(InterpolateRetiming, MapsZeroToZeroAndOneToOne) {
  KeyframeSource src(11);
  for (int i = 0; i < 1000; ++i) {
    const Retiming r = retiming(src.uniform(0.0, 50.0), src.uniform(0.0, 40.0),
                                src.uniform(0.0, 40.0), src.uniform(0.1, 5.0));
    EXPECT_EQ(arcParameter(r, 0.0), 0.0);
    EXPECT_EQ(arcParameter(r, 1.0), 1.0);
  }
}

TEST(InterpolateRetiming, MonotoneWhetherClampedOrNot) {
  KeyframeSource src(12);
  int clamped = 0;
  for (int i = 0; i < 200; ++i) {
    const Retiming r = retiming(src.uniform(0.0, 20.0), src.uniform(0.0, 40.0),
                                src.uniform(0.0, 40.0), src.uniform(0.1, 3.0));
    clamped += r.clamped ? 1 : 0;
    expectMonotone(r);
  }
  EXPECT_GT(clamped, 20);
  EXPECT_LT(clamped, 180);
  expectMonotone(retiming(1.0, 3.0, 0.0, 1.0));  // exactly at the limit
  expectMonotone(retiming(1.0, 0.0, 0.0, 1.0));  // stops at both ends
  expectMonotone(retiming(1.0, 1e9, 1.0, 1.0));  // far beyond it
}

TEST(InterpolateRetiming, EndSpeedsAreTheKeyframeSpeedsUnlessClamped) {
  KeyframeSource src(13);
  for (int i = 0; i < 500; ++i) {
    const double len = src.uniform(1.0, 50.0);
    const double T = src.uniform(0.1, 5.0);
    const double v0 = src.uniform(0.0, len / T);
    const double v1 = src.uniform(0.0, len / T);
    const Retiming r = retiming(len, v0, v1, T);
    ASSERT_FALSE(r.clamped);
    EXPECT_EQ(r.factor, 1.0);
    const double du = 1e-7;
    EXPECT_NEAR(arcParameter(r, du) * len / (du * T), v0, 1e-5 * (1.0 + v0 + len / T));
    EXPECT_NEAR((1.0 - arcParameter(r, 1.0 - du)) * len / (du * T), v1,
                1e-5 * (1.0 + v1 + len / T));
    EXPECT_NEAR(arcSpeed(r, 0.0), v0, 1e-12 * (1.0 + v0));
    EXPECT_NEAR(arcSpeed(r, 1.0), v1, 1e-12 * (1.0 + v1));
  }
}

TEST(InterpolateRetiming, ClampScalesBothEndsByTheSameFactor) {
  // a0 + a1 = (8 + 4) * 1 = 12 > 3 L = 6: factor 1/2.
  const Retiming r = retiming(2.0, 8.0, 4.0, 1.0);
  EXPECT_TRUE(r.clamped);
  EXPECT_DOUBLE_EQ(r.factor, 0.5);
  EXPECT_DOUBLE_EQ(r.a0, 4.0);
  EXPECT_DOUBLE_EQ(r.a1, 2.0);
  EXPECT_NEAR(arcSpeed(r, 0.0), 4.0, 1e-12);
  EXPECT_NEAR(arcSpeed(r, 1.0), 2.0, 1e-12);
  // By finite differences too: the car leaves at factor * v0 and arrives at factor * v1.
  const double du = 1e-7;
  EXPECT_NEAR(arcParameter(r, du) * 2.0 / du, 4.0, 1e-5);
  EXPECT_NEAR((1.0 - arcParameter(r, 1.0 - du)) * 2.0 / du, 2.0, 1e-5);
  // The limit itself is not clamped.
  EXPECT_FALSE(retiming(2.0, 3.0, 3.0, 1.0).clamped);
}

TEST(InterpolateRetiming, ZeroLengthMeansSEqualsUAndNoClamp) {
  const Retiming r = retiming(0.0, 100.0, 100.0, 1.0);
  EXPECT_FALSE(r.clamped);
  EXPECT_EQ(r.factor, 1.0);
  for (double u : {0.0, 0.125, 0.5, 0.875, 1.0}) EXPECT_EQ(arcParameter(r, u), u);
  EXPECT_EQ(arcSpeed(r, 0.5), 0.0);
}

TEST(InterpolateRetiming, ZeroSpeedsEaseInAndOut) {
  const Retiming r = retiming(10.0, 0.0, 0.0, 2.0);
  EXPECT_FALSE(r.clamped);
  EXPECT_EQ(arcSpeed(r, 0.0), 0.0);
  EXPECT_EQ(arcSpeed(r, 1.0), 0.0);
  EXPECT_NEAR(arcParameter(r, 0.5), 0.5, 1e-15);  // symmetric
  EXPECT_LT(arcParameter(r, 0.1), 0.1);
}

TEST(InterpolateRetiming, SamplesTheCurve) {
  const Retiming r = retiming(10.0, 2.0, 7.0, 1.5);
  const auto samples = sampleRetiming(r, 11);
  ASSERT_EQ(samples.size(), 11u);
  EXPECT_EQ(samples.front().u, 0.0);
  EXPECT_EQ(samples.back().u, 1.0);
  EXPECT_EQ(samples.back().s, 1.0);
  for (const auto& sample : samples) {
    EXPECT_EQ(sample.s, arcParameter(r, sample.u));
    EXPECT_EQ(sample.speed, arcSpeed(r, sample.u));
  }
  EXPECT_TRUE(sampleRetiming(r, 0).empty());
  EXPECT_EQ(sampleRetiming(r, 1).size(), 1u);
}

TEST(InterpolateRetiming, CircularCarLeavesAndArrivesAtItsSpeeds) {
  Keyframe k0;
  k0.position = {0.0, 0.0};
  k0.headingDeg = 0.0;
  k0.speed = 3.0;
  k0.mode = Mode::Circular;
  k0.duration = 2.0;
  Keyframe k1;
  k1.position = {10.0, 10.0};
  k1.headingDeg = 90.0;
  k1.speed = 6.0;
  const SegmentCurve curve(k0, k1);
  ASSERT_FALSE(curve.retiming().clamped);
  EXPECT_EQ(curve.retiming(), segmentRetiming(k0, k1));
  const double du = 1e-7;
  const double T = k0.duration;
  EXPECT_NEAR(glm::distance(curve.at(du).position, k0.position) / (du * T), 3.0, 1e-5);
  EXPECT_NEAR(glm::distance(k1.position, curve.at(1.0 - du).position) / (du * T), 6.0, 1e-5);
}

}  // namespace
}  // namespace roadloop::anim
