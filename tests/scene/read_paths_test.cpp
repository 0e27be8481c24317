// The scene reader's two ways to read (scene/src/scene_read.hpp): one pass for a good file, two
// passes for the error to report. Every text the one pass accepts reads to the scene the two
// passes read; the fast path for [x, y] arrays gives from_chars's values; and a defect anywhere
// in a ring gives the message and LINE:COL written out here from the reader's rules.

#include "../../scene/src/scene_read.hpp"
#include "roadloop/scene/io.hpp"
#include "support/files.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

using detail::parseSceneOnePass;
using detail::parseSceneTwoPasses;

/// What a reading gave: the scene, or the error's what().
struct Outcome {
  std::optional<Scene> scene;
  std::string error;
};

Outcome twoPasses(std::string_view text, InputFormat format) {
  try {
    return {parseSceneTwoPasses(text, "t.json", format), {}};
  } catch (const FileError& e) {
    return {std::nullopt, e.what()};
  }
}

/// The one pass's scene, or nullopt when it gave up (a defect or a layout it leaves to the two
/// passes).
std::optional<Scene> onePass(std::string_view text, InputFormat format) {
  try {
    return parseSceneOnePass(text, "t.json", format);
  } catch (const FileError&) {
  } catch (const detail::NeedsTwoPasses&) {
  }
  return std::nullopt;
}

/// What loadScene's stream gives for `text` in a file, read with `options`.
Outcome streamed(std::string_view text, InputFormat format, const detail::StreamOptions& options,
                 detail::StreamStats* stats = nullptr, std::size_t statSize = SIZE_MAX) {
  static test::TempDir dir("stream");
  const std::string path = dir.path("t.json");
  test::writeFile(path, text);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  EXPECT_GE(fd, 0);
  Outcome out;
  try {
    out.scene = detail::loadStreamed(fd, statSize == SIZE_MAX ? text.size() : statSize, "t.json",
                                     format, options, stats);
  } catch (const FileError& e) {
    out.error = e.what();
  }
  ::close(fd);
  return out;
}

/// Streamed reads cut the text everywhere: a byte at a time with no slack (nearly every token
/// cut, so nearly every read falls back), a few bytes, and enough for most tokens.
constexpr detail::StreamOptions kCuts[] = {{1, 0, 4096}, {7, 5, 4096}, {64, 32, 4096}};

/// `got` is `want`: the same scene, or the same message.
void expectSameOutcome(const Outcome& got, const Outcome& want, const std::string& label) {
  if (want.scene) {
    ASSERT_TRUE(got.scene) << label << ": " << got.error;
    EXPECT_TRUE(*got.scene == *want.scene) << label;
  } else {
    EXPECT_FALSE(got.scene) << label;
    EXPECT_EQ(got.error, want.error) << label;
  }
}

/// The invariant: what the one pass accepts, the two passes accept too, as an equal scene;
/// parseScene gives the two passes' outcome in every case; and so does a file streamed
/// however its reads are cut.
void expectAgree(std::string_view text, InputFormat format, const std::string& label) {
  const Outcome two = twoPasses(text, format);
  const std::optional<Scene> one = onePass(text, format);
  if (one) {
    ASSERT_TRUE(two.scene) << label << ": one pass accepted what two passes refuse: " << two.error;
    EXPECT_TRUE(*one == *two.scene) << label;
  }
  try {
    const Scene s = parseScene(text, "t.json", format);
    ASSERT_TRUE(two.scene) << label;
    EXPECT_TRUE(s == *two.scene) << label;
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), two.error) << label;
  }
  for (const detail::StreamOptions& cut : kCuts) {
    expectSameOutcome(streamed(text, format, cut), two,
                      label + ", streamed " + std::to_string(cut.chunk) + " bytes a read");
  }
}

