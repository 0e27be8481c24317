// Reading scene v1 files: what loads, what round-trips, and what every kind of bad input
// reports (path and LINE:COL), including the hostile inputs (deep nesting, bad UTF-8).

#include "roadloop/scene/io.hpp"

#include "support/files.hpp"
#include "support/process.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

using roadloop::test::dataPath;
using roadloop::test::readFile;
using roadloop::test::TempDir;
using roadloop::test::writeFile;

/// LINE:COL of byte `offset`, columns counting code points (what the reader promises).
std::string lineColumn(std::string_view text, std::size_t offset) {
  int line = 1;
  int column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      line++;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      column++;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

FileError parseError(std::string_view text) {
  try {
    parseScene(text, "t.json", InputFormat::Scene);
  } catch (const FileError& e) {
    return e;
  }
  ADD_FAILURE() << "no FileError for: " << text.substr(0, 300);
  return FileError(FileError::Kind::Parse, "", 0, 0, "", "no error");
}

// ---------------------------------------------------------------------------------------
// Valid scenes

TEST(LoadScene, ReadsEveryFieldOfTheFullFixture) {
  const Scene s = loadScene(dataPath("full_scene.json"));
  ASSERT_EQ(s.road.rings.size(), 2u);
  EXPECT_EQ(s.road.rings[0], (geometry::Ring{{0, 0}, {100, 0}, {100, 60.5}, {0, 60.5}}));
  EXPECT_EQ(s.road.rings[1], (geometry::Ring{{20, 20}, {80, 20}, {80, 40}, {20, 40}}));

  ASSERT_EQ(s.cars.size(), 2u);
  const Car& red = s.cars[0];
  EXPECT_EQ(red.name, "red");
  EXPECT_EQ(red.color, "#d03030");
  EXPECT_TRUE(red.track.closed);
  EXPECT_EQ(red.size, glm::dvec2(4.0, 2.0));
  ASSERT_EQ(red.track.keyframes.size(), 3u);
  EXPECT_EQ(red.track.keyframes[0].speed, 1.5);
  EXPECT_EQ(red.track.keyframes[1].mode, anim::Mode::Bezier);
  EXPECT_EQ(red.track.keyframes[1].duration, 2.5);
  EXPECT_EQ(red.track.keyframes[1].headingDeg, 90.0);
  EXPECT_EQ(red.track.keyframes[2].mode, anim::Mode::Circular);
  EXPECT_EQ(red.track.keyframes[2].duration, 0.1);
  ASSERT_EQ(red.keyframeExtra.size(), 3u);
  EXPECT_EQ(red.keyframeExtra[0]["label"], "start");
  EXPECT_TRUE(red.keyframeExtra[1].empty());
  EXPECT_EQ(red.keyframeExtra[2]["note"]["nested"][7], "x\ty\u00e9\U0001F697");
  EXPECT_EQ(red.extra["driver"]["name"], "Zo\u00eb");

  // Absent optional fields stay absent; keyframe fields take their defaults.
  const Car& plain = s.cars[1];
  EXPECT_FALSE(plain.name);
  EXPECT_FALSE(plain.color);
  EXPECT_FALSE(plain.size);
  EXPECT_FALSE(plain.track.closed);
  EXPECT_TRUE(plain.keyframeExtra.empty());
  EXPECT_EQ(plain.track.keyframes[0].headingDeg, -720.25);
  EXPECT_EQ(plain.track.keyframes[1],
            (anim::Keyframe{{50, 50.123456789012345}, 0.0, 0.0, anim::Mode::Linear, 1.0}));

  ASSERT_TRUE(s.settings);
  EXPECT_EQ(s.settings->carsShown, 2);
  EXPECT_EQ(s.settings->previewLevel, 4);
  EXPECT_EQ(s.settings->extra["theme"], "dark");
  EXPECT_EQ(s.roadExtra["surface"]["lanes"], 2);

  // Unknown top-level keys keep their file order.
  std::vector<std::string> keys;
  for (const auto& [k, v] : s.extra.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"comment", "last"}));
}

TEST(LoadScene, MinimalSceneHasNoCarsAndNoSettings) {
  const Scene s = loadScene(dataPath("minimal.json"));
  EXPECT_EQ(s.road.rings.size(), 1u);
  EXPECT_TRUE(s.cars.empty());
  EXPECT_FALSE(s.settings);
  EXPECT_TRUE(s.extra.empty());
  const std::string text = serializeScene(s);
  EXPECT_NE(text.find("\"cars\": []"), std::string::npos) << text;
  EXPECT_EQ(text.find("settings"), std::string::npos) << text;
  EXPECT_EQ(text.find("holes"), std::string::npos) << text;
}

TEST(LoadScene, EmptyLoopAndTinyRingsLoadForValidateToJudge) {
  const Scene empty = parseScene(R"({"format": "roadloop-scene", "version": 1,
      "road": {"loop": [], "holes": [[[1, 1]], []]}})",
                                 "t.json", InputFormat::Scene);
  ASSERT_EQ(empty.road.rings.size(), 3u);
  EXPECT_TRUE(empty.road.rings[0].empty());
  EXPECT_EQ(empty.road.rings[1].size(), 1u);
  // A figure-eight is a bad road, not a bad file.
  const Scene eight = parseScene(R"({"format": "roadloop-scene", "version": 1,
      "road": {"loop": [[0, 0], [1, 1], [1, 0], [0, 1]]}})",
                                 "t.json", InputFormat::Scene);
  EXPECT_EQ(eight.road.rings[0].size(), 4u);
}

