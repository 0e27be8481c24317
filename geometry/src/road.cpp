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