std::string numberText(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A coordinate in one of the forms files hold: short decimals, integers, shortest round trip,
/// exponents, zeros, the 1e15 limit.
std::string randomNumber(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  char buf[64];
  switch (rng() % 10) {
    case 0:
      return std::to_string(static_cast<long long>(rng() % 2000001) - 1000000);
    case 1:
      std::snprintf(buf, sizeof buf, "%.6f", 1e5 * unit(rng));
      return buf;
    case 2:
      std::snprintf(buf, sizeof buf, "%.17g", 1e3 * unit(rng));
      return buf;
    case 3:
      std::snprintf(buf, sizeof buf, "%.*e", static_cast<int>(rng() % 18), unit(rng));
      return buf;
    case 4:
      std::snprintf(buf, sizeof buf, "%.*E", static_cast<int>(rng() % 10),
                    unit(rng) * std::pow(10.0, static_cast<double>(rng() % 55) - 40.0));
      return buf;
    case 5: {
      static const char* kEdges[] = {"0",
                                     "-0",
                                     "0.0",
                                     "-0.0",
                                     "1e15",
                                     "-1e15",
                                     "1E+15",
                                     "0e999",
                                     "0.000001",
                                     "1e-300",
                                     "1234567890.12345678901234",
                                     "0.00000000000000000000000012345678901234567890"};
      return kEdges[rng() % std::size(kEdges)];
    }
    case 6:  // 16-19 significant digits: around the 2^53 edge of the exact fast path
      std::snprintf(buf, sizeof buf, "%llu.%03u",
                    static_cast<unsigned long long>(rng() % 100000000000000ULL),
                    static_cast<unsigned>(rng() % 1000));
      return buf;
    case 7: {  // 1-15 digits before the point (below the 1e15 limit) and 0-24 after: every
               // length the reader takes eight at a time, or fewer
      std::string text = rng() % 2 ? "-" : "";
      const std::size_t whole = 1 + rng() % 15, fraction = rng() % 25;
      text += static_cast<char>('1' + rng() % 9);
      for (std::size_t k = 1; k < whole; ++k) text += static_cast<char>('0' + rng() % 10);
      if (fraction > 0) text += '.';
      for (std::size_t k = 0; k < fraction; ++k) text += static_cast<char>('0' + rng() % 10);
      return text;
    }
    default:
      return numberText(std::ldexp(unit(rng), static_cast<int>(rng() % 60) - 10));
  }
}

std::string space(std::mt19937_64& rng) {
  static const char* kSpaces[] = {"", "", "", " ", "\n", " \t", "\r\n  "};
  return kSpaces[rng() % std::size(kSpaces)];
}

/// A ring as JSON text with random number forms and spacing, and the ring from_chars reads
/// (the oracle: the general path reads every number with from_chars).
std::string ringText(std::mt19937_64& rng, std::size_t n, bool geojson, geometry::Ring& expected) {
  std::string text = "[" + space(rng);
  expected.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (i) text += space(rng) + "," + space(rng);
    glm::dvec2 p;
    text += "[" + space(rng);
    const std::size_t count = geojson ? 2 + rng() % 2 : 2;
    for (std::size_t k = 0; k < count; ++k) {
      const std::string number = randomNumber(rng);
      double v = 0.0;
      const auto r = std::from_chars(number.data(), number.data() + number.size(), v);
      EXPECT_TRUE(r.ec == std::errc()) << number;
      if (k < 2) p[static_cast<glm::length_t>(k)] = v;
      if (k) text += space(rng) + "," + space(rng);
      text += number;
    }
    text += space(rng) + "]";
    expected.push_back(p);
  }
  text += space(rng) + "]";
  return text;
}

TEST(ReadPaths, FastPathReadsEveryNumberFormAsFromChars) {
  std::mt19937_64 rng(7);
  for (int round = 0; round < 200; ++round) {
    geometry::Ring loop, hole;
    const std::string text = R"({"format": "roadloop-scene", "version": 1, "road": {"loop": )" +
                             ringText(rng, rng() % 300, false, loop) + R"(, "holes": [)" +
                             ringText(rng, rng() % 20, false, hole) + "]}}";
    const std::optional<Scene> one = onePass(text, InputFormat::Scene);
    ASSERT_TRUE(one) << text.substr(0, 400);
    ASSERT_EQ(one->road.rings.size(), 2u);
    ASSERT_EQ(one->road.rings[0].size(), loop.size());
    for (std::size_t i = 0; i < loop.size(); ++i) {
      // Bitwise: -0 stays -0.
      ASSERT_EQ(std::signbit(one->road.rings[0][i].x), std::signbit(loop[i].x)) << i;
      ASSERT_EQ(one->road.rings[0][i], loop[i]) << "point " << i;
    }
    EXPECT_EQ(one->road.rings[1], hole);
    expectAgree(text, InputFormat::Scene, "round " + std::to_string(round));
  }
}

