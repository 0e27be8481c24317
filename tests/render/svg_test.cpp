// The SVG backend without a GL context: a draw list's elements at the camera's pixels, in the
// list's colours, +y up, and a document that parses as XML (python3's xml.etree).
#include "roadloop/render/svg.hpp"

#include "roadloop/scene/io.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace render = roadloop::render;
namespace scene = roadloop::scene;
using render::Color;
using render::DrawList;
using render::Marker;
using render::Part;
using Json = nlohmann::json;

// The camera of most tests: 200 x 100 px, world (10, 20) at the centre, 2 px per unit.
constexpr int kWidth = 200, kHeight = 100;
constexpr double kUnitsPerPixel = 0.5;
const glm::dvec2 kCentre{10.0, 20.0};

render::Camera camera() {
  render::Camera c;
  c.centre = kCentre;
  c.unitsPerPixel = kUnitsPerPixel;
  return c;
}

/// The pixel of a world point, worked out here rather than by Camera: origin top left, y down.
glm::dvec2 expectedPixel(glm::dvec2 world) {
  return {0.5 * kWidth + (world.x - kCentre.x) / kUnitsPerPixel,
          0.5 * kHeight - (world.y - kCentre.y) / kUnitsPerPixel};
}

/// The document as python3's xml.etree reads it: every element with its tag (namespace
/// dropped), attributes, text and the id of the nearest enclosing group with one.
constexpr const char* kParse = R"(
import json, sys, xml.etree.ElementTree as E
root = E.parse(sys.argv[1]).getroot()
ns = '{http://www.w3.org/2000/svg}'
out = {'root': root.tag, 'attrib': dict(root.attrib), 'elements': []}
def walk(e, group):
    for c in e:
        tag = c.tag[len(ns):] if c.tag.startswith(ns) else c.tag
        out['elements'].append({'tag': tag, 'group': group, 'attrib': dict(c.attrib),
                                'text': c.text or ''})
        walk(c, (c.get('id') or group) if tag == 'g' else group)
walk(root, '')
print(json.dumps(out))
)";

Json parseSvg(const std::string& svg) {
  static const std::string dir = roadloop::test::freshDir("svg");
  static int count = 0;
  const std::string file = dir + "/" + std::to_string(count++) + ".svg";
  roadloop::test::spit(file, svg);
  const roadloop::test::Outcome r =
      roadloop::test::run({"/usr/bin/python3", "-c", kParse, file}, dir);
  EXPECT_EQ(r.code, 0) << "not well-formed XML: " << r.err << "\n" << svg.substr(0, 2000);
  if (r.code != 0) return Json::object({{"elements", Json::array()}});
  return Json::parse(r.out);
}

bool havePython() {
  return access("/usr/bin/python3", X_OK) == 0;
}

#define ROADLOOP_NEED_PYTHON() \
  if (!havePython()) GTEST_SKIP() << "/usr/bin/python3 is needed to parse the SVG"

std::vector<Json> elements(const Json& doc, const std::string& tag, const std::string& group) {
  std::vector<Json> out;
  for (const Json& e : doc["elements"])
    if (e["tag"] == tag && e["group"] == group) out.push_back(e);
  return out;
}

std::string attr(const Json& e, const std::string& name) {
  return e["attrib"].contains(name) ? e["attrib"][name].get<std::string>() : std::string();
}

double number(const Json& e, const std::string& name) {
  return std::stod(attr(e, name));
}

