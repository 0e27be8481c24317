// Real GL through the EGL surfaceless context: what must be where in the picture.
#include "roadloop/render/offscreen.hpp"

#include "roadloop/anim/timeline.hpp"
#include "roadloop/geometry/locate.hpp"
#include "roadloop/scene/io.hpp"
#include "support/process.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#define STBI_ONLY_PNG
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

namespace {

using roadloop::test::loadExample;
namespace render = roadloop::render;
namespace scene = roadloop::scene;

struct Rgb {
  int r = 0, g = 0, b = 0;
};

Rgb pixel(const render::Image& image, glm::dvec2 at) {
  const int x = static_cast<int>(std::floor(at.x)), y = static_cast<int>(std::floor(at.y));
  EXPECT_TRUE(x >= 0 && y >= 0 && x < image.width && y < image.height) << x << "," << y;
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                         static_cast<std::size_t>(x)) *
                        4;
  return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]};
}

bool near(Rgb a, Rgb b, int tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

std::string show(Rgb c) {
  return "(" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ")";
}

constexpr Rgb kBackground{0xee, 0xf3, 0xe6};
constexpr Rgb kRoad{0x9a, 0x9a, 0x9a};

/// The context, or a skip with the reason when this machine has no EGL surfaceless GL.
std::unique_ptr<render::OffscreenContext> makeContext(int width, int height, std::string& why) {
  try {
    return std::make_unique<render::OffscreenContext>(width, height);
  } catch (const std::runtime_error& e) {
    why = e.what();
    return nullptr;
  }
}

#define ROADLOOP_CONTEXT(name, w, h)         \
  std::string why_##name;                    \
  auto name = makeContext(w, h, why_##name); \
  if (!name) GTEST_SKIP() << "no offscreen GL: " << why_##name

/// Writes the picture next to the test binary for a person to look at.
void keep(const render::Image& image, const std::string& name) {
  const std::string png = render::encodePng(image);
  if (FILE* f = std::fopen(name.c_str(), "wb")) {
    std::fwrite(png.data(), 1, png.size(), f);
    std::fclose(f);
  }
}

TEST(Offscreen, OvalShowsRoadBackgroundAndCar) {
  constexpr int kW = 400, kH = 300;
  ROADLOOP_CONTEXT(context, kW, kH);
  const scene::Scene s = loadExample("oval.json");
  const scene::Derived d = scene::derive(s, scene::previewLevel(s));
  const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
  const render::Image image = context->render(render::buildDrawList(s, d), camera);
  keep(image, "offscreen_oval.png");
  ASSERT_EQ(image.width, kW);
  ASSERT_EQ(image.height, kH);
  ASSERT_EQ(image.rgba.size(), static_cast<std::size_t>(kW * kH * 4));

  EXPECT_TRUE(near(pixel(image, {kW / 2 + 0.5, kH / 2 + 0.5}), kRoad, 3))
      << show(pixel(image, {kW / 2 + 0.5, kH / 2 + 0.5}));
  EXPECT_TRUE(near(pixel(image, {1.5, 1.5}), kBackground, 2)) << show(pixel(image, {1.5, 1.5}));
  EXPECT_TRUE(near(pixel(image, {kW - 1.5, kH - 1.5}), kBackground, 2));
  // Car 0 ("#d03030") at time 0 is at its keyframe 0, (-50, -30): below and left of the centre.
  const glm::dvec2 car = camera.toPixel(s.cars[0].track.keyframes[0].position, kW, kH);
  EXPECT_GT(car.y, kH / 2.0);
  EXPECT_TRUE(near(pixel(image, car), {0xd0, 0x30, 0x30}, 12)) << show(pixel(image, car));
  EXPECT_EQ(image.rgba[3], 255);  // opaque
}

TEST(Offscreen, CarsMoveWithTime) {
  constexpr int kW = 400, kH = 300;
  ROADLOOP_CONTEXT(context, kW, kH);
  const scene::Scene s = loadExample("oval.json");
  const scene::Derived d = scene::derive(s, 3);
  const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
  render::DrawOptions options;
  options.time = 0.5;  // car 0 drives 100 units in 2 s: at (-25, -30)
  options.showKeyframes = false;
  options.showTrajectories = false;
  const render::Image image = context->render(render::buildDrawList(s, d, options), camera);
  const glm::dvec2 at = roadloop::anim::evaluateTrack(s.cars[0].track, 0.5).pose.position;
  EXPECT_NEAR(at.x, -25.0, 1e-9);
  EXPECT_TRUE(near(pixel(image, camera.toPixel(at, kW, kH)), {0xd0, 0x30, 0x30}, 12));
  // Where it was at time 0 is plain road now.
  const glm::dvec2 before = camera.toPixel(s.cars[0].track.keyframes[0].position, kW, kH);
  EXPECT_TRUE(near(pixel(image, before), kRoad, 3)) << show(pixel(image, before));
}

TEST(Offscreen, FigureEightIsRedAtTheCrossing) {
  constexpr int kW = 500, kH = 320;
  ROADLOOP_CONTEXT(context, kW, kH);
  const scene::Scene s = loadExample("figure_eight.json");
  const scene::Derived d = scene::derive(s, 3);
  ASSERT_EQ(d.validation.problems.size(), 1u);
  const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
  const render::Image image = context->render(render::buildDrawList(s, d), camera);
  keep(image, "offscreen_figure_eight.png");
  const glm::dvec2 crossing = camera.toPixel(d.validation.problems[0].point, kW, kH);
  const Rgb red{0xe0, 0x20, 0x1a};
  EXPECT_TRUE(near(pixel(image, crossing), red, 16)) << show(pixel(image, crossing));
  // The ring round it: red 8 px above the point, clear of the crossing edges.
  EXPECT_TRUE(near(pixel(image, crossing + glm::dvec2(0, -8)), red, 40))
      << show(pixel(image, crossing + glm::dvec2(0, -8)));
  // Both lobes are filled.
  const glm::dvec2 left = camera.toPixel({-60, 0}, kW, kH), right = camera.toPixel({60, 0}, kW, kH);
  EXPECT_TRUE(near(pixel(image, left), kRoad, 3)) << show(pixel(image, left));
  EXPECT_TRUE(near(pixel(image, right), kRoad, 3)) << show(pixel(image, right));
}

TEST(Offscreen, RingRoadHoleShowsBackground) {
  constexpr int kW = 320, kH = 240;
  ROADLOOP_CONTEXT(context, kW, kH);
  const scene::Scene s = loadExample("ring_road.json");
  const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
  const render::Image image =
      context->render(render::buildDrawList(s, scene::derive(s, 3)), camera);
  EXPECT_TRUE(near(pixel(image, {kW / 2 + 0.5, kH / 2 + 0.5}), kBackground, 2));
}

TEST(Offscreen, ManyCarsAndRepeatableFrames) {
  constexpr int kW = 1024, kH = 1024;
  ROADLOOP_CONTEXT(context, kW, kH);
  render::DrawList list;
  for (int i = 0; i < 10000; ++i) {
    render::CarInstance car;
    car.position = {static_cast<float>(i % 100), static_cast<float>(i / 100)};
    car.headingRad = 0.01f * static_cast<float>(i);
    car.size = {0.8f, 0.4f};
    car.color = {0.2f, 0.4f, 0.9f, 1.0f};
    car.offRoad = i >= 5000 && i % 7 == 0;
    list.cars.push_back(car);
  }
  const render::Camera camera = render::Camera::fit({{0, 0}, {99, 99}}, kW, kH);
  const auto start = std::chrono::steady_clock::now();
  const render::Image a = context->render(list, camera);
  const render::Image b = context->render(list, camera);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_LT(seconds, 10.0);
  // A car's centre has the car's colour.
  const glm::dvec2 at = camera.toPixel({1, 0}, kW, kH);
  EXPECT_TRUE(near(pixel(a, at), {51, 102, 230}, 30)) << show(pixel(a, at));
  keep(a, "offscreen_many_cars.png");
}

/// How many bytes of two pictures differ (all of them when the sizes do).
std::size_t differingBytes(const render::Image& a, const render::Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size())
    return std::max(a.rgba.size(), b.rgba.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) n += a.rgba[i] != b.rgba[i];
  return n;
}

/// figure_eight with a blue car driving along y = 0.25 through the crossing (at t = 1) and a
/// second car parked on the left lobe.
scene::Scene eightWithCars() {
  scene::Scene s = loadExample("figure_eight.json");
  scene::Car through;
  through.color = "#3050d0";
  through.size = glm::dvec2(16.0, 6.0);
  through.track.keyframes = {{{-40.0, 0.25}, 0.0, 40.0, roadloop::anim::Mode::Linear, 2.0},
                             {{40.0, 0.25}, 0.0, 40.0, roadloop::anim::Mode::Linear, 2.0}};
  through.track.closed = false;
  s.cars.push_back(through);
  scene::Car parked;
  parked.track.keyframes = {{{-60.0, 0.0}, 90.0, 0.0, roadloop::anim::Mode::Linear, 1.0},
                            {{-60.0, 0.0}, 90.0, 0.0, roadloop::anim::Mode::Linear, 1.0}};
  s.cars.push_back(parked);
  return s;
}

// roadloop render draws the scene layer once (keepScene) and each frame's cars over it
// (renderOver); the reference is the whole Layers::All list drawn at once, as before. Equal
// bytes, for scenes with moving cars, problems, vertex and selection markers, holes.
TEST(Offscreen, KeptSceneFramesEqualWholeListFrames) {
  constexpr int kW = 360, kH = 270;
  ROADLOOP_CONTEXT(context, kW, kH);
  struct Case {
    std::string name;
    scene::Scene scene;
    int selectedCar, selectedKeyframe;
  };
  const std::vector<Case> cases = {
      {"oval.json", loadExample("oval.json"), -1, -1},
      {"oval.json selected", loadExample("oval.json"), 0, 1},
      {"crossing.json", loadExample("crossing.json"), 1, 0},
      {"ring_road.json", loadExample("ring_road.json"), -1, -1},
      {"plaza_corners.json", loadExample("plaza_corners.json"), -1, -1},
      {"figure_eight + cars", eightWithCars(), -1, -1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const scene::Derived d = scene::derive(c.scene, scene::previewLevel(c.scene));
    const render::Camera camera = render::Camera::fit(render::sceneBounds(c.scene), kW, kH);
    render::DrawOptions options;
    options.selectedCar = c.selectedCar;
    options.selectedKeyframe = c.selectedKeyframe;
    render::DrawList sceneLayer, cars;
    render::buildDrawList(c.scene, d, options, sceneLayer, render::Layers::Scene);
    context->keepScene(sceneLayer, camera);
    std::vector<render::Image> frames;
    for (const double t : {0.0, 0.7, 1.0, 2.3}) {
      options.time = t;
      options.offRoad.assign(c.scene.cars.size(), false);
      if (!options.offRoad.empty()) options.offRoad[0] = true;  // the halo too
      const render::Image whole =
          context->render(render::buildDrawList(c.scene, d, options), camera);
      render::buildDrawList(c.scene, d, options, cars, render::Layers::Cars);
      const render::Image over = context->renderOver(cars);
      EXPECT_EQ(differingBytes(whole, over), 0u) << "t = " << t;
      frames.push_back(whole);
    }
    // The cars move, so the frames compared above are not all one picture.
    if (c.name != "plaza_corners.json" && c.name != "ring_road.json") {
      EXPECT_GT(differingBytes(frames[0], frames[1]), 0u);
    }
  }
}

// The kept scene's markers lie over the posed cars, as in the whole list: at t = 1 the blue car
// is on the figure eight's crossing, whose problem dot stays red on top of it.
TEST(Offscreen, KeptMarkersLieOverThePosedCars) {
  constexpr int kW = 500, kH = 320;
  ROADLOOP_CONTEXT(context, kW, kH);
  const scene::Scene s = eightWithCars();
  const scene::Derived d = scene::derive(s, 3);
  ASSERT_EQ(d.validation.problems.size(), 1u);
  const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
  render::DrawOptions options;
  options.showKeyframes = false;
  render::DrawList sceneLayer, cars;
  render::buildDrawList(s, d, options, sceneLayer, render::Layers::Scene);
  context->keepScene(sceneLayer, camera);
  options.time = 1.0;
  render::buildDrawList(s, d, options, cars, render::Layers::Cars);
  ASSERT_EQ(cars.cars.size(), 2u);
  const render::Image image = context->renderOver(cars);
  const glm::dvec2 crossing = camera.toPixel(d.validation.problems[0].point, kW, kH);
  EXPECT_TRUE(near(pixel(image, crossing), {0xe0, 0x20, 0x1a}, 16)) << show(pixel(image, crossing));
  // Past the ring round the dot, still on the car (half its length is 17 px), its own blue.
  const glm::dvec2 beside = crossing + glm::dvec2(12.5, 0.0);
  EXPECT_TRUE(near(pixel(image, beside), {0x30, 0x50, 0xd0}, 12)) << show(pixel(image, beside));
  keep(image, "offscreen_kept_markers.png");
}

// The 10^5-vertex road itself (scenes/large_star.json, with cars added): equal bytes.
TEST(Offscreen, KeptLargeStarFrameEqualsWholeListFrame) {
  constexpr int kW = 800, kH = 600;
  ROADLOOP_CONTEXT(context, kW, kH);
  scene::Scene s = loadExample("large_star.json");
  ASSERT_EQ(s.road.vertexCount(), 100000u);
  for (int c = 0; c < 3; ++c) {
    scene::Car car;
    for (int k = 0; k < 4; ++k) {
      const double t = M_PI / 2.0 * k + 0.4 * c;
      car.track.keyframes.push_back({{970.0 * std::cos(t), 970.0 * std::sin(t)},
                                     t * 180.0 / M_PI + 90.0,
                                     40.0,
                                     static_cast<roadloop::anim::Mode>(c),
                                     2.0});
    }
    s.cars.push_back(car);
  }
  const scene::Derived d = scene::derive(s, scene::previewLevel(s));
  const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
  render::DrawOptions options;
  options.time = 1.3;
  render::DrawList sceneLayer, cars;
  render::buildDrawList(s, d, options, sceneLayer, render::Layers::Scene);
  context->keepScene(sceneLayer, camera);
  render::buildDrawList(s, d, options, cars, render::Layers::Cars);
  const render::Image over = context->renderOver(cars);
  const render::Image whole = context->render(render::buildDrawList(s, d, options), camera);
  EXPECT_EQ(differingBytes(whole, over), 0u);
  keep(over, "offscreen_large_star.png");
  // Its PNG (zlib's deflate, png.cpp) decodes to the same pixels in stb_image's own inflate.
  const std::string png = render::encodePng(over);
  int w = 0, h = 0, channels = 0;
  unsigned char* decoded =
      stbi_load_from_memory(reinterpret_cast<const unsigned char*>(png.data()),
                            static_cast<int>(png.size()), &w, &h, &channels, 4);
  ASSERT_NE(decoded, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, kW);
  EXPECT_EQ(h, kH);
  EXPECT_TRUE(std::equal(over.rgba.begin(), over.rgba.end(), decoded));
  stbi_image_free(decoded);
  EXPECT_LT(png.size(), over.rgba.size() / 10);  // flat colours compress
}

/// The list with its triangle batches not indexed: each triangle's three corners in turn.
render::DrawList cornersEach(render::DrawList list) {
  for (render::TriangleBatch& batch : list.triangles) {
    std::vector<glm::vec2> corners;
    for (std::size_t t = 0; t < batch.triangleCount(); ++t)
      if (const auto c = batch.triangle(t)) corners.insert(corners.end(), c->begin(), c->end());
    batch.vertices = corners;
    batch.indices.clear();
  }
  return list;
}

// The road's fill is indexed (one vertex per road vertex): it draws what its triangles drawn
// three corners each draw, byte for byte, on the example scenes and the 10^5-vertex star.
TEST(Offscreen, IndexedFillDrawsWhatItsTrianglesCornerByCornerDraw) {
  constexpr int kW = 400, kH = 300;
  ROADLOOP_CONTEXT(context, kW, kH);
  for (const char* name :
       {"oval.json", "ring_road.json", "plaza.geojson", "crossing.json", "large_star.json"}) {
    SCOPED_TRACE(name);
    const scene::Scene s = loadExample(name);
    const scene::Derived d = scene::derive(s, scene::previewLevel(s));
    const render::DrawList list = render::buildDrawList(s, d);
    ASSERT_FALSE(list.triangles.empty());
    ASSERT_FALSE(list.triangles[0].indices.empty());
    const render::DrawList plain = cornersEach(list);
    ASSERT_EQ(plain.triangles[0].vertices.size(), 3 * d.triangulation.triangles.size());
    const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
    // Zoomed in on a vertex of the loop too: triangles larger than the picture, cut by its
    // edges.
    for (const double zoom : {1.0, 0.05}) {
      render::Camera c = camera;
      c.unitsPerPixel *= zoom;
      if (zoom != 1.0) c.centre = s.road.rings[0][0];
      const render::Image indexed = context->render(list, c);
      EXPECT_EQ(differingBytes(indexed, context->render(plain, c)), 0u) << zoom;
      EXPECT_GT(differingBytes(indexed, context->render(render::DrawList{}, c)), 0u) << zoom;
    }
  }
}

// Triangles with a non-finite corner or an index out of range are left out; the rest are drawn,
// in both kinds of batch.
TEST(Offscreen, TrianglesThatCannotBeDrawnAreLeftOut) {
  ROADLOOP_CONTEXT(context, 120, 100);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  render::TriangleBatch good;
  good.vertices = {{0, 0}, {4, 0}, {0, 4}, {4, 4}, {0, 4}, {4, 0}, {5, 5}, {9, 5}, {5, 9}};
  good.color = {0.1f, 0.6f, 0.3f, 0.8f};
  render::TriangleBatch indexed = good;
  indexed.vertices = {{0, 0}, {4, 0}, {0, 4}, {4, 4}, {nan, 1}, {5, 5}, {9, 5}, {5, 9}};
  indexed.indices = {0, 1, 2, 3, 2, 4, 3, 2, 1, 0, 1, 99, 5, 6, 7};
  render::TriangleBatch arrays = good;
  arrays.vertices = {{0, 0}, {4, 0}, {0, 4}, {nan, 0}, {1, 1}, {2, 2},
                     {4, 4}, {0, 4}, {4, 0}, {5, 5},   {9, 5}, {5, 9}};
  render::Camera camera;
  camera.centre = {4.5, 4.5};
  camera.unitsPerPixel = 0.1;
  render::DrawList expected, a, b;
  expected.triangles = {good};
  a.triangles = {indexed};
  b.triangles = {arrays};
  const render::Image image = context->render(expected, camera);
  EXPECT_EQ(differingBytes(context->render(a, camera), image), 0u);
  EXPECT_EQ(differingBytes(context->render(b, camera), image), 0u);
  // 80 % of (0.1, 0.6, 0.3) over the background #eef3e6.
  EXPECT_TRUE(near(pixel(image, camera.toPixel({1, 1}, 120, 100)), {69, 171, 107}, 2))
      << show(pixel(image, camera.toPixel({1, 1}, 120, 100)));
}

// A stamped draw reuses the shapes uploaded by the last draw of its stamp (the viewer's scene
// layer, redrawn when the view moves): the list's own are not read again until the stamp
// changes, its polylines are tessellated again when the zoom changes, and unstamped draws in
// between leave the kept ones alone.
TEST(Offscreen, StampedDrawsReuseTheirShapes) {
  constexpr int kW = 300, kH = 240;
  ROADLOOP_CONTEXT(context, kW, kH);
  const scene::Scene oval = loadExample("oval.json");
  const scene::Scene ring = loadExample("ring_road.json");
  render::DrawList a, b;
  render::buildDrawList(oval, scene::derive(oval, 3), {}, a, render::Layers::Scene);
  render::buildDrawList(ring, scene::derive(ring, 3), {}, b, render::Layers::Scene);
  const render::Camera camera = render::Camera::fit(render::sceneBounds(oval), kW, kH);
  render::DrawParts shapes;
  shapes.cars = shapes.markers = false;
  render::DrawParts stamp1 = shapes, stamp2 = shapes;
  stamp1.shapesStamp = 1;
  stamp2.shapesStamp = 2;

  const render::Image first = context->render(a, camera, stamp1);
  EXPECT_EQ(differingBytes(first, context->render(a, camera, shapes)), 0u);
  EXPECT_EQ(differingBytes(context->render(b, camera, stamp1), first), 0u);  // a's, kept
  const render::Image ringImage = context->render(b, camera, stamp2);
  EXPECT_EQ(differingBytes(ringImage, context->render(b, camera, shapes)), 0u);
  EXPECT_GT(differingBytes(ringImage, first), 0u);
  EXPECT_EQ(differingBytes(context->render(a, camera, stamp2), ringImage), 0u);
  // Panned: the same quads seen elsewhere (a's not read); zoomed: the lines tessellated again
  // at the new scale, from the list of the stamp.
  for (const double zoom : {1.0, 0.5, 2.0}) {
    render::Camera moved = camera;
    moved.centre += glm::dvec2(7.0, -3.0);
    moved.unitsPerPixel *= zoom;
    const render::DrawList& list = zoom == 1.0 ? a : b;
    EXPECT_EQ(
        differingBytes(context->render(list, moved, stamp2), context->render(b, moved, shapes)), 0u)
        << zoom;
  }
  // The kept picture of a stamped list, shown under an unstamped overlay.
  render::DrawParts all;
  all.shapesStamp = 2;
  context->keepScene(b, camera);
  EXPECT_EQ(
      differingBytes(context->renderOver(render::DrawList{}), context->render(b, camera, all)), 0u);
}

// A long road seen close up: the renderer uploads only what can reach the view (and a quarter
// of a view round it), and what it draws does not depend on where that upload was made. A
// stamped draw panned within the upload, from the buffers it has, equals a fresh unstamped
// draw of the view; panned beyond them, the list is read again.
TEST(Offscreen, CulledDrawsDoNotDependOnWhereTheUploadWasMade) {
  constexpr int kW = 320, kH = 240;
  ROADLOOP_CONTEXT(context, kW, kH);
  geometry::Ring star;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const double t = 2.0 * M_PI * i / kN;
    const double r = 1000.0 + 40.0 * std::sin(300.0 * t);
    star.push_back({r * std::cos(t), r * std::sin(t)});
  }
  const scene::Scene road = roadloop::test::scene(geometry::Road{{star}}, {});
  render::DrawList list;
  render::buildDrawList(road, scene::derive(road, 3), {}, list, render::Layers::Scene);
  render::Camera camera;
  camera.centre = {1000.0, 0.0};
  camera.unitsPerPixel = 0.25;  // the view is 80 x 60 units of a ring 6 300 long
  render::DrawParts shapes;     // the markers (the vertices) are drawn every time from the list
  shapes.cars = shapes.markers = false;
  render::DrawParts stamped = shapes;
  stamped.shapesStamp = 7;
  const render::Image first = context->render(list, camera, stamped);
  EXPECT_EQ(differingBytes(first, context->render(list, camera, shapes)), 0u);
  EXPECT_GT(differingBytes(first, context->render(render::DrawList{}, camera, shapes)), 1000u);
  const render::DrawList empty;
  for (const glm::dvec2 pan : {glm::dvec2(15.0, 10.0), glm::dvec2(-19.0, -7.0)}) {
    render::Camera moved = camera;
    moved.centre += pan;
    // Within the upload: drawn from the buffers (the empty list is not read).
    EXPECT_EQ(differingBytes(context->render(empty, moved, stamped),
                             context->render(list, moved, shapes)),
              0u)
        << pan.x;
  }
  // Beyond it (half a view): the list is read again, and drawn as a fresh draw is.
  render::Camera far = camera;
  far.centre += glm::dvec2(40.0, 0.0);
  EXPECT_EQ(differingBytes(context->render(list, far, stamped), context->render(list, far, shapes)),
            0u);
  EXPECT_EQ(
      differingBytes(context->render(empty, far, stamped), context->render(list, far, shapes)), 0u);
  // Seen from far off, the whole ring is there.
  render::Camera whole = render::Camera::fit(render::sceneBounds(road), kW, kH);
  EXPECT_EQ(
      differingBytes(context->render(list, whole, stamped), context->render(list, whole, shapes)),
      0u);
}

// A stamped list patched and drawn with the change named (DrawParts::changedSince and
// changedLines, as the viewer's drag step) draws what a fresh draw of it draws: the renderer
// measures again only the blocks of the points named. A change named against another stamp
// than the last one drawn is not trusted: everything is measured again.
TEST(Offscreen, NamedChangesDrawWhatAFreshDrawDraws) {
  constexpr int kW = 320, kH = 240;
  ROADLOOP_CONTEXT(context, kW, kH);
  render::DrawList list;
  render::Polyline line;
  line.widthPx = 3.0f;
  line.dashed = true;
  for (int i = 0; i < 20000; ++i)  // a zigzag along x, 0.5 units a point
    line.points.push_back({0.5f * static_cast<float>(i), (i % 2 == 0) ? 0.0f : 3.0f});
  list.polylines.push_back(line);
  render::Camera camera;
  camera.centre = {5000.0, 0.0};
  camera.unitsPerPixel = 0.1;
  render::DrawParts shapes;
  shapes.cars = shapes.markers = false;
  const auto stamped = [&](std::uint64_t stamp, std::uint64_t since,
                           std::vector<render::LineChange> lines) {
    render::DrawParts p = shapes;
    p.shapesStamp = stamp;
    p.changedSince = since;
    p.changedLines = lines;
    return context->render(list, camera, p);
  };
  EXPECT_EQ(differingBytes(stamped(1, 0, {}), context->render(list, camera, shapes)), 0u);
  // Points of a block far off brought into view, named.
  std::vector<glm::vec2>& points = list.polylines[0].points;
  for (std::uint32_t j = 3000; j <= 3002; ++j)
    points[j] = {5000.0f + 2.0f * static_cast<float>(j - 3000), 5.0f};
  const render::Image named = stamped(2, 1, {{0, 3000, 3002}});
  EXPECT_EQ(differingBytes(named, context->render(list, camera, shapes)), 0u);
  // Brought into view again elsewhere, but named against stamp 1 (2 was drawn last) and
  // for other points: not trusted.
  for (std::uint32_t j = 15000; j <= 15001; ++j)
    points[j] = {4990.0f, -4.0f + 3.0f * static_cast<float>(j - 15000)};
  const render::Image stale = stamped(3, 1, {{0, 100, 101}});
  EXPECT_EQ(differingBytes(stale, context->render(list, camera, shapes)), 0u);
  EXPECT_GT(differingBytes(stale, named), 0u);
}

// A named change of the fill (DrawParts::changedFill, as a drag step's patch) is written into
// the buffers in place and draws what a fresh draw draws: a moved vertex, a flipped pair of
// triangles, a culled triangle brought into view (appended), one taken out of it (made
// degenerate), with the view culling the fill and with the whole fill in view. A moved vertex
// on another side of the upload than before uploads the fill again.
TEST(Offscreen, NamedFillChangesDrawWhatAFreshDrawDraws) {
  constexpr int kW = 320, kH = 240;
  ROADLOOP_CONTEXT(context, kW, kH);
  constexpr int kCols = 200, kRows = 100;  // a grid of 10 x 10 cells, two triangles a cell
  for (const bool culling : {true, false}) {
    render::DrawList list;
    render::TriangleBatch fill;
    fill.part = render::Part::Road;
    fill.color = render::Color{0.6f, 0.6f, 0.6f, 1.0f};
    for (int y = 0; y <= kRows; ++y)
      for (int x = 0; x <= kCols; ++x)
        fill.vertices.push_back({10.0f * static_cast<float>(x), 10.0f * static_cast<float>(y)});
    const auto at = [](int x, int y) { return static_cast<std::uint32_t>(y * (kCols + 1) + x); };
    for (int y = 0; y < kRows; ++y)
      for (int x = 0; x < kCols; ++x)
        if ((x + y) % 3 != 0)  // holes, so the background shows
          fill.indices.insert(fill.indices.end(), {at(x, y), at(x + 1, y), at(x, y + 1),
                                                   at(x + 1, y), at(x + 1, y + 1), at(x, y + 1)});
    // Triangle 0 a big one over the middle, so taking it out shows at either zoom.
    std::copy_n(std::array<std::uint32_t, 3>{at(95, 45), at(105, 45), at(100, 55)}.begin(), 3,
                fill.indices.begin());
    list.triangles.push_back(fill);
    render::Camera camera;
    camera.centre = {1000.0, 500.0};
    camera.unitsPerPixel = culling ? 0.5 : 8.0;  // 160 x 120 units of 2000 x 1000, or all
    render::DrawParts shapes;
    shapes.cars = shapes.markers = false;
    std::uint64_t stamp = 1;
    render::DrawParts first = shapes;
    first.shapesStamp = stamp;
    EXPECT_EQ(
        differingBytes(context->render(list, camera, first), context->render(list, camera, shapes)),
        0u);
    const auto drawChange = [&](const render::FillChange& change) {
      render::DrawParts p = shapes;
      p.changedSince = stamp;
      p.shapesStamp = ++stamp;
      p.changedFill = &change;
      return context->render(list, camera, p);
    };
    render::TriangleBatch& batch = list.triangles[0];
    const std::size_t triangles = batch.triangleCount();
    const auto triangleAt = [&](glm::vec2 p) {  // a triangle with a corner at p
      for (std::uint32_t t = 0; t < triangles; ++t)
        if (batch.vertices[batch.indices[3 * t]] == p) return t;
      ADD_FAILURE() << "no triangle at " << p.x << "," << p.y;
      return 0u;
    };
    // A vertex in view moved, a pair flipped, a far triangle stretched into view and the big
    // one made to point past the vertices (not drawn).
    render::FillChange change;
    change.named = true;
    const std::uint32_t moved = at(101, 51);
    batch.vertices[moved] += glm::vec2(3.0f, -2.0f);
    change.vertices = {moved};
    const std::uint32_t pair = triangleAt({990.0f, 490.0f});
    const std::uint32_t a = at(99, 49), b = at(100, 49), c = at(99, 50), d = at(100, 50);
    std::copy_n(std::array<std::uint32_t, 6>{a, b, d, a, d, c}.begin(), 6,
                batch.indices.begin() + 3 * pair);
    const std::uint32_t far = triangleAt({100.0f, 100.0f});
    batch.indices[3 * far + 1] = at(103, 50);
    batch.indices[3 * far + 2] = at(102, 53);
    const std::uint32_t gone = 0;
    batch.indices[3 * gone + 1] = 99999999;
    change.triangles = {pair, pair + 1, far, gone};
    EXPECT_EQ(differingBytes(drawChange(change), context->render(list, camera, shapes)), 0u)
        << culling;
    // Moved again, then out of the upload's region (another side): uploaded again.
    batch.vertices[moved] += glm::vec2(-1.0f, 1.0f);
    EXPECT_EQ(differingBytes(drawChange(change), context->render(list, camera, shapes)), 0u)
        << culling;
    batch.vertices[moved] = {1010.0f, -400.0f};
    EXPECT_EQ(differingBytes(drawChange(change), context->render(list, camera, shapes)), 0u)
        << culling;
    // A far triangle's vertices brought into view, its triangles culled and not named (their
    // indices are the same): uploaded again.
    render::FillChange far2;
    far2.named = true;
    far2.vertices = {at(30, 31), at(31, 31), at(30, 32)};
    batch.vertices[at(30, 31)] = {990.0f, 470.0f};
    batch.vertices[at(31, 31)] = {1030.0f, 470.0f};
    batch.vertices[at(30, 32)] = {990.0f, 510.0f};
    EXPECT_EQ(differingBytes(drawChange(far2), context->render(list, camera, shapes)), 0u)
        << culling;
  }
}

/// The PNG file's pixels (an empty image when it cannot be read).
render::Image decodePng(const std::string& path) {
  render::Image image;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &image.width, &image.height, &channels, 4);
  if (!data) return {};
  image.rgba.assign(data, data + static_cast<std::size_t>(image.width) *
                                     static_cast<std::size_t>(image.height) * 4);
  stbi_image_free(data);
  return image;
}

