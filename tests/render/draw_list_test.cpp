// Draw lists without a window: what a scene turns into, primitive by primitive.
#include "roadloop/render/draw_list.hpp"

#include "roadloop/scene/io.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

using roadloop::anim::Keyframe;
using roadloop::anim::Mode;
using roadloop::render::CarInstance;
using roadloop::render::Color;
using roadloop::render::DrawList;
using roadloop::render::Marker;
using roadloop::render::Polyline;
using roadloop::test::loadExample;
namespace render = roadloop::render;
namespace scene = roadloop::scene;
namespace geometry = roadloop::geometry;

bool isProblemRed(const Color& c) {
  return c.r > 0.85f && c.g < 0.2f && c.b < 0.2f && c.a > 0.99f;
}

std::vector<Polyline> redPolylines(const DrawList& list) {
  std::vector<Polyline> out;
  for (const Polyline& p : list.polylines)
    if (isProblemRed(p.color)) out.push_back(p);
  return out;
}

std::vector<CarInstance> carsWithAlpha(const DrawList& list, float lo, float hi) {
  std::vector<CarInstance> out;
  for (const CarInstance& c : list.cars)
    if (c.color.a >= lo && c.color.a <= hi) out.push_back(c);
  return out;
}

std::vector<CarInstance> solidCars(const DrawList& list) {
  return carsWithAlpha(list, 0.99f, 1.0f);
}
std::vector<CarInstance> paleCars(const DrawList& list) {
  return carsWithAlpha(list, 0.2f, 0.5f);
}

/// A square road of side 100 and `cars` cars of three keyframes each inside it.
scene::Scene squareScene(int cars) {
  scene::Scene s;
  s.road.rings = {{{0, 0}, {100, 0}, {100, 100}, {0, 100}}};
  for (int i = 0; i < cars; ++i) {
    scene::Car car;
    const double y = 20.0 + 10.0 * i;
    car.track.keyframes = {Keyframe{{20, y}, 0.0, 5.0, Mode::Linear, 1.0},
                           Keyframe{{80, y}, 90.0, 5.0, Mode::Bezier, 1.0},
                           Keyframe{{50, y + 5}, 180.0, 5.0, Mode::Circular, 1.0}};
    s.cars.push_back(car);
  }
  return s;
}

TEST(DrawList, FillHasTheTriangulationsTriangles) {
  const scene::Scene s = loadExample("oval.json");
  const scene::Derived d = scene::derive(s, 3);
  ASSERT_TRUE(d.validation.valid);
  ASSERT_FALSE(d.triangulation.triangles.empty());
  const DrawList list = render::buildDrawList(s, d);
  ASSERT_EQ(list.triangles.size(), 1u);
  // Indexed: the triangulation's vertices once each, its triangles as they are.
  const render::TriangleBatch& fill = list.triangles[0];
  ASSERT_EQ(fill.vertices.size(), d.triangulation.vertices.size());
  ASSERT_EQ(fill.triangleCount(), d.triangulation.triangles.size());
  for (std::size_t t = 0; t < fill.triangleCount(); ++t) {
    const auto corners = fill.triangle(t);
    ASSERT_TRUE(corners);
    for (std::size_t k = 0; k < 3; ++k) {
      const glm::dvec2 v = d.triangulation.vertices[d.triangulation.triangles[t][k]];
      EXPECT_EQ((*corners)[k], glm::vec2(static_cast<float>(v.x), static_cast<float>(v.y)));
    }
  }
  // Control ring and preview ring both drawn; one vertex marker per control vertex.
  EXPECT_EQ(d.preview.rings.size(), 1u);
  EXPECT_EQ(std::count_if(list.polylines.begin(), list.polylines.end(),
                          [](const Polyline& p) { return p.dashed; }),
            1);
  EXPECT_GE(list.markers.size(), s.road.vertexCount());
  EXPECT_GT(list.primitiveCount(), fill.triangleCount());
}

