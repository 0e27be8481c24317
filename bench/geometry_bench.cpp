// validate, triangulate and preview at 10^2 .. 10^6 vertices on the smooth and the jittered
// star (polygons.hpp). Run through bench/run.sh, which adds the peers (GEOS, earcut).
#include "polygons.hpp"

#include "roadloop/geometry/preview.hpp"
#include "roadloop/geometry/triangulate.hpp"
#include "roadloop/geometry/validate.hpp"

#include <benchmark/benchmark.h>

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
