// validate, triangulate and preview at 10^2 .. 10^6 vertices on the smooth and the jittered
// star (polygons.hpp). Run through bench/run.sh, which adds the peers (GEOS, earcut).
#include "polygons.hpp"

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace roadloop::bench {
namespace {

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t jitter : {0, 1})
    for (std::int64_t n : {100, 1000, 10000, 100000, 1000000}) b->Args({n, jitter});
  b->Unit(benchmark::kMillisecond);
}

void BM_Validate(benchmark::State& state) {
  const geometry::Road road{
      {starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1))}};
  for (auto _ : state) {
    const geometry::Validation v = geometry::validate(road);
    if (!v.valid) state.SkipWithError("benchmark polygon is invalid");
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(state.range(1) ? "jittered" : "smooth");
}
BENCHMARK(BM_Validate)->Apply(sizes);

/// The roads of the batch benchmark (bench/batch_input.py's distribution): 1000 stars of
/// 20-200 vertices, radius times a uniform factor in [0.5, 1] per vertex, coordinates
/// rounded to 6 decimals, every tenth with two vertices swapped (most of those self-intersect): the
/// fixed cost of validate on the small roads a batch is made of. An iteration validates all
/// 1000, so its time in ms is the time per road in us.
void BM_ValidateBatchRoads(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::vector<geometry::Road> roads;
  std::size_t vertices = 0;
  for (int i = 0; i < 1000; ++i) {
    const int n = std::uniform_int_distribution<int>(20, 200)(rng);
    const double cx = std::uniform_real_distribution<double>(-1e5, 1e5)(rng);
    const double cy = std::uniform_real_distribution<double>(-1e5, 1e5)(rng);
    const double radius = std::uniform_real_distribution<double>(10, 1000)(rng);
    const double step = 2 * 3.141592653589793 / n;
    geometry::Ring ring;
    for (int k = 0; k < n; ++k) {
      const double a = k * step + std::uniform_real_distribution<double>(0, 0.9 * step)(rng);
      const double r = radius * std::uniform_real_distribution<double>(0.5, 1.0)(rng);
      ring.push_back({std::round((cx + r * std::cos(a)) * 1e6) / 1e6,
                      std::round((cy + r * std::sin(a)) * 1e6) / 1e6});
    }
    if (i % 10 == 9) {
      const int k = std::uniform_int_distribution<int>(0, n - 3)(rng);
      std::swap(ring[k], ring[k + 2]);
    }
    vertices += ring.size();
    roads.push_back({{std::move(ring)}});
  }
  std::size_t invalid = 0;
  for (auto _ : state) {
    invalid = 0;
    for (const geometry::Road& road : roads) {
      const geometry::Validation v = geometry::validate(road);
      invalid += !v.valid;
      benchmark::DoNotOptimize(v);
    }
  }
  if (invalid == 0 || invalid > 100) state.SkipWithError("expected some tenth roads invalid");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * roads.size()));
  state.SetLabel(std::to_string(vertices / roads.size()) + " vertices a road, " +
                 std::to_string(invalid) + " invalid");
}
BENCHMARK(BM_ValidateBatchRoads)->Unit(benchmark::kMillisecond);

/// An invalid road with 10^5 crossings, every one reported (range(1) = 0), or validate stopped
/// at 10 problems (range(1) = 10). range(0): 0 = 2*10^5 points on a circle visited in swapped
/// pairs (short edges, each crossing its next), 1 = the star polygon {10007/11} (long chords,
/// each crossing 20 others: 100 070 crossings).
void BM_ValidateManyCrossings(benchmark::State& state) {
  geometry::Ring ring;
  if (state.range(0) == 0) {
    const int m = 100000;
    auto p = [&](int k) {
      const double t = 2.0 * M_PI * k / (2 * m);
      return glm::dvec2(1e6 * std::cos(t), 1e6 * std::sin(t));
    };
    for (int i = 0; i < m; ++i) {
      ring.push_back(p(2 * i + 1));
      ring.push_back(p(2 * i));
    }
  } else {
    const int p = 10007, q = 11;
    for (int i = 0; i < p; ++i) {
      const double t = 2.0 * M_PI * static_cast<double>((static_cast<long>(i) * q) % p) / p;
      ring.push_back({1e6 * std::cos(t), 1e6 * std::sin(t)});
    }
  }
  const geometry::Road road{{ring}};
  geometry::ValidateOptions options;
  options.maxProblems = static_cast<std::size_t>(state.range(1));
  std::size_t problems = 0;
  for (auto _ : state) {
    const geometry::Validation v = geometry::validate(road, options);
    problems = v.problems.size();
    benchmark::DoNotOptimize(v);
  }
  state.counters["problems"] = static_cast<double>(problems);
  state.SetLabel(state.range(0) == 0 ? "swapped pairs" : "star {10007/11}");
}
BENCHMARK(BM_ValidateManyCrossings)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 10})
    ->Args({1, 10})
    ->Unit(benchmark::kMillisecond);

void BM_Triangulate(benchmark::State& state) {
  const geometry::Road road{
      {starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1))}};
  for (auto _ : state) {
    const geometry::Triangulation t = geometry::triangulate(road);
    if (t.triangles.size() != road.vertexCount() - 2) state.SkipWithError("wrong triangle count");
    benchmark::DoNotOptimize(t);
  }
  state.SetLabel(state.range(1) ? "jittered" : "smooth");
}
BENCHMARK(BM_Triangulate)->Apply(sizes);

void BM_PreviewLevel3(benchmark::State& state) {
  const geometry::Road road{
      {starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1))}};
  for (auto _ : state) benchmark::DoNotOptimize(geometry::preview(road));
  state.SetLabel(state.range(1) ? "jittered" : "smooth");
}
BENCHMARK(BM_PreviewLevel3)->Apply(sizes);

/// The viewer's case: one vertex moved, the preview re-evaluated in place.
void BM_PreviewMoveOneVertex(benchmark::State& state) {
  geometry::Road road{{starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1))}};
  geometry::PreviewEvaluator evaluator;
  geometry::Preview out;
  evaluator.evaluate(road, out);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = (k++ * 7919) % road.rings[0].size();
    road.rings[0][i].x += 1e-3;
    evaluator.updateVertex(road, 0, static_cast<int>(i), out);
    benchmark::DoNotOptimize(out);
  }
  state.SetLabel(state.range(1) ? "jittered, updateVertex" : "smooth, updateVertex");
}
BENCHMARK(BM_PreviewMoveOneVertex)->Apply(sizes)->Unit(benchmark::kMicrosecond);

void BM_PreviewReevaluate(benchmark::State& state) {
  geometry::Road road{{starPolygon(static_cast<std::size_t>(state.range(0)), state.range(1))}};
  geometry::PreviewEvaluator evaluator;
  geometry::Preview out;
  evaluator.evaluate(road, out);
  for (auto _ : state) {
    road.rings[0][0].x += 1e-3;
    evaluator.evaluate(road, out);
    benchmark::DoNotOptimize(out);
  }
  state.SetLabel(state.range(1) ? "jittered, full re-evaluate" : "smooth, full re-evaluate");
}
BENCHMARK(BM_PreviewReevaluate)->Apply(sizes);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
