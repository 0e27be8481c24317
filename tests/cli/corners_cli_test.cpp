// Corners through the command (SPEC section 7): preview, compare and check of scenes whose
// road.corners are sharp, as processes; a bad corner is one error line and exit 2.
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace {

using roadloop::test::expectOneErrorLine;
using roadloop::test::Outcome;
using roadloop::test::roadloopShell;

const std::string kSquare = R"({"format": "roadloop-scene", "version": 1, "road": {
  "loop": [[0, 0], [10, 0], [10, 10], [0, 10]],
  "corners": [{"ring": 0, "vertex": 0, "sharpness": 10}, {"ring": 0, "vertex": 1, "sharpness": 10},
              {"ring": 0, "vertex": 2, "sharpness": 10}, {"ring": 0, "vertex": 3, "sharpness": 10}]},
  "cars": []})";

TEST(CornersCli, PreviewOfASquareWithFourSharpCornersHasTheCorners) {
  for (int level = 0; level <= 6; ++level) {
    const Outcome r = roadloopShell("preview - --json --level " + std::to_string(level), kSquare);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& ring = j["boundaries"][0];
    const std::size_t perSpan = std::size_t{1} << level;
    ASSERT_EQ(ring.size(), 4 * perSpan);
    const double corners[4][2] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    for (std::size_t v = 0; v < 4; ++v) {
      EXPECT_EQ(ring[v * perSpan][0].get<double>(), corners[v][0]) << level;
      EXPECT_EQ(ring[v * perSpan][1].get<double>(), corners[v][1]) << level;
    }
    for (const auto& p : ring) {
      const double x = p[0], y = p[1];
      EXPECT_LT(std::min({std::abs(x), std::abs(y), std::abs(x - 10), std::abs(y - 10)}), 1e-12);
    }
  }
  // The same square without its corners is the smooth B-spline, inside the square's corners.
  const Outcome smooth = roadloopShell("preview - --json --level 0",
                                       R"({"format": "roadloop-scene", "version": 1,
          "road": {"loop": [[0, 0], [10, 0], [10, 10], [0, 10]]}, "cars": []})");
  ASSERT_EQ(smooth.code, 0) << smooth.err;
  EXPECT_NEAR(nlohmann::json::parse(smooth.out)["boundaries"][0][0][0].get<double>(), 10.0 / 6,
              1e-12);
}

TEST(CornersCli, CompareAndCheckUseTheSamePreview) {
  const Outcome c = roadloopShell("compare - --json", kSquare);
  ASSERT_EQ(c.code, 0) << c.err;
  const auto cj = nlohmann::json::parse(c.out);
  EXPECT_LT(cj["hausdorff"].get<double>(), 1e-12);
  EXPECT_NEAR(cj["area_preview"].get<double>(), 100.0, 1e-9);

  const Outcome k = roadloopShell("check - --json", kSquare);
  ASSERT_EQ(k.code, 0) << k.err;
  const auto kj = nlohmann::json::parse(k.out);
  ASSERT_EQ(kj["rings"].size(), 1u);
  EXPECT_EQ(kj["rings"][0]["min_radius"].get<double>(), 0.0);
  EXPECT_EQ(kj["rings"][0]["point"], nlohmann::json::parse("[0, 0]"));

  // A semi-sharp corner: tight but smooth, a radius between 0 and the smooth ring's.
  std::string semi = kSquare;
  semi.replace(semi.find("\"sharpness\": 10"), 15, "\"sharpness\": 3");
  const Outcome s = roadloopShell("check - --json", semi);
  ASSERT_EQ(s.code, 0) << s.err;
  const double r = nlohmann::json::parse(s.out)["rings"][0]["min_radius"];
  EXPECT_EQ(r, 0.0);  // the other three corners are still sharp
  const Outcome one = roadloopShell(
      "check - --json",
      R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [[0, 0], [10, 0], [10, 10], [0, 10]],
          "corners": [{"ring": 0, "vertex": 2, "sharpness": 3}]}, "cars": []})");
  ASSERT_EQ(one.code, 0) << one.err;
  const double tight = nlohmann::json::parse(one.out)["rings"][0]["min_radius"];
  const Outcome smooth = roadloopShell(
      "check - --json",
      R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [[0, 0], [10, 0], [10, 10], [0, 10]]}, "cars": []})");
  ASSERT_EQ(smooth.code, 0) << smooth.err;
  const double round = nlohmann::json::parse(smooth.out)["rings"][0]["min_radius"];
  EXPECT_GT(tight, 0.0);
  EXPECT_LT(tight, round / 4);
}

TEST(CornersCli, ABadCornerIsOneErrorLineAndExitTwo) {
  std::string bad = kSquare;
  bad.replace(bad.find("\"vertex\": 3"), 11, "\"vertex\": 9");
  for (const std::string command : {"preview", "check", "compare", "validate"}) {
    const Outcome r = roadloopShell(command + " -", bad);
    EXPECT_EQ(r.code, 2) << command << ": " << r.err;
    expectOneErrorLine(r);
    EXPECT_NE(r.err.find("road.corners[3].vertex: no vertex 9 in ring 0 (it has 4)"),
              std::string::npos)
        << r.err;
  }
}

TEST(CornersCli, TheExampleScenePreviewsAndChecks) {
  const Outcome p = roadloopShell("preview scenes/plaza_corners.json --json");
  ASSERT_EQ(p.code, 0) << p.err;
  const auto j = nlohmann::json::parse(p.out);
  EXPECT_EQ(j["level"], 4);
  ASSERT_EQ(j["boundaries"].size(), 2u);
  EXPECT_EQ(j["boundaries"][0][0], nlohmann::json::parse("[0, 0]"));  // a sharp corner
  const Outcome k = roadloopShell("check scenes/plaza_corners.json --json");
  ASSERT_LE(k.code, 1) << k.err;
  EXPECT_EQ(nlohmann::json::parse(k.out)["rings"][0]["min_radius"].get<double>(), 0.0);
}

}  // namespace
