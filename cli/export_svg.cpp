// roadloop export SCENE --svg FILE.svg [--level K]: a picture readable at a glance: the filled
// road, the control loop, the smooth preview, the cars' keyframes, and problems in red. It is
// the draw list `roadloop render` draws at time 0, written by the SVG backend (so the same
// mapping and colours), with a title line. An invalid road is still drawn (exit code 1 says it
// is invalid), with the preview of each ring that can be smoothed.
#include "common.hpp"

#include "roadloop/geometry/locate.hpp"
#include "roadloop/render/draw_list.hpp"
#include "roadloop/render/svg.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace roadloop::cli {

namespace {

constexpr int kLongSide = 1000;  // pixels
constexpr int kMinSide = 200;    // pixels
constexpr int kTitleBand = 30;   // pixels above the picture for the title line

struct Size {
  int width = kLongSide, height = kLongSide;
};

/// The picture's size below the title: kLongSide along the scene's longer side, its aspect
/// across.
Size pictureSize(const geometry::Bounds& b) {
  if (b.empty()) return {};
  const glm::dvec2 extent = b.max - b.min;
  const auto across = [](double ratio) {
    if (!std::isfinite(ratio)) return kLongSide;
    return static_cast<int>(
        std::clamp(std::round(kLongSide * ratio), double{kMinSide}, double{kLongSide}));
  };
  if (extent.x >= extent.y) return {kLongSide, across(extent.y / extent.x)};
  return {across(extent.x / extent.y), kLongSide};
}

}  // namespace

Command addExport(CLI::App& app) {
  struct Args {
    std::string scene, svg;
    std::optional<int> level;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub =
      app.add_subcommand("export", "Draw the road, its preview and its problems as SVG");
  sub->add_option("SCENE", args->scene, "scene file (.json, .geojson, or - for stdin)")->required();
  sub->add_option("--svg", args->svg, "SVG file to write (- for stdout)")->required();
  addLevelOption(*sub, args->level);
  return [args]() {
    const scene::Scene s = load(args->scene);
    const int level = chooseLevel(s, args->level);
    scene::Derived derived = timed("derive", [&] { return scene::derive(s, level); });
    const geometry::Validation& v = derived.validation;
    if (!v.valid) scene::previewEachRing(s, level, derived);

    // What `roadloop render` draws at time 0: the shown cars posed, in warning where they are
    // off the road or collide (a locator only when some car is there to test).
    render::DrawOptions options;
    std::optional<geometry::RoadLocator> locator;
    if (v.valid && !s.cars.empty()) locator.emplace(s.road);
    options.defaultCarSize = scene::defaultCarSize(s);
    options.offRoad = scene::warningFlagsAt(s, derived, locator ? &*locator : nullptr, 0.0,
                                            *options.defaultCarSize);
    const render::DrawList list = render::buildDrawList(s, derived, options);

    // The camera `render --size WxH` would use, over a band for the title.
    const geometry::Bounds bounds = render::sceneBounds(s);
    const Size size = pictureSize(bounds);
    render::Camera camera = render::Camera::fit(bounds, size.width, size.height);
    camera.centre.y += 0.5 * kTitleBand * camera.unitsPerPixel;
    render::SvgOptions svgOptions;
    svgOptions.title =
        args->scene + ": " +
        (v.valid ? "valid road"
                 : "INVALID road, " + std::to_string(v.problems.size()) +
                       (v.problems.size() == 1 ? " problem" : " problems") + " (red)") +
        ", " + std::to_string(v.vertices) + " vertices, preview level " + std::to_string(level);
    if (!v.valid) svgOptions.titleColor = render::kProblemColor;
    const std::string svg = timed("svg", [&] {
      return render::drawListToSvg(list, camera, size.width, size.height + kTitleBand, svgOptions);
    });
    writeOutput(args->svg, svg);
    return v.valid ? kDone : kInvalidRoad;
  };
}

}  // namespace roadloop::cli
