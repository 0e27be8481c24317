#pragma once
// The benchmark polygons, shared by the C++ benchmarks and the peer scripts (through
// bench_polygons, which writes them as raw little-endian float64 x, y pairs).
//   smooth star:   r = R (1 + 0.4 cos 5θ), n vertices evenly spaced in θ
//   jittered star: the same radius times a uniform factor in [0.9, 1.1] per vertex (seed 42)
// Both are simple (star-shaped about the origin); the jittered one has ~50 % reflex vertices.

#include "roadloop/geometry/road.hpp"

#include <cmath>
#include <cstdint>
#include <random>

namespace roadloop::bench {

inline geometry::Ring starPolygon(std::size_t n, bool jittered) {
  geometry::Ring ring(n);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(0.9, 1.1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    double r = 1000.0 * (1.0 + 0.4 * std::cos(5.0 * t));
    if (jittered) r *= jitter(rng);
    ring[i] = {r * std::cos(t), r * std::sin(t)};
  }
  return ring;
}

}  // namespace roadloop::bench