TEST(LoadScene, AcceptsEdgeNumbersAndABom) {
  const Scene s = parseScene(
      "\xEF\xBB\xBF{\"format\": \"roadloop-scene\", \"version\": 1, \"road\": {\"loop\": "
      "[[1e-310, -0], [0e-400, 1E+15], [-1e15, 0.000001], [123456789012345, -2.5e-3]]}}",
      "t.json", InputFormat::Scene);
  const geometry::Ring& r = s.road.rings[0];
  EXPECT_EQ(r[0].x, 1e-310);  // subnormal: representable, so not an underflow
  EXPECT_EQ(r[1], glm::dvec2(0.0, 1e15));
  EXPECT_EQ(r[2], glm::dvec2(-1e15, 0.000001));
  EXPECT_EQ(r[3], glm::dvec2(123456789012345.0, -2.5e-3));
}

TEST(LoadScene, HeadingsTakeAnyFiniteDouble) {
  // SPEC section 2: the 1e15 limit does not apply to heading_deg; they round-trip exactly.
  const Scene s = parseScene(
      R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [[0, 0], [1, 0], [1, 1]]},
          "cars": [{"keyframes": [{"position": [0, 0], "heading_deg": 1.7e308},
                                  {"position": [1, 1], "heading_deg": -1.7976931348623157e308},
                                  {"position": [1, 0], "heading_deg": -1e16}]}]})",
      "t.json", InputFormat::Scene);
  const auto& k = s.cars.at(0).track.keyframes;
  EXPECT_EQ(k[0].headingDeg, 1.7e308);
  EXPECT_EQ(k[1].headingDeg, -std::numeric_limits<double>::max());
  EXPECT_EQ(k[2].headingDeg, -1e16);
  EXPECT_EQ(parseScene(serializeScene(s), "back.json", InputFormat::Scene), s);
}

TEST(LoadScene, ColumnsCountCodePointsAndSkipTheBom) {
  // {"é": "😀", "format": 1  -> the 1 is the 22nd character (26th byte).
  FileError e = parseError("{\"\xC3\xA9\": \"\xF0\x9F\x98\x80\", \"format\": 1, \"version\": 1}");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.column(), 22);
  e = parseError("\xEF\xBB\xBF{\"format\": 1}");
  EXPECT_EQ(e.column(), 12);
  EXPECT_STREQ(e.what(),
               "t.json:1:12: format: expected the string \"roadloop-scene\", got a number");
  e = parseError("{\n  \"format\": \"roadloop-scene\",\r\n  \"version\": 2\n}");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 14);
}

// ---------------------------------------------------------------------------------------
// Round trip

TEST(RoundTrip, FullSceneWithUnknownKeysAtEveryLevel) {
  const Scene loaded = loadScene(dataPath("full_scene.json"));
  const std::string first = serializeScene(loaded);
  const Scene again = parseScene(first, "saved.json", InputFormat::Scene);
  EXPECT_EQ(again, loaded);
  const std::string second = serializeScene(again);
  EXPECT_EQ(second, first);
  EXPECT_EQ(first.back(), '\n');

  // Unknown keys come back at their level, with their types (3 stays 3, 2.0 stays 2.0).
  EXPECT_TRUE(again.extra["last"][1][1][0].is_number_integer());
  EXPECT_TRUE(again.cars[0].keyframeExtra[2]["note"]["nested"][1].is_number_float());
  EXPECT_EQ(again.cars[0].keyframeExtra[2]["note"]["nested"][3].get<double>(), 1e300);
  EXPECT_EQ(again.settings->extra["theme"], "dark");
  EXPECT_EQ(again.roadExtra["surface"]["friction"].get<double>(), 0.8);
}

TEST(RoundTrip, WriterLayoutIsStableAndReadable) {
  const std::string text = serializeScene(loadScene(dataPath("full_scene.json")));
  // Known keys in a fixed order, unknown ones after them.
  const std::vector<std::string> order = {"\"format\"",   "\"version\"", "\"road\"", "\"cars\"",
                                          "\"settings\"", "\"comment\"", "\"last\""};
  std::size_t at = 0;
  for (const std::string& key : order) {
    const std::size_t next = text.find("\n  " + key + ": ", at);
    ASSERT_NE(next, std::string::npos) << key << " in\n" << text;
    at = next;
  }
  EXPECT_EQ(text.rfind("{\n  \"format\": \"roadloop-scene\",\n  \"version\": 1,\n", 0), 0u);
  // Points compact, one per line; keyframes without unknown keys on one line.
  EXPECT_NE(text.find("\n      [100, 60.5],\n"), std::string::npos) << text;
  EXPECT_NE(text.find("{\"position\": [90, 10], \"heading_deg\": 90, \"speed\": 2, \"mode\": "
                      "\"bezier\", \"duration\": 2.5}"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\"size\": [4, 2]"), std::string::npos);
  EXPECT_EQ(text.find('\t'), std::string::npos);
}

