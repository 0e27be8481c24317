// The batch input scanner: the three layouts and how they are told apart, items cut the same
// whatever the read size, the place each item's error names, and the whole-input failures.
#include "roadloop/scene/feature_stream.hpp"

#include "roadloop/scene/io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace roadloop::scene {
namespace {

struct Item {
  std::size_t index;
  std::string text;
  int line, column;
};

struct Outcome {
  std::vector<Item> items;
  StreamLayout layout = StreamLayout::Lines;
  std::string failure;  // FileError::what() of a whole-input failure
};

Outcome cut(std::string_view text, std::size_t chunk = 1 << 16) {
  Outcome out;
  FeatureStream stream(text, "in", FeatureStreamOptions{chunk});
  FeatureItem item;
  try {
    while (stream.next(item)) out.items.push_back({item.index, item.text, item.line, item.column});
  } catch (const FileError& e) {
    EXPECT_EQ(e.kind(), FileError::Kind::Parse);
    out.failure = e.what();
  }
  out.layout = stream.layout();
  return out;
}

FeatureRead readItem(const Outcome& o, std::size_t i) {
  FeatureItem item;
  item.index = o.items.at(i).index;
  item.text = o.items.at(i).text;
  item.line = o.items.at(i).line;
  item.column = o.items.at(i).column;
  return readFeature(item, o.layout, "in");
}

std::string polygon(double x) {
  const std::string a = std::to_string(x);
  return R"({"type":"Polygon","coordinates":[[[)" + a + R"(,0],[10,0],[10,10],[)" + a +
         R"(,10],[)" + a + ",0]]]}";
}

std::string feature(int id, double x) {
  return R"({"type":"Feature","id":)" + std::to_string(id) +
         R"(,"properties":{"name":"a]}\"{[\\"},"geometry":)" + polygon(x) + "}";
}

const std::vector<std::string> kFeatures = {
    feature(1, 0),
    feature(2, 1),
    R"({"type":"Feature","id":"m","properties":null,"geometry":{"type":"MultiPolygon","coordinates":[]}})",
    polygon(2),
    R"({"type":"Feature","id":4,"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,1],[0,1],[1,0],[0,0]]]}})",
    R"({"type":"Feature","geometry":null,"properties":{}})",
    "17",
    feature(7, 3)};

std::string collection(const std::vector<std::string>& features, const std::string& sep = ",") {
  std::string s = R"({"type":"FeatureCollection","features":[)";
  for (std::size_t i = 0; i < features.size(); ++i) s += (i ? sep : "") + features[i];
  return s + "]}";
}

std::string lines(const std::vector<std::string>& features, const std::string& before = "",
                  const std::string& after = "\n") {
  std::string s;
  for (const auto& f : features) s += before + f + after;
  return s;
}

/// Each item read as a road or an error, the error without its place.
std::vector<std::string> verdicts(const Outcome& o) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < o.items.size(); ++i) {
    const FeatureRead r = readItem(o, i);
    std::string v = r.id ? r.id->dump() + " " : "- ";
    if (r.scene) {
      v += "road " + std::to_string(r.scene->road.vertexCount());
    } else {
      // "in:L:C: PATH: what" -> "what" after the path's last ": ".
      v += "error " + r.error.substr(r.error.rfind(": ") + 2);
    }
    out.push_back(v);
  }
  return out;
}

TEST(FeatureStream, TheThreeLayoutsGiveTheSameItems) {
  const Outcome c = cut(collection(kFeatures));
  const Outcome l = cut(lines(kFeatures));
  const Outcome r = cut(lines(kFeatures, "\x1E"));
  ASSERT_TRUE(c.failure.empty()) << c.failure;
  ASSERT_TRUE(l.failure.empty()) << l.failure;
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_EQ(c.layout, StreamLayout::Collection);
  EXPECT_EQ(l.layout, StreamLayout::Lines);
  EXPECT_EQ(r.layout, StreamLayout::Records);
  ASSERT_EQ(c.items.size(), kFeatures.size());
  for (const Outcome* o : {&c, &l, &r}) {
    ASSERT_EQ(o->items.size(), kFeatures.size());
    for (std::size_t i = 0; i < kFeatures.size(); ++i) {
      EXPECT_EQ(o->items[i].text, kFeatures[i]);
      EXPECT_EQ(o->items[i].index, i);
    }
  }
  const std::vector<std::string> v = verdicts(c);
  EXPECT_EQ(verdicts(l), v);
  EXPECT_EQ(verdicts(r), v);
  EXPECT_EQ(v[0], "1 road 4");
  EXPECT_EQ(v[2].rfind("\"m\" error \"MultiPolygon\" is not supported", 0), 0u) << v[2];
  EXPECT_EQ(v[3], "- road 4");
  EXPECT_EQ(v[4], "4 road 4");  // a bow tie reads; validate judges it
  EXPECT_EQ(v[5].rfind("- error the feature has no geometry", 0), 0u) << v[5];
  EXPECT_EQ(v[6].rfind("- error expected a GeoJSON object, got a number", 0), 0u) << v[6];
}

