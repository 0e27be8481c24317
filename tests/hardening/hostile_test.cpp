// Hostile scene files fed to `roadloop validate` as a process: every one is refused with exit
// code 2 and exactly one stderr line `roadloop: FILE:LINE:COL: PATH: what`, without crash or
// hang. The 10^7-vertex road (ROADLOOP_HEAVY_TESTS=1) must load in bounded memory and time.
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <regex>
#include <string>
#include <vector>

namespace {

using roadloop::test::freshDir;
using roadloop::test::oneErrorLine;
using roadloop::test::Outcome;
using roadloop::test::roadloop;
using roadloop::test::slurp;
using roadloop::test::spit;

/// One hostile file: its name (the extension picks the reader), its bytes, and the JSON path
/// the error line must name (empty: any).
struct Hostile {
  std::string label;
  std::string file;
  std::string text;
  std::string path;
};

std::string scene(const std::string& road, const std::string& more = "") {
  return R"({"format": "roadloop-scene", "version": 1, "road": )" + road + more + "}";
}
const std::string kLoop = R"({"loop": [[0, 0], [10, 0], [10, 10], [0, 10]]})";
std::string withCars(const std::string& cars) {
  return scene(kLoop, R"(, "cars": )" + cars);
}
std::string withKeyframe(const std::string& members) {
  return withCars(R"([{"keyframes": [{"position": [0, 0])" + members +
                  R"(}, {"position": [1, 1]}]}])");
}
std::string deep(std::size_t depth, const std::string& open, const std::string& close) {
  std::string s;
  s.reserve(depth * (open.size() + close.size()));
  for (std::size_t i = 0; i < depth; ++i) s += open;
  for (std::size_t i = 0; i < depth; ++i) s += close;
  return s;
}

std::vector<Hostile> hostileFiles() {
  std::vector<Hostile> h;
  auto add = [&](std::string label, std::string file, std::string text, std::string path = "") {
    h.push_back({std::move(label), std::move(file), std::move(text), std::move(path)});
  };
  // Nesting 10^5 deep: at the root, under an unknown key, as objects, in a GeoJSON file.
  add("deep_arrays_root", "deep.json", deep(100000, "[", "]"));
  add("deep_arrays_key", "deep.json", scene(kLoop, R"(, "x": )" + deep(100000, "[", "]")), "x");
  add("deep_objects", "deep.json", scene(kLoop, R"(, "x": )" + deep(100000, R"({"a": )", "}")));
  add("deep_unclosed", "deep.json", deep(100000, "[", ""));
  add("deep_loop", "deep.json", scene(R"({"loop": )" + deep(100000, "[", "]") + "}"));
  add("deep_geojson", "deep.geojson",
      R"({"type": "Polygon", "coordinates": )" + deep(100000, "[", "]") + "}");
  // Numbers out of range, both ways, in known and unknown places.
  add("huge_coordinate", "n.json", scene(R"({"loop": [[1e400, 0], [1, 0], [1, 1]]})"),
      "road.loop[0][0]");
  add("huge_negative", "n.json", scene(R"({"loop": [[0, -1e400], [1, 0], [1, 1]]})"),
      "road.loop[0][1]");
  add("tiny_coordinate", "n.json", scene(R"({"loop": [[1e-400, 0], [1, 0], [1, 1]]})"),
      "road.loop[0][0]");
  add("huge_unknown", "n.json", scene(kLoop, R"(, "x": 1e400)"), "x");
  add("tiny_unknown", "n.json", scene(kLoop, R"(, "x": [-1e-400])"), "x[0]");
  add("huge_speed", "n.json", withKeyframe(R"(, "speed": 1e400)"), "cars[0].keyframes[0].speed");
  add("over_limit", "n.json", scene(R"({"loop": [[1.000000000000001e15, 0], [1, 0], [1, 1]]})"),
      "road.loop[0][0]");
  add("huge_version", "n.json", R"({"format": "roadloop-scene", "version": 1e400})", "version");
  add("huge_integer", "n.json",
      R"({"format": "roadloop-scene", "version": 123456789012345678901234567890})", "version");
  // NaN and Infinity, spelled several ways.
  for (const char* spelling : {"NaN", "nan", "-NaN", "+NaN", "Infinity", "-Infinity", "+Infinity",
                               "inf", "-inf", "INF", "1e999999", "-1e999999", "Inf"}) {
    add(std::string("nonfinite_") + spelling, "nan.json",
        scene(std::string(R"({"loop": [[)") + spelling + R"(, 0], [1, 0], [1, 1]]})"));
    add(std::string("nonfinite_heading_") + spelling, "nan.json",
        withKeyframe(std::string(R"(, "heading_deg": )") + spelling));
  }
  for (const char* spelling : {"0x10", ".5", "5.", "01", "+1", "1e", "1e+", "-", "--1", "1_000"})
    add(std::string("bad_number_") + spelling, "num.json",
        scene(std::string(R"({"loop": [[)") + spelling + R"(, 0], [1, 0], [1, 1]]})"));
  // Duplicate keys at every level.
  add("dup_root", "dup.json", scene(kLoop, R"(, "road": {})"), "road");
  add("dup_format", "dup.json", R"({"format": "roadloop-scene", "format": "x", "version": 1})",
      "format");
  add("dup_road", "dup.json", scene(R"({"loop": [], "loop": []})"), "road.loop");
  add("dup_car", "dup.json", withCars(R"([{"name": "a", "name": "b", "keyframes": []}])"),
      "cars[0].name");
  add("dup_keyframe", "dup.json", withKeyframe(R"(, "speed": 1, "speed": 2)"),
      "cars[0].keyframes[0].speed");
  add("dup_settings", "dup.json",
      scene(kLoop, R"(, "settings": {"cars_shown": 1, "cars_shown": 2})"), "settings.cars_shown");
  add("dup_unknown", "dup.json", scene(kLoop, R"(, "x": {"a": 1, "a": 1})"), "x.a");
  add("dup_escaped", "dup.json", scene(kLoop, R"(, "x": {"a": 1, "\u0061": 1})"), "x");
  add("dup_geojson", "dup.geojson",
      R"({"type": "Polygon", "type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]})",
      "type");
  // Invalid UTF-8 and bad escapes.
  add("utf8_ff", "u.json", scene(kLoop, ", \"x\": \"\xff\""), "x");
  add("utf8_overlong", "u.json", scene(kLoop, ", \"x\": \"\xc0\xaf\""), "x");
  add("utf8_surrogate", "u.json", scene(kLoop, ", \"x\": \"\xed\xa0\x80\""), "x");
  add("utf8_too_big", "u.json", scene(kLoop, ", \"x\": \"\xf4\x90\x80\x80\""), "x");
  add("utf8_cut", "u.json", scene(kLoop, ", \"x\": \"\xe2\x82\""), "x");
  add("utf8_in_key", "u.json", scene(kLoop, ", \"\x80\": 1"));
  add("utf8_name", "u.json", withCars("[{\"name\": \"\xc3\", \"keyframes\": []}]"));
  add("utf8_outside_string", "u.json", scene(kLoop, "\xc3\xa9"));
  add("lone_surrogate", "u.json", scene(kLoop, R"(, "x": "\ud800")"), "x");
  add("lone_low_surrogate", "u.json", scene(kLoop, R"(, "x": "\udc00x")"), "x");
  add("bad_escape", "u.json", scene(kLoop, R"(, "x": "\q")"), "x");
  add("short_escape", "u.json", scene(kLoop, R"(, "x": "\u12")"), "x");
  add("control_char", "u.json", scene(kLoop, ", \"x\": \"a\tb\""), "x");
  add("nul_byte", "u.json", scene(kLoop, std::string(", \"x\": \"a\0b\"", 12)), "x");
  // Empty, blank, BOM only, trailing garbage, two documents.
  add("empty", "empty.json", "");
  add("blank", "blank.json", " \n\t\r\n");
  add("bom_only", "bom.json", "\xef\xbb\xbf");
  add("trailing", "t.json", scene(kLoop) + " x");
  add("two_documents", "t.json", scene(kLoop) + scene(kLoop));
  add("trailing_comma", "t.json", scene(R"({"loop": [[0, 0], [1, 0], [1, 1],]})"));
  add("comment", "t.json", "// c\n" + scene(kLoop));
  add("single_quotes", "t.json", "{'format': 'roadloop-scene', 'version': 1}");
  // Wrong types at every level.
  add("root_array", "w.json", "[]", "(root)");
  add("root_string", "w.json", R"("scene")", "(root)");
  add("root_number", "w.json", "1", "(root)");
  add("root_null", "w.json", "null", "(root)");
  add("format_number", "w.json", R"({"format": 1, "version": 1})", "format");
  add("format_unknown", "w.json", R"({"format": "roadloop-scenery", "version": 1})", "format");
  add("format_missing", "w.json", R"({"version": 1, "road": {"loop": []}})");
  add("version_string", "w.json", R"({"format": "roadloop-scene", "version": "1"})", "version");
  add("version_float", "w.json", R"({"format": "roadloop-scene", "version": 1.5})", "version");
  add("version_newer", "w.json", R"({"format": "roadloop-scene", "version": 2})", "version");
  add("version_negative", "w.json", R"({"format": "roadloop-scene", "version": -1})", "version");
  add("version_missing", "w.json", R"({"format": "roadloop-scene", "road": {"loop": []}})");
  add("road_string", "w.json", scene(R"("road")"), "road");
  add("road_array", "w.json", scene("[]"), "road");
  add("loop_object", "w.json", scene(R"({"loop": {}})"), "road.loop");
  add("loop_number", "w.json", scene(R"({"loop": 3})"), "road.loop");
  add("point_string", "w.json", scene(R"({"loop": ["0, 0", [1, 0], [1, 1]]})"), "road.loop[0]");
  add("point_short", "w.json", scene(R"({"loop": [[0], [1, 0], [1, 1]]})"), "road.loop[0]");
  add("point_long", "w.json", scene(R"({"loop": [[0, 0, 0], [1, 0], [1, 1]]})"), "road.loop[0]");
  add("coordinate_string", "w.json", scene(R"({"loop": [["0", 0], [1, 0], [1, 1]]})"),
      "road.loop[0][0]");
  add("coordinate_null", "w.json", scene(R"({"loop": [[null, 0], [1, 0], [1, 1]]})"),
      "road.loop[0][0]");
  add("coordinate_bool", "w.json", scene(R"({"loop": [[0, true], [1, 0], [1, 1]]})"),
      "road.loop[0][1]");
  add("holes_object", "w.json", scene(R"({"loop": [[0, 0], [1, 0], [1, 1]], "holes": {}})"),
      "road.holes");
  add("hole_number", "w.json", scene(R"({"loop": [[0, 0], [1, 0], [1, 1]], "holes": [1]})"),
      "road.holes[0]");
  add("hole_point_string", "w.json",
      scene(R"({"loop": [[0, 0], [1, 0], [1, 1]], "holes": [["x"]]})"), "road.holes[0][0]");
  add("cars_object", "w.json", withCars("{}"), "cars");
  add("car_string", "w.json", withCars(R"(["car"])"), "cars[0]");
  add("keyframes_object", "w.json", withCars(R"([{"keyframes": {}}])"), "cars[0].keyframes");
  add("keyframes_missing", "w.json", withCars("[{}]"), "cars[0]");
  add("keyframe_number", "w.json", withCars(R"([{"keyframes": [1, 2]}])"), "cars[0].keyframes[0]");
  add("position_string", "w.json",
      withCars(R"([{"keyframes": [{"position": "here"}, {"position": [1, 1]}]}])"),
      "cars[0].keyframes[0].position");
  add("position_missing", "w.json", withCars(R"([{"keyframes": [{}, {"position": [1, 1]}]}])"),
      "cars[0].keyframes[0]");
  add("heading_string", "w.json", withKeyframe(R"(, "heading_deg": "north")"),
      "cars[0].keyframes[0].heading_deg");
  add("speed_string", "w.json", withKeyframe(R"(, "speed": "1")"), "cars[0].keyframes[0].speed");
  add("speed_negative", "w.json", withKeyframe(R"(, "speed": -1)"), "cars[0].keyframes[0].speed");
  add("mode_number", "w.json", withKeyframe(R"(, "mode": 1)"), "cars[0].keyframes[0].mode");
  add("mode_unknown", "w.json", withKeyframe(R"(, "mode": "spline")"), "cars[0].keyframes[0].mode");
  add("duration_zero", "w.json", withKeyframe(R"(, "duration": 0)"),
      "cars[0].keyframes[0].duration");
  add("duration_negative", "w.json", withKeyframe(R"(, "duration": -0.5)"),
      "cars[0].keyframes[0].duration");
  add("duration_string", "w.json", withKeyframe(R"(, "duration": "1s")"),
      "cars[0].keyframes[0].duration");
  add("closed_string", "w.json",
      withCars(R"([{"closed": "yes", "keyframes": [{"position": [0, 0]}, {"position": [1, 1]}]}])"),
      "cars[0].closed");
  add("name_number", "w.json",
      withCars(R"([{"name": 7, "keyframes": [{"position": [0, 0]}, {"position": [1, 1]}]}])"),
      "cars[0].name");
  add("color_bad", "w.json",
      withCars(R"([{"color": "red", "keyframes": [{"position": [0, 0]}, {"position": [1, 1]}]}])"),
      "cars[0].color");
  add("size_short", "w.json",
      withCars(R"([{"size": [4], "keyframes": [{"position": [0, 0]}, {"position": [1, 1]}]}])"),
      "cars[0].size");
  add("one_keyframe", "w.json", withCars(R"([{"keyframes": [{"position": [0, 0]}]}])"),
      "cars[0].keyframes");
  add("settings_array", "w.json", scene(kLoop, R"(, "settings": [])"), "settings");
  add("cars_shown_string", "w.json", scene(kLoop, R"(, "settings": {"cars_shown": "6"})"),
      "settings.cars_shown");
  add("cars_shown_float", "w.json", scene(kLoop, R"(, "settings": {"cars_shown": 1.5})"),
      "settings.cars_shown");
  add("preview_level_string", "w.json", scene(kLoop, R"(, "settings": {"preview_level": "3"})"),
      "settings.preview_level");
  // GeoJSON that is not a Polygon.
  add("geo_multipolygon", "g.geojson",
      R"({"type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 0], [1, 1], [0, 0]]]]})", "type");
  add("geo_linestring", "g.geojson", R"({"type": "LineString", "coordinates": [[0, 0], [1, 1]]})",
      "type");
  add("geo_point", "g.geojson", R"({"type": "Point", "coordinates": [0, 0]})", "type");
  add("geo_collection", "g.geojson",
      R"({"type": "GeometryCollection", "geometries": [{"type": "Polygon", "coordinates": []}]})",
      "type");
  add("geo_feature_linestring", "g.geojson",
      R"({"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}})",
      "geometry.type");
  add("geo_feature_multipolygon", "g.geojson",
      R"({"type": "Feature", "properties": {}, "geometry": {"type": "MultiPolygon",)"
      R"( "coordinates": [[[[0, 0], [1, 0], [1, 1], [0, 0]]]]}})",
      "geometry.type");
  add("geo_feature_null", "g.geojson", R"({"type": "Feature", "geometry": null})", "geometry");
  add("geo_no_type", "g.geojson", R"({"coordinates": [[[0, 0], [1, 0], [1, 1]]]})");
  add("geo_coordinates_string", "g.geojson", R"({"type": "Polygon", "coordinates": "x"})",
      "coordinates");
  add("geo_point_short", "g.geojson", R"({"type": "Polygon", "coordinates": [[[0], [1, 0]]]})",
      "coordinates[0][0]");
  add("geo_nan", "g.geojson", R"({"type": "Polygon", "coordinates": [[[NaN, 0], [1, 0]]]})");
  add("geo_huge", "g.geojson",
      R"({"type": "Polygon", "coordinates": [[[1e400, 0], [1, 0], [1, 1]]]})",
      "coordinates[0][0][0]");
  add("geo_scene_in_geojson", "g.geojson", scene(kLoop));
  return h;
}

