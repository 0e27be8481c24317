#include "roadloop/geometry/road.hpp"

#include "area_sum.hpp"
#include "exact_sum.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace roadloop::geometry {

std::size_t Road::vertexCount() const {
  std::size_t n = 0;
  for (const Ring& r : rings) n += r.size();
  return n;
}

std::string cornersProblem(const Road& road) {
  for (std::size_t c = 0; c < road.corners.size(); ++c) {
    const Corner& k = road.corners[c];
    const std::string entry = "corner " + std::to_string(c) + " ";
    if (k.ring >= road.rings.size())
      return entry + "names ring " + std::to_string(k.ring) + " of a road with " +
             std::to_string(road.rings.size()) + " rings";
    if (k.vertex >= road.rings[k.ring].size())
      return entry + "names vertex " + std::to_string(k.vertex) + " of ring " +
             std::to_string(k.ring) + " (it has " + std::to_string(road.rings[k.ring].size()) + ")";
    if (!(k.sharpness >= 0.0 && k.sharpness <= 10.0))
      return entry + "has sharpness " + std::to_string(k.sharpness) + ", not in 0..10";
    if (c > 0) {
      const Corner& p = road.corners[c - 1];
      if (p.ring > k.ring || (p.ring == k.ring && p.vertex >= k.vertex))
        return entry +
               "is out of order or repeats a vertex (corners are sorted by ring, "
               "then vertex, one per vertex)";
    }
  }
  return {};
}

double Bounds::diagonal() const {
  return empty() ? 0.0 : glm::length(max - min);
}

namespace {

detail::ExactSum exactShoelace(const Ring& ring, double sign) {
  detail::ExactSum sum;
  for (std::size_t i = 0, n = ring.size(); i < n && n >= 3; ++i)
    sum.addCross(ring[i], ring[i + 1 == n ? 0 : i + 1], sign);
  return sum;
}

double exactTwiceArea(const Ring& ring) {
  return exactShoelace(ring, 1.0).value();
}

}  // namespace

// std::fma is a library call where the build does not assume FMA hardware (four a vertex
// here, most of validate()'s time on a smooth road); a clone for FMA machines inlines them.
// The same correctly rounded results either way.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ROADLOOP_FMA_CLONES __attribute__((target_clones("fma", "default")))
#else
#define ROADLOOP_FMA_CLONES
#endif

/// Twice the ring's area as a fan from its first point and as the shoelace about the origin,
/// each in two halves (even and odd terms) so that chains of dependent additions overlap.
template <class Fan, class Shoelace>
[[gnu::always_inline]] inline void fanAndShoelace(const Ring& ring, Fan& fan, Shoelace& shoelace) {
  const std::size_t n = ring.size();
  const glm::dvec2 o = ring[0];
  Fan fan2 = fan.half();
  Shoelace shoelace2 = shoelace.half();
  std::size_t i = 1;
  for (; i + 2 < n; i += 2) {
    fan.add(o, ring[i], ring[i + 1]);
    fan2.add(o, ring[i + 1], ring[i + 2]);
    shoelace.add(ring[i - 1], ring[i]);
    shoelace2.add(ring[i], ring[i + 1]);
  }
  for (; i + 1 < n; ++i) {
    fan.add(o, ring[i], ring[i + 1]);
    shoelace.add(ring[i - 1], ring[i]);
  }
  // The shoelace terms not yet added: (i - 1, i) up to (n - 1, 0).
  for (std::size_t j = i - 1; j < n; ++j) shoelace.add(ring[j], ring[j + 1 == n ? 0 : j + 1]);
  fan.add(fan2);
  shoelace.add(shoelace2);
}

namespace {

/// The shoelace terms' magnitudes, and the edges' lengths summed in ring order into one sum
/// (both halves share it) as perimeter() sums them: the closing edge first, then 0, 1, ...
/// (fanAndShoelace adds the shoelace terms edge by edge in ring order, the closing one last).
class MagnitudeAndLength {
 public:
  MagnitudeAndLength(double* length, std::size_t* remaining)
      : length_(length), remaining_(remaining) {}
  void add(const glm::dvec2& p, const glm::dvec2& q) {
    magnitude_.add(p, q);
    if (*remaining_ == 0) return;  // the closing edge: its length was added first
    --*remaining_;
    *length_ += glm::distance(p, q);
  }
  void add(const MagnitudeAndLength& other) { magnitude_.add(other.magnitude_); }
  MagnitudeAndLength half() const { return {length_, remaining_}; }
  double magnitude() const { return magnitude_.magnitude(); }