TEST(ReadPaths, FastPathReadsGeoJsonPositionsWithAltitudes) {
  std::mt19937_64 rng(11);
  for (int round = 0; round < 100; ++round) {
    geometry::Ring ring;
    const std::string text =
        R"({"type": "Feature", "properties": {"n": 1}, "geometry": {"type": "Polygon", "coordinates": [)" +
        ringText(rng, 3 + rng() % 200, true, ring) + "]}}";
    if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
    const std::optional<Scene> one = onePass(text, InputFormat::GeoJson);
    ASSERT_TRUE(one) << text.substr(0, 400);
    EXPECT_EQ(one->road.rings.at(0), ring);
    expectAgree(text, InputFormat::GeoJson, "round " + std::to_string(round));
  }
}

/// 15 to 19 significant digits with powers of ten within 10^±22 (the fast path's extended
/// precision branch and its fallback near halfway points), and more digits (from_chars):
/// every value as from_chars reads it.
TEST(ReadPaths, LongDecimalsReadAsFromChars) {
  std::mt19937_64 rng(13);
  std::string text = R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [)";
  std::vector<double> expected;
  for (int i = 0; i < 100000; ++i) {
    const int digits = 15 + static_cast<int>(rng() % 8);  // 15..22
    std::string mantissa = std::to_string(1 + rng() % 9);
    while (static_cast<int>(mantissa.size()) < digits)
      mantissa += static_cast<char>('0' + rng() % 10);
    // The point somewhere in the digits, or an exponent, keeping |v| <= 1e15.
    std::string number;
    if (rng() % 2) {
      const std::size_t intDigits = 1 + rng() % 14;
      number = mantissa.substr(0, intDigits) + "." + mantissa.substr(intDigits);
    } else {
      number = mantissa + "e-" + std::to_string(digits - 15 + static_cast<int>(rng() % 30));
    }
    if (rng() % 2) number = "-" + number;
    double v = 0.0;
    std::from_chars(number.data(), number.data() + number.size(), v);
    expected.push_back(v);
    text += (i % 2 ? ", " : i ? "], [" : "[") + number;
  }
  text += "]]}}";
  const std::optional<Scene> one = onePass(text, InputFormat::Scene);
  ASSERT_TRUE(one);
  const geometry::Ring& ring = one->road.rings.at(0);
  ASSERT_EQ(ring.size() * 2, expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(ring[i / 2][static_cast<glm::length_t>(i % 2)], expected[i]) << i;
  }
}

/// A random scene with all the parts a file can have.
Scene randomScene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coordinate(-1e4, 1e4);
  Scene scene;
  const std::size_t rings = 1 + rng() % 3;
  for (std::size_t r = 0; r < rings; ++r) {
    geometry::Ring ring(rng() % 50 + (r == 0 ? 3 : 1));
    for (glm::dvec2& p : ring) p = {coordinate(rng), coordinate(rng)};
    scene.road.rings.push_back(std::move(ring));
  }
  if (rng() % 2) scene.road.corners.push_back({0, 1, 2.5});
  if (rng() % 2) scene.roadExtra["surface"] = "gravel";
  const std::size_t cars = rng() % 3;
  for (std::size_t c = 0; c < cars; ++c) {
    Car car;
    if (rng() % 2) car.name = "car " + std::to_string(c);
    if (rng() % 2) car.color = "#a0b0c0";
    if (rng() % 2) car.size = glm::dvec2(4.0, 2.0);
    car.track.closed = rng() % 2;
    for (int k = 0; k < 2 + static_cast<int>(rng() % 4); ++k) {
      anim::Keyframe key;
      key.position = {coordinate(rng), coordinate(rng)};
      key.headingDeg = coordinate(rng);
      key.speed = std::abs(coordinate(rng)) / 100;
      key.duration = 0.5 + std::abs(coordinate(rng)) / 1e3;
      key.mode = static_cast<anim::Mode>(rng() % 3);
      car.track.keyframes.push_back(key);
    }
    if (rng() % 2) car.extra["driver"] = {{"name", "Zo\u00eb"}, {"laps", 3}};
    scene.cars.push_back(std::move(car));
  }
  if (rng() % 2) {
    Settings settings;
    settings.carsShown = static_cast<int>(rng() % 6);
    if (rng() % 2) settings.previewLevel = 2;
    scene.settings = settings;
  }
  if (rng() % 2) scene.extra["note"] = {1, 2.5, "three", nullptr, true};
  return scene;
}