// Test names and failure messages show the label, not the bytes.
void PrintTo(const Hostile& h, std::ostream* os) {
  *os << h.label;
}

class HostileFile : public ::testing::TestWithParam<Hostile> {};

TEST_P(HostileFile, ExitsTwoWithOneLineNamingThePlace) {
  const Hostile& h = GetParam();
  const std::string dir = freshDir("hostile");
  ASSERT_FALSE(dir.empty());
  spit(dir + "/" + h.file, h.text);
  const Outcome r = roadloop({"validate", h.file}, dir, "", std::chrono::seconds(60));
  ASSERT_FALSE(r.timedOut) << h.label << ": no answer within 60 s";
  EXPECT_EQ(r.code, 2) << h.label << "\nstdout: " << r.out << "\nstderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  ASSERT_TRUE(oneErrorLine(r)) << h.label;
  // The reader knows line and column for every defect of these files.
  const std::string prefix = "roadloop: " + h.file + ":";
  EXPECT_TRUE(std::regex_search(r.err, std::regex("^roadloop: [^:]+:[0-9]+:[0-9]+: ")))
      << h.label << ": " << r.err;
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << h.label << ": " << r.err;
  if (!h.path.empty()) {
    // The path named is h.path or a path below it (x.a, x[0]...).
    const std::size_t at = r.err.find(": " + h.path);
    const std::size_t next = at + 2 + h.path.size();
    EXPECT_TRUE(at != std::string::npos && next < r.err.size() &&
                (r.err[next] == ':' || r.err[next] == '.' || r.err[next] == '['))
        << h.label << ": path " << h.path << " not named in: " << r.err;
  }
}