TEST(RoundTrip, ProgrammaticSceneComesBackEqual) {
  Scene s;
  s.road.rings = {{{0.1, 0.2}, {1e15, -1e15}, {3.0, -0.0}, {1e-300, 2.0 / 3.0}},
                  {{0.3, 0.3}, {0.4, 0.3}, {0.4, 0.4}}};
  Car car;
  car.name = "quote \" backslash \\ newline \n tab \t unicode \u00e9 nul-free";
  car.color = "#A0b0C0";
  car.size = glm::dvec2(0.5, 1e-9);
  car.track.closed = false;
  car.track.keyframes = {{{1, 2}, 359.999, 0.0, anim::Mode::Circular, 1e-9},
                         {{3, 4}, -1e15, 1e15, anim::Mode::Bezier, 1e15}};
  car.extra["z"] = Extra::array({1, -2, 3.5, "s", nullptr, Extra::object()});
  car.keyframeExtra = {Extra::object(), Extra({{"k", {{"deep", Extra::array()}}}})};
  s.cars = {car, car};
  s.cars[1].keyframeExtra.clear();
  s.settings = Settings{};
  s.settings->previewLevel = 0;
  s.extra["\u00fcber key"] = 1.0;
  s.roadExtra["w"] = false;

  const std::string text = serializeScene(s);
  const Scene back = parseScene(text, "t.json", InputFormat::Scene);
  EXPECT_EQ(back, s) << text;
  EXPECT_EQ(serializeScene(back), text);
  EXPECT_FALSE(back.settings->carsShown);
  EXPECT_TRUE(back.extra["\u00fcber key"].is_number_float());
}

TEST(RoundTrip, UnknownKeySpelledLikeAKnownOneIsNotWrittenTwice) {
  Scene s = loadScene(dataPath("minimal.json"));
  s.extra["version"] = 7;
  s.roadExtra["loop"] = 1;
  const std::string text = serializeScene(s);
  EXPECT_NO_THROW(parseScene(text, "t.json", InputFormat::Scene)) << text;
  EXPECT_EQ(text.find("7"), std::string::npos);
}

TEST(RoundTrip, NonFiniteNumbersAreRefusedByTheWriter) {
  Scene s = loadScene(dataPath("full_scene.json"));
  s.cars[1].track.keyframes[0].speed = std::nan("");
  try {
    serializeScene(s);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.kind(), FileError::Kind::Write);
    EXPECT_EQ(e.path(), "cars[1].keyframes[0].speed");
  }
}

// ---------------------------------------------------------------------------------------
// Bad input: one table, each case names the token the error must point at.

struct BadCase {
  const char* name;
  std::string text;
  std::string token;  ///< the error is at its first byte (plus delta); "" = end of text
  int delta = 0;
  std::string path;
  std::string message;  ///< a part of what is wrong
  int nth = 0;          ///< which occurrence of token
};

std::ostream& operator<<(std::ostream& out, const BadCase& c) {
  return out << c.name;
}

const std::string kHead =
    R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [[0, 0], [1, 0], [1, 1]]})";

std::string scene(const std::string& rest) {
  return kHead + rest + "}";
}
std::string withCars(const std::string& cars) {
  return scene(", \"cars\": " + cars);
}
std::string withCar(const std::string& members) {
  return withCars(R"([{"keyframes": [{"position": [0, 0]}, {"position": [1, 1]}])" + members +
                  "}]");
}
std::string withKeyframe(const std::string& keyframe) {
  return withCars(R"([{"keyframes": [)" + keyframe + R"(, {"position": [1, 1]}]}])");
}
std::string withLoop(const std::string& loop) {
  return R"({"format": "roadloop-scene", "version": 1, "road": {"loop": )" + loop + "}}";
}
std::string withVersion(const std::string& version) {
  return R"({"format": "roadloop-scene", "version": )" + version +
         R"(, "road": {"loop": [[0, 0], [1, 0], [1, 1]]}})";
}
std::string withSettings(const std::string& settings) {
  return scene(", \"settings\": " + settings);
}