TEST(ReadPaths, SerializedScenesReadInOnePassToTheTwoPassScene) {
  std::mt19937_64 rng(3);
  for (int round = 0; round < 200; ++round) {
    const Scene scene = randomScene(rng);
    const std::string v1 = serializeScene(scene);
    const std::optional<Scene> one = onePass(v1, InputFormat::Scene);
    ASSERT_TRUE(one) << v1;
    EXPECT_TRUE(*one == scene);
    expectAgree(v1, InputFormat::Scene, "scene v1, round " + std::to_string(round));
    expectAgree(v1, InputFormat::Detect, "scene v1 detected, round " + std::to_string(round));

    const std::string geojson = serializeGeoJson(scene);
    const std::optional<Scene> oneGeo = onePass(geojson, InputFormat::GeoJson);
    ASSERT_TRUE(oneGeo) << geojson;
    EXPECT_TRUE(oneGeo->road == scene.road);
    EXPECT_TRUE(oneGeo->cars == scene.cars);
    expectAgree(geojson, InputFormat::GeoJson, "GeoJSON, round " + std::to_string(round));
    expectAgree(geojson, InputFormat::Detect, "GeoJSON detected, round " + std::to_string(round));
  }
}

TEST(ReadPaths, GeoJsonShapesAndMemberOrders) {
  const std::string ring = "[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]";
  const std::string roadloop =
      R"("roadloop": {"cars": [{"keyframes": [{"position": [1, 1]}, {"position": [2, 2]}]}], "corners": [{"ring": 0, "vertex": 2, "sharpness": 10}], "x": 1})";
  const std::vector<std::string> texts = {
      R"({"type": "Polygon", "coordinates": [)" + ring + "]}",
      R"({"type": "Polygon", "bbox": [0, 0, 10, 10], "coordinates": [)" + ring + "], " + roadloop +
          "}",
      R"({"type": "Polygon", )" + roadloop + R"(, "coordinates": [)" + ring + "]}",
      R"({"type": "Feature", "id": "a", )" + roadloop +
          R"(, "geometry": {"type": "Polygon", "roadloop": 5, "coordinates": [)" + ring +
          R"(]}, "properties": {"k": [1, {"v": null}]}})",
      R"({"type": "FeatureCollection", "name": "n", "features": [{"type": "Feature", "properties": null, "geometry": {"type": "Polygon", "coordinates": [)" +
          ring + R"(]}}], "crs": {"type": "name"}})",
      // Layouts the one pass leaves to the two: "type" not first, several features, a
      // Polygon in a collection, a scene-like root detected.
      R"({"coordinates": [)" + ring + R"(], "type": "Polygon"})",
      R"({"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": {"type": "Polygon", "coordinates": []}}, {"type": "Feature"}]})",
      R"({"type": "FeatureCollection", "features": [{"type": "Polygon", "coordinates": [[[0, 0]]]}]})",
      R"({"type": "Feature", "geometry": null})",
      R"({"type": "Polygon", "coordinates": [)" + ring + R"(], "format": "roadloop-scene"})",
      // Defects the one pass meets: corners naming a vertex the road lacks, a duplicate key.
      R"({"type": "Polygon", "roadloop": {"corners": [{"ring": 0, "vertex": 9, "sharpness": 1}]}, "coordinates": [)" +
          ring + "]}",
      R"({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [], "coordinates": []}})",
  };
  for (std::size_t i = 0; i < texts.size(); ++i) {
    for (const InputFormat format : {InputFormat::GeoJson, InputFormat::Detect}) {
      expectAgree(texts[i], format, "text " + std::to_string(i));
    }
  }
  EXPECT_TRUE(onePass(texts[1], InputFormat::GeoJson));
  EXPECT_TRUE(onePass(texts[3], InputFormat::GeoJson));
  EXPECT_TRUE(onePass(texts[4], InputFormat::GeoJson));
  EXPECT_FALSE(onePass(texts[9], InputFormat::Detect));  // a "format" member: a scene
  const Scene corners = parseScene(texts[2], "t.json", InputFormat::GeoJson);
  ASSERT_EQ(corners.road.corners.size(), 1u);
  EXPECT_EQ(corners.road.corners[0].vertex, 2u);
}