/// The numbers of a path's d, in order (commands dropped).
std::vector<double> pathNumbers(const std::string& d) {
  std::string spaced;
  for (char c : d) spaced += std::isalpha(static_cast<unsigned char>(c)) ? ' ' : c;
  std::istringstream in(spaced);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

void expectAt(double x, double y, glm::dvec2 world, const std::string& what) {
  const glm::dvec2 p = expectedPixel(world);
  EXPECT_NEAR(x, p.x, 0.006) << what;
  EXPECT_NEAR(y, p.y, 0.006) << what;
}

render::Polyline line(std::vector<glm::vec2> points, Color color, float width, Part part,
                      bool closed = false, bool dashed = false) {
  render::Polyline l;
  l.points = std::move(points);
  l.color = color;
  l.widthPx = width;
  l.part = part;
  l.closed = closed;
  l.dashed = dashed;
  return l;
}

/// A list with one of everything, at known world points.
DrawList knownList() {
  DrawList list;
  render::TriangleBatch road;
  road.vertices = {{10, 20}, {20, 20}, {10, 30}, {0, 10}, {5, 10}, {0, 15.5f}};
  road.color = render::kRoadColor;
  road.part = Part::Road;
  list.triangles.push_back(road);
  list.polylines.push_back(line({{0, 15}, {30, 15}}, render::kControlColor, 1.5f, Part::Control));
  list.polylines.push_back(line({{2, 18}, {18, 18}, {18, 24}, {2, 24}},
                                {0.122f, 0.435f, 0.816f, 0.5f}, 2.0f, Part::Preview, true, true));
  list.polylines.push_back(line({{1, 1}, {3, 3}}, render::kProblemColor, 4.0f, Part::Problem));
  render::CarInstance car;
  car.position = {14, 22};
  car.headingRad = static_cast<float>(std::numbers::pi / 2.0);
  car.size = {4, 2};
  car.color = {0.816f, 0.188f, 0.188f, 0.35f};
  car.part = Part::Keyframe;
  list.cars.push_back(car);
  car.color.a = 1.0f;
  car.offRoad = true;
  car.position = {6, 18};
  car.part = Part::Car;
  list.cars.push_back(car);
  list.markers.push_back(
      {{10, 20}, 5.0f, Marker::Shape::Disc, render::kControlColor, Part::Vertex});
  list.markers.push_back(
      {{1, 1}, 18.0f, Marker::Shape::Ring, render::kProblemColor, Part::Problem});
  list.markers.push_back({{1, 1}, 5.0f, Marker::Shape::Disc, render::kProblemColor, Part::Problem});
  list.markers.push_back(
      {{12, 21}, 12.0f, Marker::Shape::Square, Color{0.0f, 0.0f, 1.0f, 1.0f}, Part::Selection});
  list.markers.push_back({{16, 19}, 10.0f, Marker::Shape::Cross, Color{1.0f}, Part::Other});
  return list;
}

TEST(Svg, ElementsLieAtTheCamerasPixelsWithYUp) {
  ROADLOOP_NEED_PYTHON();
  const Json doc = parseSvg(render::drawListToSvg(knownList(), camera(), kWidth, kHeight));
  EXPECT_EQ(doc["root"], "{http://www.w3.org/2000/svg}svg");
  EXPECT_EQ(doc["attrib"]["width"], "200");
  EXPECT_EQ(doc["attrib"]["height"], "100");
  EXPECT_EQ(doc["attrib"]["viewBox"], "0 0 200 100");

  // Triangles: one path, each triangle's three corners.
  const auto road = elements(doc, "path", "road");
  ASSERT_EQ(road.size(), 1u);
  const std::vector<double> corners = pathNumbers(attr(road[0], "d"));
  const DrawList list = knownList();
  ASSERT_EQ(corners.size(), 2 * list.triangles[0].vertices.size());
  for (std::size_t i = 0; i < list.triangles[0].vertices.size(); ++i)
    expectAt(corners[2 * i], corners[2 * i + 1], list.triangles[0].vertices[i], "corner");
  // +y up: the world point above the centre is above the picture's middle row.
  EXPECT_DOUBLE_EQ(corners[5], 30.0);
  EXPECT_LT(corners[5], corners[1]);
  EXPECT_EQ(attr(road[0], "fill"), "#9a9a9a");

  // A two-point line as <line>, a longer one as a path, closed with Z.
  const auto control = elements(doc, "line", "control");
  ASSERT_EQ(control.size(), 1u);
  expectAt(number(control[0], "x1"), number(control[0], "y1"), {0, 15}, "x1 y1");
  expectAt(number(control[0], "x2"), number(control[0], "y2"), {30, 15}, "x2 y2");
  EXPECT_EQ(attr(control[0], "stroke"), "#2b2b2b");
  EXPECT_EQ(attr(control[0], "stroke-width"), "1.5");

  const auto preview = elements(doc, "path", "preview");
  ASSERT_EQ(preview.size(), 1u);
  const std::string d = attr(preview[0], "d");
  EXPECT_EQ(d.back(), 'Z');
  const std::vector<double> ring = pathNumbers(d);
  ASSERT_EQ(ring.size(), 8u);
  expectAt(ring[4], ring[5], {18, 24}, "preview point 2");
  EXPECT_EQ(attr(preview[0], "stroke"), "#1f6fd0");
  EXPECT_EQ(attr(preview[0], "stroke-opacity"), "0.5");
  EXPECT_EQ(attr(preview[0], "stroke-width"), "2");
  EXPECT_EQ(attr(preview[0], "stroke-dasharray"),
            std::to_string(static_cast<int>(render::kDashPx)) + " " +
                std::to_string(static_cast<int>(render::kDashGapPx)));

  const auto problems = elements(doc, "line", "problems");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(attr(problems[0], "stroke"), "#e0201a");
  EXPECT_EQ(attr(problems[0], "stroke-width"), "4");

  // Cars: placed at their pixel, turned by minus the heading (pixels are y down), the body
  // 2 px per unit, the keyframe copy faded.
  const auto keyframes = elements(doc, "g", "keyframes");
  ASSERT_EQ(keyframes.size(), 1u);
  const glm::dvec2 at = expectedPixel({14, 22});
  EXPECT_EQ(attr(keyframes[0], "transform"), "translate(" + std::to_string(static_cast<int>(at.x)) +
                                                 " " + std::to_string(static_cast<int>(at.y)) +
                                                 ") rotate(-90)");
  EXPECT_EQ(attr(keyframes[0], "opacity"), "0.35");
  const auto keyframeRects = elements(doc, "rect", "keyframes");
  ASSERT_EQ(keyframeRects.size(), 3u);  // rim, body, windscreen
  EXPECT_EQ(attr(keyframeRects[0], "width"), "8");
  EXPECT_EQ(attr(keyframeRects[0], "height"), "4");
  EXPECT_EQ(attr(keyframeRects[1], "fill"), "#d03030");
  // Off road: two halo rects more, and no fading.
  const auto carRects = elements(doc, "rect", "cars");
  EXPECT_EQ(carRects.size(), 5u);
  ASSERT_EQ(elements(doc, "g", "cars").size(), 1u);
  EXPECT_EQ(attr(elements(doc, "g", "cars")[0], "opacity"), "");

  // Markers at their pixels: a disc of the size's radius, a ring drawn inside its size, a
  // square of the size's side.
  const auto vertex = elements(doc, "circle", "vertices");
  ASSERT_EQ(vertex.size(), 1u);
  expectAt(number(vertex[0], "cx"), number(vertex[0], "cy"), {10, 20}, "vertex");
  EXPECT_EQ(attr(vertex[0], "r"), "2.5");
  EXPECT_EQ(attr(vertex[0], "fill"), "#2b2b2b");
  const auto problemPoints = elements(doc, "circle", "problems-markers");
  ASSERT_EQ(problemPoints.size(), 2u);
  expectAt(number(problemPoints[0], "cx"), number(problemPoints[0], "cy"), {1, 1}, "ring");
  EXPECT_EQ(attr(problemPoints[0], "fill"), "none");
  EXPECT_EQ(attr(problemPoints[0], "stroke"), "#e0201a");
  EXPECT_DOUBLE_EQ(number(problemPoints[0], "r") + 0.5 * number(problemPoints[0], "stroke-width"),
                   9.0);
  const auto square = elements(doc, "rect", "selection");
  ASSERT_EQ(square.size(), 1u);
  expectAt(number(square[0], "x") + 6.0, number(square[0], "y") + 6.0, {12, 21}, "square");
  EXPECT_EQ(attr(square[0], "width"), "12");
  EXPECT_EQ(attr(square[0], "fill"), "#0000ff");
  const auto cross = elements(doc, "path", "markers");
  ASSERT_EQ(cross.size(), 1u);
  const std::vector<double> arms = pathNumbers(attr(cross[0], "d"));
  ASSERT_EQ(arms.size(), 8u);
  expectAt(0.5 * (arms[0] + arms[2]), 0.5 * (arms[1] + arms[3]), {16, 19}, "cross");
  EXPECT_EQ(attr(cross[0], "stroke"), "#ffffff");

  // The background, first, in the list's colour.
  ASSERT_FALSE(doc["elements"].empty());
  EXPECT_EQ(doc["elements"][0]["tag"], "rect");
  EXPECT_EQ(attr(doc["elements"][0], "fill"), "#eef3e6");
}

TEST(Svg, GroupsFollowTheGlBackendsOrderAndHaveUniqueIds) {
  ROADLOOP_NEED_PYTHON();
  const Json doc = parseSvg(render::drawListToSvg(knownList(), camera(), kWidth, kHeight));
  std::vector<std::string> ids;
  for (const Json& e : doc["elements"])
    if (e["tag"] == "g" && e["group"] == "") ids.push_back(attr(e, "id"));
  EXPECT_EQ(ids,
            (std::vector<std::string>{"road", "control", "preview", "problems", "keyframes", "cars",
                                      "vertices", "problems-markers", "selection", "markers"}));
  std::set<std::string> unique;
  for (const Json& e : doc["elements"]) {
    if (e["attrib"].contains("id")) {
      EXPECT_TRUE(unique.insert(attr(e, "id")).second) << e;
    }
  }
}

TEST(Svg, ColoursAreTheListsRoundedAsTheGlBackendPacksThem) {
  for (const float v : {0.0f, 0.1f, 0.5f, 0.604f, 1.0f})
    EXPECT_EQ(render::toRgba8({v, v, v, v})[0], static_cast<int>(std::lround(v * 255.0f))) << v;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto clamped = render::toRgba8({-1.0f, 2.0f, nan, 0.5f});
  EXPECT_EQ(clamped[0], 0);
  EXPECT_EQ(clamped[1], 255);
  EXPECT_EQ(clamped[2], 0);
  EXPECT_EQ(clamped[3], 128);
  DrawList list;
  list.background = {0.0f, 0.5f, 1.0f, 1.0f};
  list.markers.push_back({{10, 20}, 6.0f, Marker::Shape::Disc, {0.2f, 0.4f, 0.6f, 0.25f}});
  const std::string svg = render::drawListToSvg(list, camera(), kWidth, kHeight);
  EXPECT_NE(svg.find("fill=\"#0080ff\""), std::string::npos) << svg;
  EXPECT_NE(svg.find("fill=\"#336699\" fill-opacity=\"0.25\""), std::string::npos) << svg;
}

TEST(Svg, TitleIsEscapedAndTheDocumentStillParses) {
  ROADLOOP_NEED_PYTHON();
  render::SvgOptions options;
  options.title = "a<b & \"c\" \x01 caf\xc3\xa9 \xff\xfe end";
  options.titleColor = render::kProblemColor;
  const Json doc = parseSvg(render::drawListToSvg(knownList(), camera(), kWidth, kHeight, options));
  const auto title = elements(doc, "text", "");
  ASSERT_EQ(title.size(), 1u);
  EXPECT_EQ(title[0]["text"], "a<b & \"c\" \xEF\xBF\xBD caf\xc3\xa9 \xEF\xBF\xBD\xEF\xBF\xBD end");
  EXPECT_EQ(attr(title[0], "fill"), "#e0201a");
}

TEST(Svg, NonFiniteThingsAreSkippedAndABadCameraDrawsTheBackgroundAlone) {
  ROADLOOP_NEED_PYTHON();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  DrawList list = knownList();
  list.triangles[0].vertices[1].x = nan;  // the first triangle goes
  list.polylines[0].widthPx = nan;
  list.cars[0].headingRad = nan;
  list.markers[0].position.y = std::numeric_limits<float>::infinity();
  const Json doc = parseSvg(render::drawListToSvg(list, camera(), kWidth, kHeight));
  const auto road = elements(doc, "path", "road");
  ASSERT_EQ(road.size(), 1u);
  EXPECT_EQ(pathNumbers(attr(road[0], "d")).size(), 6u);
  EXPECT_TRUE(elements(doc, "line", "control").empty());
  EXPECT_TRUE(elements(doc, "rect", "keyframes").empty());
  EXPECT_TRUE(elements(doc, "circle", "vertices").empty());
  const std::string text = render::drawListToSvg(list, camera(), kWidth, kHeight);
  for (const char* e : {"nan", "inf"}) EXPECT_EQ(text.find(e), std::string::npos) << e;

  for (const double upp : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    render::Camera bad = camera();
    bad.unitsPerPixel = upp;
    const Json empty = parseSvg(render::drawListToSvg(knownList(), bad, 0, -5));
    ASSERT_EQ(empty["elements"].size(), 1u) << upp;
    EXPECT_EQ(empty["elements"][0]["tag"], "rect");
    EXPECT_EQ(empty["attrib"]["width"], "1");
  }
}

TEST(Svg, LongLinesKeepWhatThePixelsShow) {
  // 10^5 points round a circle 200 px across: about its 628 px / half a pixel.
  DrawList list;
  render::Polyline ring;
  ring.closed = true;
  for (int i = 0; i < 100000; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 100000.0;
    ring.points.push_back(glm::vec2(kCentre + 50.0 * glm::dvec2(std::cos(t), std::sin(t))));
  }
  list.polylines.push_back(ring);
  const std::string svg = render::drawListToSvg(list, camera(), kWidth, kHeight);
  const std::size_t from = svg.find(" d=\"") + 4;
  const std::vector<double> points = pathNumbers(svg.substr(from, svg.find('"', from) - from));
  EXPECT_GT(points.size() / 2, 1000u);
  EXPECT_LT(points.size() / 2, 1400u);
  EXPECT_LT(svg.size(), 40000u);
}

TEST(Svg, AnInvalidSceneShowsItsCrossingEdgesAtTheirPixels) {
  ROADLOOP_NEED_PYTHON();
  const scene::Scene s =
      scene::loadScene(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/figure_eight.json");
  const scene::Derived derived = scene::derive(s, 3);
  ASSERT_FALSE(derived.validation.valid);
  const DrawList list = render::buildDrawList(s, derived);
  const render::Camera cam = render::Camera::fit(render::sceneBounds(s), 640, 480);
  const Json doc = parseSvg(render::drawListToSvg(list, cam, 640, 480));
  std::vector<const render::Polyline*> red;
  for (const render::Polyline& p : list.polylines)
    if (p.part == Part::Problem) red.push_back(&p);
  const auto lines = elements(doc, "line", "problems");
  ASSERT_FALSE(red.empty());
  ASSERT_EQ(lines.size(), red.size());
  for (std::size_t i = 0; i < red.size(); ++i) {
    const glm::dvec2 a = cam.toPixel(glm::dvec2(red[i]->points.front()), 640, 480);
    EXPECT_NEAR(number(lines[i], "x1"), a.x, 0.006);
    EXPECT_NEAR(number(lines[i], "y1"), a.y, 0.006);
    EXPECT_EQ(attr(lines[i], "stroke"), "#e0201a");
  }
  EXPECT_FALSE(elements(doc, "circle", "problems-markers").empty());
}

/// The closed loops of a path's d ("M x y x y ... Z" each), in pixels.
std::vector<std::vector<glm::dvec2>> pathLoops(const std::string& d) {
  std::vector<std::vector<glm::dvec2>> loops;
  std::size_t at = 0;
  while ((at = d.find('M', at)) != std::string::npos) {
    const std::size_t end = d.find('Z', at);
    const std::vector<double> v = pathNumbers(d.substr(at + 1, end - at - 1));
    auto& loop = loops.emplace_back();
    for (std::size_t i = 0; i + 1 < v.size(); i += 2) loop.push_back({v[i], v[i + 1]});
    at = end;
  }
  return loops;
}

int winding(const std::vector<std::vector<glm::dvec2>>& loops, glm::dvec2 p) {
  int w = 0;
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const glm::dvec2 a = loop[i], b = loop[(i + 1) % loop.size()];
      const double side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
      if (a.y <= p.y && b.y > p.y && side > 0) ++w;
      if (a.y > p.y && b.y <= p.y && side < 0) --w;
    }
  return w;
}

bool inTriangle(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
  const auto side = [&](glm::dvec2 u, glm::dvec2 v) {
    return (v.x - u.x) * (p.y - u.y) - (p.x - u.x) * (v.y - u.y);
  };
  const double s0 = side(a, b), s1 = side(b, c), s2 = side(c, a);
  return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
}

double distanceToSegment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double t =
      glm::dot(ab, ab) > 0 ? std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

// The fill is written as the outline of its triangles: filled by the nonzero rule it covers
// exactly what the triangles cover, with far fewer points than their corners.
TEST(Svg, TheFillsOutlineCoversExactlyItsTriangles) {
  constexpr int kW = 400, kH = 300;
  for (const char* name : {"oval.json", "ring_road.json", "figure_eight.json", "plaza.geojson"}) {
    const scene::Scene s = scene::loadScene(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/" + name);
    const DrawList list = render::buildDrawList(s, scene::derive(s, 2));
    if (list.triangles.empty()) continue;
    const render::Camera cam = render::Camera::fit(render::sceneBounds(s), kW, kH);
    const std::string svg = render::drawListToSvg(list, cam, kW, kH);
    const std::size_t from = svg.find(" d=\"", svg.find("<g id=\"road\"")) + 4;
    const auto loops = pathLoops(svg.substr(from, svg.find('"', from) - from));
    std::size_t points = 0;
    for (const auto& loop : loops) points += loop.size();
    std::vector<glm::vec2> corners;
    for (std::size_t t = 0; t < list.triangles[0].triangleCount(); ++t)
      if (const auto c = list.triangles[0].triangle(t))
        corners.insert(corners.end(), c->begin(), c->end());
    EXPECT_LT(points, corners.size()) << name;
    if (std::string(name) != "figure_eight.json") {
      std::size_t vertices = 0;
      for (const auto& ring : s.road.rings) vertices += ring.size();
      EXPECT_EQ(points, vertices) << name << ": the outline of a filled polygon is its rings";
      EXPECT_EQ(loops.size(), s.road.rings.size()) << name;
    }
    std::vector<glm::dvec2> pixels;
    for (const glm::vec2& c : corners) pixels.push_back(cam.toPixel(glm::dvec2(c), kW, kH));
    int inside = 0;
    for (double y = 0.37; y < kH; y += 3.1) {
      for (double x = 0.29; x < kW; x += 3.3) {
        const glm::dvec2 p{x, y};
        bool nearEdge = false;
        for (const auto& loop : loops)
          for (std::size_t i = 0; i < loop.size() && !nearEdge; ++i)
            nearEdge = distanceToSegment(p, loop[i], loop[(i + 1) % loop.size()]) < 0.02;
        if (nearEdge) continue;
        bool covered = false;
        for (std::size_t i = 0; i + 2 < pixels.size() && !covered; i += 3)
          covered = inTriangle(p, pixels[i], pixels[i + 1], pixels[i + 2]);
        inside += covered;
        EXPECT_EQ(winding(loops, p) != 0, covered) << name << " at " << x << ", " << y;
      }
    }
    EXPECT_GT(inside, 100) << name;
  }
}

// Triangles of either orientation, sharing edges or not, degenerate or not.
TEST(Svg, OutlinesTakeTrianglesOfEitherTurn) {
  DrawList list;
  render::TriangleBatch square;
  // The square [0, 10]^2 as two triangles, one clockwise; a zero-area one on its diagonal.
  square.vertices = {{0, 0},   {10, 0}, {10, 10}, {0, 0},  {0, 10},
                     {10, 10}, {0, 0},  {5, 5},   {10, 10}};
  list.triangles.push_back(square);
  render::Camera cam;
  cam.centre = {5, 5};
  cam.unitsPerPixel = 0.1;
  const std::string svg = render::drawListToSvg(list, cam, 200, 200);
  const std::size_t from = svg.find(" d=\"") + 4;
  const auto loops = pathLoops(svg.substr(from, svg.find('"', from) - from));
  ASSERT_EQ(loops.size(), 1u) << svg;
  ASSERT_EQ(loops[0].size(), 4u);
  EXPECT_EQ(std::abs(winding(loops, {100, 100})), 1);
  EXPECT_EQ(winding(loops, {160, 100}), 0);
}

}  // namespace
