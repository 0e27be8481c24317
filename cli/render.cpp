// roadloop render SCENE --out FILE.png [--time T] [--size WxH]
// roadloop render SCENE --out-dir DIR --frames N [--fps F]: the scene as the viewer draws it,
// headless (EGL surfaceless, no display). An invalid road is still drawn (exit code 1).
#include "common.hpp"

#include "roadloop/geometry/locate.hpp"
#include "roadloop/render/draw_list.hpp"
#include "roadloop/render/offscreen.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>

namespace roadloop::cli {

namespace {

constexpr int kMaxSide = 16384;
constexpr long kMaxFrames = 1'000'000;

struct Size {
  int width = 800, height = 600;
};

Size parseSize(const std::string& text) {
  const std::string what = "--size " + text + ": must be WxH with W and H in 1.." +
                           std::to_string(kMaxSide) + ", e.g. 800x600";
  const std::size_t x = text.find_first_of("xX");
  const auto side = [&](std::size_t from, std::size_t to) {
    int v = 0;
    const char* first = text.data() + from;
    const char* last = text.data() + to;
    const auto [end, error] = std::from_chars(first, last, v);
    if (from == to || *first == '-' || error != std::errc() || end != last || v < 1 || v > kMaxSide)
      throw Failure(kBadInput, what);
    return v;
  };
  if (x == std::string::npos) throw Failure(kBadInput, what);
  return {side(0, x), side(x + 1, text.size())};
}

std::string frameName(long i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05ld.png", i);
  return name;
}

}  // namespace

Command addRender(CLI::App& app) {
  struct Args {
    std::string scene, out, outDir, size = "800x600";
    std::optional<long> frames;
    double fps = 30.0, time = 0.0;
    std::optional<int> level;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "render", "Draw the scene as PNG, one picture or a frame sequence (no display needed)");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  CLI::Option* out = sub->add_option("--out", args->out, "PNG file to write (- for stdout)");
  CLI::Option* outDir = sub->add_option("--out-dir", args->outDir,
                                        "folder for DIR/frame_00000.png, ... (must exist)");
  CLI::Option* frames =
      sub->add_option("--frames", args->frames, "number of frames (with --out-dir)");
  sub->add_option("--fps", args->fps,
                  "frames per second: frame i is at time T + i / F (default 30)");
  sub->add_option("--time", args->time, "animation time T in seconds (default 0)");
  sub->add_option("--size", args->size,
                  "image size WxH in pixels, each 1..16384 (default 800x600)");
  addLevelOption(*sub, args->level);
  out->excludes(outDir);
  outDir->needs(frames);
  frames->needs(outDir);
  sub->footer(
      "Shows the first settings.cars_shown cars (all when absent); the picture fits the road\n"
      "and the shown cars' keyframes. An invalid road is still drawn, its problems in red.\n"
      "Exit codes: 0 done, 1 the road is invalid, 2 bad input or usage, 3 an output could not\n"
      "be written or the offscreen OpenGL context (EGL surfaceless) could not be created.");
  return [args]() {
    if (args->out.empty() && args->outDir.empty())
      throw Failure(kBadInput, "render needs --out FILE.png or --out-dir DIR --frames N");
    const Size size = parseSize(args->size);
    if (!std::isfinite(args->time) || std::abs(args->time) > 1e15)
      throw Failure(kBadInput, "--time " + formatNumber(args->time) + ": must be finite");
    if (!std::isfinite(args->fps) || args->fps <= 0.0 || args->fps > 1e6)
      throw Failure(kBadInput, "--fps " + formatNumber(args->fps) + ": must be in (0, 10^6]");
    const long count = args->frames.value_or(1);
    if (count < 1 || count > kMaxFrames)
      throw Failure(kBadInput, "--frames " + std::to_string(count) + ": must be 1.." +
                                   std::to_string(kMaxFrames));
    const scene::Scene s = load(args->scene);
    const int level = chooseLevel(s, args->level);
    if (!args->outDir.empty()) {
      std::error_code error;
      if (!std::filesystem::is_directory(args->outDir, error))
        throw Failure(kCannotWrite, args->outDir + ": cannot write: no such directory");
    }
    const scene::Derived derived = scene::derive(s, level);
    const render::Camera camera =
        render::Camera::fit(render::sceneBounds(s), size.width, size.height);
    // Warnings at the frame's time, as the viewer shows them: off road (only for a valid road,
    // like the off_road warning), a body leaving the road or meeting another.
    std::optional<geometry::RoadLocator> locator;
    if (derived.validation.valid) locator.emplace(s.road);
    std::unique_ptr<render::OffscreenContext> context;
    try {
      context = std::make_unique<render::OffscreenContext>(size.width, size.height);
    } catch (const std::runtime_error& e) {
      throw Failure(kCannotWrite, e.what());
    }

    // The scene layer does not change over the sequence: it is built and drawn once, and each
    // frame draws its posed cars over that picture (the same pixels as drawing it all). A
    // frame whose cars are those of the frame before is that frame again.
    render::DrawOptions options;
    const glm::dvec2 defaultSize = scene::defaultCarSize(s);
    options.defaultCarSize = defaultSize;
    render::DrawList cars, previousCars;
    std::string png;
    try {
      render::DrawList sceneLayer;
      render::buildDrawList(s, derived, options, sceneLayer, render::Layers::Scene);
      context->keepScene(sceneLayer, camera);
    } catch (const std::runtime_error& e) {
      throw Failure(kCannotWrite, e.what());
    }
    for (long i = 0; i < count; ++i) {
      options.time = args->time + static_cast<double>(i) / args->fps;
      options.offRoad = scene::warningFlagsAt(s, derived, locator ? &*locator : nullptr,
                                              options.time, defaultSize);
      render::buildDrawList(s, derived, options, cars, render::Layers::Cars);
      if (i == 0 || cars != previousCars) {
        try {
          png = render::encodePng(context->renderOver(cars));
        } catch (const std::runtime_error& e) {
          throw Failure(kCannotWrite, e.what());
        }
        std::swap(cars, previousCars);
      }
      if (args->outDir.empty()) {
        writeOutput(args->out, png);
      } else {
        writeOutput((std::filesystem::path(args->outDir) / frameName(i)).string(), png);
        printProgress("frame " + std::to_string(i + 1) + "/" + std::to_string(count));
      }
    }
    return derived.validation.valid ? kDone : kInvalidRoad;
  };
}

}  // namespace roadloop::cli