/// Where the text differs from a valid one, every kind of defect: one pass and parseScene agree
/// with the two passes (the reported error) on every mutation of serialized scenes.
TEST(ReadPaths, MutatedTextsAgree) {
  std::mt19937_64 rng(5);
  static const char* kInserts[] = {
      ",", "]", "[", "}", "{",    "\"",           "-",  "0",    "01", "1e999", "2e15",
      ".", "e", "x", " ", "null", "\"loop\": []", "\\", "\xC3", "1.5"};
  for (int round = 0; round < 300; ++round) {
    const Scene scene = randomScene(rng);
    const bool geojson = rng() % 2;
    std::string text = geojson ? serializeGeoJson(scene) : serializeScene(scene);
    const std::size_t at = rng() % text.size();
    switch (rng() % 3) {
      case 0:
        text.erase(at, 1 + rng() % 3);
        break;
      case 1:
        text.insert(at, kInserts[rng() % std::size(kInserts)]);
        break;
      default:
        text[at] = kInserts[rng() % std::size(kInserts)][0];
    }
    const InputFormat format = geojson ? InputFormat::GeoJson : InputFormat::Scene;
    expectAgree(text, format, "round " + std::to_string(round) + ": " + text);
    expectAgree(text, InputFormat::Detect, "detect, round " + std::to_string(round));
  }
}

/// The scene reader's fuzz corpus (byte 0 picks the format, as in the harness).
TEST(ReadPaths, FuzzCorpusAgrees) {
  const std::filesystem::path dir =
      std::filesystem::path(ROADLOOP_SOURCE_DIR) / "fuzz" / "corpus" / "scene_reader";
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string data = bytes.str();
    if (data.empty()) continue;
    constexpr InputFormat kFormats[] = {InputFormat::Scene, InputFormat::GeoJson,
                                        InputFormat::Detect};
    expectAgree(std::string_view(data).substr(1), kFormats[static_cast<unsigned char>(data[0]) % 3],
                entry.path().filename().string());
    ++files;
  }
  EXPECT_GT(files, 100u);
}

