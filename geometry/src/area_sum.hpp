#pragma once
// Sums of cross products (twice the signed areas of triangles) accurate to about 2^-100 of the
// magnitudes involved: the differences from the fan's centre are kept exactly as double-double
// pairs, products split exactly by fma, and the sum is compensated. Plain double differences
// lose everything on a sliver near 1e15 (FUZZING.md, finding 5). Private to roadloop::geometry.

#include "roadloop/geometry/road.hpp"

#include <glm/vec2.hpp>

#include <cmath>

namespace roadloop::geometry::detail {

class CrossSum {
 public:
  /// Adds cross(p - o, q - o).
  void add(const glm::dvec2& o, const glm::dvec2& p, const glm::dvec2& q) {
    double ex, ey, fx, fy;
    const double ax = twoSum(p.x, -o.x, ex), ay = twoSum(p.y, -o.y, ey);
    const double bx = twoSum(q.x, -o.x, fx), by = twoSum(q.y, -o.y, fy);
    // (ax + ex)(by + fy) - (ay + ey)(bx + fx), the second-order terms dropped.
    const double p1 = ax * by, e1 = std::fma(ax, by, -p1);
    const double p2 = ay * bx, e2 = std::fma(ay, bx, -p2);
    double e3;
    const double main = twoSum(p1, -p2, e3);
    const double small = (e1 - e2 + e3) + ((ax * fy + ex * by) - (ay * fx + ey * bx));
    double e4;
    hi_ = twoSum(hi_, main, e4);
    lo_ += e4 + small;
    magnitude_ += std::abs(p1) + std::abs(p2);
  }
  /// Adds cross(p, q) (o at the origin: the differences are p and q themselves).
  void add(const glm::dvec2& p, const glm::dvec2& q) {
    const double p1 = p.x * q.y, e1 = std::fma(p.x, q.y, -p1);
    const double p2 = p.y * q.x, e2 = std::fma(p.y, q.x, -p2);
    double e3, e4;
    const double main = twoSum(p1, -p2, e3);
    hi_ = twoSum(hi_, main, e4);
    lo_ += e4 + ((e1 - e2) + e3);
    magnitude_ += std::abs(p1) + std::abs(p2);
  }
  /// Adds another sum (kept apart so that independent chains of additions overlap).
  void add(const CrossSum& other) {
    double e;
    hi_ = twoSum(hi_, other.hi_, e);
    lo_ += e + other.lo_;
    magnitude_ += other.magnitude_;
  }
  /// An empty sum to add the other half of the terms to (see road.cpp's fanAndShoelace).
  CrossSum half() const { return {}; }
  /// The sum, rounded once.
  double value() const { return hi_ + lo_; }
  /// The sum of the magnitudes of the added cross products: the error is about 2^-100 of it.
  double magnitude() const { return magnitude_; }

 private:
  static double twoSum(double a, double b, double& err) {
    const double s = a + b;
    const double bb = s - a;
    err = (a - (s - bb)) + (b - bb);
    return s;
  }
  double hi_ = 0.0, lo_ = 0.0, magnitude_ = 0.0;
};

/// CrossSum's magnitude alone, bit for bit the same (to pick the sum to compute in full).
class CrossMagnitude {
 public:
  void add(const glm::dvec2& o, const glm::dvec2& p, const glm::dvec2& q) {
    const double ax = p.x + -o.x, ay = p.y + -o.y, bx = q.x + -o.x, by = q.y + -o.y;
    magnitude_ += std::abs(ax * by) + std::abs(ay * bx);
  }
  void add(const glm::dvec2& p, const glm::dvec2& q) {
    magnitude_ += std::abs(p.x * q.y) + std::abs(p.y * q.x);
  }
  void add(const CrossMagnitude& other) { magnitude_ += other.magnitude_; }
  CrossMagnitude half() const { return {}; }
  double magnitude() const { return magnitude_; }

 private:
  double magnitude_ = 0.0;
};

/// Adds nothing (a sum not computed).
struct NoSum {
  void add(const glm::dvec2&, const glm::dvec2&, const glm::dvec2&) {}
  void add(const glm::dvec2&, const glm::dvec2&) {}
  void add(const NoSum&) {}
  NoSum half() const { return {}; }
};

/// signedArea(ring), and its perimeter into `perimeter` as perimeter(ring) gives it, both bit
/// for bit, in fewer passes over the ring.
double signedAreaAndPerimeter(const Ring& ring, double& perimeter);

/// area(road) and perimeter(road), bit for bit, in fewer passes over the rings.
double areaAndPerimeter(const Road& road, double& perimeter);

}  // namespace roadloop::geometry::detail