std::string testName(const ::testing::TestParamInfo<Hostile>& param) {
  std::string name;
  for (const char c : param.param.label) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      name += c;
    } else {
      name += c == '-' ? "minus" : c == '+' ? "plus" : c == '.' ? "dot" : "x";
    }
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Hostile, HostileFile, ::testing::ValuesIn(hostileFiles()), testName);

TEST(HostileInput, StandardInputIsNamedStdin) {
  const std::string dir = freshDir("hostile");
  const Outcome r = roadloop({"validate", "-"}, dir, scene(R"({"loop": [[NaN, 0]]})"));
  EXPECT_EQ(r.code, 2);
  ASSERT_TRUE(oneErrorLine(r));
  EXPECT_EQ(r.err.rfind("roadloop: <stdin>:1:", 0), 0u) << r.err;
}

TEST(HostileInput, EveryTruncationOfAValidSceneIsRefused) {
  const std::string full = slurp(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/ring_road.json");
  ASSERT_GT(full.size(), 1000u);
  const std::string dir = freshDir("truncated");
  // The last '}' is what closes the document: any shorter prefix is truncated.
  const std::size_t end = full.rfind('}');
  for (std::size_t cut = 0; cut < end; cut += 1 + cut / 4) {
    spit(dir + "/cut.json", full.substr(0, cut));
    const Outcome r = roadloop({"validate", "cut.json"}, dir);
    EXPECT_EQ(r.code, 2) << "cut at " << cut;
    EXPECT_TRUE(oneErrorLine(r)) << "cut at " << cut;
    EXPECT_TRUE(std::regex_search(r.err, std::regex("^roadloop: cut\\.json:[0-9]+:[0-9]+: ")))
        << "cut at " << cut << ": " << r.err;
  }
  spit(dir + "/cut.json", full.substr(0, end));
  const Outcome r = roadloop({"validate", "cut.json"}, dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(oneErrorLine(r));
}

TEST(HostileInput, MissingAndUnreadableFilesExitTwo) {
  const std::string dir = freshDir("hostile");
  for (const std::string name : {"missing.json", ".", "/proc/self/mem"}) {
    const Outcome r = roadloop({"validate", name}, dir);
    EXPECT_EQ(r.code, 2) << name;
    EXPECT_TRUE(oneErrorLine(r)) << name;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
  }
}

/// The 10^7-vertex road: a convex 10^7-gon on integer coordinates (about 240 MB of JSON).
/// ROADLOOP_HEAVY_TESTS=1 enables it (scripts/test.sh sets it for the dev build, not for ASan,
/// whose shadow memory inflates RSS); ROADLOOP_HEAVY_RSS_MB bounds the child's peak RSS
/// (default 320: the dev build measured 163 MiB with the file streamed, the points alone being
/// 153 MiB; reading the whole text first, as before 2026-12-17, holds its 240 MB beside them).
TEST(HostileInput, TenMillionVertexRoadInBoundedMemory) {
  const char* heavy = std::getenv("ROADLOOP_HEAVY_TESTS");
  if (!heavy || std::string(heavy) != "1") GTEST_SKIP() << "set ROADLOOP_HEAVY_TESTS=1 to run";
  const char* rssEnv = std::getenv("ROADLOOP_HEAVY_RSS_MB");
  const long rssLimitMb = rssEnv ? std::atol(rssEnv) : 320;
  const std::string dir = freshDir("heavy");
  {
    constexpr long kVertices = 10000000;
    constexpr double kRadius = 1e9;  // 628 between neighbours: rounding keeps it simple
    std::FILE* f = std::fopen((dir + "/huge.json").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs(R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [)", f);
    for (long i = 0; i < kVertices; ++i) {
      const double a = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(kVertices);
      std::fprintf(f, "%s[%.0f,%.0f]", i ? "," : "", std::round(kRadius * std::cos(a)),
                   std::round(kRadius * std::sin(a)));
    }
    std::fputs("]}}\n", f);
    ASSERT_EQ(std::fclose(f), 0);
  }
  const Outcome r =
      roadloop({"validate", "huge.json", "--json"}, dir, "", std::chrono::seconds(900));
  std::printf("10^7 vertices: exit %d, %.1f s, peak RSS %ld MiB\n", r.code, r.seconds,
              r.maxRssKb / 1024);
  std::remove((dir + "/huge.json").c_str());
  ASSERT_FALSE(r.timedOut) << "no answer within 900 s";
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"vertices\": 10000000"), std::string::npos) << r.out.substr(0, 200);
  EXPECT_LT(r.maxRssKb / 1024, rssLimitMb);
  // Progress on stderr while it works (SPEC: the only other thing stderr carries).
  EXPECT_NE(r.err.find("roadloop: progress: reading huge.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("roadloop: progress: the road has 10000000 vertices"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("roadloop: progress: validate in "), std::string::npos) << r.err;
}

}  // namespace
