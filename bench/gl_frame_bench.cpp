// The viewer's frame loop with its GL side: frame_bench's drag steps, each followed by what
// viewer/main.cpp does after the scene layer changed (the kept picture drawn again, then the
// cars over it, the layer's version as the shapes' stamp), in the EGL surfaceless context of
// roadloop render (llvmpipe here), read back so the GL work is finished before the clock stops.
// Issue 10 item 4: a drag step <= 16 ms. "Time" is wall clock (UseRealTime; llvmpipe rasterises on
// its own threads); the counters split it: `app_ms` the App's update and layers (frame_bench's
// row), `gl_ms` the rest.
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

/// An app on frame_bench's road of n vertices in a kWidth x kHeight window, road editor on
/// when `editing`, the whole road in view.
void openApp(viewer::App& app, std::size_t n, bool editing) {
  app.setBackgroundChecks(true);
  app.setDocument(scene::Document(roadScene(n, false)));
  app.setWindowSize(kWidth, kHeight, kWidth);
  if (editing && !app.roadEditor()) app.run(viewer::Command::ToggleRoadEditor);
  app.fitView();
}

/// The GL side of a frame whose layers are up to date, as main.cpp draws it: the kept picture
/// of the scene layer (stamped with its version, its last change named) and the cars over it,
/// read back. `cars` is the app's car layer of the frame (built once a frame).
void drawWithGl(viewer::App& app, const render::Camera& camera, const render::DrawList& cars) {
  const viewer::App::SceneLayerChange change = app.sceneLayerChange();
  context().keepScene(app.sceneLayer(), camera, app.sceneLayerVersion(), change.since, change.lines,
                      change.fill);
  benchmark::DoNotOptimize(context().renderOver(cars));
}

/// Drags vertex n / 7 of the loop out and back, 1 px per step, one frame per step with its GL
/// side. `edgePx`: the view zoomed so the vertex's edges are that many pixels long; 0: the
/// whole road in view (the view the file opens in).
void dragWithGl(benchmark::State& state, double edgePx) {
  const auto n = static_cast<std::size_t>(state.range(0));
  viewer::App app;
  openApp(app, n, true);
  const std::size_t index = n / 7;
  const glm::dvec2 v = app.doc().scene().road.rings[0][index];
  if (edgePx > 0.0) {
    const double edge = glm::length(app.doc().scene().road.rings[0][index + 1] - v);
    app.zoomTo(v, edge / edgePx);
  }
  app.updateDerived();
  drawWithGl(app, app.view().camera, app.carLayer());
  const glm::dvec2 start = app.view().toPixel(v);
  const glm::dvec2 out = glm::normalize(glm::dvec2(v.x, -v.y));
  app.onCursor(start);
  app.onMouseButton(kLeftButton, true, 0, false);
  if (app.drag().kind != viewer::Drag::Kind::Vertex) {
    state.SkipWithError("the vertex was not picked");
    return;
  }
  int step = 0, incremental = 0;
  double appMs = 0.0, glMs = 0.0;
  for (auto _ : state) {
    step = (step + 1) % 40;
    const double reach = step < 20 ? step : 40 - step;
    const auto t0 = std::chrono::steady_clock::now();
    app.onCursor(start + reach * out);
    app.updateDerived();
    benchmark::DoNotOptimize(&app.sceneLayer());
    const render::DrawList& cars = app.carLayer();
    appMs += since(t0);
    if (app.pipeline().lastUpdate() == geometry::LiveUpdate::Incremental) ++incremental;
    const auto t1 = std::chrono::steady_clock::now();
    drawWithGl(app, app.view().camera, cars);
    glMs += since(t1);
  }
  if (!app.pipeline().derived().validation.valid)
    state.SkipWithError("the drag made the road invalid");
  const double steps = static_cast<double>(state.iterations());
  state.counters["app_ms"] = appMs / steps;
  state.counters["gl_ms"] = glMs / steps;
  state.counters["incremental"] = incremental / steps;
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

/// Insert a vertex at the middle of an edge, frame, delete it, frame (frame_bench's
/// BM_InsertDeleteVertex), each frame with its GL side, zoomed in as the drag: two edits.
void BM_InsertDeleteWithGl(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  viewer::App app;
  openApp(app, n, true);
  const int edge = static_cast<int>(n / 7);
  const geometry::Ring& loop = app.doc().scene().road.rings[0];
  const glm::dvec2 a = loop[static_cast<std::size_t>(edge)];
  const glm::dvec2 mid = 0.5 * (a + loop[static_cast<std::size_t>(edge) + 1]);
  app.zoomTo(mid, glm::length(loop[static_cast<std::size_t>(edge) + 1] - a) / 6.0);
  const auto frameWithGl = [&]() {
    app.updateDerived();
    drawWithGl(app, app.view().camera, app.carLayer());
  };
  frameWithGl();
  for (auto _ : state) {
    if (!app.edit().insertVertex(0, edge, mid)) state.SkipWithError("insert refused");
    frameWithGl();
    if (!app.edit().deleteVertex(0, edge + 1)) state.SkipWithError("delete refused");
    frameWithGl();
  }
  state.SetLabel("one iteration = two edits, each with its frame and GL side");
}
BENCHMARK(BM_InsertDeleteWithGl)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// Panning a zoomed-in view of the road by 2 px a frame, the scene unchanged: the kept
/// picture is drawn again for each new camera (main.cpp's KeptScene), from the shapes already
/// uploaded while the view stays within them.
void BM_PanWithGl(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  viewer::App app;
  openApp(app, n, false);
  const glm::dvec2 v = app.doc().scene().road.rings[0][n / 7];
  const double upp = glm::length(app.doc().scene().road.rings[0][n / 7 + 1] - v) / 6.0;
  app.zoomTo(v, upp);
  app.updateDerived();
  int step = 0;
  for (auto _ : state) {
    step = (step + 1) % 400;
    render::Camera camera = app.view().camera;
    camera.centre.x += 2.0 * upp * (step < 200 ? step : 400 - step);
    drawWithGl(app, camera, app.carLayer());
  }
  state.SetLabel("zoomed in, 2 px a frame, out and back 400 px");
}
BENCHMARK(BM_PanWithGl)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
