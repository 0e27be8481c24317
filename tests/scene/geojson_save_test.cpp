// GeoJSON stays GeoJSON (SPEC section 2): a scene read from GeoJSON saves as the same kind of
// object with its other members kept, the edited road as its Polygon (closing points
// repeated), bbox recomputed, and cars, settings and corners in the `roadloop` member; it
// reads back equal, and shapely reads the file too. convert (SaveFormat::SceneV1) still writes
// scene v1.

#include "roadloop/scene/document.hpp"
#include "roadloop/scene/io.hpp"

#include "support/files.hpp"
#include "support/scenes.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace roadloop::scene {
namespace {

using roadloop::test::dataPath;
using roadloop::test::geo;
using roadloop::test::readFile;
using roadloop::test::TempDir;
using roadloop::test::writeFile;

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A Feature as a GIS tool writes it: id, properties, a bbox, a foreign member of its own, the
// Polygon with a member of its own, and the roadloop member with a car, settings, corners and
// a key roadloop does not know.
const std::string kFeature = R"({
  "type": "Feature",
  "id": "road-17",
  "bbox": [0, 0, 100, 100],
  "properties": {"name": "ring", "lanes": 2, "speed_limit": 50.0, "tags": [1, "a", null]},
  "geometry": {
    "type": "Polygon",
    "crs_note": "EPSG:3857",
    "coordinates": [
      [[0, 0], [100, 0], [100, 100], [0, 100], [0, 0]],
      [[25, 25, 3], [25, 75, 3], [75, 75, 3], [75, 25, 3], [25, 25, 3]]
    ]
  },
  "source": {"tool": "qgis"},
  "roadloop": {
    "cars": [{"name": "red", "keyframes": [
      {"position": [10, 10], "heading_deg": 0, "speed": 2, "mode": "bezier", "duration": 2},
      {"position": [90, 10], "heading_deg": 90, "speed": 2, "mode": "linear", "duration": 2}]}],
    "settings": {"cars_shown": 1, "preview_level": 2},
    "corners": [{"ring": 0, "vertex": 2, "sharpness": 10}],
    "note": "kept"
  }
})";

TEST(GeoJsonSave, FeatureReadsItsRoadloopMember) {
  const Scene s = geo(kFeature);
  ASSERT_EQ(s.road.rings.size(), 2u);
  EXPECT_EQ(s.road.rings[1].size(), 4u);
  ASSERT_EQ(s.cars.size(), 1u);
  EXPECT_EQ(s.cars[0].name, "red");
  EXPECT_EQ(s.cars[0].track.keyframes.size(), 2u);
  EXPECT_EQ(s.cars[0].track.keyframes[0].mode, anim::Mode::Bezier);
  ASSERT_TRUE(s.settings);
  EXPECT_EQ(s.settings->carsShown, 1);
  EXPECT_EQ(s.settings->previewLevel, 2);
  EXPECT_EQ(s.road.corners, (std::vector<geometry::Corner>{{0, 2, 10.0}}));
  EXPECT_TRUE(s.roadExtra.empty());
  ASSERT_TRUE(s.geojson);
  EXPECT_EQ(s.geojson->kind, GeoJsonSource::Kind::Feature);
  EXPECT_EQ(s.geojson->roadloop.at("note"), "kept");
}

