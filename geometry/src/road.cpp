#include "roadloop/geometry/road.hpp"

#include "area_sum.hpp"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace roadloop::geometry {

std::size_t Road::vertexCount() const {
  std::size_t n = 0;
  for (const Ring& r : rings) n += r.size();
  return n;
}

double Bounds::diagonal() const {
  return empty() ? 0.0 : glm::length(max - min);
}

double signedArea(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 3) return 0.0;
  // In double-double, twice: as a fan from the first point (small products for a far-off
  // ring) and as the shoelace about the origin (small products for a sliver at the origin
  // whose first point is far from where its area is); the one with the smaller products wins.
  const glm::dvec2 o = ring[0];
  detail::CrossSum fan, shoelace;
  for (std::size_t i = 1; i + 1 < n; ++i) fan.add(o, ring[i], ring[i + 1]);
  for (std::size_t i = 0; i < n; ++i)
    shoelace.add({0.0, 0.0}, ring[i], ring[i + 1 == n ? 0 : i + 1]);
  return 0.5 * (fan.magnitude() <= shoelace.magnitude() ? fan.value() : shoelace.value());
}

double perimeter(const Ring& ring) {
  const std::size_t n = ring.size();
  if (n < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += glm::distance(ring[i], ring[(i + 1) % n]);
  return sum;
}

Orientation orientation(const Ring& ring) {
  const double a = signedArea(ring);
  if (a > 0) return Orientation::CounterClockwise;
  if (a < 0) return Orientation::Clockwise;
  return Orientation::Degenerate;
}

double area(const Road& road) {
  if (road.rings.empty()) return 0.0;
  double a = std::abs(signedArea(road.rings[0]));
  for (std::size_t k = 1; k < road.rings.size(); ++k) a -= std::abs(signedArea(road.rings[k]));
  return a;
}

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