// A triangulation naming a vertex it does not have (a mismatched Derived): those triangles
// are left out of the fill, the others kept in order, wherever the bad index is.
TEST(DrawList, FillLeavesOutTrianglesOfMissingVertices) {
  const scene::Scene s = loadExample("oval.json");
  const scene::Derived good = scene::derive(s, 3);
  ASSERT_GT(good.triangulation.triangles.size(), 6u);
  const auto n = static_cast<std::uint32_t>(good.triangulation.vertices.size());
  for (const std::size_t corner : {0u, 1u, 2u}) {
    scene::Derived d = good;
    auto& triangles = d.triangulation.triangles;
    triangles[1][corner] = n;  // one past the end
    triangles[4][corner] = ~0u;
    const DrawList list = render::buildDrawList(s, d);
    ASSERT_EQ(list.triangles.size(), 1u);
    std::vector<std::uint32_t> expected;
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if (t != 1 && t != 4)
        expected.insert(expected.end(), triangles[t].begin(), triangles[t].end());
    EXPECT_EQ(list.triangles[0].indices, expected) << "corner " << corner;
  }
}

TEST(DrawList, FigureEightShowsCrossingEdgesAndPoint) {
  const scene::Scene s = loadExample("figure_eight.json");
  const scene::Derived d = scene::derive(s, 3);
  ASSERT_FALSE(d.validation.valid);
  ASSERT_EQ(d.validation.problems.size(), 1u);
  const geometry::Problem& p = d.validation.problems[0];
  ASSERT_EQ(p.kind, geometry::ProblemKind::SelfIntersection);
  // Still filled (the fill follows a drag that breaks the road), but no preview.
  EXPECT_FALSE(d.triangulation.triangles.empty());
  EXPECT_TRUE(d.preview.rings.empty());

  const DrawList list = render::buildDrawList(s, d);
  const std::vector<Polyline> red = redPolylines(list);
  ASSERT_EQ(red.size(), 2u);
  const geometry::Ring& loop = s.road.loop();
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t i = static_cast<std::size_t>(p.indices[k]);
    ASSERT_EQ(red[k].points.size(), 2u);
    EXPECT_EQ(glm::dvec2(red[k].points[0]), loop[i]);
    EXPECT_EQ(glm::dvec2(red[k].points[1]), loop[(i + 1) % loop.size()]);
    EXPECT_GT(red[k].widthPx, 2.0f);
  }
  const auto ringed = std::find_if(list.markers.begin(), list.markers.end(), [&](const Marker& m) {
    return m.shape == Marker::Shape::Ring && isProblemRed(m.color);
  });
  ASSERT_NE(ringed, list.markers.end());
  EXPECT_NEAR(ringed->position.x, p.point.x, 1e-6);
  EXPECT_NEAR(ringed->position.y, p.point.y, 1e-6);
  EXPECT_NEAR(p.point.x, 0.495868, 1e-6);
}

TEST(DrawList, HoleOutsideIsDrawnRed) {
  scene::Scene s;
  s.road.rings = {{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{20, 20}, {24, 20}, {24, 24}, {20, 24}}};
  const scene::Derived d = scene::derive(s, 3);
  ASSERT_FALSE(d.validation.valid);
  const DrawList list = render::buildDrawList(s, d);
  const std::vector<Polyline> red = redPolylines(list);
  ASSERT_EQ(red.size(), 1u);
  EXPECT_TRUE(red[0].closed);
  EXPECT_EQ(red[0].points.size(), 4u);
  EXPECT_EQ(red[0].points[0], glm::vec2(20, 20));
}

