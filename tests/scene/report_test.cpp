// appendCleanValidateJson, the batch's fast path, against validateJson's dump (nlohmann's own
// serializer, the oracle): the same text for every clean road, and nothing for the others.

#include "roadloop/scene/report.hpp"

#include "roadloop/geometry/validate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace roadloop::scene {
namespace {

/// A star of n vertices about (cx, cy): valid, counter-clockwise unless `clockwise`.
geometry::Ring star(std::mt19937_64& rng, int n, double cx, double cy, double radius,
                    bool clockwise) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  geometry::Ring ring;
  const double step = 2 * 3.141592653589793 / n;
  for (int k = 0; k < n; ++k) {
    const double a = (k + 0.9 * unit(rng)) * step;
    const double r = radius * (0.5 + 0.5 * unit(rng));
    ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  if (clockwise) std::reverse(ring.begin(), ring.end());
  return ring;
}

std::string viaJson(const Scene& scene, const ValidateResult& result) {
  return validateJson(scene, result).dump();
}

std::string viaFastPath(const Scene& scene, const ValidateResult& result) {
  std::string out = "{";
  EXPECT_TRUE(appendCleanValidateJson(out, scene, result));
  return out + "}";
}

TEST(Report, CleanRoadsWriteExactlyWhatValidateJsonDumps) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0;
  for (int round = 0; round < 500; ++round) {
    // Coordinates and sizes over many magnitudes, so the doubles print in every form
    // (integers, long fractions, exponents both ways).
    const double scale = std::pow(10.0, -8.0 + 22.0 * unit(rng));
    Scene scene;
    scene.road.rings.push_back(star(rng, 3 + static_cast<int>(rng() % 200), scale * unit(rng),
                                    -scale * unit(rng), scale, round % 3 == 1));
    if (round % 4 == 0) {
      // A clockwise hole of radius scale / 10 about the loop's mean vertex, well inside the
      // loop (its radius is at least scale / 2 about its centre).
      const geometry::Ring& loop = scene.road.rings[0];
      glm::dvec2 centre{0.0, 0.0};
      for (const glm::dvec2& p : loop) centre += p / static_cast<double>(loop.size());
      scene.road.rings.push_back(
          star(rng, 3 + static_cast<int>(rng() % 20), centre.x, centre.y, scale / 10, true));
    }
    const ValidateResult result = validateScene(scene);
    if (!result.validation.valid) continue;  // a rare hole that does not fit: not a clean road
    EXPECT_EQ(viaFastPath(scene, result), viaJson(scene, result)) << "round " << round;
    ++compared;
  }
  EXPECT_GT(compared, 450);
  // Whole numbers, a degenerate orientation and non-finite sums print as the serializer does.
  Scene square;
  square.road.rings.push_back({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  ValidateResult result = validateScene(square);
  ASSERT_TRUE(result.validation.valid);
  EXPECT_EQ(viaFastPath(square, result), viaJson(square, result));
  result.validation.orientation = geometry::Orientation::Degenerate;
  result.validation.area = std::numeric_limits<double>::infinity();
  result.validation.perimeter = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(viaFastPath(square, result), viaJson(square, result));
  result.validation.area = -0.0;
  result.validation.perimeter = 1e300;
  EXPECT_EQ(viaFastPath(square, result), viaJson(square, result));
}

TEST(Report, RoadsWithProblemsOrWarningsAreLeftToValidateJson) {
  Scene bowtie;
  bowtie.road.rings.push_back({{0, 0}, {2, 2}, {2, 0}, {0, 2}});
  const ValidateResult result = validateScene(bowtie);
  ASSERT_FALSE(result.validation.problems.empty());
  std::string out = "unchanged";
  EXPECT_FALSE(appendCleanValidateJson(out, bowtie, result));
  EXPECT_EQ(out, "unchanged");

  Scene square;
  square.road.rings.push_back({{0, 0}, {2, 0}, {2, 2}, {0, 2}});
  ValidateResult warned = validateScene(square);
  warned.warnings.push_back({});
  EXPECT_FALSE(appendCleanValidateJson(out, square, warned));
  EXPECT_EQ(out, "unchanged");
}

}  // namespace
}  // namespace roadloop::scene
