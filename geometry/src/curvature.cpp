#include "roadloop/geometry/curvature.hpp"

#include "limit_spans.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace roadloop::geometry {
namespace {

// One uniform cubic B-spline segment: control points p0..p3, parameter t in [0, 1]. A span of
// the smooth ring is one; near a corner a span is a few of them (detail::spanPieces).
struct Span {
  glm::dvec2 p0, p1, p2, p3;

  glm::dvec2 at(double t) const {
    const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    return (s * s * s * p0 + (3.0 * t3 - 6.0 * t2 + 4.0) * p1 +
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) * p2 + t3 * p3) /
           6.0;
  }
  // Radius of curvature |B'|^3 / |B' x B''|: +inf on a straight piece, 0 where B' = 0.
  double radius(double t) const {
    const double s = 1.0 - t, t2 = t * t;
    const glm::dvec2 d1 = 0.5 * (-s * s * p0 + (3.0 * t2 - 4.0 * t) * p1 +
                                 (-3.0 * t2 + 2.0 * t + 1.0) * p2 + t2 * p3);
    const glm::dvec2 d2 = s * p0 + (3.0 * t - 2.0) * p1 + (1.0 - 3.0 * t) * p2 + t * p3;
    const double speed = std::hypot(d1.x, d1.y);
    const double cross = std::abs(d1.x * d2.y - d1.y * d2.x);
    if (speed == 0.0) return 0.0;
    if (cross == 0.0) return std::numeric_limits<double>::infinity();
    return speed * speed * speed / cross;
  }
};

/// Lowers `best` to the least radius of `span`, whose t in [0, 1] is ring parameter
/// t0 + t * dt: sampled, then golden-section refined around every local minimum of the samples.
void minimizeSpan(const Span& span, double t0, double dt, MinRadius& best) {
  constexpr int kSamples = 16;
  constexpr double kGolden = 0.6180339887498949;
  std::array<double, kSamples + 1> r{};
  for (int k = 0; k <= kSamples; ++k) r[k] = span.radius(static_cast<double>(k) / kSamples);
  for (int k = 0; k <= kSamples; ++k) {
    if ((k > 0 && r[k - 1] < r[k]) || (k < kSamples && r[k + 1] < r[k])) continue;
    const double tk = static_cast<double>(k) / kSamples;
    if (r[k] < best.radius) best = {r[k], span.at(tk), t0 + dt * tk};
    if (!std::isfinite(r[k])) continue;  // straight: nothing to refine
    double a = std::max(0.0, tk - 1.0 / kSamples), b = std::min(1.0, tk + 1.0 / kSamples);
    double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
    double rc = span.radius(c), rd = span.radius(d);
    for (int it = 0; it < 80 && b - a > 1e-13; ++it) {
      if (rc < rd) {
        b = d;
        d = c;
        rd = rc;
        c = b - kGolden * (b - a);
        rc = span.radius(c);
      } else {
        a = c;
        c = d;
        rc = rd;
        d = a + kGolden * (b - a);
        rd = span.radius(d);
      }
    }
    if (rc < best.radius) best = {rc, span.at(c), t0 + dt * c};
    if (rd < best.radius) best = {rd, span.at(d), t0 + dt * d};
  }
}

void checkRing(const Ring& ring) {
  if (ring.size() < 3)
    throw std::invalid_argument("a ring needs at least 3 vertices for its curvature");
  for (const glm::dvec2& p : ring) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw std::invalid_argument("the ring has a non-finite vertex");
    }
  }
}

/// Whether the curve turns at an infinitely sharp vertex b between a and c: its one-sided
/// tangents run along the control edges (the refined neighbours of b are midpoints of those
/// edges at every level), so it is smooth there only when a, b, c lie on a line in that order.
/// Exact (CGAL's filtered predicates).
bool turnsAt(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const K::Point_2 pa(a.x, a.y), pb(b.x, b.y), pc(c.x, c.y);
  if (CGAL::orientation(pa, pb, pc) != CGAL::COLLINEAR) return true;
  return !CGAL::collinear_are_strictly_ordered_along_line(pa, pb, pc);
}

}  // namespace

MinRadius minRadiusOfCurvature(const Ring& ring) {
  checkRing(ring);
  const std::size_t n = ring.size();
  MinRadius best{std::numeric_limits<double>::infinity(), ring[0], 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    // Span i runs from parameter i to i + 1: control points i - 1 .. i + 2.
    const Span span{ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n], ring[(i + 2) % n]};
    minimizeSpan(span, static_cast<double>(i), 1.0, best);
  }
  return best;
}

MinRadius minRadiusOfCurvature(const Road& road, std::size_t ringIndex) {
  if (ringIndex >= road.rings.size())
    throw std::invalid_argument("no ring " + std::to_string(ringIndex) + " for its curvature");
  if (const std::string problem = cornersProblem(road); !problem.empty())
    throw std::invalid_argument("curvature: " + problem);
  const Ring& ring = road.rings[ringIndex];
  checkRing(ring);
  const std::size_t n = ring.size();
  std::vector<double> sharpness(n, 0.0);
  for (const Corner& c : road.corners)
    if (c.ring == ringIndex) sharpness[c.vertex] = c.sharpness;

  MinRadius best{std::numeric_limits<double>::infinity(), ring[0], 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t prev = (i + n - 1) % n, next = (i + 1) % n, next2 = (i + 2) % n;
    if (detail::infinitelySharp(sharpness[i]) && turnsAt(ring[prev], ring[i], ring[next]) &&
        best.radius > 0.0) {
      best = {0.0, ring[i], static_cast<double>(i)};
    }
    const double a = sharpness[i], b = sharpness[next];
    const std::array<glm::dvec2, 4> p{ring[prev], ring[i], ring[next], ring[next2]};
    if (a == 0.0 && b == 0.0) {
      minimizeSpan({p[0], p[1], p[2], p[3]}, static_cast<double>(i), 1.0, best);
      continue;
    }
    // Near a corner the span is a few cubic pieces of OpenSubdiv's limit curve.
    for (const detail::SpanPiece& piece : *detail::spanPieces(a, b)) {
      std::array<glm::dvec2, 4> q{};
      for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t c = 0; c < 4; ++c) q[j] += piece.control[j][c] * p[c];
      minimizeSpan({q[0], q[1], q[2], q[3]}, static_cast<double>(i) + piece.u0, piece.u1 - piece.u0,
                   best);
    }
  }
  return best;
}

}  // namespace roadloop::geometry
