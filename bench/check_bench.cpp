// Issue 9's targets (SPEC section 7): `roadloop check` of 10^4 cars x 6 keyframes on a
// 10^5-vertex road over 10 s at 60 Hz (<= 2 s), one frame of the viewer's live body and
// collision tests for those cars (<= 4 ms), and the preview at level 3 of a 10^5-vertex road
// with 1 000 corners against the same road without them (within 1.5x).
#include "polygons.hpp"

#include "roadloop/geometry/locate.hpp"
#include "roadloop/geometry/preview.hpp"
#include "roadloop/scene/derived.hpp"
#include "roadloop/scene/road_check.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace roadloop::bench {
namespace {

/// A city-sized road: the 10^5-vertex smooth star scaled by 3 (r = 3000 (1 + 0.4 cos 5 theta),
/// so the disc of radius 1800 is on the road, the boundary about 24 km long), and n cars of
/// 4.5 m x 1.8 m, 6 keyframes each, every mode mixed: each car drives around a home point
/// (uniform in the disc of radius 2000, so some go over the inner bays) through keyframes
/// within 40 m of it, 1-3 s apart (5-40 m/s). About one car in twenty overlaps another at a
/// time: busy enough that bodies leave the road and meet often, as the exact tests should be
/// measured.
scene::Scene busyScene(std::size_t cars) {
  scene::Scene s;
  geometry::Ring ring = starPolygon(100000, false);
  for (glm::dvec2& v : ring) v *= 3.0;
  s.road = geometry::Road{{std::move(ring)}};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0), angle(0.0, 6.283185307179586),
      head(-180.0, 180.0), speed(0.0, 20.0), dur(1.0, 3.0);
  for (std::size_t c = 0; c < cars; ++c) {
    scene::Car car;
    car.size = glm::dvec2(4.5, 1.8);
    const double r = 2000.0 * std::sqrt(unit(rng)), a = angle(rng);
    const glm::dvec2 home(r * std::cos(a), r * std::sin(a));
    for (int k = 0; k < 6; ++k) {
      const double rk = 40.0 * std::sqrt(unit(rng)), ak = angle(rng);
      car.track.keyframes.push_back(
          {home + glm::dvec2(rk * std::cos(ak), rk * std::sin(ak)), head(rng), speed(rng),
           static_cast<anim::Mode>((c + static_cast<std::size_t>(k)) % 3), dur(rng)});
    }
    s.cars.push_back(std::move(car));
  }
  return s;
}

void BM_CheckRoad(benchmark::State& state) {
  const scene::Scene s = busyScene(static_cast<std::size_t>(state.range(0)));
  scene::CheckOptions options;
  options.until = 10.0;
  options.threads = static_cast<unsigned>(state.range(1));  // 0: every core
  std::size_t findings = 0;
  for (auto _ : state) {
    const scene::CheckResult r = scene::checkRoad(s, options);
    findings = r.findings.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["findings"] = static_cast<double>(findings);
  state.SetLabel(state.range(1) == 1
                     ? "10^4 cars x 6 keyframes, 10^5-vertex road, 10 s at 60 Hz, 1 thread"
                     : "10^4 cars x 6 keyframes, 10^5-vertex road, 10 s at 60 Hz, all cores");
  state.counters["samples"] = 10000.0 * 600.0;
}
BENCHMARK(BM_CheckRoad)
    ->Args({10000, 1})
    ->Args({10000, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

/// One frame of the viewer with every car shown: poses at the frame's time, then bodyFlags
/// (the exact body-in-road test and the broad phase plus exact collision test).
void BM_LiveBodiesOneFrame(benchmark::State& state) {
  scene::Scene s = busyScene(static_cast<std::size_t>(state.range(0)));
  const scene::Derived d = scene::derive(s, 3, false);
  const geometry::RoadLocator locator(s.road);
  const glm::dvec2 defaultSize = scene::defaultCarSize(s);
  std::vector<anim::Pose> poses(s.cars.size());
  double t = 0.0;
  std::size_t off = 0, colliding = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < s.cars.size(); ++i) poses[i] = d.timelines[i]->at(t).pose;
    const scene::BodyFlags flags = scene::bodyFlags(s, d, &locator, poses, defaultSize);
    off = static_cast<std::size_t>(std::count(flags.offRoad.begin(), flags.offRoad.end(), true));
    colliding =
        static_cast<std::size_t>(std::count(flags.colliding.begin(), flags.colliding.end(), true));
    t += 1.0 / 60.0;
    benchmark::DoNotOptimize(flags);
  }
  state.counters["off_road"] = static_cast<double>(off);
  state.counters["colliding"] = static_cast<double>(colliding);
  state.SetLabel("10^4 cars: poses + bodies on the road + collisions");
}
BENCHMARK(BM_LiveBodiesOneFrame)->Arg(10000)->Unit(benchmark::kMillisecond);

/// The preview at level 3 of the 10^5-vertex star with `range(0)` corners spread evenly over
/// it (sharpness 10, 5 and 2.5 in turn), from scratch as `roadloop preview` computes it.
void BM_PreviewCorners(benchmark::State& state) {
  const std::size_t n = 100000, corners = static_cast<std::size_t>(state.range(0));
  std::vector<geometry::Corner> cs;
  const double sharpness[] = {10.0, 5.0, 2.5};
  for (std::size_t k = 0; k < corners; ++k) cs.push_back({0, k * (n / corners), sharpness[k % 3]});
  const geometry::Road road{{starPolygon(n, false)}, cs};
  for (auto _ : state) benchmark::DoNotOptimize(geometry::preview(road));
  state.SetLabel(corners ? "10^5 vertices, level 3, with corners" : "10^5 vertices, level 3");
}
BENCHMARK(BM_PreviewCorners)->Arg(0)->Arg(1000)->Unit(benchmark::kMillisecond);

/// The viewer's drag of a vertex next to a corner: the preview points near it re-evaluated.
void BM_PreviewCornersMoveOneVertex(benchmark::State& state) {
  const std::size_t n = 100000, corners = static_cast<std::size_t>(state.range(0));
  std::vector<geometry::Corner> cs;
  for (std::size_t k = 0; k < corners; ++k) cs.push_back({0, k * (n / corners), 5.0});
  geometry::Road road{{starPolygon(n, false)}, cs};
  geometry::PreviewEvaluator evaluator;
  geometry::Preview out;
  evaluator.evaluate(road, out);
  std::size_t k = 0;
  for (auto _ : state) {
    // the vertex after a corner (or any vertex when there are none)
    const std::size_t i = corners ? ((k++ % corners) * (n / corners) + 1) % n : (k++ * 7919) % n;
    road.rings[0][i].x += 1e-3;
    evaluator.updateVertex(road, 0, static_cast<int>(i), out);
    benchmark::DoNotOptimize(out);
  }
  state.SetLabel(corners ? "next to a corner, updateVertex" : "no corners, updateVertex");
}
BENCHMARK(BM_PreviewCornersMoveOneVertex)->Arg(0)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