const std::vector<BadCase> kBadCases = {
    // Syntax
    {"Empty", "", "", 0, "(root)", "unexpected end of input"},
    {"WhitespaceOnly", " \n  ", "", 0, "(root)", "unexpected end of input"},
    {"Truncated", R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [[0, 0], [1,)", "",
     0, "road.loop[1][1]", "unexpected end of input"},
    {"TruncatedInString", R"({"format": "roadl)", "\"roadl", 0, "format", "unterminated string"},
    {"TruncatedAfterKey", R"({"format")", "", 0, "format", "expected ':'"},
    {"TruncatedObject", kHead, "", 0, "(root)", "unexpected end of input; expected ',' or '}'"},
    {"MissingComma", R"({"format": "roadloop-scene" "version": 1})", "\"version\"", 0, "(root)",
     "expected ',' or '}'"},
    {"MissingColon", R"({"format" "roadloop-scene"})", "\"roadloop", 0, "format", "expected ':'"},
    {"TrailingCommaObject", R"({"format": "roadloop-scene",})", "}", 0, "(root)", "trailing comma"},
    {"TrailingCommaArray", withLoop("[[0, 0], [1, 0],]"), ",]", 1, "road.loop", "trailing comma"},
    {"LineComment", "{\"format\": \"roadloop-scene\", // note\n \"version\": 1}", "//", 0, "(root)",
     "comments are not allowed"},
    {"BlockComment", "/* c */ {}", "/*", 0, "(root)", "comments are not allowed"},
    {"LeadingZero", withLoop("[[01, 0]]"), "01", 0, "road.loop[0][0]", "leading zeros"},
    {"LeadingPlus", withLoop("[[+1, 0]]"), "+1", 0, "road.loop[0][0]", "leading '+'"},
    {"LeadingDot", withLoop("[[.5, 0]]"), ".5", 0, "road.loop[0][0]", "digit must come before"},
    {"DotWithoutDigit", withLoop("[[1., 0]]"), "1.,", 2, "road.loop[0][0]",
     "expected a digit after '.'"},
    {"ExponentWithoutDigit", withLoop("[[1e, 0]]"), "1e,", 2, "road.loop[0][0]", "exponent"},
    {"HexNumber", withLoop("[[0x10, 0]]"), "0x10", 1, "road.loop[0][0]", "unexpected 'x'"},
    {"TrailingGarbage", kHead + "} x", " x", 1, "(root)", "unexpected text after"},
    {"TwoDocuments", kHead + "}{}", "}{", 1, "(root)", "unexpected text after"},
    {"SingleQuotes", "{'format': 1}", "'", 0, "(root)", "double quotes"},
    {"UnquotedKey", "{format: 1}", "format", 0, "(root)", "double quotes"},
    {"TabInString", withCar(", \"name\": \"a\tb\""), "\t", 0, "cars[0].name", "U+0009"},
    {"NewlineInString", withCar(", \"name\": \"a\nb\""), "\"a", 0, "cars[0].name",
     "unterminated string"},
    {"BadEscape", withCar(R"(, "name": "a\xb")"), "\\x", 0, "cars[0].name", "invalid escape \\x"},
    {"BadUnicodeEscape", withCar(R"(, "name": "\u12G4")"), "G4", 0, "cars[0].name", "4 hex digits"},
    {"TruncatedLiteral", withCar(R"(, "closed": tru)"), "tru", 0, "cars[0].closed",
     "invalid literal \"tru\""},
    {"CapitalTrue", withCar(R"(, "closed": True)"), "True", 0, "cars[0].closed",
     "invalid literal \"True\""},
    {"Undefined", withCar(R"(, "name": undefined)"), "undefined", 0, "cars[0].name",
     "invalid literal"},
    // Not-a-number and infinity, however spelled
    {"NaN", withLoop("[[NaN, 0]]"), "NaN", 0, "road.loop[0][0]", "NaN and Infinity"},
    {"LowerNan", withLoop("[[nan, 0]]"), "nan", 0, "road.loop[0][0]", "NaN and Infinity"},
    {"UpperNan", withLoop("[[0, NAN]]"), "NAN", 0, "road.loop[0][1]", "NaN and Infinity"},
    {"MinusNan", withLoop("[[-nan, 0]]"), "-nan", 0, "road.loop[0][0]", "NaN and Infinity"},
    {"Infinity", withLoop("[[Infinity, 0]]"), "Infinity", 0, "road.loop[0][0]", "NaN and Infinity"},
    {"MinusInfinity", withLoop("[[-Infinity, 0]]"), "-Infinity", 0, "road.loop[0][0]",
     "NaN and Infinity"},
    {"PlusInfinity", withLoop("[[+Infinity, 0]]"), "+Infinity", 0, "road.loop[0][0]",
     "NaN and Infinity"},
    {"Inf", withLoop("[[inf, 0]]"), "inf", 0, "road.loop[0][0]", "NaN and Infinity"},
    {"MinusInf", withLoop("[[-inf, 0]]"), "-inf", 0, "road.loop[0][0]", "NaN and Infinity"},
    {"NanInSpeed", withKeyframe(R"({"position": [0, 0], "speed": NaN})"), "NaN", 0,
     "cars[0].keyframes[0].speed", "NaN and Infinity"},
    {"NanAsString", withLoop(R"([["NaN", 0]])"), "\"NaN\"", 0, "road.loop[0][0]",
     "expected a number, got a string"},
    // Out of range
    {"Overflow", withLoop("[[1e400, 0]]"), "1e400", 0, "road.loop[0][0]",
     "number out of range (too large"},
    {"NegativeOverflow", withLoop("[[0, -1e400]]"), "-1e400", 0, "road.loop[0][1]",
     "number out of range (too large"},
    {"Underflow", withLoop("[[1e-400, 0]]"), "1e-400", 0, "road.loop[0][0]",
     "number out of range (too small"},
    {"NegativeUnderflow", withLoop("[[-1e-400, 0]]"), "-1e-400", 0, "road.loop[0][0]",
     "number out of range (too small"},
    {"HugeExponent", withLoop("[[1e99999999999999999999, 0]]"), "1e9", 0, "road.loop[0][0]",
     "number out of range (too large"},
    {"OverflowWithoutExponent", withLoop("[[1" + std::string(400, '0') + ", 0]]"), "10", 0,
     "road.loop[0][0]", "number out of range (too large"},
    {"UnderflowWithoutExponent", withLoop("[[0." + std::string(400, '0') + "1, 0]]"), "0.0", 0,
     "road.loop[0][0]", "number out of range (too small"},
    {"OverflowInUnknownKey", scene(R"(, "x": {"y": [1e309]})"), "1e309", 0, "x.y[0]",
     "number out of range"},
    {"CoordinateAbove1e15", withLoop("[[0, 0], [1.0000000000000002e15, 0]]"), "1.0", 0,
     "road.loop[1][0]", "magnitude above 1e15"},
    // Nesting
    {"DeeperThan64", scene(R"(, "x": )" + std::string(64, '[') + std::string(64, ']')),
     std::string(64, '['), 63,
     "x" +
         [] {
           std::string p;
           for (int i = 0; i < 63; ++i) p += "[0]";
           return p;
         }(),
     "nesting deeper than 64"},
    // Duplicate keys
    {"DuplicateTopLevelKey",
     R"({"format": "roadloop-scene", "version": 1, "format": "roadloop-scene"})", "\"format\"", 0,
     "format", "duplicate key \"format\"", 1},
    {"DuplicateNestedKey", withKeyframe(R"({"position": [0, 0], "speed": 1, "speed": 2})"),
     "\"speed\"", 0, "cars[0].keyframes[0].speed", "duplicate key \"speed\"", 1},
    {"DuplicateKeyViaEscape", scene(R"(, "extra": {"a": 1, "\u0061": 2})"), "\"\\u0061\"", 0,
     "extra.a", "duplicate key \"a\""},
    {"DuplicateInUnknownArray", scene(R"(, "x": [{}, {"k": 1, "k": 2}])"), "\"k\"", 0, "x[1].k",
     "duplicate key", 1},
    {"DuplicateRoadKey", withLoop("[], \"loop\": []"), "\"loop\"", 0, "road.loop", "duplicate key",
     1},
    // Invalid UTF-8 and bad \u escapes
    {"ByteFF",
     withCar(", \"name\": \"a\xff"
             "b\""),
     "\xff", 0, "cars[0].name", "invalid UTF-8: byte 0xff"},
    {"ByteFFOutsideStrings", scene(", \"x\": \xff"), "\xff", 0, "x", "invalid UTF-8"},
    {"Overlong2", withCar(", \"name\": \"\xc0\xaf\""), "\xc0", 0, "cars[0].name", "overlong"},
    {"Overlong3", withCar(", \"name\": \"\xe0\x80\xaf\""), "\xe0", 0, "cars[0].name", "overlong"},
    {"Overlong4", withCar(", \"name\": \"\xf0\x80\x80\xaf\""), "\xf0", 0, "cars[0].name",
     "overlong"},
    {"EncodedSurrogate", withCar(", \"name\": \"\xed\xa0\x80\""), "\xed", 0, "cars[0].name",
     "surrogate"},
    {"AboveU10FFFF", withCar(", \"name\": \"\xf4\x90\x80\x80\""), "\xf4", 0, "cars[0].name",
     "above U+10FFFF"},
    {"LeadByteF5", withCar(", \"name\": \"\xf5\x80\x80\x80\""), "\xf5", 0, "cars[0].name",
     "above U+10FFFF"},
    {"TruncatedSequence", withCar(", \"name\": \"\xe2\x82\""), "\xe2", 0, "cars[0].name",
     "truncated"},
    {"StrayContinuation", withCar(", \"name\": \"\x80\""), "\x80", 0, "cars[0].name",
     "continuation byte"},
    {"InvalidKey", scene(", \"k\xff\": 1"), "\xff", 0, "(root)", "invalid UTF-8"},
    {"LoneHighSurrogate", withCar(R"(, "name": "a\ud800")"), "\\ud800", 0, "cars[0].name",
     "unpaired surrogate \\ud800"},
    {"LoneLowSurrogate", withCar(R"(, "name": "\udc00a")"), "\\udc00", 0, "cars[0].name",
     "unpaired surrogate \\udc00"},
    {"HighSurrogateThenLetter", withCar(R"(, "name": "\uD800\u0041")"), "\\uD800", 0,
     "cars[0].name", "unpaired surrogate"},
    {"HighSurrogateTwice", withCar(R"(, "name": "\uD800\uD800")"), "\\uD800", 0, "cars[0].name",
     "unpaired surrogate"},
    // Scene semantics
    {"RootArray", "[1, 2]", "[", 0, "(root)", "expected a scene object, got an array"},
    {"RootString", " \"roadloop\" ", "\"", 0, "(root)", "expected a scene object, got a string"},
    {"FormatMissing", R"({"version": 1, "road": {"loop": []}})", "{", 0, "format",
     "required key is missing"},
    {"FormatUnknown", R"({"format": "geojson", "version": 1})", "\"geojson\"", 0, "format",
     "unknown format \"geojson\"; expected \"roadloop-scene\""},
    {"FormatNumber", R"({"version": 1, "format": 7})", "7", 0, "format",
     "expected the string \"roadloop-scene\", got a number"},
    {"VersionMissing", R"({"format": "roadloop-scene", "road": {"loop": []}})", "{", 0, "version",
     "required key is missing"},
    {"Version2", withVersion("2"), "2", 0, "version",
     "version 2 is newer than this roadloop supports (1)"},
    {"VersionHuge", withVersion("123456789012345678901234567890"), "1234", 0, "version",
     "is newer than this roadloop supports (1)"},
    {"VersionString", withVersion("\"1\""), "\"1\"", 0, "version",
     "expected the integer 1, got a string"},
    {"VersionFloat", withVersion("1.0"), "1.0", 0, "version", "got 1.0 (not an integer)"},
    {"VersionExponent", withVersion("1e0"), "1e0", 0, "version", "not an integer"},
    {"VersionZero", withVersion("0"), "0,", 0, "version", "version 0 is not a valid version"},
    {"VersionNegative", withVersion("-1"), "-1", 0, "version", "not a valid version"},
    {"RoadMissing", R"({"format": "roadloop-scene", "version": 1})", "{", 0, "road",
     "required key is missing"},
    {"RoadArray", R"({"format": "roadloop-scene", "version": 1, "road": []})", "[]", 0, "road",
     "expected a road object, got an array"},
    {"LoopMissing", R"({"format": "roadloop-scene", "version": 1, "road": {"holes": []}})",
     "{\"holes", 0, "road.loop", "required key is missing"},
    {"LoopNumber", withLoop("5"), "5}", 0, "road.loop",
     "expected an array of [x, y] points, got a number"},
    {"PointWithThreeNumbers", withLoop("[[0, 0], [1, 0, 0]]"), "[1, 0, 0]", 0, "road.loop[1]",
     "got more than 2 numbers"},
    {"PointWithOneNumber", withLoop("[[0, 0], [1]]"), "[1]", 0, "road.loop[1]",
     "a point must be [x, y]: got 1 number"},
    {"PointEmpty", withLoop("[[]]"), "[]", 0, "road.loop[0]", "got 0 numbers"},
    {"PointObject", withLoop(R"([{"x": 0, "y": 0}])"), "{\"x", 0, "road.loop[0]",
     "expected a point [x, y], got an object"},
    {"CoordinateString", withLoop(R"([[0, 0], ["1", 0]])"), "\"1\"", 0, "road.loop[1][0]",
     "expected a number, got a string"},
    {"CoordinateNull", withLoop("[[0, null]]"), "null", 0, "road.loop[0][1]",
     "expected a number, got null"},
    {"HolesObject",
     R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [], "holes": {}}})", "{}", 0,
     "road.holes", "expected an array of rings, got an object"},
    {"HolePointBad",
     R"({"format": "roadloop-scene", "version": 1, "road": {"holes": [[[0, 0], [true, 1]]], "loop": []}})",
     "true", 0, "road.holes[0][1][0]", "expected a number, got a boolean"},
    {"CarsObject", withCars("{}"), "{}", 0, "cars", "expected an array of cars, got an object"},
    {"CarNumber", withCars("[5]"), "5]", 0, "cars[0]", "expected a car object, got a number"},
    {"KeyframesMissing", withCars(R"([{"name": "x"}, {"name": "y"}])"), "{\"name\": \"x", 0,
     "cars[0].keyframes", "required key is missing"},
    {"OneKeyframe", withCars(R"([{"keyframes": [{"position": [0, 0]}]}])"), "[{\"position", 0,
     "cars[0].keyframes", "a car needs at least 2 keyframes, got 1"},
    {"NoKeyframes", withCars(R"([{"keyframes": []}])"), "[]", 0, "cars[0].keyframes", "got 0"},
    {"KeyframeNotObject", withKeyframe("[0, 0]"), "[0, 0]", 0, "cars[0].keyframes[0]",
     "expected a keyframe object, got an array", 1},
    {"PositionMissing", withKeyframe(R"({"speed": 1})"), "{\"speed", 0,
     "cars[0].keyframes[0].position", "required key is missing"},
    {"PositionBad", withKeyframe(R"({"position": [0]})"), "[0]", 0, "cars[0].keyframes[0].position",
     "got 1 number"},
    {"NegativeSpeed", withKeyframe(R"({"position": [0, 0], "speed": -1})"), "-1", 0,
     "cars[0].keyframes[0].speed", "speed must be >= 0, got -1"},
    {"TinyNegativeSpeed", withKeyframe(R"({"position": [0, 0], "speed": -1e-9})"), "-1e-9", 0,
     "cars[0].keyframes[0].speed", "speed must be >= 0"},
    {"SpeedString", withKeyframe(R"({"position": [0, 0], "speed": "fast"})"), "\"fast\"", 0,
     "cars[0].keyframes[0].speed", "expected a number, got a string"},
    {"ZeroDuration", withKeyframe(R"({"position": [0, 0], "duration": 0})"), "0}", 0,
     "cars[0].keyframes[0].duration", "duration must be > 0, got 0"},
    {"NegativeDuration", withKeyframe(R"({"position": [0, 0], "duration": -2.5})"), "-2.5", 0,
     "cars[0].keyframes[0].duration", "duration must be > 0, got -2.5"},
    {"MinusZeroDuration", withKeyframe(R"({"position": [0, 0], "duration": -0.0})"), "-0.0", 0,
     "cars[0].keyframes[0].duration", "duration must be > 0"},
    {"DurationTooLong", withKeyframe(R"({"position": [0, 0], "duration": 2e15})"), "2e15", 0,
     "cars[0].keyframes[0].duration", "magnitude above 1e15"},
    {"UnknownMode", withKeyframe(R"({"position": [0, 0], "mode": "fast"})"), "\"fast\"", 0,
     "cars[0].keyframes[0].mode", "unknown mode \"fast\""},
    {"ModeCapitalised", withKeyframe(R"({"position": [0, 0], "mode": "Linear"})"), "\"Linear\"", 0,
     "cars[0].keyframes[0].mode", "unknown mode"},
    {"ModeNumber", withKeyframe(R"({"position": [0, 0], "mode": 1})"), "1}", 0,
     "cars[0].keyframes[0].mode", "expected \"linear\", \"bezier\" or \"circular\", got a number"},
    {"HeadingOverflows", withKeyframe(R"({"position": [0, 0], "heading_deg": -1e309})"), "-1e309",
     0, "cars[0].keyframes[0].heading_deg", "number out of range"},
    {"ColorName", withCar(R"(, "color": "red")"), "\"red\"", 0, "cars[0].color",
     "expected a color \"#rrggbb\", got \"red\""},
    {"ColorBadHex", withCar(R"(, "color": "#12345g")"), "\"#1", 0, "cars[0].color",
     "expected a color"},
    {"ColorShort", withCar(R"(, "color": "#123")"), "\"#1", 0, "cars[0].color", "expected a color"},
    {"ColorNumber", withCar(R"(, "color": 255)"), "255", 0, "cars[0].color", "got a number"},
    {"NameNumber", withCar(R"(, "name": 5)"), "5}", 0, "cars[0].name",
     "expected a string, got a number"},
    {"ClosedString", withCar(R"(, "closed": "yes")"), "\"yes\"", 0, "cars[0].closed",
     "expected true or false, got a string"},
    {"SizeZeroLength", withCar(R"(, "size": [0, 1])"), "0, 1", 0, "cars[0].size[0]",
     "length must be > 0, got 0"},
    {"SizeNegativeWidth", withCar(R"(, "size": [1, -1])"), "-1", 0, "cars[0].size[1]",
     "width must be > 0, got -1"},
    {"SizeOneNumber", withCar(R"(, "size": [1])"), "[1]", 0, "cars[0].size", "got 1 number"},
    {"SizeThreeNumbers", withCar(R"(, "size": [1, 2, 3])"), "[1, 2, 3]", 0, "cars[0].size",
     "more than 2"},
    {"SizeString", withCar(R"(, "size": "big")"), "\"big\"", 0, "cars[0].size",
     "expected a size [length, width], got a string"},
    {"SettingsArray", withSettings("[]"), "[]}", 0, "settings",
     "expected a settings object, got an array"},
    {"CarsShownNegative", withSettings(R"({"cars_shown": -1})"), "-1", 0, "settings.cars_shown",
     "cars_shown must be an integer >= 0, got -1"},
    {"CarsShownFloat", withSettings(R"({"cars_shown": 2.5})"), "2.5", 0, "settings.cars_shown",
     "got 2.5 (not an integer)"},
    {"CarsShownExponent", withSettings(R"({"cars_shown": 1e1})"), "1e1", 0, "settings.cars_shown",
     "not an integer"},
    {"CarsShownHuge", withSettings(R"({"cars_shown": 99999999999})"), "999", 0,
     "settings.cars_shown", "must be an integer >= 0"},
    {"PreviewLevel7", withSettings(R"({"cars_shown": 1, "preview_level": 7})"), "7}", 0,
     "settings.preview_level", "preview_level must be an integer from 0 to 6, got 7"},
    {"PreviewLevelString", withSettings(R"({"preview_level": "3"})"), "\"3\"", 0,
     "settings.preview_level", "expected an integer from 0 to 6, got a string"},
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, IsRefusedWithPathAndPosition) {
  const BadCase& c = GetParam();
  std::size_t offset = c.text.size();
  if (!c.token.empty()) {
    offset = c.text.find(c.token);
    for (int i = 0; i < c.nth && offset != std::string::npos; ++i) {
      offset = c.text.find(c.token, offset + 1);
    }
    ASSERT_NE(offset, std::string::npos) << "token not in text";
    offset += static_cast<std::size_t>(c.delta);
  }
  const FileError e = parseError(c.text);
  const std::string what = e.what();
  const std::string prefix = "t.json:" + lineColumn(c.text, offset) + ": " + c.path + ": ";
  EXPECT_EQ(what.substr(0, prefix.size()), prefix) << "what(): " << what;
  EXPECT_NE(e.message().find(c.message), std::string::npos) << "what(): " << what;
  EXPECT_EQ(e.kind(), FileError::Kind::Parse);
  EXPECT_EQ(e.path(), c.path);
  EXPECT_GT(e.line(), 0);
}

INSTANTIATE_TEST_SUITE_P(Scene, BadInput, ::testing::ValuesIn(kBadCases),
                         [](const ::testing::TestParamInfo<BadCase>& param) {
                           return std::string(param.param.name);
                         });

TEST(BadInputDetail, FullMessageFormat) {
  const std::string text = withKeyframe(R"({"position": [0, 0], "speed": -1})");
  const FileError e = parseError(text);
  const std::string col = std::to_string(text.find("-1") + 1);
  EXPECT_EQ(std::string(e.what()),
            "t.json:1:" + col + ": cars[0].keyframes[0].speed: speed must be >= 0, got -1");
}

TEST(BadInputDetail, NestingOf64IsAcceptedAnd65Refused) {
  // The root object is level 1: 63 more arrays make 64 levels.
  const std::string ok = scene(R"(, "x": )" + std::string(63, '[') + std::string(63, ']'));
  const Scene s = parseScene(ok, "t.json", InputFormat::Scene);
  EXPECT_TRUE(s.extra["x"].is_array());
  const std::string objects = [] {
    std::string t = R"({"format": "roadloop-scene", "version": 1, "road": {"loop": []}, "x": )";
    for (int i = 0; i < 64; ++i) t += R"({"a": )";
    t += "1";
    for (int i = 0; i < 64; ++i) t += "}";
    return t + "}";
  }();
  const FileError e = parseError(objects);
  EXPECT_NE(e.message().find("nesting deeper than 64"), std::string::npos) << e.what();
}

TEST(BadInputDetail, HundredThousandDeepArrayIsAnErrorNotACrash) {
  // Run with a small stack too: the limit must hold before any recursion.
  for (const char open : {'[', '{'}) {
    std::string text;
    if (open == '[') {
      text = std::string(100000, '[') + std::string(100000, ']');
    } else {
      for (int i = 0; i < 100000; ++i) text += "{\"a\":";
    }
    const FileError e = parseError(text);
    EXPECT_NE(e.message().find("nesting deeper than 64"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.column(), open == '[' ? 65 : 64 * 5 + 1);
  }
}

TEST(BadInputDetail, DeepNestingInAFile) {
  TempDir tmp;
  const std::string path = tmp.path("deep.json");
  writeFile(path, R"({"format": "roadloop-scene", "version": 1, "road": {"loop": )" +
                      std::string(100000, '[') + std::string(100000, ']') + "}}");
  try {
    loadScene(path);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.message().find("nesting deeper than 64"), std::string::npos);
  }
}

TEST(BadInputDetail, ValueErrorsOnLaterLinesPointThere) {
  const std::string text = readFile(dataPath("bad/negative_speed.json"));
  try {
    loadScene(dataPath("bad/negative_speed.json"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()),
              dataPath("bad/negative_speed.json") + ":" + lineColumn(text, text.find("-1")) +
                  ": cars[0].keyframes[0].speed: speed must be >= 0, got -1");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(BadInputDetail, KeysThatAreNotIdentifiersAreQuotedInPaths) {
  const FileError e = parseError(scene(R"(, "my key": {"a.b": [1e999]})"));
  EXPECT_EQ(e.path(), R"(["my key"]["a.b"][0])");
}

TEST(BadInputDetail, SyntaxErrorWinsOverAnEarlierValueError) {
  // The whole text is checked as JSON before any value is looked at.
  const FileError e = parseError(withVersion("2").substr(0, 60));
  EXPECT_NE(e.message().find("unexpected end of input"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------
// Files and standard input

TEST(LoadFile, MissingFileIsAReadError) {
  TempDir tmp;
  const std::string path = tmp.path("nope.json");
  try {
    loadScene(path);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.kind(), FileError::Kind::Read);
    EXPECT_EQ(std::string(e.what()), path + ": cannot read: No such file or directory");
  }
}

TEST(LoadFile, DirectoryIsAReadError) {
  TempDir tmp;
  try {
    loadScene(tmp.dir());
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.kind(), FileError::Kind::Read);
    EXPECT_EQ(std::string(e.what()), tmp.dir() + ": cannot read: Is a directory");
  }
}

// Root reads files without read permission, so as root the load runs in a child as nobody, who
// owns the folder and the file as a user owns theirs (CI runs as root).
TEST(LoadFile, UnreadableFileIsAReadError) {
  TempDir tmp;
  const std::string path = tmp.path("secret.json");
  writeFile(path, readFile(dataPath("minimal.json")));
  std::filesystem::permissions(path, std::filesystem::perms::none);
  const test::Unprivileged r = test::runUnprivileged({tmp.dir(), path}, [&]() -> std::string {
    std::string outcome;
    try {
      loadScene(path);
      outcome = "no error";
    } catch (const FileError& e) {
      outcome =
          std::string(e.kind() == FileError::Kind::Read ? "" : "(not a read error) ") + e.what();
    }
    // The same file loads once its owner may read it: the permission was the cause.
    std::filesystem::permissions(path, std::filesystem::perms::owner_read);
    try {
      loadScene(path);
      return outcome + "; loads when readable";
    } catch (const FileError& e) {
      return outcome + "; still fails when readable: " + e.what();
    }
  });
  if (!r.ran) ROADLOOP_SKIP_OR_FAIL_IN_CI("cannot drop root's privileges: " + r.why);
  EXPECT_EQ(r.result, path + ": cannot read: Permission denied; loads when readable");
}

/// Runs loadScene("-") with standard input reading `text`.
Scene loadFromStdin(const std::string& text) {
  TempDir tmp;
  const std::string path = tmp.path("stdin");
  writeFile(path, text);
  const int fd = ::open(path.c_str(), O_RDONLY);
  const int saved = ::dup(STDIN_FILENO);
  ::dup2(fd, STDIN_FILENO);
  ::close(fd);
  struct Restore {
    int saved;
    ~Restore() {
      ::dup2(saved, STDIN_FILENO);
      ::close(saved);
    }
  } restore{saved};
  return loadScene("-");
}

TEST(LoadFile, StandardInputDetectsSceneOrGeoJson) {
  const Scene fromScene = loadFromStdin(readFile(dataPath("full_scene.json")));
  EXPECT_EQ(fromScene, loadScene(dataPath("full_scene.json")));
  const Scene fromGeo = loadFromStdin(readFile(dataPath("polygon.geojson")));
  EXPECT_EQ(fromGeo.road.rings.at(0).size(), 4u);
  try {
    loadFromStdin("{\"format\": \"roadloop-scene\",\n \"version\": \"one\"}");
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(std::string(e.what()), "<stdin>:2:13: version: expected the integer 1, got a string");
  }
  // "type" and "format" both there: a scene (and the wrong one).
  EXPECT_THROW(loadFromStdin(R"({"type": "Polygon", "format": "x", "coordinates": []})"),
               FileError);
}

// ---------------------------------------------------------------------------------------
// Size and speed

std::string bigSceneText(std::size_t vertices) {
  std::string text = R"({"format": "roadloop-scene", "version": 1, "road": {"loop": [)";
  text.reserve(vertices * 40);
  char buf[80];
  for (std::size_t i = 0; i < vertices; ++i) {
    const double a =
        2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(vertices);
    const int n = std::snprintf(buf, sizeof buf, "%s\n[%.15g, %.15g]", i ? "," : "",
                                1000.0 * std::cos(a), 1000.0 * std::sin(a));
    text.append(buf, static_cast<std::size_t>(n));
  }
  text += "]}, \"cars\": []}\n";
  return text;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(Performance, MillionVertexSceneLoadsQuickly) {
  constexpr std::size_t kVertices = 1000000;
  TempDir tmp;
  const std::string path = tmp.path("big.json");
  writeFile(path, bigSceneText(kVertices));
  auto start = std::chrono::steady_clock::now();
  const Scene s = loadScene(path);
  const double load = secondsSince(start);
  ASSERT_EQ(s.road.rings.at(0).size(), kVertices);
  start = std::chrono::steady_clock::now();
  const std::string text = serializeScene(s);
  const double save = secondsSince(start);
  start = std::chrono::steady_clock::now();
  const Scene back = parseScene(text, "big.json", InputFormat::Scene);
  const double reload = secondsSince(start);
  EXPECT_EQ(back, s);
  std::printf(
      "[ timing ] 10^6 vertices (%.1f MB): load %.3f s, serialize %.3f s, re-parse %.3f s\n",
      static_cast<double>(std::filesystem::file_size(path)) / 1e6, load, save, reload);
  // Generous: sanitizer and debug builds are many times slower than RelWithDebInfo.
  EXPECT_LT(load, 10.0);
}

}  // namespace
}  // namespace roadloop::scene