/// LINE:COL of byte `offset` (ASCII text).
std::string lineColumn(std::string_view text, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

std::string errorOf(const std::string& text, InputFormat format) {
  try {
    parseScene(text, "t.json", format);
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no error)";
}

/// A bad number in place of each coordinate of a ring read by the fast path: the message and
/// place the reader's rules give (syntax errors from the validating pass, value errors from the
/// value readers), written out here.
TEST(ReadPaths, BadNumberAtEveryPlaceOfARing) {
  struct Bad {
    const char* text;
    std::size_t column;   ///< where in it the error points
    const char* message;  ///< after "t.json:L:C: PATH: "
  };
  const Bad kBad[] = {
      {"01", 0, "invalid number: leading zeros are not allowed"},
      {"1.", 2, "invalid number: expected a digit after '.'"},
      {"-", 0, "invalid number: expected a digit after '-'"},
      {"1e", 2, "invalid number: expected a digit in the exponent"},
      {"+1", 0, "invalid number: a leading '+' is not allowed"},
      {".5", 0, "invalid number: a digit must come before '.'"},
      {"1.5x", 3, "invalid number: unexpected 'x'"},
      {"NaN", 0, "invalid literal \"NaN\" (NaN and Infinity are not JSON numbers)"},
      {"1e400", 0, "number out of range (too large for a double)"},
      {"-1e-400", 0, "number out of range (too small: it would round to 0)"},
      {"2e15", 0, "number out of range: magnitude above 1e15 (got 2e15)"},
      {"-1000000000000000.5", 0,
       "number out of range: magnitude above 1e15 (got -1000000000000000.5)"},
      {"true", 0, "expected a number, got a boolean"},
      {"\"1\"", 0, "expected a number, got a string"},
  };
  constexpr std::size_t kPoints = 5;
  for (const bool geojson : {false, true}) {
    for (const Bad& bad : kBad) {
      for (std::size_t i = 0; i < kPoints; ++i) {
        for (std::size_t k = 0; k < 2; ++k) {
          std::string text = geojson ? "{\"type\": \"Polygon\", \"coordinates\": [[\n"
                                     : "{\"format\": \"roadloop-scene\", \"version\": 1,\n"
                                       "\"road\": {\"loop\": [\n";
          std::size_t at = 0;
          for (std::size_t j = 0; j < kPoints; ++j) {
            text += j ? ",\n  [" : "  [";
            for (std::size_t c = 0; c < 2; ++c) {
              if (c) text += ", ";
              if (j == i && c == k) {
                at = text.size() + bad.column;
                text += bad.text;
              } else {
                text += std::to_string(j * 10 + c) + ".25";
              }
            }
            text += "]";
          }
          text += geojson ? "\n]]}\n" : "\n]}}\n";
          const std::string path = std::string(geojson ? "coordinates[0]" : "road.loop") + "[" +
                                   std::to_string(i) + "][" + std::to_string(k) + "]";
          EXPECT_EQ(errorOf(text, geojson ? InputFormat::GeoJson : InputFormat::Scene),
                    "t.json:" + lineColumn(text, at) + ": " + path + ": " + bad.message)
              << text;
        }
      }
    }
  }
}

/// Broken structure inside a ring: the same messages at every place.
TEST(ReadPaths, BrokenPointAtEveryPlaceOfARing) {
  struct Bad {
    const char* text;    ///< replaces the point
    std::size_t column;  ///< where in it the error points
    bool atPoint;        ///< the path is the point's (else the coordinate's [0])
    const char* message;
  };
  const Bad kBad[] = {
      {"[1, 2, 3]", 0, true, "a point must be [x, y]: got more than 2 numbers"},
      {"[1]", 0, true, "a point must be [x, y]: got 1 number"},
      {"[]", 0, true, "a point must be [x, y]: got 0 numbers"},
      {"[1, 2,]", 6, true, "trailing comma before ']'"},
      {"[1 2]", 3, true, "expected ',' or ']' after an array element"},
      {"{}", 0, true, "expected a point [x, y], got an object"},
      {"[[1], 2]", 1, false, "expected a number, got an array"},
  };
  constexpr std::size_t kPoints = 4;
  for (const Bad& bad : kBad) {
    for (std::size_t i = 0; i < kPoints; ++i) {
      std::string text = "{\"format\": \"roadloop-scene\", \"version\": 1, \"road\": {\"loop\": [";
      std::size_t at = 0;
      for (std::size_t j = 0; j < kPoints; ++j) {
        if (j) text += ", ";
        if (j == i) {
          at = text.size() + bad.column;
          text += bad.text;
        } else {
          text += "[" + std::to_string(j) + ", 1]";
        }
      }
      text += "]}}";
      const std::string path = "road.loop[" + std::to_string(i) + "]" + (bad.atPoint ? "" : "[0]");
      EXPECT_EQ(errorOf(text, InputFormat::Scene),
                "t.json:" + lineColumn(text, at) + ": " + path + ": " + bad.message)
          << text;
    }
  }
}

/// A syntax error after a value error: the syntax error is reported (the two-pass rule), though
/// the one pass meets the value error first.
TEST(ReadPaths, SyntaxErrorLaterWinsOverValueErrorEarlier) {
  const std::string text =
      "{\"format\": \"roadloop-scene\", \"version\": 1, \"road\": {\"loop\": [[2e15, 0], [1, 1], "
      "[2, 0]]}, \"cars\": [01]}";
  EXPECT_EQ(errorOf(text, InputFormat::Scene),
            "t.json:" + lineColumn(text, text.find("01")) +
                ": cars[0]: invalid number: leading zeros are not allowed");
}

/// The file streams to `scene`, read in one pass as it streams (`inOnePass`) or read again
/// whole.
void expectStreamsTo(std::string_view text, InputFormat format,
                     const detail::StreamOptions& options, bool inOnePass, const Scene& scene,
                     std::size_t statSize = SIZE_MAX) {
  detail::StreamStats stats;
  const Outcome out = streamed(text, format, options, &stats, statSize);
  ASSERT_TRUE(out.scene) << out.error;
  EXPECT_EQ(stats.streamed, inOnePass) << text;
  EXPECT_TRUE(*out.scene == scene) << text;
}

/// A valid file streams in one pass to the scene written, not read again, whatever its format
/// and however small the reads, once the slack holds its longest token.
TEST(Streamed, ValidFilesStreamToTheSceneWithoutReadingAgain) {
  std::mt19937_64 rng(11);
  for (int round = 0; round < 200; ++round) {
    const Scene scene = randomScene(rng);
    for (const bool geojson : {false, true}) {
      const std::string text = geojson ? serializeGeoJson(scene) : serializeScene(scene);
      const InputFormat format = geojson ? InputFormat::GeoJson : InputFormat::Scene;
      for (const InputFormat as : {format, InputFormat::Detect}) {
        expectStreamsTo(text, as, {3 + rng() % 64, 64, 4096}, true,
                        parseScene(text, "t.json", format));
      }
    }
  }
}

/// A large file is read a chunk at a time and what the reader has left behind is given back:
/// it never holds more than a chunk, the slack twice and a page of text (at the defaults,
/// about 6 MiB whatever the file's size), and reads the scene parseScene reads.
TEST(Streamed, ALargeFileHoldsAFewChunksAtATime) {
  Scene scene;
  geometry::Ring ring(200000);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const double t = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(ring.size());
    ring[i] = {std::cos(t) * (100.0 + 0.001 * static_cast<double>(i % 7)), std::sin(t) * 100.0};
  }
  scene.road.rings.push_back(std::move(ring));
  const detail::StreamOptions options{65536, 4096, 8192};
  for (const bool geojson : {false, true}) {
    const std::string text = geojson ? serializeGeoJson(scene) : serializeScene(scene);
    ASSERT_GT(text.size(), 100 * options.chunk);
    detail::StreamStats stats;
    const Outcome out =
        streamed(text, geojson ? InputFormat::GeoJson : InputFormat::Scene, options, &stats);
    ASSERT_TRUE(out.scene) << out.error;
    EXPECT_TRUE(stats.streamed);
    EXPECT_TRUE(out.scene->road == scene.road);
    EXPECT_GE(stats.reads, text.size() / options.chunk);
    EXPECT_LE(stats.maxHeld, options.chunk + 2 * options.slack + options.page);
  }
}

