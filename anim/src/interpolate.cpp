#include "roadloop/anim/interpolate.hpp"

#include "retiming_curve.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace roadloop::anim {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// Below this turn sin(s b / 2) / sin(b / 2) equals s to the last bit, and the products that
// form it could underflow: treat the segment as a translation.
constexpr double kTinyTurnRad = 1e-200;

glm::dvec2 lerp(const glm::dvec2& a, const glm::dvec2& b, double u) {
  return a + u * (b - a);
}

glm::dvec2 complexMul(const glm::dvec2& a, const glm::dvec2& b) {
  return {a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x};
}

}  // namespace

double wrapDeg(double deg) {
  if (deg > -180.0 && deg <= 180.0) return deg;
  // Within 540 degrees one exact +-360 suffices (Sterbenz); beyond, fmod (exact) first.
  if (deg > 180.0 && deg <= 540.0) return deg - 360.0;
  if (deg <= -180.0 && deg > -540.0) return deg + 360.0;
  // fmod is exact; r lies in (-360, 360) and r -+ 360 is then exact too (Sterbenz), which the
  // SPEC formula's own division and ceil are not near the range's ends.
  double r = std::fmod(deg, 360.0);
  if (r > 180.0) {
    r -= 360.0;
  } else if (r <= -180.0) {
    r += 360.0;
  }
  return r;
}

glm::dvec2 direction(double headingDeg) {
  const double rad = wrapDeg(headingDeg) * kDegToRad;
  return {std::cos(rad), std::sin(rad)};
}

double turnDeg(const Keyframe& k0, const Keyframe& k1) {
  const double d = k1.headingDeg - k0.headingDeg;
  // Headings near the double range overflow the difference; the same turn mod 360 then.
  return std::isfinite(d) ? wrapDeg(d) : wrapDeg(wrapDeg(k1.headingDeg) - wrapDeg(k0.headingDeg));
}

std::array<glm::dvec2, 4> bezierControls(const Keyframe& k0, const Keyframe& k1) {
  const double t = k0.duration;
  return {k0.position, k0.position + (k0.speed * t / 3.0) * direction(k0.headingDeg),
          k1.position - (k1.speed * t / 3.0) * direction(k1.headingDeg), k1.position};
}

CircularArc circularArc(const Keyframe& k0, const Keyframe& k1) {
  CircularArc arc;
  const glm::dvec2 delta = k1.position - k0.position;
  const double chord = std::hypot(delta.x, delta.y);
  arc.turnRad = turnDeg(k0, k1) * kDegToRad;
  if (std::abs(arc.turnRad) < kTinyTurnRad) {
    arc.translation = true;
    arc.length = chord;
    return arc;
  }
  arc.translation = false;
  const double half = arc.turnRad / 2.0;
  const double sinHalf = std::sin(half);
  arc.radius = chord / (2.0 * std::abs(sinHalf));
  arc.length = std::abs(arc.turnRad) * arc.radius;
  // c = p0 + (p1 - p0) / (1 - e^{ib}) and 1 / (1 - e^{ib}) = i e^{-ib/2} / (2 sin(b/2)).
  const glm::dvec2 factor =
      complexMul({0.0, 1.0}, {std::cos(half), -std::sin(half)}) / (2.0 * sinHalf);
  arc.centre = k0.position + complexMul(factor, delta);
  return arc;
}

SegmentCurve::SegmentCurve(const Keyframe& k0, const Keyframe& k1)
    : start_{k0.position, k0.headingDeg},
      p1_(k1.position),
      turnDeg_(anim::turnDeg(k0, k1)),
      duration_(k0.duration),
      mode_(k0.mode) {
  const CircularArc circle = circularArc(k0, k1);
  retiming_ = anim::retiming(circle.length, k0.speed, k1.speed, k0.duration);
  const double t = k0.duration;
  switch (mode_) {
    case Mode::Linear:
      break;
    case Mode::Bezier:
      data_ = BezierData{(k0.speed * t / 3.0) * direction(k0.headingDeg),
                         (k1.speed * t / 3.0) * direction(k1.headingDeg), wrapDeg(k0.headingDeg)};
      break;
    case Mode::Circular: {
      CircularData c;
      if (!circle.translation) {
        c.halfTurn = circle.turnRad / 2.0;
        const double sinHalf = std::sin(c.halfTurn);
        c.k = complexMul(k1.position - k0.position, {std::cos(c.halfTurn), -sinHalf}) / sinHalf;
      }
      c.arcLength = retiming_.arcLength;
      c.a0 = retiming_.a0;
      c.a1 = retiming_.a1;
      data_ = c;
      break;
    }
  }
}

