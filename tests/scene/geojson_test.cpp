// GeoJSON input: Polygon, Feature and one-feature FeatureCollection become a road; every
// other geometry is refused naming its type and path; the same hardened JSON reader applies.

#include "roadloop/scene/io.hpp"

#include "support/files.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace roadloop::scene {
namespace {

using roadloop::test::dataPath;
using roadloop::test::geo;
using roadloop::test::readFile;

FileError geoError(std::string_view text) {
  try {
    parseScene(text, "t.geojson", InputFormat::GeoJson);
  } catch (const FileError& e) {
    return e;
  }
  ADD_FAILURE() << "no FileError for: " << text;
  return FileError(FileError::Kind::Parse, "", 0, 0, "", "no error");
}

const geometry::Ring kSquare = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};

TEST(GeoJson, PolygonDropsTheClosingPoint) {
  const Scene s = loadScene(dataPath("polygon.geojson"));
  ASSERT_EQ(s.road.rings.size(), 1u);
  EXPECT_EQ(s.road.rings[0], kSquare);
  EXPECT_TRUE(s.cars.empty());
  EXPECT_FALSE(s.settings);
}

TEST(GeoJson, FeatureWithHoleInAnyKeyOrder) {
  const Scene s = loadScene(dataPath("feature_with_hole.geojson"));
  ASSERT_EQ(s.road.rings.size(), 2u);
  EXPECT_EQ(s.road.rings[0], (geometry::Ring{{0, 0}, {100, 0}, {100, 100}, {0, 100}}));
  EXPECT_EQ(s.road.rings[1], (geometry::Ring{{25, 25}, {25, 75}, {75, 75}, {75, 25}}));
  // GeoJSON members other than the geometry are not scene data: they are kept with the source.
  EXPECT_TRUE(s.extra.empty());
  ASSERT_TRUE(s.geojson);
  EXPECT_EQ(s.geojson->kind, GeoJsonSource::Kind::Feature);
}

TEST(GeoJson, CollectionOfOneFeatureWith3dCoordinates) {
  const Scene s = loadScene(dataPath("collection.geojson"));
  ASSERT_EQ(s.road.rings.size(), 1u);
  EXPECT_EQ(s.road.rings[0], (geometry::Ring{{1, 2}, {5, 2}, {5, 6}}));
}

TEST(GeoJson, UnclosedRingIsTakenAsItIs) {
  const Scene s =
      geo(R"({"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10]]]})");
  EXPECT_EQ(s.road.rings.at(0), kSquare);
  // Closed only in the third coordinate: still closed (z is ignored).
  const Scene z = geo(
      R"({"type": "Polygon", "coordinates": [[[0, 0, 1], [10, 0], [10, 10], [0, 10], [0, 0, 2]]]})");
  EXPECT_EQ(z.road.rings.at(0), kSquare);
}

TEST(GeoJson, ConvertedRoadSavesAsAScene) {
  Scene s = loadScene(dataPath("feature_with_hole.geojson"));
  const Scene back = parseScene(serializeScene(s), "t.json", InputFormat::Scene);
  ASSERT_TRUE(s.geojson);
  s.geojson.reset();  // scene v1 has no GeoJSON wrapper
  EXPECT_EQ(back, s);
}

TEST(GeoJson, ExtensionIsCaseInsensitive) {
  char pattern[] = "/tmp/roadloop-geojson-test-XXXXXX";
  ASSERT_NE(::mkdtemp(pattern), nullptr);
  const std::string dir = pattern;
  const std::string path = dir + "/Road.GeoJSON";
  std::filesystem::copy_file(dataPath("polygon.geojson"), path);
  const Scene s = loadScene(path);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(s.road.rings.at(0), kSquare);
}

TEST(GeoJson, DetectionForStandardInput) {
  const std::string polygon = R"({"coordinates": [[[0, 0], [1, 0], [1, 1]]], "type": "Polygon"})";
  EXPECT_EQ(parseScene(polygon, "<stdin>", InputFormat::Detect).road.rings.at(0).size(), 3u);
  const Scene s = parseScene(
      R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [[0, 0], [1, 0], [1, 1]]}})",
      "<stdin>", InputFormat::Detect);
  EXPECT_EQ(s.road.rings.at(0).size(), 3u);
}

struct RefusedCase {
  const char* name;
  std::string text;
  std::string token;
  std::string path;
  std::string message;
};

std::ostream& operator<<(std::ostream& out, const RefusedCase& c) {
  return out << c.name;
}

