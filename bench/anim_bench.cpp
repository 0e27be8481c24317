// Per-frame animation costs: the poses of 10^4 cars with 6 keyframes each, and the off-road
// test of those cars on a 10^5-vertex road (targets: 1 ms and 2 ms per frame).
#include "polygons.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/scene/checks.hpp"

#include <benchmark/benchmark.h>

#include <random>

namespace roadloop::bench {
namespace {

/// n cars of 6 keyframes scattered over the star's disc, every mode mixed.
std::vector<anim::Timeline> cars(std::size_t n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-900.0, 900.0), head(-180.0, 180.0), speed(0.0, 50.0),
      dur(0.5, 2.0);
  std::vector<anim::Timeline> out;
  out.reserve(n);
  for (std::size_t c = 0; c < n; ++c) {
    anim::Track track;
    for (int k = 0; k < 6; ++k)
      track.keyframes.push_back({{pos(rng), pos(rng)},
                                 head(rng),
                                 speed(rng),
                                 static_cast<anim::Mode>((c + static_cast<std::size_t>(k)) % 3),
                                 dur(rng)});
    out.emplace_back(track);
  }
  return out;
}

void BM_PosesOneFrame(benchmark::State& state) {
  const auto timelines = cars(static_cast<std::size_t>(state.range(0)));
  std::vector<anim::Pose> poses(timelines.size());
  double t = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < timelines.size(); ++i) poses[i] = timelines[i].at(t).pose;
    t += 1.0 / 60.0;
    benchmark::DoNotOptimize(poses.data());
  }
  state.SetLabel("10^4 cars x 6 keyframes, all modes");
}
BENCHMARK(BM_PosesOneFrame)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_OffRoadOneFrame(benchmark::State& state) {
  const geometry::Road road{{starPolygon(100000, false)}};
  const geometry::RoadLocator locator(road);
  const auto timelines = cars(static_cast<std::size_t>(state.range(0)));
  std::vector<anim::Pose> poses(timelines.size());
  for (std::size_t i = 0; i < timelines.size(); ++i) poses[i] = timelines[i].at(0.7).pose;
  for (auto _ : state) benchmark::DoNotOptimize(scene::offRoadNow(locator, poses));
  state.SetLabel("10^4 cars on a 10^5-vertex road");
}
BENCHMARK(BM_OffRoadOneFrame)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
