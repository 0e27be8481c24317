// Issue 10 item 3's floor: what CGAL alone takes for the points and constraints that
// triangulate() hands it, measured beside geometry_bench's BM_Triangulate on the same stars.
//   BM_CgalDelaunay: CGAL's Delaunay_triangulation_2 of the ring's points, one spatially sorted
//                    batch (no constraints, no info): the least a CGAL Delaunay fill can cost.
//   BM_CgalCdt:      CGAL's Constrained_Delaunay_triangulation_2 of the same points (batch)
//                    and then the ring's edges as constraints: CGAL's whole share of
//                    triangulate(), with nothing of ours (no duplicate search, no marking of the
//                    inside, no output).
// Shapes: 0 the smooth star, 1 the jittered star (bench/polygons.hpp), 2 as many points
// uniform in the smooth star's box (the Delaunay triangulation's usual benchmark input; for
// BM_CgalDelaunay only). CGAL's headers stay in this file.
#include "polygons.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace roadloop::bench {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::vector<K::Point_2> points(std::size_t n, int shape) {
  std::vector<K::Point_2> out;
  out.reserve(n);
  if (shape == 2) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> x(-600.0, 1400.0), y(-1400.0, 1400.0);
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(x(rng), y(rng));
    return out;
  }
  for (const glm::dvec2& p : starPolygon(n, shape == 1)) out.emplace_back(p.x, p.y);
  return out;
}

const char* label(int shape) {
  return shape == 0 ? "smooth" : shape == 1 ? "jittered" : "uniform in the box";
}

void BM_CgalDelaunay(benchmark::State& state) {
  const std::vector<K::Point_2> p =
      points(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    CGAL::Delaunay_triangulation_2<K> dt(p.begin(), p.end());
    if (dt.number_of_vertices() != p.size()) state.SkipWithError("points lost");
    benchmark::DoNotOptimize(dt);
  }
  state.SetLabel(label(static_cast<int>(state.range(1))));
}
BENCHMARK(BM_CgalDelaunay)
    ->ArgsProduct({{100, 100'000, 1'000'000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

void BM_CgalCdt(benchmark::State& state) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<K>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
  const std::vector<K::Point_2> p =
      points(static_cast<std::size_t>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<std::pair<K::Point_2, std::uint32_t>> keyed;
  for (const K::Point_2& q : p) keyed.emplace_back(q, static_cast<std::uint32_t>(keyed.size()));
  std::vector<Cdt::Vertex_handle> h(p.size());
  for (auto _ : state) {
    // The points as one batch with their ring index (spatially sorted inside), then the ring's
    // edges as constraints by vertex handle.
    Cdt cdt;
    cdt.insert(keyed.begin(), keyed.end());
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
      h[v->info()] = v;
    for (std::size_t i = 0; i < h.size(); ++i) cdt.insert_constraint(h[i], h[(i + 1) % h.size()]);
    if (cdt.number_of_vertices() != p.size()) state.SkipWithError("points lost");
    benchmark::DoNotOptimize(cdt);
  }
  state.SetLabel(label(static_cast<int>(state.range(1))));
}
BENCHMARK(BM_CgalCdt)
    ->ArgsProduct({{100, 100'000, 1'000'000}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
