// The roadloop command run as a process: exit codes, stdout JSON, and the one stderr line.
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using roadloop::test::expectOneErrorLine;
using roadloop::test::Outcome;
using roadloop::test::roadloopShell;
using roadloop::test::slurp;

std::string tempDir() {
  static const std::string dir = roadloop::test::freshDir("cli");
  return dir;
}

/// Runs `roadloop ARGS` (shell text) from the source folder, optionally feeding stdin.

nlohmann::json stdoutJson(const Outcome& r) {
  return nlohmann::json::parse(r.out);
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = tempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CliValidate, ValidSceneJson) {
  const Outcome r = roadloopShell("validate scenes/oval.json --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  const auto j = stdoutJson(r);
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["orientation"], "ccw");
  EXPECT_EQ(j["vertices"], 48);
  EXPECT_GT(j["area"].get<double>(), 0.0);
  EXPECT_GT(j["perimeter"].get<double>(), 0.0);
  EXPECT_TRUE(j["problems"].empty());
  EXPECT_TRUE(j["warnings"].is_array());
}

TEST(CliValidate, InvalidSceneExitsOneWithProblems) {
  const Outcome r = roadloopShell("validate scenes/figure_eight.json --json");
  ASSERT_EQ(r.code, 1) << r.err;
  const auto j = stdoutJson(r);
  EXPECT_EQ(j["valid"], false);
  ASSERT_FALSE(j["problems"].empty());
  const auto& p = j["problems"][0];
  EXPECT_EQ(p["kind"], "self_intersection");
  EXPECT_EQ(p["ring"], 0);
  EXPECT_EQ(p["edges"].size(), 2u);
  EXPECT_EQ(p["point"].size(), 2u);
  EXPECT_TRUE(j["orientation"].is_null() || j["orientation"].is_string());
}

TEST(CliValidate, HumanReportNamesTheScene) {
  const Outcome r = roadloopShell("validate scenes/ring_road.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scenes/ring_road.json: valid road"), std::string::npos) << r.out;
}

TEST(CliTriangulate, CountAndAreaMatchTheRoad) {
  const Outcome v = roadloopShell("validate scenes/ring_road.json --json");
  const Outcome t = roadloopShell("triangulate scenes/ring_road.json --json");
  ASSERT_EQ(t.code, 0) << t.err;
  const auto jv = stdoutJson(v), jt = stdoutJson(t);
  EXPECT_EQ(jt["triangles"].get<int>(), jv["vertices"].get<int>() - 2 + 2 * 1);
  EXPECT_NEAR(jt["area"].get<double>(), jv["area"].get<double>(), 1e-9 * jv["area"].get<double>());
}

TEST(CliTriangulate, WritesObj) {
  const std::string obj = tempDir() + "/oval.obj";
  const Outcome t = roadloopShell("triangulate scenes/oval.json --out " + obj);
  ASSERT_EQ(t.code, 0) << t.err;
  const std::string text = slurp(obj);
  EXPECT_EQ(std::count(text.begin(), text.end(), 'f'), 46);
  EXPECT_NE(text.find("\nv 100 0 0\n"), std::string::npos);
}

TEST(CliTriangulate, RefusesInvalidRoad) {
  const Outcome t = roadloopShell("triangulate scenes/figure_eight.json --json");
  EXPECT_EQ(t.code, 1);
  EXPECT_TRUE(t.out.empty());
  EXPECT_EQ(t.err.rfind("roadloop: scenes/figure_eight.json: invalid road: self_intersection", 0),
            0u)
      << t.err;
}

TEST(CliTriangulate, UnwritableOutputExitsThree) {
  const Outcome t = roadloopShell("triangulate scenes/oval.json --out /nonexistent-dir/x.obj");
  EXPECT_EQ(t.code, 3);
  expectOneErrorLine(t);
}

