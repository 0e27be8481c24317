#include "roadloop/anim/interpolate.hpp"

#include "anim_test_util.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

namespace roadloop::anim {
namespace {

using testing::angleGap;
using testing::headingOf;
using testing::key;
using testing::KeyframeSource;

constexpr double kPi = std::numbers::pi;

// The SPEC formula, evaluated as written.
double specWrap(double d) {
  return d - 360.0 * std::ceil((d - 180.0) / 360.0);
}

// The rigid motion computed the direct way: c + R(b)(p0 - c) = p1 solved for c.
std::complex<double> directCentre(const Keyframe& k0, const Keyframe& k1) {
  const double b = specWrap(k1.headingDeg - k0.headingDeg) * kPi / 180.0;
  const std::complex<double> p0(k0.position.x, k0.position.y);
  const std::complex<double> p1(k1.position.x, k1.position.y);
  const std::complex<double> r = std::polar(1.0, b);
  return (p1 - r * p0) / (1.0 - r);
}

glm::dvec2 toVec(std::complex<double> z) {
  return {z.real(), z.imag()};
}

TEST(InterpolateWrap, MatchesSpecFormulaAndRange) {
  KeyframeSource src(1);
  for (int i = 0; i < 100000; ++i) {
    const double d = src.uniform(-5000.0, 5000.0);
    const double w = wrapDeg(d);
    EXPECT_GT(w, -180.0);
    EXPECT_LE(w, 180.0);
    EXPECT_NEAR(w, specWrap(d), 1e-9) << d;
  }
  for (double d : {-1e15, -1e9, -12345.678, 1e9, 1e15, 1e300, -1e300}) {
    const double w = wrapDeg(d);
    EXPECT_GT(w, -180.0) << d;
    EXPECT_LE(w, 180.0) << d;
  }
}

TEST(InterpolateWrap, Boundaries) {
  EXPECT_EQ(wrapDeg(180.0), 180.0);
  EXPECT_EQ(wrapDeg(-180.0), 180.0);
  EXPECT_EQ(wrapDeg(540.0), 180.0);
  EXPECT_EQ(wrapDeg(-540.0), 180.0);
  EXPECT_EQ(wrapDeg(360.0), 0.0);
  EXPECT_EQ(wrapDeg(0.0), 0.0);
  EXPECT_EQ(wrapDeg(720.0 + 10.0), 10.0);
  EXPECT_EQ(wrapDeg(-190.0), 170.0);
  EXPECT_EQ(wrapDeg(190.0), -170.0);
  EXPECT_NEAR(wrapDeg(180.0 + 1e-12), -180.0 + 1e-12, 1e-15);
  EXPECT_LE(wrapDeg(-180.0 + 1e-13), 180.0);
  EXPECT_GT(wrapDeg(-180.0 + 1e-13), -180.0);
  EXPECT_TRUE(std::isnan(wrapDeg(std::numeric_limits<double>::quiet_NaN())));
}

TEST(InterpolateDirection, ReducedHeadingsGiveTheSameVector) {
  EXPECT_EQ(direction(730.0), direction(10.0));
  EXPECT_EQ(direction(-350.0), direction(10.0));
  EXPECT_NEAR(glm::length(direction(123.4)), 1.0, 1e-15);
  EXPECT_NEAR(direction(90.0).y, 1.0, 1e-15);
  EXPECT_NEAR(direction(90.0).x, 0.0, 1e-15);
}

TEST(InterpolateSegment, StartIsTheKeyframeExactlyAndEndIsP1) {
  KeyframeSource src(2);
  for (int i = 0; i < 3000; ++i) {
    const Keyframe k0 = src.next(src.randomMode());
    const Keyframe k1 = src.next(Mode::Linear);
    const SegmentCurve curve(k0, k1);
    const Pose start = curve.at(0.0);
    EXPECT_EQ(start.position, k0.position);
    EXPECT_EQ(start.headingDeg, k0.headingDeg);
    const Pose end = curve.at(1.0);
    EXPECT_EQ(end.position, k1.position);
    EXPECT_LT(angleGap(end.headingDeg, k1.headingDeg), 1e-9);
    EXPECT_EQ(evaluateSegment(k0, k1, 0.37), curve.at(0.37));
  }
}

TEST(InterpolateLinear, FollowsTheSpecFormula) {
  const Keyframe k0 = key({1.0, 2.0}, 720.0 + 10.0);
  const Keyframe k1 = key({5.0, -6.0}, -10.0);
  for (double u : {0.0, 0.25, 0.5, 0.9}) {
    const Pose p = evaluateSegment(k0, k1, u);
    EXPECT_DOUBLE_EQ(p.position.x, 1.0 + u * 4.0);
    EXPECT_DOUBLE_EQ(p.position.y, 2.0 + u * -8.0);
    EXPECT_DOUBLE_EQ(p.headingDeg, 730.0 + u * -20.0);  // the short way: wrap(-740) = -20
  }
}

TEST(InterpolateBezier, ControlPointsFollowSpeedAndHeading) {
  const Keyframe k0 = key({0.0, 0.0}, 90.0, 3.0, Mode::Bezier, 2.0);
  const Keyframe k1 = key({10.0, 0.0}, 0.0, 6.0);
  const auto b = bezierControls(k0, k1);
  EXPECT_EQ(b[0], k0.position);
  EXPECT_NEAR(b[1].x, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(b[1].y, 2.0);  // v0 T / 3 = 3 * 2 / 3
  EXPECT_DOUBLE_EQ(b[2].x, 6.0);  // 10 - 6 * 2 / 3
  EXPECT_DOUBLE_EQ(b[2].y, 0.0);
  EXPECT_EQ(b[3], k1.position);
  // The De Casteljau point at u = 1/2 is (B0 + 3 B1 + 3 B2 + B3) / 8.
  const glm::dvec2 mid = (b[0] + 3.0 * b[1] + 3.0 * b[2] + b[3]) / 8.0;
  const Pose p = evaluateSegment(k0, k1, 0.5);
  EXPECT_NEAR(p.position.x, mid.x, 1e-12);
  EXPECT_NEAR(p.position.y, mid.y, 1e-12);
}

TEST(InterpolateBezier, HeadingIsTheTangentDirection) {
  KeyframeSource src(3);
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const Keyframe k0 = src.next(Mode::Bezier);
    const Keyframe k1 = src.next(Mode::Linear);
    const SegmentCurve curve(k0, k1);
    for (int j = 1; j < 40; ++j) {
      const double u = j / 40.0;
      const double h = 1e-6;
      const glm::dvec2 dp = curve.at(u + h).position - curve.at(u - h).position;
      if (glm::length(dp) < 1e-6) continue;  // near a cusp the difference says nothing
      EXPECT_LT(angleGap(curve.at(u).headingDeg, headingOf(dp)), 1e-4) << i << " u=" << u;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(InterpolateBezier, EndSpeedsAreTheKeyframeSpeeds) {
  KeyframeSource src(4);
  for (int i = 0; i < 200; ++i) {
    const Keyframe k0 = src.next(Mode::Bezier);
    const Keyframe k1 = src.next(Mode::Linear);
    const SegmentCurve curve(k0, k1);
    const double du = 1e-7;
    const double T = k0.duration;
    const double v0 = glm::length(curve.at(du).position - curve.at(0.0).position) / (du * T);
    const double v1 = glm::length(curve.at(1.0).position - curve.at(1.0 - du).position) / (du * T);
    EXPECT_NEAR(v0, k0.speed, 1e-4 * (1.0 + k0.speed) + 1e-3);
    EXPECT_NEAR(v1, k1.speed, 1e-4 * (1.0 + k1.speed) + 1e-3);
  }
}

TEST(InterpolateBezier, ZeroTangentFallsBackToTheLinearHeading) {
  // Coincident keyframes and zero speeds: every control point is the same.
  const Keyframe k0 = key({3.0, 4.0}, 10.0, 0.0, Mode::Bezier);
  const Keyframe k1 = key({3.0, 4.0}, 100.0, 0.0);
  for (double u : {0.0, 0.1, 0.5, 0.99, 1.0}) {
    const Pose p = evaluateSegment(k0, k1, u);
    EXPECT_EQ(p.position, k0.position);
    EXPECT_DOUBLE_EQ(p.headingDeg, 10.0 + u * 90.0);
  }
  // Zero start speed: the tangent vanishes only at u = 0, where the start pose holds.
  const Keyframe a = key({0.0, 0.0}, 45.0, 0.0, Mode::Bezier);
  const Keyframe b = key({10.0, 0.0}, 0.0, 0.0);
  EXPECT_EQ(evaluateSegment(a, b, 0.0).headingDeg, 45.0);
  EXPECT_NEAR(evaluateSegment(a, b, 0.5).headingDeg, 0.0, 1e-12);  // straight along +x
}

TEST(InterpolateBezier, HugeCoordinatesKeepTheHeading) {
  // Q1 - Q0 comes from control-polygon edges, so a small tangent far from the origin does
  // not cancel away.
  const Keyframe k0 = key({1e9, 1e9}, 30.0, 1e-3, Mode::Bezier);
  const Keyframe k1 = key({1e9 + 1.0, 1e9}, 60.0, 1e-3);
  EXPECT_NEAR(evaluateSegment(k0, k1, 1e-9).headingDeg, 30.0, 1e-3);
  EXPECT_NEAR(evaluateSegment(k0, k1, 1.0 - 1e-9).headingDeg, 60.0, 1e-3);
}

TEST(InterpolateCircular, MatchesTheFixedPointRotation) {
  KeyframeSource src(5);
  int checked = 0;
  while (checked < 2000) {
    const Keyframe k0 = src.next(Mode::Circular);
    const Keyframe k1 = src.next(Mode::Linear);
    const double b = specWrap(k1.headingDeg - k0.headingDeg) * kPi / 180.0;
    if (std::abs(b) < 1e-2) continue;  // the direct formula is ill-conditioned there
    ++checked;
    const std::complex<double> c = directCentre(k0, k1);
    const std::complex<double> p0(k0.position.x, k0.position.y);
    const SegmentCurve curve(k0, k1);
    const CircularArc arc = circularArc(k0, k1);
    ASSERT_FALSE(arc.translation);
    const double scale = 1.0 + std::abs(c) + std::abs(p0 - c);
    EXPECT_NEAR(arc.centre.x, c.real(), 1e-10 * scale);
    EXPECT_NEAR(arc.centre.y, c.imag(), 1e-10 * scale);
    EXPECT_NEAR(arc.radius, std::abs(p0 - c), 1e-10 * scale);
    for (double s : {0.1, 0.3, 0.5, 0.77, 0.95}) {
      const glm::dvec2 expected = toVec(c + std::polar(1.0, s * b) * (p0 - c));
      const glm::dvec2 got = curve.pathPosition(s);
      EXPECT_NEAR(got.x, expected.x, 1e-10 * scale);
      EXPECT_NEAR(got.y, expected.y, 1e-10 * scale);
    }
    for (double u : {0.2, 0.6, 0.9}) {
      // The car turns with the rigid motion: heading advances as the radius vector does.
      const double s = curve.arcParameter(u);
      const Pose p = curve.at(u);
      EXPECT_NEAR(p.headingDeg, k0.headingDeg + s * wrapDeg(k1.headingDeg - k0.headingDeg), 1e-9);
      const double swept =
          std::arg((std::complex<double>(p.position.x, p.position.y) - c) / (p0 - c));
      EXPECT_NEAR(std::remainder(swept - s * b, 2 * kPi), 0.0, 1e-8);
    }
  }
}

TEST(InterpolateCircular, KeepsAConstantDistanceFromItsFixedPoint) {
  KeyframeSource src(6);
  for (int i = 0; i < 500; ++i) {
    const Keyframe k0 = src.next(Mode::Circular);
    const Keyframe k1 = src.next(Mode::Linear);
    const CircularArc arc = circularArc(k0, k1);
    if (arc.translation) continue;
    const SegmentCurve curve(k0, k1);
    const double r0 = glm::distance(k0.position, arc.centre);
    EXPECT_NEAR(glm::distance(k1.position, arc.centre), r0, 1e-9 * (1.0 + r0));
    for (int j = 0; j <= 50; ++j) {
      const double dist = glm::distance(curve.at(j / 50.0).position, arc.centre);
      EXPECT_NEAR(dist, r0, 1e-9 * (1.0 + r0));
    }
  }
}

TEST(InterpolateCircular, TurnsByExactlyTheWrappedTurn) {
  for (auto [h0, h1] : {std::pair{10.0, 100.0},
                        {720.0 + 10.0, -10.0},
                        {-170.0, 170.0},
                        {0.0, 180.0},
                        {0.0, -180.0},
                        {1e6 + 5.0, 3.0}}) {
    const Keyframe k0 = key({0.0, 0.0}, h0, 1.0, Mode::Circular);
    const Keyframe k1 = key({4.0, 3.0}, h1, 1.0);
    const SegmentCurve curve(k0, k1);
    EXPECT_EQ(curve.turnDeg(), wrapDeg(h1 - h0));
    EXPECT_EQ(curve.at(1.0).headingDeg, h0 + wrapDeg(h1 - h0));
    EXPECT_LT(angleGap(curve.at(1.0).headingDeg, h1), 1e-9);
    EXPECT_NEAR(curve.at(1.0 - 1e-12).headingDeg - h0, wrapDeg(h1 - h0), 1e-6);
  }
}

TEST(InterpolateCircular, HalfCircleAtExactly180Degrees) {
  const Keyframe k0 = key({0.0, 0.0}, -90.0, 2.0, Mode::Circular);
  const Keyframe k1 = key({10.0, 0.0}, 90.0, 2.0);
  const CircularArc arc = circularArc(k0, k1);
  ASSERT_FALSE(arc.translation);
  EXPECT_DOUBLE_EQ(arc.turnRad, kPi);
  EXPECT_NEAR(arc.centre.x, 5.0, 1e-12);
  EXPECT_NEAR(arc.centre.y, 0.0, 1e-12);
  EXPECT_NEAR(arc.radius, 5.0, 1e-12);
  EXPECT_NEAR(arc.length, 5.0 * kPi, 1e-12);
  const SegmentCurve curve(k0, k1);
  for (int j = 0; j <= 100; ++j) {
    EXPECT_NEAR(glm::distance(curve.at(j / 100.0).position, arc.centre), 5.0, 1e-12);
  }
  // +180 turns counter-clockwise about the centre: from (0, 0) through (5, -5) to (10, 0).
  const glm::dvec2 mid = curve.pathPosition(0.5);
  EXPECT_NEAR(mid.x, 5.0, 1e-12);
  EXPECT_NEAR(mid.y, -5.0, 1e-12);
  const std::complex<double> c = directCentre(k0, k1);
  const glm::dvec2 direct = toVec(c + std::polar(1.0, kPi / 2) * (0.0 - c));
  EXPECT_NEAR(mid.x, direct.x, 1e-12);
  EXPECT_NEAR(mid.y, direct.y, 1e-12);
}

TEST(InterpolateCircular, ContinuousAsTheTurnGoesToZero) {
  const Keyframe k0 = key({1.0, 2.0}, 30.0, 3.0, Mode::Circular);
  Keyframe k1 = key({11.0, -4.0}, 30.0, 5.0);
  const SegmentCurve straight(k0, k1);
  ASSERT_TRUE(straight.arc().translation);
  EXPECT_DOUBLE_EQ(straight.arc().length, std::hypot(10.0, 6.0));
  for (double tiny : {1e-9, -1e-9, 1e-6, 1e-300}) {
    k1.headingDeg = 30.0 + tiny;
    const SegmentCurve bent(k0, k1);
    EXPECT_NEAR(bent.arc().length, straight.arc().length, 1e-9);
    for (int j = 0; j <= 20; ++j) {
      const double u = j / 20.0;
      const glm::dvec2 a = straight.at(u).position;
      const glm::dvec2 b = bent.at(u).position;
      // The arc bulges from the chord by about chord * b / 8.
      const double tol = 12.0 * std::abs(tiny) * kPi / 180.0 + 1e-13;
      EXPECT_NEAR(a.x, b.x, tol) << tiny << " u=" << u;
      EXPECT_NEAR(a.y, b.y, tol) << tiny << " u=" << u;
    }
  }
  // The straight case is a translation along the chord.
  const glm::dvec2 half = straight.pathPosition(0.5);
  EXPECT_DOUBLE_EQ(half.x, 6.0);
  EXPECT_DOUBLE_EQ(half.y, -1.0);
}

TEST(InterpolateCircular, CoincidentKeyframesSpinInPlace) {
  const Keyframe k0 = key({7.0, -3.0}, 0.0, 4.0, Mode::Circular);
  const Keyframe k1 = key({7.0, -3.0}, 90.0, 9.0);
  const SegmentCurve curve(k0, k1);
  EXPECT_EQ(curve.arc().length, 0.0);
  EXPECT_FALSE(curve.retiming().clamped);
  for (double u : {0.0, 0.25, 0.5, 1.0}) {
    const Pose p = curve.at(u);
    EXPECT_EQ(p.position, k0.position);
    EXPECT_DOUBLE_EQ(p.headingDeg, 90.0 * u);  // s = u when L = 0
  }
}

TEST(InterpolateCircular, ArcLengthMatchesThePolyline) {
  KeyframeSource src(7);
  for (int i = 0; i < 100; ++i) {
    const Keyframe k0 = src.next(Mode::Circular);
    const Keyframe k1 = src.next(Mode::Linear);
    const SegmentCurve curve(k0, k1);
    double sum = 0.0;
    const int n = 20000;
    for (int j = 0; j < n; ++j) {
      sum +=
          glm::distance(curve.pathPosition(j / double(n)), curve.pathPosition((j + 1) / double(n)));
    }
    EXPECT_NEAR(sum, curve.arc().length, 1e-6 * curve.arc().length);
  }
}

}  // namespace
}  // namespace roadloop::anim
