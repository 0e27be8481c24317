// Corners in scene files (SPEC sections 2 and 7): road.corners in scene v1 and the roadloop
// member of GeoJSON become typed, sorted corners; every defect is one line with its path and
// LINE:COL; the writers write them back so that a saved scene reads back equal.

#include "roadloop/scene/io.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

using geometry::Corner;

std::string sceneWith(const std::string& corners, const std::string& holes = "") {
  return R"({"format": "roadloop-scene", "version": 1, "road": {
  "loop": [[0, 0], [10, 0], [10, 10], [0, 10]],)" +
         (holes.empty() ? "" : "\n  \"holes\": " + holes + ",") + "\n  \"corners\": " + corners +
         "}, \"cars\": []}";
}

std::string errorOf(const std::string& text, InputFormat format = InputFormat::Scene) {
  try {
    parseScene(text, "t.json", format);
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CornersIo, ReadsTypedSortedCorners) {
  const Scene s = parseScene(
      sceneWith(
          R"([{"sharpness": 2.5, "vertex": 3, "ring": 0}, {"ring": 1, "vertex": 0, "sharpness": 10},
  {"ring": 0, "vertex": 1, "sharpness": 0}])",
          R"([[[4, 4], [6, 4], [5, 6]]])"),
      "t.json", InputFormat::Scene);
  EXPECT_EQ(s.road.corners, (std::vector<Corner>{{0, 1, 0.0}, {0, 3, 2.5}, {1, 0, 10.0}}));
  EXPECT_TRUE(s.roadExtra.empty());
  EXPECT_EQ(geometry::cornersProblem(s.road), "");
  // Written back in order, and read back equal, in scene v1 and in GeoJSON.
  const std::string text = serializeScene(s);
  EXPECT_NE(text.find(R"("corners": [
      {"ring": 0, "vertex": 1, "sharpness": 0},
      {"ring": 0, "vertex": 3, "sharpness": 2.5},
      {"ring": 1, "vertex": 0, "sharpness": 10}
    ])"),
            std::string::npos)
      << text;
  EXPECT_EQ(parseScene(text, "t.json", InputFormat::Scene), s);
  const Scene geo = parseScene(serializeGeoJson(s), "t.geojson", InputFormat::GeoJson);
  EXPECT_EQ(geo.road, s.road);
  EXPECT_EQ(parseScene(serializeGeoJson(geo), "t.geojson", InputFormat::GeoJson), geo);
  // No corners, no key.
  Scene plain = s;
  plain.road.corners.clear();
  EXPECT_EQ(serializeScene(plain).find("corners"), std::string::npos);
  EXPECT_EQ(serializeGeoJson(plain).find("corners"), std::string::npos);
}

TEST(CornersIo, EveryDefectIsOneLineWithItsPlace) {
  struct Case {
    std::string corners, holes, want;
  };
  const std::vector<Case> cases = {
      {R"([{"ring": 0, "vertex": 17, "sharpness": 1}])", "",
       "t.json:3:37: road.corners[0].vertex: no vertex 17 in ring 0 (it has 4)"},
      {R"([{"ring": 0, "vertex": 1, "sharpness": 1}, {"ring": 2, "vertex": 0, "sharpness": 1}])",
       R"([[[4, 4], [6, 4], [5, 6]]])",
       "t.json:4:66: road.corners[1].ring: no ring 2 (the road has the loop, ring 0, and 1 hole)"},
      {R"([{"ring": 0, "vertex": 1, "sharpness": 10.5}])", "",
       "t.json:3:53: road.corners[0].sharpness: sharpness must be a number from 0 to 10, got 10.5"},
      {R"([{"ring": 0, "vertex": 1, "sharpness": -0.1}])", "",
       "t.json:3:53: road.corners[0].sharpness: sharpness must be a number from 0 to 10, got -0.1"},
      {R"([{"ring": 0, "vertex": 1, "sharpness": "10"}])", "",
       "road.corners[0].sharpness: expected a number from 0 to 10"},
      {R"([{"ring": 0, "vertex": 1.5, "sharpness": 1}])", "",
       "road.corners[0].vertex: expected an integer >= 0, got 1.5 (not an integer)"},
      {R"([{"ring": -1, "vertex": 1, "sharpness": 1}])", "",
       "road.corners[0].ring: ring must be an integer >= 0, got -1"},
      {R"([{"ring": 0, "sharpness": 1}])", "", "road.corners[0].vertex: required key is missing"},
      {R"([{"ring": 0, "vertex": 1}])", "",
       "road.corners[0].sharpness: required key is missing (0 to 10)"},
      {R"([{"ring": 0, "vertex": 1, "sharpness": 1, "note": "x"}])", "",
       "road.corners[0].note: unknown key \"note\" in a corner"},
      {R"([{"ring": 0, "vertex": 2, "sharpness": 1}, {"ring": 0, "vertex": 1, "sharpness": 1}, {"ring": 0, "vertex": 2, "sharpness": 3}])",
       "",
       "road.corners[2]: a second corner for vertex 2 of ring 0 (the first is road.corners[0])"},
      {R"({"ring": 0})", "", "road.corners: expected an array of corners"},
      {R"([7])", "", "road.corners[0]: expected a corner"},
      {R"([{"ring": 0, "vertex": 99999999999999999999999, "sharpness": 1}])", "",
       "road.corners[0].vertex: no vertex"},
  };
  for (const Case& c : cases) {
    const std::string got = errorOf(sceneWith(c.corners, c.holes));
    EXPECT_NE(got.find(c.want), std::string::npos) << "got: " << got << "\nwant: " << c.want;
    EXPECT_EQ(got.find('\n'), std::string::npos) << got;
    EXPECT_EQ(got.rfind("t.json:", 0), 0u) << got;  // FILE:LINE:COL first
  }
}

TEST(CornersIo, GeoJsonRoadloopMemberCarriesThem) {
  const std::string feature = R"({"type": "Feature", "properties": {},
  "roadloop": {"corners": [{"ring": 0, "vertex": 2, "sharpness": 10}, {"ring": 0, "vertex": 0, "sharpness": 3}]},
  "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]}})";
  const Scene s = parseScene(feature, "t.geojson", InputFormat::GeoJson);
  EXPECT_EQ(s.road.corners, (std::vector<Corner>{{0, 0, 3.0}, {0, 2, 10.0}}));
  EXPECT_EQ(parseScene(serializeGeoJson(s), "t.geojson", InputFormat::GeoJson), s);
  // Scene v1 from GeoJSON keeps them as road.corners.
  EXPECT_EQ(parseScene(serializeScene(s), "t.json", InputFormat::Scene).road, s.road);

  std::string bad = feature;
  bad.replace(bad.find("\"vertex\": 2"), 11, "\"vertex\": 4");
  EXPECT_NE(errorOf(bad, InputFormat::GeoJson)
                .find("roadloop.corners[0].vertex: no vertex 4 in ring 0 (it has 4)"),
            std::string::npos)
      << errorOf(bad, InputFormat::GeoJson);
}

}  // namespace
}  // namespace roadloop::scene