TEST(DrawList, CarsShownLimitsTheCars) {
  scene::Scene s = squareScene(3);
  s.settings = scene::Settings{};
  s.settings->carsShown = 2;
  const DrawList list = render::buildDrawList(s, scene::derive(s, 3));
  EXPECT_EQ(solidCars(list).size(), 2u);
  EXPECT_EQ(paleCars(list).size(), 6u);  // three keyframes each of the two cars shown
  std::size_t trajectories = 0;
  for (const Polyline& p : list.polylines) trajectories += p.color.a > 0.3f && p.color.a < 0.6f;
  EXPECT_EQ(trajectories, 2u);

  s.settings->carsShown = 0;
  EXPECT_TRUE(render::buildDrawList(s, scene::derive(s, 3)).cars.empty());
  s.settings.reset();  // absent: all cars
  EXPECT_EQ(solidCars(render::buildDrawList(s, scene::derive(s, 3))).size(), 3u);
}

TEST(DrawList, KeyframesArePaleCopiesOfTheirCar) {
  scene::Scene s = squareScene(1);
  s.cars[0].color = "#2f6fd8";
  s.cars[0].size = glm::dvec2(6.0, 3.0);
  const DrawList list = render::buildDrawList(s, scene::derive(s, 3));
  const std::vector<CarInstance> pale = paleCars(list);
  ASSERT_EQ(pale.size(), 3u);
  const std::vector<CarInstance> solid = solidCars(list);
  ASSERT_EQ(solid.size(), 1u);
  for (std::size_t k = 0; k < 3; ++k) {
    const Keyframe& kf = s.cars[0].track.keyframes[k];
    EXPECT_EQ(glm::dvec2(pale[k].position), kf.position);
    EXPECT_NEAR(pale[k].headingRad, kf.headingDeg * std::numbers::pi / 180.0, 1e-6);
    EXPECT_NEAR(pale[k].color.a, 0.35f, 1e-6f);
    EXPECT_EQ(glm::vec3(pale[k].color), glm::vec3(solid[0].color));
    EXPECT_EQ(pale[k].size, glm::vec2(6.0f, 3.0f));
  }
  EXPECT_NEAR(solid[0].color.r, 0x2f / 255.0f, 1e-6f);
  EXPECT_NEAR(solid[0].color.g, 0x6f / 255.0f, 1e-6f);
  EXPECT_NEAR(solid[0].color.b, 0xd8 / 255.0f, 1e-6f);

  render::DrawOptions hidden;
  hidden.showKeyframes = false;
  EXPECT_TRUE(paleCars(render::buildDrawList(s, scene::derive(s, 3), hidden)).empty());
}

TEST(DrawList, CarsArePosedAtTheTime) {
  const scene::Scene s = squareScene(1);
  const scene::Derived d = scene::derive(s, 3);
  render::DrawOptions options;
  for (std::size_t k = 0; k < 3; ++k) {
    options.time = static_cast<double>(k);  // every segment lasts one second
    const std::vector<CarInstance> solid = solidCars(render::buildDrawList(s, d, options));
    ASSERT_EQ(solid.size(), 1u);
    const Keyframe& kf = s.cars[0].track.keyframes[k];
    EXPECT_EQ(glm::dvec2(solid[0].position), kf.position);
    EXPECT_NEAR(std::remainder(solid[0].headingRad - kf.headingDeg * std::numbers::pi / 180.0,
                               2 * std::numbers::pi),
                0.0, 1e-6);
  }
  // Without precomputed timelines the same poses come out.
  scene::Derived bare = d;
  bare.timelines.clear();
  options.time = 0.4;
  EXPECT_EQ(solidCars(render::buildDrawList(s, bare, options))[0].position,
            solidCars(render::buildDrawList(s, d, options))[0].position);
  // Default size: 3 % of the road's diagonal long, half that wide.
  const float length = static_cast<float>(0.03 * std::sqrt(2.0) * 100.0);
  EXPECT_NEAR(solidCars(render::buildDrawList(s, d))[0].size.x, length, 1e-4f);
  EXPECT_NEAR(solidCars(render::buildDrawList(s, d))[0].size.y, 0.5f * length, 1e-4f);
}