TEST(CliPreview, BoundariesHaveNTimesTwoToTheLevelPoints) {
  const Outcome r = roadloopShell("preview scenes/ring_road.json --level 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = stdoutJson(r);
  EXPECT_EQ(j["level"], 2);
  ASSERT_EQ(j["boundaries"].size(), 2u);
  EXPECT_EQ(j["boundaries"][0].size(), 64u * 4);
  EXPECT_EQ(j["boundaries"][1].size(), 48u * 4);
}

TEST(CliPreview, DefaultLevelComesFromTheScene) {
  const Outcome r = roadloopShell("preview scenes/oval.json --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(stdoutJson(r)["level"], 3);
}

TEST(CliPreview, BadLevelAndHugeOutputAreRefused) {
  const Outcome r = roadloopShell("preview scenes/oval.json --level 7");
  EXPECT_EQ(r.code, 2);
  expectOneErrorLine(r);
  // 200 000 vertices at level 6 would be 12.8 million points.
  std::ostringstream s;
  s << "{\"format\":\"roadloop-scene\",\"version\":1,\"road\":{\"loop\":[";
  for (int i = 0; i < 200000; ++i) {
    const double a = 2 * M_PI * i / 200000;
    s << (i ? "," : "") << "[" << 100 * std::cos(a) << "," << 100 * std::sin(a) << "]";
  }
  s << "]}}";
  const std::string big = writeTemp("big.json", s.str());
  const Outcome h = roadloopShell("preview " + big + " --level 6 --json");
  EXPECT_EQ(h.code, 2);
  expectOneErrorLine(h);
  EXPECT_NE(h.err.find("lower the level"), std::string::npos);
}

TEST(CliProgress, LargeInputsReportProgressOnStderr) {
  // 17 MiB of blank padding after a small scene: large enough for progress, quick to read.
  const std::string scene = slurp(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/ring_road.json");
  const std::string padded = writeTemp("padded.json", scene + std::string(17u << 20, ' '));
  const Outcome r = roadloopShell("validate " + padded + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(stdoutJson(r)["valid"].get<bool>());
  std::istringstream lines(r.err);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_EQ(line.rfind("roadloop: progress: ", 0), 0u) << line;
  }
  EXPECT_GE(count, 3) << r.err;
  EXPECT_NE(r.err.find("progress: reading " + padded + " (17 MiB)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("progress: read in "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("progress: validate in "), std::string::npos) << r.err;

  // A large bad file: progress, then still exactly one error line naming the place.
  const std::string bad =
      writeTemp("bad_large.json", std::string(17u << 20, ' ') + "{\"format\": 1");
  const Outcome b = roadloopShell("validate " + bad);
  EXPECT_EQ(b.code, 2);
  std::istringstream badLines(b.err);
  int errors = 0;
  while (std::getline(badLines, line)) {
    if (line.rfind("roadloop: progress: ", 0) == 0) continue;
    ++errors;
    EXPECT_EQ(line.rfind("roadloop: " + bad + ":", 0), 0u) << line;
  }
  EXPECT_EQ(errors, 1) << b.err;
}

TEST(CliCompare, JsonHasTheContractKeys) {
  const Outcome r = roadloopShell("compare scenes/oval.json --json --level 3");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = stdoutJson(r);
  for (const char* key : {"level", "hausdorff", "mean_distance", "area_control", "area_preview",
                          "perimeter_control", "perimeter_preview", "preview_simple"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["hausdorff"].get<double>(), 0.0);
  EXPECT_LT(j["area_preview"].get<double>(), j["area_control"].get<double>());
}

// SPEC section 5: --level K outside 0..6, negative included, is bad usage (exit 2). A negative
// level once meant "not given" and silently used the scene's level.
TEST(CliLevel, OutOfRangeIsBadUsageForEveryCommand) {
  const std::string svg = tempDir() + "/level.svg";
  for (const std::string& command : std::vector<std::string>{
           "preview scenes/oval.json", "preview scenes/oval.json --json",
           "compare scenes/oval.json --json", "export scenes/oval.json --svg " + svg}) {
    for (const char* level : {"-1", "-100", "7", "2147483648", "abc", "1.5", ""}) {
      for (const std::string& option :
           {std::string("--level ") + level, std::string("--level=") + level}) {
        const std::string args = command + " " + option;
        const Outcome r = roadloopShell(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.out << r.err;
        EXPECT_TRUE(roadloop::test::oneErrorLine(r)) << args;
        EXPECT_NE(r.err.find("--level"), std::string::npos) << args << ": " << r.err;
        EXPECT_TRUE(r.out.empty()) << args << ": " << r.out.substr(0, 200);
        EXPECT_FALSE(std::ifstream(svg).good()) << args << ": the SVG was written";
      }
    }
  }
  // The option comes after the scene or before it, and -3 is a value, not an option.
  const Outcome before = roadloopShell("preview --level -3 scenes/oval.json --json");
  EXPECT_EQ(before.code, 2) << before.err;
  EXPECT_TRUE(roadloop::test::oneErrorLine(before));
  EXPECT_NE(before.err.find("-3"), std::string::npos) << before.err;
}

TEST(CliLevel, EveryLevelFromZeroToSixIsTaken) {
  for (int level = 0; level <= 6; ++level) {
    const std::string k = std::to_string(level);
    const Outcome p = roadloopShell("preview scenes/oval.json --json --level=" + k);
    ASSERT_EQ(p.code, 0) << k << ": " << p.err;
    EXPECT_EQ(stdoutJson(p)["level"], level);
    const Outcome c = roadloopShell("compare scenes/oval.json --json --level " + k);
    ASSERT_EQ(c.code, 0) << k << ": " << c.err;
    EXPECT_EQ(stdoutJson(c)["level"], level);
    const Outcome e = roadloopShell("export scenes/oval.json --svg - --level " + k);
    ASSERT_EQ(e.code, 0) << k << ": " << e.err;
    EXPECT_NE(e.out.find("preview level " + k + "</text>"), std::string::npos) << k;
  }
}

// `--out -` writes the OBJ to stdout; with --json that would put OBJ lines into the JSON.
TEST(CliObjOnStdout, RefusedWithJson) {
  for (const char* args :
       {"triangulate scenes/oval.json --json --out -",
        "triangulate scenes/oval.json --out - --json", "preview scenes/oval.json --json --out -",
        "preview scenes/oval.json --level 2 --out - --json"}) {
    const Outcome r = roadloopShell(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_TRUE(roadloop::test::oneErrorLine(r)) << args;
    EXPECT_EQ(r.err,
              "roadloop: --out - with --json would mix OBJ into the JSON on stdout; give a file "
              "name\n")
        << args;
    EXPECT_TRUE(r.out.empty()) << args << ": " << r.out.substr(0, 200);
  }
}

TEST(CliObjOnStdout, AloneOrBesideAFileItStillWorks) {
  const Outcome t = roadloopShell("triangulate scenes/oval.json --out -");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(t.out.rfind("# roadloop triangulate scenes/oval.json\n", 0), 0u) << t.out;
  EXPECT_EQ(std::count(t.out.begin(), t.out.end(), 'f'), 46);
  const Outcome p = roadloopShell("preview scenes/oval.json --level 1 --out -");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(p.out.rfind("# roadloop preview scenes/oval.json level 1\n", 0), 0u) << p.out;
  // --json with a file: the JSON alone on stdout, the OBJ in the file.
  const std::string obj = tempDir() + "/preview.obj";
  const Outcome j = roadloopShell("preview scenes/oval.json --level 1 --json --out " + obj);
  ASSERT_EQ(j.code, 0) << j.err;
  EXPECT_EQ(stdoutJson(j)["level"], 1);
  EXPECT_EQ(slurp(obj).rfind("# roadloop preview scenes/oval.json level 1\n", 0), 0u);
}

TEST(CliConvert, GeoJsonBecomesAScene) {
  const std::string out = tempDir() + "/plaza.json";
  const Outcome c = roadloopShell("convert scenes/plaza.geojson --out " + out);
  ASSERT_EQ(c.code, 0) << c.err;
  const Outcome a = roadloopShell("validate scenes/plaza.geojson --json");
  const Outcome b = roadloopShell("validate " + out + " --json");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(stdoutJson(a)["area"], stdoutJson(b)["area"]);
  EXPECT_EQ(stdoutJson(b)["vertices"], 12);
  EXPECT_EQ(nlohmann::json::parse(slurp(out))["format"], "roadloop-scene");
}

TEST(CliExport, DrawsValidAndInvalidRoads) {
  const std::string svg = tempDir() + "/oval.svg";
  ASSERT_EQ(roadloopShell("export scenes/oval.json --svg " + svg).code, 0);
  const std::string text = slurp(svg);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_NE(text.find("id=\"preview\""), std::string::npos);
  const std::string bad = tempDir() + "/eight.svg";
  EXPECT_EQ(roadloopShell("export scenes/figure_eight.json --svg " + bad).code, 1);
  EXPECT_NE(slurp(bad).find("<line"), std::string::npos) << "crossing edges are highlighted";
}

TEST(CliInput, StdinAndErrors) {
  const std::string scene = slurp(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/oval.json");
  EXPECT_EQ(roadloopShell("validate -", scene).code, 0);

  const Outcome syntax =
      roadloopShell("validate -", "{\"format\": \"roadloop-scene\",\n  \"version\": 1,,}");
  EXPECT_EQ(syntax.code, 2);
  expectOneErrorLine(syntax);
  EXPECT_EQ(syntax.err.rfind("roadloop: <stdin>:2:", 0), 0u) << syntax.err;

  const std::string badSpeed = writeTemp(
      "speed.json",
      "{\"format\":\"roadloop-scene\",\"version\":1,\"road\":{\"loop\":[[0,0],[1,0],[0,1]]},\n"
      "\"cars\":[{\"keyframes\":[{\"position\":[0,0],\"speed\":-1},{\"position\":[1,1]}]}]}");
  const Outcome speed = roadloopShell("validate " + badSpeed);
  EXPECT_EQ(speed.code, 2);
  expectOneErrorLine(speed);
  EXPECT_NE(speed.err.find("cars[0].keyframes[0].speed"), std::string::npos) << speed.err;
  EXPECT_NE(speed.err.find(badSpeed + ":2:"), std::string::npos) << speed.err;

  const Outcome missing = roadloopShell("validate /no/such/file.json");
  EXPECT_EQ(missing.code, 2);
  expectOneErrorLine(missing);
}

std::vector<std::vector<std::string>> csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    for (std::string cell; std::getline(l, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(CliSample, OnePeriodPerCarAtSixtyHertz) {
  const Outcome r = roadloopShell("sample scenes/oval.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = csv(r.out);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(r.out.rfind("car,time,x,y,heading_deg,segment,mode", 0), 0u);
  // Car 0 (red): linear, durations 2 + 1.2 + 2 + 1.2 = 6.4 s -> k = 0 .. 383.
  std::size_t red = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_GE(rows[i].size(), 7u);
    const double heading = std::stod(rows[i][4]);
    EXPECT_GT(heading, -180.0);
    EXPECT_LE(heading, 180.0);
    if (rows[i][0] != "0") continue;
    EXPECT_DOUBLE_EQ(std::stod(rows[i][1]), static_cast<double>(red) / 60.0);
    ++red;
  }
  EXPECT_EQ(red, 384u);
  // Keyframe 0 exactly at t = 0, and halfway along the first linear segment at t = 1.
  EXPECT_EQ(rows[1][2], "-50");
  EXPECT_EQ(rows[1][3], "-30");
  EXPECT_EQ(rows[1][6], "linear");
  EXPECT_EQ(rows[61][1], "1");
  EXPECT_EQ(rows[61][2], "0");
  EXPECT_EQ(rows[61][3], "-30");
  EXPECT_DOUBLE_EQ(std::stod(rows[61][4]), 45.0);
}

TEST(CliSample, OneCarForAFixedDuration) {
  const Outcome r = roadloopShell("sample scenes/oval.json --car 2 --duration 10 --rate 30");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = csv(r.out);
  EXPECT_EQ(rows.size(), 1u + 300u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][0], "2");
    EXPECT_EQ(rows[i][6], "circular");
  }
}

TEST(CliSample, BadArgumentsExitTwo) {
  for (const char* args : {"--rate 0", "--rate -5", "--car 7", "--car -1", "--duration -1",
                           "--rate 1e9 --duration 1e9"}) {
    const Outcome r = roadloopShell(std::string("sample scenes/oval.json ") + args);
    EXPECT_EQ(r.code, 2) << args;
    expectOneErrorLine(r);
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST(CliUsage, VersionHelpAndBadUsage) {
  const Outcome v = roadloopShell("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("roadloop ", 0), 0u);
  for (const char* sub :
       {"validate", "triangulate", "preview", "compare", "export", "convert", "sample"}) {
    const Outcome h = roadloopShell(std::string(sub) + " --help");
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("SCENE"), std::string::npos) << sub;
  }
  const Outcome none = roadloopShell("");
  EXPECT_EQ(none.code, 2);
  expectOneErrorLine(none);
  const Outcome unknown = roadloopShell("frobnicate scenes/oval.json");
  EXPECT_EQ(unknown.code, 2);
  expectOneErrorLine(unknown);
  const Outcome noArg = roadloopShell("validate");
  EXPECT_EQ(noArg.code, 2);
  expectOneErrorLine(noArg);
}

}  // namespace
