#pragma once
// The road's area and perimeter as LiveRoad keeps them (exact sums of their terms, rounded
// once) against validate()'s (a compensated area, error about 2^-100 of the sum of the
// products' magnitudes; a plain perimeter sum, about one ulp per edge): equal to that.

#include "roadloop/geometry/road.hpp"
#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstddef>

namespace roadloop::test {

inline ::testing::AssertionResult figuresAgree(const geometry::Road& road,
                                               const geometry::Validation& live,
                                               const geometry::Validation& fresh) {
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  double products = 0.0, lengths = 0.0;
  std::size_t edges = 0;
  for (const geometry::Ring& r : road.rings) {
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
      const glm::dvec2 &a = r[i], &b = r[i + 1 == n ? 0 : i + 1];
      products += std::abs(a.x * b.y) + std::abs(a.y * b.x);
      lengths += glm::distance(a, b);
      ++edges;
    }
  }
  const bool area = std::isfinite(fresh.area)
                        ? std::abs(live.area - fresh.area) <= 1e-15 * products + 1e-300
                        : same(live.area, fresh.area);
  const bool perimeter = std::isfinite(fresh.perimeter)
                             ? std::abs(live.perimeter - fresh.perimeter) <=
                                   2.3e-16 * static_cast<double>(edges + 1) * lengths + 1e-300
                             : same(live.perimeter, fresh.perimeter);
  if (area && perimeter) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "area " << live.area << " vs " << fresh.area << ", perimeter " << live.perimeter
         << " vs " << fresh.perimeter;
}

}  // namespace roadloop::test
