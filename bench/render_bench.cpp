// roadloop render's frame loop on scenes/large_star.json (10^5 vertices) at 800 x 600, in
// the EGL surfaceless context the command uses, split into its steps: building the draw list,
// GL drawing and glReadPixels, PNG encoding and writing the file. Target (issue 10 item 7): a
// frame <= 0.25 s. "Time" is wall clock (UseRealTime); "CPU" is this thread's alone, so it
// leaves out llvmpipe's rasteriser threads. /1 adds six cars on the road (the file has none),
// so the per-frame layer has something to draw.
#include "roadloop/render/draw_list.hpp"
#include "roadloop/render/offscreen.hpp"
#include "roadloop/scene/derived.hpp"
#include "roadloop/scene/io.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

namespace roadloop::bench {
namespace {

constexpr int kWidth = 800, kHeight = 600;
constexpr double kFps = 30.0;

/// large_star as `roadloop render` sees it: the scene, its derived data at the file's preview
/// level, the camera; with `cars`, six cars driving round the middle of the road.
struct Setup {
  scene::Scene scene;
  scene::Derived derived;
  render::Camera camera;
  render::DrawOptions options;
};

const Setup& setup(bool cars) {
  static std::unique_ptr<Setup> cache[2];
  std::unique_ptr<Setup>& s = cache[cars ? 1 : 0];
  if (s) return *s;
  s = std::make_unique<Setup>();
  s->scene = scene::loadScene(ROADLOOP_SOURCE_DIR "/scenes/large_star.json");
  if (cars) {
    for (int c = 0; c < 6; ++c) {
      scene::Car car;
      for (int k = 0; k < 4; ++k) {
        const double t = M_PI / 2.0 * k + 0.25 * c;
        car.track.keyframes.push_back({{970.0 * std::cos(t), 970.0 * std::sin(t)},
                                       t * 180.0 / M_PI + 90.0,
                                       1.0 + 0.2 * c,
                                       static_cast<anim::Mode>(c % 3),
                                       40.0});
      }
      s->scene.cars.push_back(car);
    }
  }
  s->derived = scene::derive(s->scene, scene::previewLevel(s->scene));
  s->camera = render::Camera::fit(render::sceneBounds(s->scene), kWidth, kHeight);
  s->options.defaultCarSize = scene::defaultCarSize(s->scene);
  return *s;
}

/// The offscreen context, made once (EGL set-up and shader compilation are not per frame).
render::OffscreenContext& context() {
  static render::OffscreenContext c(kWidth, kHeight);
  return c;
}

render::DrawOptions at(const Setup& s, std::int64_t frame) {
  render::DrawOptions o = s.options;
  o.time = static_cast<double>(frame) / kFps;
  return o;
}

void writeFile(const std::string& bytes) {
  static const std::string path = "/tmp/roadloop_render_bench.png";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size())
    throw std::runtime_error("cannot write " + path);
  std::fclose(f);
}

// Once per process, not per frame: reading the file and deriving the fill and the preview.
void ReadAndDerive(benchmark::State& state) {
  for (auto _ : state) {
    const scene::Scene s = scene::loadScene(ROADLOOP_SOURCE_DIR "/scenes/large_star.json");
    benchmark::DoNotOptimize(scene::derive(s, scene::previewLevel(s)));
  }
}

// Before issue 10 item 7: every frame built the whole draw list and drew all of it.

void BuildAll(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  std::int64_t frame = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(render::buildDrawList(s.scene, s.derived, at(s, frame++)));
}

void DrawAllAndRead(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  const render::DrawList list = render::buildDrawList(s.scene, s.derived, at(s, 0));
  for (auto _ : state) benchmark::DoNotOptimize(context().render(list, s.camera));
}

void ClearAndRead(benchmark::State& state) {
  const Setup& s = setup(false);
  const render::DrawList empty;
  for (auto _ : state) benchmark::DoNotOptimize(context().render(empty, s.camera));
}

void EncodePng(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  const render::Image image =
      context().render(render::buildDrawList(s.scene, s.derived, at(s, 0)), s.camera);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string png = render::encodePng(image);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["png_KB"] = static_cast<double>(bytes) / 1024.0;
}

void WriteFile(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  const std::string png = render::encodePng(
      context().render(render::buildDrawList(s.scene, s.derived, at(s, 0)), s.camera));
  for (auto _ : state) writeFile(png);
}

void FrameBefore(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  std::int64_t frame = 0;
  for (auto _ : state) {
    const render::DrawList list = render::buildDrawList(s.scene, s.derived, at(s, frame++));
    writeFile(render::encodePng(context().render(list, s.camera)));
  }
}

// After: the scene layer built and drawn once per sequence (keepScene), each frame the cars
// layer alone over it (renderOver), as roadloop render does now.

void KeepScene(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  render::DrawList scene;
  for (auto _ : state) {
    render::buildDrawList(s.scene, s.derived, at(s, 0), scene, render::Layers::Scene);
    context().keepScene(scene, s.camera);
    benchmark::DoNotOptimize(context().renderOver(render::DrawList{}));  // waits for the GL
  }
}

void BuildCars(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  render::DrawList cars;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render::buildDrawList(s.scene, s.derived, at(s, frame++), cars, render::Layers::Cars);
    benchmark::DoNotOptimize(cars.cars.data());
  }
}

/// Keeps large_star's scene layer in the context (what KeepScene times).
void keepLargeStar(const Setup& s) {
  render::DrawList scene;
  render::buildDrawList(s.scene, s.derived, at(s, 0), scene, render::Layers::Scene);
  context().keepScene(scene, s.camera);
}

void DrawOverAndRead(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  keepLargeStar(s);
  render::DrawList cars;
  render::buildDrawList(s.scene, s.derived, at(s, 0), cars, render::Layers::Cars);
  for (auto _ : state) benchmark::DoNotOptimize(context().renderOver(cars));
}

/// Every frame drawn and encoded, even when its cars are the frame before's.
void FrameAfter(benchmark::State& state) {
  const Setup& s = setup(state.range(0) != 0);
  keepLargeStar(s);
  render::DrawList cars;
  std::int64_t frame = 0;
  for (auto _ : state) {
    render::buildDrawList(s.scene, s.derived, at(s, frame++), cars, render::Layers::Cars);
    writeFile(render::encodePng(context().renderOver(cars)));
  }
}

#define ROADLOOP_RENDER_BENCH(name) \
  BENCHMARK(name)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()

BENCHMARK(ReadAndDerive)->Unit(benchmark::kMillisecond)->UseRealTime();
ROADLOOP_RENDER_BENCH(BuildAll);
ROADLOOP_RENDER_BENCH(DrawAllAndRead);
BENCHMARK(ClearAndRead)->Unit(benchmark::kMillisecond)->UseRealTime();
ROADLOOP_RENDER_BENCH(EncodePng);
ROADLOOP_RENDER_BENCH(WriteFile);
ROADLOOP_RENDER_BENCH(FrameBefore);
ROADLOOP_RENDER_BENCH(KeepScene);
ROADLOOP_RENDER_BENCH(BuildCars);
ROADLOOP_RENDER_BENCH(DrawOverAndRead);
ROADLOOP_RENDER_BENCH(FrameAfter);

}  // namespace
}  // namespace roadloop::bench

BENCHMARK_MAIN();
