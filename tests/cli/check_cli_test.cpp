// `roadloop check` as a process (SPEC section 7): the JSON keys, exit 0 / 1 / 2, one error line.
#include "support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace {

using roadloop::test::expectOneErrorLine;
using roadloop::test::Outcome;
using roadloop::test::roadloopShell;

TEST(CheckCli, JsonHasTheSpecKeys) {
  const Outcome r = roadloopShell("check scenes/oval.json --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], true);
  EXPECT_TRUE(j["findings"].is_array());
  EXPECT_TRUE(j["findings"].empty());
  ASSERT_EQ(j["cars"].size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(j["cars"][c]["car"], c);
    EXPECT_GT(j["cars"][c]["min_clearance"].get<double>(), 0.0);
    EXPECT_TRUE(j["cars"][c]["time"].is_number());
    EXPECT_EQ(j["cars"][c]["point"].size(), 2u);
  }
  ASSERT_EQ(j["rings"].size(), 1u);
  EXPECT_EQ(j["rings"][0]["ring"], 0);
  EXPECT_GT(j["rings"][0]["min_radius"].get<double>(), 0.0);
}

// scenes/crossing.json: red and blue drive the same square in opposite directions, so they
// meet twice a 12 s lap (every 6 s, the first time near 1.5 s where their paths cross at
// x = 0); green's keyframe 1 at t = 4 s puts its body (width 3) at y = 49 facing +x, its side
// at y = 50.5 past the road's edge y = 50.
TEST(CheckCli, TheCrossingSceneHasACollisionEverySixSecondsAndABodyOffTheRoad) {
  const Outcome r = roadloopShell("check scenes/crossing.json --json");
  ASSERT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["findings"].size(), 2u) << r.out;
  const auto& off = j["findings"][0];
  EXPECT_EQ(off["kind"], "body_off_road");
  EXPECT_EQ(off["car"], 2);
  bool atFour = false;
  for (const auto& interval : off["intervals"])
    atFour = atFour || (interval[0].get<double>() <= 4.0 && interval[1].get<double>() >= 4.0);
  EXPECT_TRUE(atFour) << off.dump();
  const auto& hit = j["findings"][1];
  EXPECT_EQ(hit["kind"], "collision");
  EXPECT_EQ(hit["cars"], nlohmann::json::array({0, 1}));
  ASSERT_EQ(hit["intervals"].size(), 3u);  // within the 16 s horizon: near 1.5, 7.5, 13.5 s
  for (std::size_t i = 0; i < 3; ++i) {
    const double t0 = hit["intervals"][i][0], t1 = hit["intervals"][i][1];
    EXPECT_LT(t0, 1.5 + 6.0 * static_cast<double>(i));
    EXPECT_GT(t1, 1.5 + 6.0 * static_cast<double>(i));
    if (i > 0) {
      EXPECT_NEAR(t0 - hit["intervals"][i - 1][0].get<double>(), 6.0, 1.0 / 60.0);
    }
  }
}

TEST(CheckCli, AFindingExitsOne) {
  // The ring road's two cars meet twice a lap.
  const Outcome r = roadloopShell("check scenes/ring_road.json --json");
  EXPECT_EQ(r.code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j["findings"].empty());
  EXPECT_EQ(j["findings"][0]["kind"], "collision");
  EXPECT_EQ(j["findings"][0]["cars"], nlohmann::json::parse("[0, 1]"));
  for (const auto& interval : j["findings"][0]["intervals"]) {
    // Sample times k / 60.
    const double t0 = interval[0], t1 = interval[1];
    EXPECT_EQ(t0 * 60.0, std::round(t0 * 60.0));
    EXPECT_LE(t0, t1);
  }
  // Human-readable: one line per finding.
  const Outcome text = roadloopShell("check scenes/ring_road.json");
  EXPECT_EQ(text.code, 1);
  EXPECT_NE(text.out.find("collision: "), std::string::npos) << text.out;
}

TEST(CheckCli, AnInvalidRoadExitsOneWithoutFindings) {
  const Outcome r = roadloopShell("check scenes/figure_eight.json --json");
  EXPECT_EQ(r.code, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["valid"], false);
  EXPECT_TRUE(j["findings"].empty());
}

TEST(CheckCli, BadOptionsExitTwoWithOneLine) {
  for (const char* args : {"--rate 0", "--rate -5", "--rate 10001", "--rate nan", "--rate inf",
                           "--rate x", "--until 0", "--until -1", "--until inf", "--until 1e400",
                           "--level 7", "--level -1", "--until 1e12"}) {
    const Outcome r = roadloopShell(std::string("check scenes/oval.json ") + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    expectOneErrorLine(r);
    EXPECT_TRUE(r.out.empty()) << args;
  }
  const Outcome huge = roadloopShell("check scenes/oval.json --rate 10000 --until 1e5");
  EXPECT_EQ(huge.code, 2);
  EXPECT_NE(huge.err.find("lower --rate or --until"), std::string::npos) << huge.err;
  const Outcome missing = roadloopShell("check no-such-file.json");
  EXPECT_EQ(missing.code, 2);
  expectOneErrorLine(missing);
}

TEST(CheckCli, RateUntilAndStandardInput) {
  const Outcome r =
      roadloopShell("check - --json --rate 10 --until 2",
                    roadloop::test::slurp(std::string(ROADLOOP_SOURCE_DIR) + "/scenes/oval.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["samples_per_car"], 20);
  EXPECT_EQ(j["horizon"], 2.0);
}

}  // namespace