TEST(DrawList, OffRoadFlagReachesTheCar) {
  const scene::Scene s = squareScene(2);
  render::DrawOptions options;
  options.offRoad = {false, true};
  const std::vector<CarInstance> solid =
      solidCars(render::buildDrawList(s, scene::derive(s, 3), options));
  ASSERT_EQ(solid.size(), 2u);
  EXPECT_FALSE(solid[0].offRoad);
  EXPECT_TRUE(solid[1].offRoad);
  for (const CarInstance& c : paleCars(render::buildDrawList(s, scene::derive(s, 3), options)))
    EXPECT_FALSE(c.offRoad);
}

TEST(DrawList, SelectedCarAndKeyframeAreMarked) {
  const scene::Scene s = squareScene(2);
  render::DrawOptions options;
  const std::size_t plain = render::buildDrawList(s, scene::derive(s, 3), options).markers.size();
  options.selectedCar = 1;
  options.selectedKeyframe = 2;
  const DrawList list = render::buildDrawList(s, scene::derive(s, 3), options);
  // One marker per keyframe, plus the selected keyframe's ring and heading handle tip.
  EXPECT_EQ(list.markers.size(), plain + 3 + 2);
  const glm::vec2 selected(s.cars[1].track.keyframes[2].position);
  EXPECT_TRUE(std::any_of(list.markers.begin(), list.markers.end(), [&](const Marker& m) {
    return m.position == selected && m.shape == Marker::Shape::Ring && m.sizePx > 15.0f;
  }));
}

TEST(DrawList, NeverThrows) {
  const scene::Scene empty;
  scene::Derived d;
  ASSERT_NO_THROW(d = scene::derive(empty, 3));
  DrawList list;
  ASSERT_NO_THROW(list = render::buildDrawList(empty, d));
  EXPECT_TRUE(list.triangles.empty());
  EXPECT_TRUE(list.cars.empty());

  // One keyframe: no track to drive, so no posed car; the keyframe itself is still shown.
  scene::Scene one = squareScene(1);
  one.cars[0].track.keyframes.resize(1);
  ASSERT_NO_THROW(d = scene::derive(one, 3));
  ASSERT_NO_THROW(list = render::buildDrawList(one, d));
  EXPECT_TRUE(solidCars(list).empty());
  EXPECT_EQ(paleCars(list).size(), 1u);

  // No keyframes, NaN coordinates, a bad level, a mismatched Derived: still nothing thrown.
  scene::Scene bad = squareScene(2);
  bad.cars[0].track.keyframes.clear();
  bad.cars[1].track.keyframes[1].position.x = std::nan("");
  bad.road.rings[0][2].y = std::numeric_limits<double>::infinity();
  bad.road.rings.push_back({{1, 1}, {1, 1}});
  ASSERT_NO_THROW(d = scene::derive(bad, 9));
  EXPECT_TRUE(d.triangulation.triangles.empty());
  ASSERT_NO_THROW(list = render::buildDrawList(bad, d));
  ASSERT_NO_THROW(list = render::buildDrawList(bad, scene::Derived{}));
  for (const Polyline& p : list.polylines)
    for (const glm::vec2& q : p.points) EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
}

TEST(DrawList, VertexMarkersSkippedForHugeRoads) {
  scene::Scene s;
  geometry::Ring ring;
  for (int i = 0; i < 20001; ++i) {
    const double a = 2 * std::numbers::pi * i / 20001.0;
    ring.push_back({std::cos(a), std::sin(a)});
  }
  s.road.rings = {ring};
  EXPECT_TRUE(render::buildDrawList(s, scene::Derived{}).markers.empty());
  s.road.rings[0].resize(20000);
  EXPECT_EQ(render::buildDrawList(s, scene::Derived{}).markers.size(), 20000u);
}