 private:
  detail::CrossMagnitude magnitude_;
  double* length_;
  std::size_t* remaining_;
};

/// signedArea() once the magnitudes are known: the sum with the smaller products in full.
ROADLOOP_FMA_CLONES double signedAreaOf(const Ring& ring, double fanMagnitude,
                                        double shoelaceMagnitude) {
  detail::CrossSum best;
  if (fanMagnitude <= shoelaceMagnitude) {
    detail::NoSum none;
    fanAndShoelace(ring, best, none);
  } else {
    detail::NoSum none;
    fanAndShoelace(ring, none, best);
  }
  // Cancelled below 2^-40 of its products (a sliver mixing far and tiny coordinates): the
  // rounded second-order terms are no longer small beside it; the exact shoelace sum then.
  if (!(std::abs(best.value()) > 0x1p-40 * best.magnitude())) {
    const double exact = exactTwiceArea(ring);
    if (std::isfinite(exact)) return 0.5 * exact;
  }
  return 0.5 * best.value();
}

}  // namespace

namespace detail {

double signedAreaAndPerimeter(const Ring& ring, double& length) {
  const std::size_t n = ring.size();
  if (n < 3) {
    length = perimeter(ring);
    return 0.0;
  }
  // The magnitudes' pass sums the lengths too (the sqrt chain overlaps the magnitudes').
  double sum = glm::distance(ring[n - 1], ring[0]);
  std::size_t remaining = n - 1;
  detail::CrossMagnitude fanSize;
  MagnitudeAndLength shoelaceSize(&sum, &remaining);
  fanAndShoelace(ring, fanSize, shoelaceSize);
  length = sum;
  return signedAreaOf(ring, fanSize.magnitude(), shoelaceSize.magnitude());
}

}  // namespace detail

ROADLOOP_FMA_CLONES double signedArea(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 3) return 0.0;
  // In double-double, as a fan from the first point (small products for a far-off ring) or
  // as the shoelace about the origin (small products for a sliver at the origin whose first
  // point is far from where its area is): the one with the smaller products, found first by
  // their magnitudes alone (a quarter of the work), is computed.
  detail::CrossMagnitude fanSize, shoelaceSize;
  fanAndShoelace(ring, fanSize, shoelaceSize);
  return signedAreaOf(ring, fanSize.magnitude(), shoelaceSize.magnitude());
}

double perimeter(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 2) return 0.0;
  double sum = glm::distance(ring[n - 1], ring[0]);
  for (std::size_t i = 0; i + 1 < n; ++i) sum += glm::distance(ring[i], ring[i + 1]);
  return sum;
}

Orientation orientation(const Ring& ring) {
  const double a = signedArea(ring);
  if (a > 0) return Orientation::CounterClockwise;
  if (a < 0) return Orientation::Clockwise;
  return Orientation::Degenerate;
}

namespace {

/// area(road) from the rings' signed areas (signedArea(road.rings[k]) for each k).
template <class RingArea>
double areaFrom(const Road& road, RingArea&& signedAreaOfRing) {
  if (road.rings.empty()) return 0.0;
  const double loop = signedAreaOfRing(0);
  double a = std::abs(loop), scale = std::abs(loop);
  for (std::size_t k = 1; k < road.rings.size(); ++k) {
    const double hole = std::abs(signedAreaOfRing(k));
    a -= hole;
    scale += hole;
  }
  // Holes that almost fill the loop (FUZZING.md finding 27): the rings' rounded areas cancel,
  // so their terms are summed exactly, each ring with the sign that makes it count as road.
  if (road.rings.size() > 1 && !(std::abs(a) > 0x1p-40 * scale)) {
    detail::ExactSum total;
    for (std::size_t k = 0; k < road.rings.size(); ++k) {
      const double s = signedAreaOfRing(k);
      const double sign = (k == 0) == (s >= 0.0) ? 1.0 : -1.0;
      total.add(exactShoelace(road.rings[k], sign), 1.0);
    }
    const double exact = total.value();
    if (std::isfinite(exact)) return 0.5 * exact;
  }
  return a;
}

}  // namespace

double area(const Road& road) {
  return areaFrom(road, [&](std::size_t k) { return signedArea(road.rings[k]); });
}

namespace detail {

double areaAndPerimeter(const Road& road, double& length) {
  // Each ring's area and perimeter in one pass, summed as area() and perimeter() sum them.
  thread_local std::vector<double> areas;
  areas.resize(road.rings.size());
  length = 0.0;
  for (std::size_t k = 0; k < road.rings.size(); ++k) {
    double ringLength = 0.0;
    areas[k] = signedAreaAndPerimeter(road.rings[k], ringLength);
    length += ringLength;
  }
  return areaFrom(road, [&](std::size_t k) { return areas[k]; });
}

}  // namespace detail

double perimeter(const Road& road) {
  double p = 0.0;
  for (const Ring& r : road.rings) p += perimeter(r);
  return p;
}

Bounds bounds(const Road& road) {
  Bounds b;
  bool first = true;
  for (const Ring& r : road.rings) {
    for (const glm::dvec2& p : r) {
      if (first) {
        b.min = b.max = p;
        first = false;
      } else {
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
      }
    }
  }
  return b;
}

}  // namespace roadloop::geometry