const std::vector<RefusedCase> kRefused = {
    {"MultiPolygon", "", "\"MultiPolygon\"", "geometry.type",
     "\"MultiPolygon\" is not supported; expected a Polygon"},
    {"LineString", "", "\"LineString\"", "type", "\"LineString\" is not supported"},
    {"Point", R"({"type": "Point", "coordinates": [0, 0]})", "\"Point\"", "type",
     "expected a Polygon, or a Feature holding one"},
    {"GeometryCollection", R"({"type": "Feature", "geometry": {"type": "GeometryCollection"}})",
     "\"GeometryCollection\"", "geometry.type", "not supported"},
    {"FeatureInFeature",
     R"({"type": "Feature", "geometry": {"type": "Feature", "geometry": null}})",
     "\"Feature\", \"geometry\": null", "geometry.type", "expected a Polygon"},
    {"NullGeometry", R"({"type": "Feature", "properties": {}, "geometry": null})", "null}",
     "geometry", "no geometry"},
    {"MissingType", R"({"coordinates": []})", "{", "type", "required key is missing"},
    {"SceneReadAsGeoJson", R"({"format": "roadloop-scene", "version": 1, "road": {"loop": []}})",
     "{", "type", "required key is missing"},
    {"TypeNotString", R"({"type": 5})", "5", "type", "expected a GeoJSON type name"},
    {"MissingCoordinates", R"({"type": "Polygon"})", "{", "coordinates", "required key is missing"},
    {"EmptyCollection", R"({"type": "FeatureCollection", "features": []})", "[]", "features",
     "exactly one Polygon feature, got 0"},
    {"TwoFeatures",
     R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": null}, {}]})",
     "[{", "features", "got 2 features"},
    {"PolygonInCollection",
     R"({"type": "FeatureCollection", "features": [{"type": "Polygon", "coordinates": []}]})",
     "\"Polygon\"", "features[0].type", "expected a Feature holding a Polygon"},
    {"MultiPolygonInCollection",
     R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": []}}]})",
     "\"MultiPolygon\"", "features[0].geometry.type", "\"MultiPolygon\" is not supported"},
    {"PositionWithOneNumber", R"({"type": "Polygon", "coordinates": [[[0, 0], [1]]]})", "[1]",
     "coordinates[0][1]", "at least 2 numbers"},
    {"RingNotArray", R"({"type": "Polygon", "coordinates": [5]})", "5]", "coordinates[0]",
     "expected a linear ring"},
    {"AltitudeNotNumber", R"({"type": "Polygon", "coordinates": [[[0, 0, "high"]]]})", "\"high\"",
     "coordinates[0][0][2]", "expected a number, got a string"},
    {"CoordinateTooLarge", R"({"type": "Polygon", "coordinates": [[[0, 2e15]]]})", "2e15",
     "coordinates[0][0][1]", "magnitude above 1e15"},
    {"Overflow", R"({"type": "Polygon", "coordinates": [[[0, 1e400]]]})", "1e400",
     "coordinates[0][0][1]", "number out of range"},
    {"DuplicateType", R"({"type": "Polygon", "type": "Polygon", "coordinates": []})",
     "\"type\": \"Polygon\", \"coordinates", "type", "duplicate key"},
    {"NaNInProperties", R"({"type": "Polygon", "properties": {"x": NaN}, "coordinates": []})",
     "NaN", "properties.x", "NaN and Infinity"},
    {"RootArray", "[]", "[", "(root)", "expected a GeoJSON object, got an array"},
    {"Truncated", R"({"type": "Polygon", "coordinates": [[[0, 0])", "", "coordinates[0]",
     "unexpected end of input"},
};

class GeoJsonRefused : public ::testing::TestWithParam<RefusedCase> {};

TEST_P(GeoJsonRefused, NamesTypeAndPath) {
  RefusedCase c = GetParam();
  if (c.text.empty()) {
    c.text = readFile(dataPath(c.name == std::string("MultiPolygon") ? "multipolygon.geojson"
                                                                     : "linestring.geojson"));
  }
  const std::size_t offset = c.token.empty() ? c.text.size() : c.text.find(c.token);
  ASSERT_NE(offset, std::string::npos);
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (c.text[i] == '\n') {
      line++;
      column = 1;
    } else {
      column++;
    }
  }
  const FileError e = geoError(c.text);
  EXPECT_EQ(e.line(), line) << e.what();
  EXPECT_EQ(e.column(), column) << e.what();
  EXPECT_EQ(e.path(), c.path) << e.what();
  EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
}

INSTANTIATE_TEST_SUITE_P(GeoJson, GeoJsonRefused, ::testing::ValuesIn(kRefused),
                         [](const ::testing::TestParamInfo<RefusedCase>& param) {
                           return std::string(param.param.name);
                         });

TEST(GeoJson, RefusedFileNamesTheFile) {
  try {
    loadScene(dataPath("multipolygon.geojson"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              dataPath("multipolygon.geojson") +
                  ":5:13: geometry.type: \"MultiPolygon\" is not supported; expected a Polygon");
  }
}

}  // namespace
}  // namespace roadloop::scene
