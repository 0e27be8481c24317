// The viewer's frame loop with its GL side: frame_bench's drag steps, each followed by what
// viewer/main.cpp does after the scene layer changed (the kept picture drawn again, then the
// cars over it), in the EGL surfaceless context of roadloop render (llvmpipe here), read back
// so the GL work is finished before the clock stops. Issue 10 item 4: a drag step <= 16 ms.
// "Time" is wall clock (UseRealTime; llvmpipe rasterises on its own threads); the counters
// split it: `app_ms` the App's update and layers (frame_bench's row), `gl_ms` the rest.
#include "support.hpp"

#include "app.hpp"
#include "roadloop/render/offscreen.hpp"

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>

#include <chrono>

namespace roadloop::bench {
namespace {

constexpr int kWidth = 1280, kHeight = 800;
constexpr int kLeftButton = 0;  // GLFW_MOUSE_BUTTON_LEFT

render::OffscreenContext& context() {
  static render::OffscreenContext c(kWidth, kHeight);
  return c;
}

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

/// Drags vertex n / 7 of the loop out and back, 1 px per step, one frame per step with its GL
/// side. `edgePx`: the view zoomed so the vertex's edges are that many pixels long; 0: the
/// whole road in view (the view the file opens in).
void dragWithGl(benchmark::State& state, double edgePx) {
  const auto n = static_cast<std::size_t>(state.range(0));
  viewer::App app;
  app.setBackgroundChecks(true);
  app.setDocument(scene::Document(roadScene(n, false)));
  app.setWindowSize(kWidth, kHeight, kWidth);
  if (!app.roadEditor()) app.run(viewer::Command::ToggleRoadEditor);
  app.fitView();
  const std::size_t index = n / 7;
  const glm::dvec2 v = app.doc().scene().road.rings[0][index];
  if (edgePx > 0.0) {
    const double edge = glm::length(app.doc().scene().road.rings[0][index + 1] - v);
    app.zoomTo(v, edge / edgePx);
  }
  app.updateDerived();
  context().keepScene(app.sceneLayer(), app.view().camera);
  benchmark::DoNotOptimize(context().renderOver(app.carLayer()));
  const glm::dvec2 start = app.view().toPixel(v);
  const glm::dvec2 out = glm::normalize(glm::dvec2(v.x, -v.y));
  app.onCursor(start);
  app.onMouseButton(kLeftButton, true, 0, false);
  if (app.drag().kind != viewer::Drag::Kind::Vertex) {
    state.SkipWithError("the vertex was not picked");
    return;
  }
  int step = 0;
  double appMs = 0.0, glMs = 0.0;
  for (auto _ : state) {
    step = (step + 1) % 40;
    const double reach = step < 20 ? step : 40 - step;
    const auto t0 = std::chrono::steady_clock::now();
    app.onCursor(start + reach * out);
    app.updateDerived();
    const render::DrawList& sceneLayer = app.sceneLayer();
    const render::DrawList& carLayer = app.carLayer();
    appMs += since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    context().keepScene(sceneLayer, app.view().camera);
    benchmark::DoNotOptimize(context().renderOver(carLayer));
    glMs += since(t1);
  }
  if (!app.pipeline().derived().validation.valid)
    state.SkipWithError("the drag made the road invalid");
  const double steps = static_cast<double>(state.iterations());
  state.counters["app_ms"] = appMs / steps;
  state.counters["gl_ms"] = glMs / steps;
  state.SetLabel(edgePx > 0.0 ? "zoomed in: edges ~6 px" : "the whole road in view");
}

void BM_DragStepWithGl(benchmark::State& state) {
  dragWithGl(state, 6.0);
}
BENCHMARK(BM_DragStepWithGl)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_DragStepWithGlWholeRoad(benchmark::State& state) {
  dragWithGl(state, 0.0);
}
BENCHMARK(BM_DragStepWithGlWholeRoad)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