TEST(GeoJsonSave, FeatureKeepsEveryMemberInOrderAndRecomputesTheBox) {
  Scene s = geo(kFeature);
  s.road.rings[0][2] = {140.0, 120.0};  // an edit: the box must follow it
  s.cars[0].track.keyframes[1].speed = 3.5;
  const std::string text = serializeGeoJson(s);
  const Json out = Json::parse(text);
  const Json in = Json::parse(kFeature);

  // Members in their order; the roadloop member is written last.
  std::vector<std::string> keysIn, keysOut;
  for (const auto& item : in.items()) keysIn.push_back(item.key());
  for (const auto& item : out.items()) keysOut.push_back(item.key());
  EXPECT_EQ(keysOut, keysIn);
  EXPECT_EQ(keysOut.back(), "roadloop");
  EXPECT_EQ(out["type"], "Feature");
  EXPECT_EQ(out["id"], "road-17");
  EXPECT_EQ(out["properties"], in["properties"]);
  EXPECT_TRUE(out["properties"]["speed_limit"].is_number_float());
  EXPECT_EQ(out["source"], in["source"]);
  EXPECT_EQ(out["bbox"], Json::parse("[0, 0, 140, 120]"));
  EXPECT_EQ(out["geometry"]["type"], "Polygon");
  EXPECT_EQ(out["geometry"]["crs_note"], "EPSG:3857");
  // Each ring closed again: the first position repeated at the end.
  const Json& rings = out["geometry"]["coordinates"];
  ASSERT_EQ(rings.size(), 2u);
  EXPECT_EQ(rings[0], Json::parse("[[0, 0], [100, 0], [140, 120], [0, 100], [0, 0]]"));
  EXPECT_EQ(rings[1].size(), 5u);
  EXPECT_EQ(rings[1].front(), rings[1].back());
  EXPECT_EQ(out["roadloop"]["cars"][0]["keyframes"][1]["speed"], 3.5);
  EXPECT_EQ(out["roadloop"]["settings"]["preview_level"], 2);
  EXPECT_EQ(out["roadloop"]["corners"], in["roadloop"]["corners"]);
  EXPECT_EQ(out["roadloop"]["note"], "kept");

  const Scene back = geo(text);
  EXPECT_EQ(back, s);
  EXPECT_EQ(serializeGeoJson(back), text);
}

TEST(GeoJsonSave, UnchangedGisFileSavesAsTheSameJson) {
  // No roadloop member and nothing to put in one: the file stays plain GeoJSON, equal as JSON
  // (the box was right, no third coordinates).
  const std::string text = R"({"type": "Feature", "properties": null, "id": 7,
    "geometry": {"type": "Polygon", "bbox": [-1, -2, 3, 4],
                 "coordinates": [[[-1, -2], [3, -2], [3, 4], [-1, -2]]]}})";
  const std::string saved = serializeGeoJson(geo(text));
  EXPECT_EQ(Json::parse(saved), Json::parse(text)) << saved;
  EXPECT_EQ(saved.find("roadloop"), std::string::npos);
}

TEST(GeoJsonSave, BarePolygonCarriesTheRoadloopMemberWhenItHasCars) {
  Scene s = geo(R"({"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 0]]]})");
  EXPECT_EQ(s.geojson->kind, GeoJsonSource::Kind::Polygon);
  EXPECT_EQ(Json::parse(serializeGeoJson(s)).size(), 2u);  // type, coordinates
  Car car;
  car.track.keyframes = {{{1, 1}, 0, 1, anim::Mode::Linear, 1},
                         {{9, 1}, 0, 1, anim::Mode::Linear, 1}};
  s.cars.push_back(car);
  const std::string text = serializeGeoJson(s);
  const Json out = Json::parse(text);
  EXPECT_EQ(out["type"], "Polygon");
  EXPECT_EQ(out["roadloop"]["cars"].size(), 1u);
  EXPECT_EQ(geo(text), s);
}