Retiming SegmentCurve::retiming() const {
  return retiming_;
}

CircularArc SegmentCurve::arc() const {
  Keyframe k0;
  k0.position = start_.position;
  k0.headingDeg = 0.0;
  Keyframe k1;
  k1.position = p1_;
  k1.headingDeg = turnDeg_;  // wrap(turnDeg_ - 0) is turnDeg_ itself
  return circularArc(k0, k1);
}

glm::dvec2 SegmentCurve::pathPosition(double w) const {
  if (!(w > 0.0)) return start_.position;
  if (w >= 1.0) return p1_;
  const glm::dvec2& p0 = start_.position;
  if (const auto* bezier = std::get_if<BezierData>(&data_)) {
    // De Casteljau on B0..B3 taken relative to B0 = p0: 0, D0, (p1 - p0) - D2, p1 - p0.
    const glm::dvec2 delta = p1_ - p0;
    const glm::dvec2 b2 = delta - bezier->d2;
    const glm::dvec2 p5 = w * bezier->d0;
    const glm::dvec2 p6 = lerp(bezier->d0, b2, w);
    const glm::dvec2 p7 = lerp(b2, delta, w);
    return p0 + lerp(lerp(p5, p6, w), lerp(p6, p7, w), w);
  }
  if (const auto* circular = std::get_if<CircularData>(&data_)) {
    if (circular->halfTurn == 0.0) return lerp(p0, p1_, w);
    // e^{i(s-1)b/2} sin(sb/2) / sin(b/2) (p1 - p0) = sin(sb/2) e^{isb/2} K.
    const double sigma = std::sin(w * circular->halfTurn);
    const double gamma = std::cos(w * circular->halfTurn);
    return p0 + sigma * complexMul({gamma, sigma}, circular->k);
  }
  return lerp(p0, p1_, w);
}

double SegmentCurve::arcParameter(double u) const {
  if (const auto* circular = std::get_if<CircularData>(&data_)) {
    return detail::arcParameter(circular->arcLength, circular->a0, circular->a1, u);
  }
  return std::clamp(u, 0.0, 1.0);
}

Pose SegmentCurve::at(double u) const {
  if (!(u > 0.0)) return start_;
  if (u >= 1.0) return {p1_, start_.headingDeg + turnDeg_};
  const double linearHeading = start_.headingDeg + u * turnDeg_;
  if (const auto* bezier = std::get_if<BezierData>(&data_)) {
    // Q1 - Q0 by De Casteljau on the control polygon's edges: the same vector as the
    // difference of the two points, without cancelling large coordinates.
    const glm::dvec2 d1 = (p1_ - start_.position) - bezier->d2 - bezier->d0;
    const glm::dvec2 tangent = lerp(lerp(bezier->d0, d1, u), lerp(d1, bezier->d2, u), u);
    double heading = linearHeading;
    if (tangent.x != 0.0 || tangent.y != 0.0) {
      // Unwrapped next to the linear heading; the reduced copy keeps the difference small
      // (within 540 degrees, so wrapDeg needs no fmod) and exact.
      const double angle = std::atan2(tangent.y, tangent.x) * kRadToDeg;
      heading = linearHeading + wrapDeg(angle - (bezier->h0Reduced + u * turnDeg_));
    }
    return {pathPosition(u), heading};
  }
  if (const auto* circular = std::get_if<CircularData>(&data_)) {
    const double s = detail::arcParameter(circular->arcLength, circular->a0, circular->a1, u);
    return {pathPosition(s), start_.headingDeg + s * turnDeg_};
  }
  return {lerp(start_.position, p1_, u), linearHeading};
}

Pose evaluateSegment(const Keyframe& k0, const Keyframe& k1, double u) {
  return SegmentCurve(k0, k1).at(u);
}

}  // namespace roadloop::anim