/// A token longer than the slack may be cut by the end of a read: the file is read again whole
/// and gives the same scene.
TEST(Streamed, ATokenLongerThanTheSlackIsReadAgainWhole) {
  std::mt19937_64 rng(2);
  Scene scene = randomScene(rng);
  Car car;
  car.name = std::string(5000, 'n');
  car.track.keyframes.resize(2);
  car.track.keyframes[1].position = {1, 1};
  scene.cars.push_back(car);
  const std::string text = serializeScene(scene);
  expectStreamsTo(text, InputFormat::Scene, {256, 64, 4096}, false, scene);
}

/// A file longer than fstat said when it was opened (written to meanwhile) is read again whole:
/// what it holds then is what is read, a scene or an error. A shorter one streams to its end.
TEST(Streamed, AFileThatGrewIsReadAgainWholeAndOneThatShrankToItsEnd) {
  std::mt19937_64 rng(4);
  const Scene scene = randomScene(rng);
  const std::string text = serializeScene(scene);
  for (const std::string& tail : {std::string(40, ' '), std::string("  x")}) {
    const std::string grown = text + tail;
    detail::StreamStats stats;
    const Outcome out = streamed(grown, InputFormat::Scene, {64, 32, 4096}, &stats, text.size());
    EXPECT_FALSE(stats.streamed);
    expectSameOutcome(out, twoPasses(grown, InputFormat::Scene), "grown by " + tail);
    if (tail.back() == 'x') {
      EXPECT_NE(out.error.find("unexpected text after the JSON document"), std::string::npos);
    } else if (out.scene) {
      EXPECT_TRUE(*out.scene == scene);
    }
  }
  expectStreamsTo(text, InputFormat::Scene, {64, 32, 4096}, true, scene, text.size() + 500);
}

/// A byte order mark, then a scene or a defect: streamed as parseScene reads it (offsets,
/// lines and columns after the mark), however the first reads cut the mark itself.
TEST(Streamed, AByteOrderMarkIsSkippedHoweverTheReadsCutIt) {
  std::mt19937_64 rng(6);
  const Scene scene = randomScene(rng);
  const std::string bom = "\xEF\xBB\xBF";
  const std::string good = bom + serializeScene(scene);
  std::string bad = good;
  bad.insert(bad.size() / 2, "]");
  for (const std::string& text : {good, bad, bom, bom + " ", std::string("\xEF\xBB")}) {
    expectAgree(text, InputFormat::Scene, "with a byte order mark");
    expectAgree(text, InputFormat::Detect, "detected, with a byte order mark");
    for (std::size_t chunk = 1; chunk <= 5; ++chunk) {
      expectSameOutcome(streamed(text, InputFormat::Scene, {chunk, 64, 4096}),
                        twoPasses(text, InputFormat::Scene),
                        "byte order mark, reads of " + std::to_string(chunk));
    }
  }
}