// roadloop render's frames, as files, against the whole Layers::All list drawn in this process
// the way the command drew every frame before it kept the scene: oval's cars move (every frame
// drawn), figure_eight has none (frames after the first reuse it) and is invalid (exit 1).
TEST(Offscreen, CliFramesEqualWholeListFrames) {
  constexpr int kW = 240, kH = 180;
  ROADLOOP_CONTEXT(context, kW, kH);
  const std::string dir = roadloop::test::freshDir("render_frames");
  for (const std::string name : {"oval.json", "figure_eight.json"}) {
    SCOPED_TRACE(name);
    const std::string out = dir + "/" + name;
    std::filesystem::create_directories(out);
    const roadloop::test::Outcome r =
        roadloop::test::roadloopShell("render scenes/" + name + " --out-dir " + out +
                                      " --frames 3 --fps 4 --time 0.3 --size 240x180");
    const scene::Scene s = loadExample(name);
    const scene::Derived d = scene::derive(s, scene::previewLevel(s));
    ASSERT_EQ(r.code, d.validation.valid ? 0 : 1) << r.err;
    std::optional<roadloop::geometry::RoadLocator> locator;
    if (d.validation.valid) locator.emplace(s.road);
    const render::Camera camera = render::Camera::fit(render::sceneBounds(s), kW, kH);
    render::DrawOptions options;
    options.defaultCarSize = scene::defaultCarSize(s);
    for (int i = 0; i < 3; ++i) {
      options.time = 0.3 + i / 4.0;
      options.offRoad = scene::warningFlagsAt(s, d, locator ? &*locator : nullptr, options.time,
                                              *options.defaultCarSize);
      const render::Image whole = context->render(render::buildDrawList(s, d, options), camera);
      const render::Image file = decodePng(out + "/frame_0000" + std::to_string(i) + ".png");
      ASSERT_EQ(file.width, kW) << i;
      EXPECT_EQ(differingBytes(whole, file), 0u) << "frame " << i;
    }
  }
}