TEST(Color, ParsesHexAndFallsBack) {
  const Color fallback{0.1f, 0.2f, 0.3f, 1.0f};
  EXPECT_EQ(render::parseColor("#ff0080", fallback), Color(1.0f, 0.0f, 128 / 255.0f, 1.0f));
  EXPECT_EQ(render::parseColor("#F00", fallback), Color(1.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(render::parseColor("red", fallback), fallback);
  EXPECT_EQ(render::parseColor("#12345g", fallback), fallback);
  EXPECT_EQ(render::parseColor("", fallback), fallback);
  EXPECT_NE(render::paletteColor(0), render::paletteColor(1));
  EXPECT_EQ(render::paletteColor(0), render::paletteColor(6));
}

TEST(Camera, FitShowsTheBounds) {
  const geometry::Bounds b{{-100, -60}, {100, 60}};
  const render::Camera c = render::Camera::fit(b, 800, 600);
  EXPECT_EQ(c.centre, glm::dvec2(0, 0));
  for (const glm::dvec2 corner : {b.min, b.max, glm::dvec2(b.min.x, b.max.y)}) {
    const glm::dvec2 px = c.toPixel(corner, 800, 600);
    EXPECT_GE(px.x, 0.0);
    EXPECT_LE(px.x, 800.0);
    EXPECT_GE(px.y, 0.0);
    EXPECT_LE(px.y, 600.0);
  }
  // The width is the tight side: 200 units over 800 px less 8 % margins.
  EXPECT_NEAR(c.unitsPerPixel, 200.0 / (800.0 * 0.84), 1e-12);
  // y up: a higher world point is a smaller pixel row.
  EXPECT_LT(c.toPixel({0, 50}, 800, 600).y, c.toPixel({0, -50}, 800, 600).y);
  EXPECT_EQ(c.toPixel({0, 0}, 800, 600), glm::dvec2(400, 300));

  // Degenerate bounds still give a usable camera.
  for (const geometry::Bounds& d : {geometry::Bounds{}, geometry::Bounds{{5, 5}, {5, 5}}}) {
    const render::Camera e = render::Camera::fit(d, 100, 50);
    EXPECT_GT(e.unitsPerPixel, 0.0);
    EXPECT_TRUE(std::isfinite(e.unitsPerPixel));
  }
}

TEST(Camera, PixelWorldRoundTrip) {
  render::Camera c;
  c.centre = {12.5, -3.25};
  c.unitsPerPixel = 0.37;
  for (const glm::dvec2 px : {glm::dvec2(0, 0), glm::dvec2(640, 480), glm::dvec2(17.5, 301.25)}) {
    const glm::dvec2 back = c.toPixel(c.toWorld(px, 640, 480), 640, 480);
    EXPECT_NEAR(back.x, px.x, 1e-9);
    EXPECT_NEAR(back.y, px.y, 1e-9);
  }
  const glm::dvec2 w{100.0, -40.0};
  const glm::dvec2 back = c.toWorld(c.toPixel(w, 640, 480), 640, 480);
  EXPECT_NEAR(back.x, w.x, 1e-9);
  EXPECT_NEAR(back.y, w.y, 1e-9);
}

TEST(SceneBounds, HoldsRoadAndKeyframes) {
  scene::Scene s = squareScene(1);
  s.cars[0].track.keyframes[1].position = {150, 50};
  const geometry::Bounds b = render::sceneBounds(s);
  EXPECT_GT(b.max.x, 150.0);
  EXPECT_LE(b.min.x, 0.0);
  EXPECT_TRUE(render::sceneBounds(scene::Scene{}).empty());
}

// Each primitive says what it shows (the SVG's groups are named after it), and the colours
// are the ones draw_list.hpp names.
TEST(DrawList, PrimitivesSayWhatTheyShow) {
  using render::Part;
  scene::Scene s = squareScene(2);
  s.road.rings[0] = {{0, 0}, {100, 100}, {100, 0}, {0, 100}};  // a bow tie: edges cross
  const scene::Derived d = scene::derive(s, 2);
  ASSERT_FALSE(d.validation.valid);
  render::DrawOptions options;
  options.selectedCar = 0;
  options.selectedKeyframe = 1;
  const DrawList list = render::buildDrawList(s, d, options);
  const auto count = [](const auto& items, Part part) {
    return std::count_if(items.begin(), items.end(),
                         [part](const auto& item) { return item.part == part; });
  };
  for (const render::TriangleBatch& b : list.triangles) {
    EXPECT_EQ(b.part, Part::Road);
    EXPECT_EQ(b.color, render::kRoadColor);
  }
  EXPECT_EQ(count(list.polylines, Part::Control), 1);
  EXPECT_EQ(count(list.polylines, Part::Trajectory), 2);
  EXPECT_GE(count(list.polylines, Part::Problem), 2);
  EXPECT_EQ(count(list.polylines, Part::Selection), 1) << "the selected keyframe's handle";
  EXPECT_EQ(count(list.polylines, Part::Other), 0);
  for (const Polyline& p : list.polylines) {
    if (p.part == Part::Control) {
      EXPECT_EQ(p.color, render::kControlColor);
    }
    if (p.part == Part::Problem) {
      EXPECT_EQ(p.color, render::kProblemColor);
    }
  }
  EXPECT_EQ(count(list.markers, Part::Vertex), 4);
  EXPECT_GE(count(list.markers, Part::Problem), 2);
  EXPECT_EQ(count(list.markers, Part::Selection), 3 + 2) << "3 keyframes, ring and handle tip";
  EXPECT_EQ(count(list.markers, Part::Other), 0);
  EXPECT_EQ(count(list.cars, Part::Keyframe), 6);
  EXPECT_EQ(count(list.cars, Part::Car), 2);

  // A valid road's preview.
  const scene::Scene square = squareScene(0);
  const DrawList valid = render::buildDrawList(square, scene::derive(square, 2));
  ASSERT_EQ(count(valid.polylines, Part::Preview), 1);
  for (const Polyline& p : valid.polylines)
    if (p.part == Part::Preview) {
      EXPECT_EQ(p.color, render::kPreviewColor);
      EXPECT_TRUE(p.dashed);
    }
  // Reused storage starts each primitive afresh.
  DrawList reused = list;
  render::buildDrawList(square, scene::derive(square, 2), {}, reused);
  EXPECT_EQ(count(reused.polylines, Part::Selection), 0);
  EXPECT_EQ(count(reused.polylines, Part::Preview), 1);
}

// The comb on an ellipse (curvature varying along it): each tooth at its preview point, along
// the normal, away from the centre of curvature, as long as the curvature of the circle through
// the point and its neighbours (Menger's 4 * area / product of the sides) times the scale that
// takes the 95th percentile of those curvatures to 6 % of the road's diagonal.
TEST(DrawList, CombTeethAreTheCurvatureTimesOneScale) {
  scene::Scene s;
  geometry::Ring ring;
  for (int i = 0; i < 48; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 48.0;
    ring.push_back({30.0 * std::cos(a), 12.0 * std::sin(a)});
  }
  s.road.rings = {ring};
  const scene::Derived d = scene::derive(s, 3);
  const geometry::Ring& preview = d.preview.rings.at(0);
  const std::size_t n = preview.size();
  ASSERT_LT(n, 4000u);  // every preview point gets its tooth
  std::vector<double> k(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = preview[(i + n - 1) % n], b = preview[i], c = preview[(i + 1) % n];
    const double twiceArea = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    k[i] = 2.0 * twiceArea / (glm::length(b - a) * glm::length(c - b) * glm::length(c - a));
  }
  std::vector<double> sorted(n);
  std::transform(k.begin(), k.end(), sorted.begin(), [](double v) { return std::abs(v); });
  std::sort(sorted.begin(), sorted.end());
  const geometry::Bounds bounds = geometry::bounds(s.road);
  const double diagonal = glm::length(bounds.max - bounds.min);
  const double scale = 0.06 * diagonal / sorted[n * 95 / 100];
  ASSERT_GT(sorted.back(), 1.5 * sorted.front());  // not a circle

  render::DrawOptions options;
  options.showCurvatureComb = true;
  const DrawList list = render::buildDrawList(s, d, options);
  std::vector<const Polyline*> teeth;
  for (const Polyline& l : list.polylines)
    if (l.part == render::Part::Comb && !l.closed) teeth.push_back(&l);
  ASSERT_EQ(teeth.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 a = preview[(i + n - 1) % n], b = preview[i], c = preview[(i + 1) % n];
    const glm::dvec2 chord = glm::normalize(c - a);
    const glm::dvec2 tip = b - std::clamp(k[i] * scale, -0.25 * diagonal, 0.25 * diagonal) *
                                   glm::dvec2(-chord.y, chord.x);
    ASSERT_EQ(teeth[i]->points.size(), 2u);
    EXPECT_NEAR(teeth[i]->points[0].x, b.x, 1e-4) << i;
    EXPECT_NEAR(teeth[i]->points[0].y, b.y, 1e-4) << i;
    EXPECT_NEAR(teeth[i]->points[1].x, tip.x, 1e-4 * diagonal) << i;
    EXPECT_NEAR(teeth[i]->points[1].y, tip.y, 1e-4 * diagonal) << i;
  }
}

}  // namespace

// The viewer keeps its preview in floats (LiveOptions::previewInFloat), its fill without vertices
// of its own (fillVertices off) and its layer shows that preview and the fill's triangles
// themselves (DrawOptions::shareDerived): a list built or patched from those, sharing or not, is
// the list the defaults give, bit for bit (each float is the double rounded, as the list rounds
// it; the fill's vertices are the road's).
TEST(DrawList, APreviewInFloatsDrawsAsTheOneInDoubles) {
  for (const char* name : {"oval.json", "ring_road.json", "plaza_corners.json"}) {
    SCOPED_TRACE(name);
    scene::Scene s = loadExample(name);
    const int level = scene::previewLevel(s);
    geometry::LiveOptions inDoubles = scene::liveOptions(level, true), inFloats = inDoubles;
    inFloats.previewInFloat = true;
    inFloats.fillVertices = false;  // as the viewer: the fill's vertices drawn from the road
    scene::Derived d, f;
    geometry::LiveRoad liveD, liveF;
    liveD.reset(s.road, inDoubles, d);
    liveF.reset(s.road, inFloats, f);
    scene::deriveCars(s, d);
    scene::deriveCars(s, f);
    ASSERT_FALSE(d.preview.rings.empty());
    ASSERT_TRUE(d.floatPreview.rings.empty());
    ASSERT_TRUE(f.preview.rings.empty());
    ASSERT_TRUE(f.triangulation.vertices.empty());
    ASSERT_FALSE(d.triangulation.vertices.empty());
    ASSERT_EQ(f.floatPreview.rings.size(), d.preview.rings.size());
    render::DrawOptions o;
    o.showVertices = false;  // markers would make the patch below refuse
    render::DrawOptions shared = o;
    shared.shareDerived = true;
    EXPECT_EQ(render::buildDrawList(s, f, o), render::buildDrawList(s, d, o));
    // A vertex moved: the lists patched, each equal to a build.
    DrawList listD, listF, listS;
    render::buildDrawList(s, d, o, listD, render::Layers::Scene);
    render::buildDrawList(s, f, o, listF, render::Layers::Scene);
    render::buildDrawList(s, f, shared, listS, render::Layers::Scene);
    EXPECT_EQ(listS, listD);
    // Sharing: the fill's triangles and each preview ring are the derived data's own.
    ASSERT_EQ(listS.triangles.size(), 1u);
    EXPECT_EQ(listS.triangles[0].shared, &f.triangulation.triangles);
    EXPECT_TRUE(listS.triangles[0].indices.empty());
    std::size_t sharedLines = 0;
    for (const Polyline& line : listS.polylines)
      if (line.part == render::Part::Preview) {
        EXPECT_EQ(line.shared, &f.floatPreview.rings.at(sharedLines++));
        EXPECT_TRUE(line.points.empty());
      }
    EXPECT_EQ(sharedLines, f.floatPreview.rings.size());
    const DrawList sharedCopy = listS;  // an alias of f's arrays
    DrawList ownedCopy = listS;
    render::ownArrays(ownedCopy);
    const glm::dvec2 p = s.road.rings[0][2];
    const glm::dvec2 q = p + 0.02 * (s.road.rings[0][3] - p);
    s.road.rings[0][2] = q;
    ASSERT_EQ(liveD.moveVertex(0, 2, q, d), geometry::LiveUpdate::Incremental);
    ASSERT_EQ(liveF.moveVertex(0, 2, q, f), geometry::LiveUpdate::Incremental);
    ASSERT_TRUE(render::patchMovedVertex(s, d, o, 0, 2, listD));
    ASSERT_TRUE(render::patchMovedVertex(s, f, o, 0, 2, listF));
    ASSERT_TRUE(render::patchMovedVertex(s, f, shared, 0, 2, listS, liveF.changedTriangles()));
    EXPECT_EQ(listF, listD);
    EXPECT_EQ(listS, listD);
    DrawList built;
    render::buildDrawList(s, f, o, built, render::Layers::Scene);
    EXPECT_EQ(listF, built);
    // A copy made with ownArrays kept the list as it was; a plain copy's preview lines and fill
    // show the change.
    EXPECT_NE(ownedCopy, listS);
    EXPECT_EQ(sharedCopy.triangles[0].indexList().data(), listS.triangles[0].indexList().data());
    for (std::size_t k = 0; k < listS.polylines.size(); ++k) {
      if (listS.polylines[k].part == render::Part::Preview) {
        EXPECT_EQ(sharedCopy.polylines[k], listS.polylines[k]);
      }
    }
    // And a vertex inserted mid-edge.
    const glm::dvec2 mid = 0.5 * (s.road.rings[0][4] + s.road.rings[0][5]);
    s.road.rings[0].insert(s.road.rings[0].begin() + 5, mid);
    for (geometry::Corner& c : s.road.corners)
      if (c.ring == 0 && c.vertex >= 5) ++c.vertex;
    ASSERT_EQ(liveD.insertVertex(0, 5, mid, 0.0, d), geometry::LiveUpdate::Incremental);
    ASSERT_EQ(liveF.insertVertex(0, 5, mid, 0.0, f), geometry::LiveUpdate::Incremental);
    ASSERT_TRUE(render::patchVertexPresence(s, d, o, 0, 5, true, listD));
    ASSERT_TRUE(render::patchVertexPresence(s, f, o, 0, 5, true, listF));
    ASSERT_TRUE(render::patchVertexPresence(s, f, shared, 0, 5, true, listS));
    EXPECT_EQ(listF, listD);
    EXPECT_EQ(listS, listD);
    render::buildDrawList(s, f, o, built, render::Layers::Scene);
    EXPECT_EQ(listF, built);
    // And deleted again.
    s.road.rings[0].erase(s.road.rings[0].begin() + 5);
    for (geometry::Corner& c : s.road.corners)
      if (c.ring == 0 && c.vertex > 5) --c.vertex;
    ASSERT_EQ(liveD.deleteVertex(0, 5, d), geometry::LiveUpdate::Incremental);
    ASSERT_EQ(liveF.deleteVertex(0, 5, f), geometry::LiveUpdate::Incremental);
    ASSERT_TRUE(render::patchVertexPresence(s, d, o, 0, 5, false, listD));
    ASSERT_TRUE(render::patchVertexPresence(s, f, shared, 0, 5, false, listS));
    EXPECT_EQ(listS, listD);
    render::buildDrawList(s, d, o, built, render::Layers::Scene);
    EXPECT_EQ(listS, built);
  }
}