TEST(GeoJsonSave, OneFeatureCollectionStaysACollection) {
  const std::string text = R"({"type": "FeatureCollection", "name": "roads",
    "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}},
    "bbox": [9, 9, 9, 9],
    "features": [{"type": "Feature", "properties": {"k": "v"}, "bbox": [0, 0, 0, 0],
      "geometry": {"type": "Polygon", "coordinates": [[[1, 2], [5, 2], [5, 6], [1, 2]]]},
      "roadloop": {"settings": {"cars_shown": 0}}}]})";
  Scene s = geo(text);
  EXPECT_EQ(s.geojson->kind, GeoJsonSource::Kind::FeatureCollection);
  EXPECT_EQ(s.settings->carsShown, 0);
  const Json out = Json::parse(serializeGeoJson(s));
  EXPECT_EQ(out["type"], "FeatureCollection");
  EXPECT_EQ(out["name"], "roads");
  EXPECT_EQ(out["crs"]["properties"]["name"], "urn:ogc:def:crs:OGC:1.3:CRS84");
  EXPECT_EQ(out["bbox"], Json::parse("[1, 2, 5, 6]"));
  ASSERT_EQ(out["features"].size(), 1u);
  const Json& f = out["features"][0];
  EXPECT_EQ(f["type"], "Feature");
  EXPECT_EQ(f["properties"]["k"], "v");
  EXPECT_EQ(f["bbox"], Json::parse("[1, 2, 5, 6]"));
  EXPECT_EQ(f["roadloop"]["settings"]["cars_shown"], 0);
  EXPECT_EQ(geo(serializeGeoJson(s)), s);
}

// A road with no points has no box to write, so a bbox read with one is not kept: its saved
// file reads back to the same scene (the scene reader fuzzer found a Feature with a bbox and
// "coordinates": [] that did not). Both readers: "type" first (one pass) and last (two).
TEST(GeoJsonSave, ARoadWithNoPointsKeepsNoBox) {
  for (const std::string coordinates : {"[]", "[[]]", "[[], []]"}) {
    for (const bool typeFirst : {true, false}) {
      const std::string polygon =
          typeFirst
              ? R"({"type": "Polygon", "bbox": [0, 0, 1, 1], "coordinates": )" + coordinates + "}"
              : R"({"bbox": [0, 0, 1, 1], "coordinates": )" + coordinates +
                    R"(, "type": "Polygon"})";
      const std::string feature = R"({"type": "Feature", "properties": {"a": [0]},
        "bbox": [0, 0, 1, 1], "geometry": )" +
                                  polygon + "}";
      const std::string collection = R"({"type": "FeatureCollection", "bbox": [2, 2, 3, 3],
        "features": [)" + feature + "]}";
      for (const std::string* text : {&polygon, &feature, &collection}) {
        SCOPED_TRACE(*text);
        const Scene s = geo(*text);
        const std::string saved = serializeGeoJson(s);
        EXPECT_EQ(saved.find("bbox"), std::string::npos) << saved;
        const Scene again = geo(saved);
        EXPECT_EQ(again, s);
        EXPECT_EQ(serializeGeoJson(again), saved);
        // The members around the box are kept, in order.
        const Json out = Json::parse(saved);
        if (text == &feature) {
          EXPECT_EQ(out["properties"].dump(), R"({"a":[0]})");
        }
        if (text == &collection) {
          EXPECT_EQ(out["features"][0]["properties"].dump(), R"({"a":[0]})");
        }
      }
    }
  }
}

TEST(GeoJsonSave, ErrorsInTheRoadloopMemberNameTheirPath) {
  const auto error = [](const std::string& text) {
    try {
      geo(text);
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string polygon =
      R"("geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]})";
  EXPECT_NE(error(R"({"type": "Feature", )" + polygon + R"(, "roadloop": {"cars": [{"keyframes": [
      {"position": [0, 0], "speed": -1}, {"position": [1, 1]}]}]}})")
                .find("roadloop.cars[0].keyframes[0].speed: speed must be >= 0"),
            std::string::npos);
  EXPECT_NE(error(R"({"type": "FeatureCollection", "features": [{"type": "Feature", )" + polygon +
                  R"(, "roadloop": {"settings": {"preview_level": 9}}}]})")
                .find("features[0].roadloop.settings.preview_level: preview_level must be"),
            std::string::npos);
  EXPECT_NE(error(R"({"type": "Feature", )" + polygon + R"(, "roadloop": [1]})")
                .find("roadloop: expected the roadloop member"),
            std::string::npos);
}