TEST(FeatureStream, ItemsDoNotDependOnTheReadSize) {
  std::mt19937 rng(5);
  for (const std::string& input :
       {collection(kFeatures, " ,\n  "), lines(kFeatures, " \x1E", " \r\n\n"),
        lines(kFeatures, "\x1E\n", "\n\n"), "\xEF\xBB\xBF" + collection(kFeatures),
        std::string(R"({"bbox":[0,0,1,1],"features":[)") + kFeatures[0] + "," + kFeatures[1] +
            R"(],"type":"FeatureCollection","x":{"features":[1]}})"}) {
    const Outcome whole = cut(input, 1 << 20);
    ASSERT_TRUE(whole.failure.empty()) << whole.failure;
    for (std::size_t chunk : {1, 2, 3, 5, 7, 16, 61}) {
      const Outcome part = cut(input, chunk);
      ASSERT_TRUE(part.failure.empty()) << part.failure;
      EXPECT_EQ(part.layout, whole.layout);
      ASSERT_EQ(part.items.size(), whole.items.size()) << "chunk " << chunk;
      for (std::size_t i = 0; i < whole.items.size(); ++i) {
        EXPECT_EQ(part.items[i].text, whole.items[i].text);
        EXPECT_EQ(part.items[i].line, whole.items[i].line);
        EXPECT_EQ(part.items[i].column, whole.items[i].column);
      }
    }
  }
}

TEST(FeatureStream, ErrorsNameTheInputsLineColumnAndPath) {
  const std::string bad = R"({"type":"Feature","geometry":{"type":"LineString","coordinates":[]}})";
  // Collection, pretty: the second feature starts on line 4, column 3.
  const std::string text = "{\n \"type\": \"FeatureCollection\",\n \"features\": [\n  " +
                           kFeatures[0] + ",\n  " + bad + "\n ]\n}\n";
  const Outcome c = cut(text);
  ASSERT_TRUE(c.failure.empty()) << c.failure;
  ASSERT_EQ(c.items.size(), 2u);
  EXPECT_EQ(c.items[1].line, 5);
  EXPECT_EQ(c.items[1].column, 3);
  const FeatureRead r = readItem(c, 1);
  ASSERT_FALSE(r.scene);
  // "type" of the geometry is at column 3 + 30 (0-based offset 30 in the item).
  EXPECT_EQ(r.error, "in:5:" + std::to_string(3 + bad.find("\"LineString\"")) +
                         ": features[1].geometry.type: \"LineString\" is not supported; expected "
                         "a Polygon");
  // Lines: line 3 (a blank line is skipped but counted), after 2 spaces.
  const Outcome l = cut(kFeatures[0] + "\n\n  " + bad + "\n");
  ASSERT_EQ(l.items.size(), 2u);
  const FeatureRead rl = readItem(l, 1);
  EXPECT_EQ(rl.error.rfind(
                "in:3:" + std::to_string(3 + bad.find("\"LineString\"")) + ": geometry.type: ", 0),
            0u)
      << rl.error;
  // A broken line: its own error, the next line reads.
  const Outcome b = cut(kFeatures[0] + "\n" + kFeatures[1].substr(0, 40) + "\n" + kFeatures[7]);
  ASSERT_TRUE(b.failure.empty()) << b.failure;
  ASSERT_EQ(b.items.size(), 3u);
  EXPECT_TRUE(readItem(b, 0).scene);
  EXPECT_EQ(readItem(b, 1).error.rfind("in:2:", 0), 0u) << readItem(b, 1).error;
  EXPECT_TRUE(readItem(b, 2).scene);
  EXPECT_EQ(readItem(b, 1).id, std::nullopt);  // not JSON: no id known
}

