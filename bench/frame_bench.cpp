// The viewer's frame loop without a window: the same App the window drives (viewer/app.hpp),
// fed mouse events, then updateDerived() and the two draw-list layers, as main.cpp does every
// frame. What is timed is roadloop's own code (update and draw-list build); the GL driver is
// not in the loop. Targets (issue 4): one drag step on a 10^5-vertex road <= 16 ms, a frame of
// 10^4 animated cars <= 4 ms.
#include "support.hpp"

#include "app.hpp"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <cmath>
#include <random>

namespace roadloop::bench {
namespace {

constexpr int kLeftButton = 0;  // GLFW_MOUSE_BUTTON_LEFT

/// An app on `scene` in a 1280 x 800 window, road editor on, derived data and layers built.
void openApp(viewer::App& app, scene::Scene scene) {
  app.setBackgroundChecks(true);  // as viewer/main.cpp: checks off the frame path
  app.setDocument(scene::Document(std::move(scene)));
  app.setWindowSize(1280, 800, 1280);
  if (!app.roadEditor()) app.run(viewer::Command::ToggleRoadEditor);
  app.fitView();
  app.updateDerived();
  app.sceneLayer();
  app.carLayer();
}

/// One frame as main.cpp runs it, without GL.
void frame(viewer::App& app) {
  app.updateDerived();
  benchmark::DoNotOptimize(&app.sceneLayer());
  benchmark::DoNotOptimize(&app.carLayer());
}

/// Drags vertex `index` of the loop: zoomed in so its edges are ~6 px long, the cursor goes
/// out from the vertex and back, 1 px per step (the road stays valid), one frame per step.
void dragLoop(benchmark::State& state, bool jittered) {
  const auto n = static_cast<std::size_t>(state.range(0));
  viewer::App app;
  openApp(app, roadScene(n, jittered));
  const std::size_t index = n / 7;
  const glm::dvec2 v = app.doc().scene().road.rings[0][index];
  const double edge = glm::length(app.doc().scene().road.rings[0][index + 1] - v);
  app.zoomTo(v, edge / 6.0);
  const glm::dvec2 start = app.view().toPixel(v);
  const glm::dvec2 out = glm::normalize(glm::dvec2(v.x, -v.y));  // outwards, in pixels (y down)
  app.onCursor(start);
  app.onMouseButton(kLeftButton, true, 0, false);
  if (app.drag().kind != viewer::Drag::Kind::Vertex) {
    state.SkipWithError("the vertex was not picked");
    return;
  }
  int step = 0, incremental = 0, frames = 0;
  for (auto _ : state) {
    step = (step + 1) % 40;
    const double reach = step < 20 ? step : 40 - step;
    app.onCursor(start + reach * out);
    frame(app);
    ++frames;
    if (app.pipeline().lastUpdate() == geometry::LiveUpdate::Incremental) ++incremental;
  }
  if (!app.pipeline().derived().validation.valid)
    state.SkipWithError("the drag made the road invalid");
  state.counters["incremental"] =
      benchmark::Counter(frames > 0 ? static_cast<double>(incremental) / frames : 0.0);
  state.SetLabel(std::string(jittered ? "jittered" : "smooth") +
                 " star + hole, fill + preview level 3");
}

void BM_DragStep(benchmark::State& state) {
  dragLoop(state, false);
}
BENCHMARK(BM_DragStep)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_DragStepJittered(benchmark::State& state) {
  dragLoop(state, true);
}
BENCHMARK(BM_DragStepJittered)->Arg(100000)->Unit(benchmark::kMillisecond);

/// For comparison: the same step recomputed from scratch (render::derive), as before LiveRoad.
void BM_DragStepFromScratch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  scene::Scene s = roadScene(n, false);
  const std::size_t index = n / 7;
  const glm::dvec2 v = s.road.rings[0][index];
  int step = 0;
  for (auto _ : state) {
    step = (step + 1) % 40;
    s.road.rings[0][index] = v * (1.0 + 1e-5 * (step < 20 ? step : 40 - step));
    scene::Derived d = scene::derive(s, 3);
    benchmark::DoNotOptimize(render::buildDrawList(s, d));
  }
  state.SetLabel("validate + triangulate + preview + draw list, every step");
}
BENCHMARK(BM_DragStepFromScratch)->Arg(100000)->Unit(benchmark::kMillisecond)->Iterations(5);

/// Insert a vertex at the middle of an edge, then delete it again, one frame after each (what
/// a click on an edge and a drag off the window cost): an iteration is two edits. Issue 10 item 4's
/// target is 16 ms at 10^5 and 30 ms at 10^6 an edit; the road's part follows each incrementally
/// (LiveRoad::insertVertex, deleteVertex), the scene layer is built again.
void BM_InsertDeleteVertex(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  viewer::App app;
  openApp(app, roadScene(n, false));
  const int edge = static_cast<int>(n / 7);
  const geometry::Ring& loop = app.doc().scene().road.rings[0];
  const glm::dvec2 mid =
      0.5 * (loop[static_cast<std::size_t>(edge)] + loop[static_cast<std::size_t>(edge) + 1]);
  for (auto _ : state) {
    if (!app.edit().insertVertex(0, edge, mid)) state.SkipWithError("insert refused");
    frame(app);
    if (!app.edit().deleteVertex(0, edge + 1)) state.SkipWithError("delete refused");
    frame(app);
  }
  if (!app.pipeline().derived().validation.valid) state.SkipWithError("the road became invalid");
  state.SetLabel("one iteration = insert + frame + delete + frame: two edits");
}
BENCHMARK(BM_InsertDeleteVertex)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

/// n cars of 6 keyframes over the star's disc, every mode mixed, on a 10^5-vertex road.
scene::Scene carScene(std::size_t n) {
  scene::Scene s;
  s.road.rings.push_back(starPolygon(100000, false));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-900.0, 900.0), head(-180.0, 180.0), speed(0.0, 50.0),
      dur(0.5, 2.0);
  for (std::size_t c = 0; c < n; ++c) {
    scene::Car car;
    for (int k = 0; k < 6; ++k)
      car.track.keyframes.push_back({{pos(rng), pos(rng)},
                                     head(rng),
                                     speed(rng),
                                     static_cast<anim::Mode>((c + static_cast<std::size_t>(k)) % 3),
                                     dur(rng)});
    s.cars.push_back(car);
  }
  return s;
}

/// Playback: the clock advances 1/60 s per frame; the scene layer is kept, the cars are posed,
/// tested off road and listed for instanced drawing.
void BM_PlayCars(benchmark::State& state) {
  viewer::App app;
  openApp(app, carScene(static_cast<std::size_t>(state.range(0))));
  if (app.roadEditor()) app.run(viewer::Command::ToggleRoadEditor);
  app.setPlaying(true);
  frame(app);
  for (auto _ : state) {
    app.advance(1.0 / 60.0);
    frame(app);
  }
  state.SetLabel("cars x 6 keyframes on a 10^5-vertex road, off-road tests on");
}
BENCHMARK(BM_PlayCars)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);

/// A frame where nothing changed (the window redraws on an event): everything is cached.
void BM_IdleFrame(benchmark::State& state) {
  viewer::App app;
  openApp(app, roadScene(static_cast<std::size_t>(state.range(0)), false));
  for (auto _ : state) frame(app);
  state.SetLabel("star + hole, nothing changed");
}
BENCHMARK(BM_IdleFrame)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
