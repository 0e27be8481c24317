// Writes the benchmark polygons as raw float64 (x, y) pairs, one file per case, so the peer
// scripts (bench/peers.py) measure GEOS and earcut on exactly the same points.
#include "polygons.hpp"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: bench_polygons DIR\n");
    return 2;
  }
  for (int jittered = 0; jittered < 2; ++jittered)
    for (std::size_t n : {100u, 1000u, 10000u, 100000u, 1000000u}) {
      const auto ring = roadloop::bench::starPolygon(n, jittered != 0);
      const std::string path = std::string(argv[1]) + "/" + (jittered ? "jittered_" : "smooth_") +
                               std::to_string(n) + ".f64";
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (!f || std::fwrite(ring.data(), sizeof ring[0], ring.size(), f) != ring.size() ||
          std::fclose(f) != 0) {
        std::fprintf(stderr, "bench_polygons: cannot write %s\n", path.c_str());
        return 3;
      }
    }
  return 0;
}