TEST(FeatureStream, ABrokenFirstLineIsALineNotACollection) {
  for (const std::string& first :
       {std::string(R"({"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,)"),
        std::string(R"({"properties":{"name":"unterminated)"), std::string("{"),
        std::string(R"({"type":"Feature")")}) {
    const Outcome o = cut(first + "\n" + kFeatures[0] + "\n" + kFeatures[1] + "\n");
    ASSERT_TRUE(o.failure.empty()) << first << ": " << o.failure;
    EXPECT_EQ(o.layout, StreamLayout::Lines);
    ASSERT_EQ(o.items.size(), 3u) << first;
    EXPECT_FALSE(readItem(o, 0).scene);
    EXPECT_TRUE(readItem(o, 1).scene);
    EXPECT_TRUE(readItem(o, 2).scene);
  }
}

TEST(FeatureStream, AFeatureCollectionItemIsRefused) {
  const std::string inner = collection({kFeatures[0]});
  const Outcome o = cut(kFeatures[0] + "\n" + inner + "\n");
  ASSERT_EQ(o.items.size(), 2u);
  EXPECT_EQ(o.layout, StreamLayout::Lines);
  const FeatureRead r = readItem(o, 1);
  EXPECT_FALSE(r.scene);
  EXPECT_NE(r.error.find("a FeatureCollection is not one feature"), std::string::npos) << r.error;
}

TEST(FeatureStream, EmptyInputsHaveNoItems) {
  for (const char* text : {"", "  \n\n", "\xEF\xBB\xBF\n", "\x1E\x1E\n",
                           "{\"type\":"
                           "\"FeatureCollection\","
                           "\"features\":[]}"}) {
    const Outcome o = cut(text);
    EXPECT_TRUE(o.failure.empty()) << o.failure;
    EXPECT_TRUE(o.items.empty());
  }
}

TEST(FeatureStream, WholeInputFailures) {
  const std::string f = kFeatures[0];
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"hello\n", "in:1:1: (root): expected a GeoJSON FeatureCollection"},
      {"[" + f + "]",
       "in:1:1: (root): expected a GeoJSON FeatureCollection, or one GeoJSON "
       "object per line; got an array"},
      {"\x89PNG\r\n", "in:1:1: (root): expected a GeoJSON"},
      {R"({"type":"FeatureCollection","features":[)" + f + ",",
       "features: the input ends inside the features array"},
      {R"({"type":"FeatureCollection","features":[)" + f.substr(0, 50),
       "features[0]: the input ends inside this feature"},
      {R"({"type":"FeatureCollection","features":[)" + f + " " + f + "]}",
       "features: expected ',' or ']' after features[0]"},
      {R"({"type":"FeatureCollection","features":[)" + f + ",]}", "features: a ',' before ']'"},
      {R"({"type":"FeatureCollection","features":[)" + f + ",,]}",
       "features[1]: expected a feature"},
      {R"({"type":"FeatureCollection","features":[{"a":[}]})", "features[0]: a '}' or ']' closes"},
      {R"({"type":"FeatureCollection","features":[)" + f + "]} x", "text after the"},
      {R"({"type":"FeatureCollection","name":"x"})", "features: required key is missing"},
      {R"({"type":"FeatureCollection","features":{}})", "features: expected an array"},
      {R"({"features":[)" + f + R"(],"type":"Feature"})", "type: a root object with \"features\""},
      {R"({"features":[)" + f + "]}", "type: a root object with \"features\""},
      {R"({"type":"FeatureCollection","features":[],"features":[]})", "features: duplicate key"},
      {R"({"type":"FeatureCollection" "features":[]})", "expected ',' or '}'"},
  };
  for (const auto& [text, want] : cases) {
    const Outcome o = cut(text);
    EXPECT_NE(o.failure.find(want), std::string::npos) << text << "\n -> " << o.failure;
    EXPECT_EQ(o.failure.find('\n'), std::string::npos);
  }
  // The features before the failure were cut (the second is whole: the input ends after it).
  const Outcome o = cut(R"({"type":"FeatureCollection","features":[)" + f + "," + f);
  EXPECT_EQ(o.items.size(), 2u);
  EXPECT_FALSE(o.failure.empty());
}

TEST(FeatureStream, ReadsFilesAndRefusesWhatCannotBeRead) {
  const std::string path = ::testing::TempDir() + "roadloop_feature_stream.ndjson";
  std::ofstream(path, std::ios::binary) << lines(kFeatures);
  FeatureStream stream(path, FeatureStreamOptions{3});
  FeatureItem item;
  std::size_t n = 0;
  while (stream.next(item)) EXPECT_EQ(item.text, kFeatures[n++]);
  EXPECT_EQ(n, kFeatures.size());
  EXPECT_EQ(stream.bytesRead(), lines(kFeatures).size());
  EXPECT_EQ(stream.name(), path);
  for (const std::string& bad : {std::string("/nonexistent/x.ndjson"), ::testing::TempDir()}) {
    try {
      FeatureStream s(bad);
      s.next(item);
      ADD_FAILURE() << bad;
    } catch (const FileError& e) {
      EXPECT_EQ(e.kind(), FileError::Kind::Read);
      EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace roadloop::scene