TEST(GeoJsonSave, SavingKeepsEachFilesFormat) {
  TempDir tmp;
  const std::string path = tmp.path("road.geojson");
  writeFile(path, kFeature);
  Document doc = Document::load(path);
  ASSERT_TRUE(doc.moveVertex(0, 1, {120.0, -10.0}));
  ASSERT_TRUE(doc.setPreviewLevel(4));
  doc.save();
  const std::string saved = readFile(path);
  const Json out = Json::parse(saved);
  EXPECT_EQ(out["type"], "Feature");
  EXPECT_EQ(out["geometry"]["coordinates"][0][1], Json::parse("[120, -10]"));
  EXPECT_EQ(out["roadloop"]["settings"]["preview_level"], 4);
  // `l` reads back what `s` wrote.
  doc.reload();
  EXPECT_EQ(doc.scene().road.rings[0][1], glm::dvec2(120.0, -10.0));
  EXPECT_EQ(previewLevel(doc.scene()), 4);
  EXPECT_EQ(loadScene(path), doc.scene());

  // A scene v1 file stays scene v1; a scene saved under a .geojson name is GeoJSON (a Feature)
  // so that it reads back; convert's SceneV1 writes scene v1 whatever the input was.
  const Scene v1 = loadScene(dataPath("full_scene.json"));
  saveScene(v1, tmp.path("copy.json"));
  EXPECT_EQ(Json::parse(readFile(tmp.path("copy.json")))["format"], "roadloop-scene");
  saveScene(v1, tmp.path("copy.geojson"));
  const Json asGeo = Json::parse(readFile(tmp.path("copy.geojson")));
  EXPECT_EQ(asGeo["type"], "Feature");
  const Scene geoBack = loadScene(tmp.path("copy.geojson"));
  EXPECT_EQ(geoBack.road, v1.road);
  EXPECT_EQ(geoBack.cars, v1.cars);
  EXPECT_EQ(geoBack.settings, v1.settings);

  const Scene fromGeo = loadScene(path);
  saveScene(fromGeo, tmp.path("converted.json"), SaveFormat::SceneV1);
  const Scene converted = loadScene(tmp.path("converted.json"));
  EXPECT_FALSE(converted.geojson);
  EXPECT_EQ(converted.road, fromGeo.road);
  EXPECT_EQ(converted.cars, fromGeo.cars);
  EXPECT_EQ(converted.settings, fromGeo.settings);
  EXPECT_FALSE(fromGeo.road.corners.empty());  // road.corners, compared with the road above
  EXPECT_EQ(formatFor("-", fromGeo), SaveFormat::GeoJson);
  EXPECT_EQ(formatFor("-", v1), SaveFormat::SceneV1);
  EXPECT_EQ(formatFor("x.GEOJSON", v1), SaveFormat::GeoJson);
  EXPECT_EQ(formatFor("x.json", fromGeo), SaveFormat::SceneV1);
}

// An independent reader: shapely (GEOS) opens the saved file as a polygon with its hole.
TEST(GeoJsonSave, ShapelyReadsTheSavedFile) {
  if (std::system("/usr/bin/python3 -c 'import shapely' 2>/dev/null") != 0) {
    FAIL() << "python3-shapely is needed (scripts/install-deps.sh installs it)";
  }
  TempDir tmp;
  const std::string path = tmp.path("road.geojson");
  Scene s = geo(kFeature);
  s.road.rings[0][2] = {140.0, 120.0};
  saveScene(s, path);
  const std::string command =
      "/usr/bin/python3 -c 'import json, sys, shapely.geometry as g; "
      "f = json.load(open(sys.argv[1])); p = g.shape(f[\"geometry\"]); "
      "print(p.geom_type, len(p.interiors), p.is_valid, repr(p.area), f[\"id\"])' " +
      path;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[256] = {};
  const std::string out = std::fgets(buffer, sizeof buffer, pipe) ? buffer : "";
  EXPECT_EQ(::pclose(pipe), 0);
  // Loop (0,0) (100,0) (140,120) (0,100): shoelace 13000; the hole 50 x 50.
  EXPECT_EQ(out, "Polygon 1 True 10500.0 road-17\n");
}

}  // namespace
}  // namespace roadloop::scene