TEST(Offscreen, RenderOverWithoutAKeptSceneIsRender) {
  ROADLOOP_CONTEXT(context, 64, 48);
  render::DrawList list;
  list.cars.push_back({{0.5f, 0.5f}, 0.3f, {0.4f, 0.2f}, {0.2f, 0.4f, 0.9f, 1.0f}});
  list.markers.push_back({{0.2f, 0.2f}, 8.0f});
  const render::Image over = context->renderOver(list);
  EXPECT_EQ(differingBytes(over, context->render(list, render::Camera{})), 0u);
  EXPECT_GT(differingBytes(over, context->render(render::DrawList{}, render::Camera{})), 0u);
}

TEST(Offscreen, TwoContextsLiveTogether) {
  ROADLOOP_CONTEXT(first, 64, 48);
  std::string why;
  {
    auto second = makeContext(32, 32, why);
    ASSERT_TRUE(second) << why;
    EXPECT_EQ(second->render(render::DrawList{}, render::Camera{}).width, 32);
  }
  const render::Image image = first->render(render::DrawList{}, render::Camera{});
  EXPECT_EQ(image.width, 64);
  EXPECT_TRUE(near(pixel(image, {3, 3}), kBackground, 2));
}

TEST(Offscreen, BadSizeThrows) {
  EXPECT_THROW(render::OffscreenContext(0, 10), std::runtime_error);
  EXPECT_THROW(render::OffscreenContext(10, -1), std::runtime_error);
}

TEST(Png, RoundTripsThePixels) {
  render::Image image;
  image.width = 5;
  image.height = 3;
  for (int i = 0; i < 15; ++i)
    for (int c = 0; c < 4; ++c) image.rgba.push_back(static_cast<std::uint8_t>(i * 16 + c * 3));
  const std::string png = render::encodePng(image);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  int w = 0, h = 0, channels = 0;
  unsigned char* decoded =
      stbi_load_from_memory(reinterpret_cast<const unsigned char*>(png.data()),
                            static_cast<int>(png.size()), &w, &h, &channels, 4);
  ASSERT_NE(decoded, nullptr);
  EXPECT_EQ(w, 5);
  EXPECT_EQ(h, 3);
  EXPECT_TRUE(std::equal(image.rgba.begin(), image.rgba.end(), decoded));
  stbi_image_free(decoded);

  image.rgba.pop_back();
  EXPECT_THROW(render::encodePng(image), std::runtime_error);
}

}  // namespace