/// Whitespace longer than the reads, anywhere: the same outcome as reading the text whole.
TEST(Streamed, LongWhitespaceAnywhere) {
  std::mt19937_64 rng(8);
  const Scene scene = randomScene(rng);
  const std::string text = serializeScene(scene);
  for (int round = 0; round < 40; ++round) {
    std::string spaced = text;
    const std::size_t at = round == 0 ? 0 : round == 1 ? spaced.size() : rng() % spaced.size();
    spaced.insert(at, std::string(1 + rng() % 9000, rng() % 2 ? ' ' : '\n'));
    expectAgree(spaced, InputFormat::Scene, "spaces at " + std::to_string(at));
    expectAgree(spaced, InputFormat::Detect, "detected, spaces at " + std::to_string(at));
  }
  // Text after the document, past more whitespace than any read holds: still refused.
  for (const std::size_t spaces : {1u, 100u, 9000u}) {
    const std::string tail = text + std::string(spaces, ' ') + "x";
    expectAgree(tail, InputFormat::Scene, "text after " + std::to_string(spaces) + " spaces");
    EXPECT_NE(streamed(tail, InputFormat::Scene, {64, 32, 4096}).error.find("unexpected text"),
              std::string::npos);
  }
}

/// A field of /proc/self/status in KiB (-1 when absent).
long statusKb(const char* field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(field) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) == 0) return std::atol(line.c_str() + prefix.size());
  }
  return -1;
}

/// Issue 10's bound on reading: loading a 10^6-vertex file (47 MB of text for 16 MB of
/// points) raises the resident set by at most twice the points (reading the whole text first,
/// as before, rose by 4x). The loading runs in a fresh process, this test's binary run again
/// for this test alone with ROADLOOP_STREAM_CHILD naming the file, so that no peak of this
/// process counts (a forked child inherits its parent's high-water mark, and resetting it by
/// /proc/self/clear_refs is not a given).
TEST(Streamed, LoadingALargeFileHoldsAtMostTwiceItsPoints) {
  if (const char* child = std::getenv("ROADLOOP_STREAM_CHILD")) {
    std::ofstream("/proc/self/clear_refs") << "5";  // where it works: the peak from here on
    const long before = statusKb("VmRSS");
    long points = 0, rise = -1;
    try {
      const Scene scene = loadScene(child);
      points = static_cast<long>(scene.road.rings.at(0).size());
      rise = statusKb("VmHWM") - before;
    } catch (...) {
    }
    std::printf("stream-child: %ld %ld\n", rise, points);
    return;
  }
  test::TempDir dir("stream-memory");
  const std::string path = dir.path("large.json");
  constexpr std::size_t kPoints = 1000000;
  {
    Scene scene;
    geometry::Ring ring(kPoints);
    for (std::size_t i = 0; i < kPoints; ++i) {
      const double t = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(kPoints);
      const double r = 1000.0 + (i % 2 ? 0.5 : 0.0) + 1e-7 * static_cast<double>(i);
      ring[i] = {r * std::cos(t), r * std::sin(t)};
    }
    scene.road.rings.push_back(std::move(ring));
    test::writeFile(path, serializeScene(scene));
  }
  ASSERT_GT(std::filesystem::file_size(path), 2 * kPoints * sizeof(glm::dvec2));
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string command =
      "ROADLOOP_STREAM_CHILD='" + path + "' '" + self +
      "' --gtest_filter=Streamed.LoadingALargeFileHoldsAtMostTwiceItsPoints";
  std::FILE* out = ::popen(command.c_str(), "r");
  ASSERT_NE(out, nullptr);
  long result[2] = {-1, 0};
  bool got = false;
  char line[512];
  while (std::fgets(line, sizeof line, out)) {
    got = got || std::sscanf(line, "stream-child: %ld %ld", &result[0], &result[1]) == 2;
  }
  EXPECT_EQ(::pclose(out), 0);
  ASSERT_TRUE(got) << command;
  ASSERT_EQ(result[1], static_cast<long>(kPoints));
  const double arraysKb = static_cast<double>(kPoints * sizeof(glm::dvec2)) / 1024.0;
  std::printf("reading %zu points rose the resident set by %.1f MiB (%.2f times the points)\n",
              kPoints, static_cast<double>(result[0]) / 1024.0,
              static_cast<double>(result[0]) / arraysKb);
  // ASan's shadow memory and allocator add about half the points again (1.84x measured, 1.27x
  // without); the whole text read first gives 4x with or without.
#if defined(__SANITIZE_ADDRESS__)
  constexpr double kBound = 2.75;
#else
  constexpr double kBound = 2.0;
#endif
  EXPECT_GT(result[0], 0);
  EXPECT_LE(static_cast<double>(result[0]), kBound * arraysKb);
}

}  // namespace
}  // namespace roadloop::scene
