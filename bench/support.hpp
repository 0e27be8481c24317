#pragma once
// What several benchmarks share beyond the polygons: the viewer benchmarks' scene and a reading
// of the process's memory.

#include "polygons.hpp"

#include "roadloop/scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace roadloop::bench {

/// A star road of n vertices with a hole of n / 20 (at least 8) vertices, three cars: the
/// scene of frame_bench and memory_bench.
inline scene::Scene roadScene(std::size_t n, bool jittered) {
  scene::Scene s;
  s.road.rings.push_back(starPolygon(n, jittered));
  geometry::Ring hole;
  const std::size_t m = std::max<std::size_t>(8, n / 20);
  for (std::size_t i = 0; i < m; ++i) {
    const double t = -2.0 * M_PI * static_cast<double>(i) / static_cast<double>(m);
    hole.push_back({250.0 * std::cos(t), 250.0 * std::sin(t)});
  }
  s.road.rings.push_back(hole);
  for (int c = 0; c < 3; ++c) {
    scene::Car car;
    for (int k = 0; k < 4; ++k) {
      const double t = M_PI / 2.0 * k + 0.3 * c;
      car.track.keyframes.push_back({{600.0 * std::cos(t), 600.0 * std::sin(t)},
                                     t * 180.0 / M_PI + 90.0,
                                     20.0,
                                     static_cast<anim::Mode>(c),
                                     2.0});
    }
    s.cars.push_back(car);
  }
  return s;
}

/// A field of /proc/self/status in KiB (VmRSS, VmHWM), -1 when absent.
inline long statusKb(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(field) + ":";
  while (std::getline(status, line)) {
    if (line.rfind(prefix, 0) == 0) return std::atol(line.c_str() + prefix.size());
  }
  return -1;
}

}  // namespace roadloop::bench
