// Batch reader harness (SPEC section 9): byte 0 picks the read size, the rest is the input of
// `roadloop batch`. The scanner never crashes; it cuts the same items (text, place) and fails
// the same way whatever the read size; every item reads as a road or gives a one-line message
// naming the input; and the items that are JSON, put into a FeatureCollection and into a
// sequence (NDJSON, or RS records when one spans lines), are cut back to the same texts and
// read to the same roads, ids and messages (the place aside).
#include "fuzz_util.hpp"

#include "roadloop/scene/feature_stream.hpp"
#include "roadloop/scene/io.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace {

using roadloop::scene::FeatureItem;
using roadloop::scene::FeatureRead;
using roadloop::scene::FeatureStream;
using roadloop::scene::FeatureStreamOptions;
using roadloop::scene::FileError;
using roadloop::scene::StreamLayout;

struct Cut {
  std::vector<FeatureItem> items;
  StreamLayout layout = StreamLayout::Lines;
  std::string failure;
};

Cut cut(std::string_view text, std::size_t chunk) {
  Cut out;
  FeatureStream stream(text, "fuzz", FeatureStreamOptions{chunk});
  FeatureItem item;
  try {
    while (stream.next(item)) {
      ROADLOOP_FUZZ_CHECK(item.index == out.items.size());
      ROADLOOP_FUZZ_CHECK(!item.text.empty());
      ROADLOOP_FUZZ_CHECK(item.line >= 1 && item.column >= 1);
      out.items.push_back(item);
    }
  } catch (const FileError& e) {
    ROADLOOP_FUZZ_CHECK(e.kind() == FileError::Kind::Parse);
    out.failure = e.what();
    ROADLOOP_FUZZ_CHECK(out.failure.rfind("fuzz:", 0) == 0);
    ROADLOOP_FUZZ_CHECK(out.failure.find('\n') == std::string::npos);
  }
  out.layout = stream.layout();
  return out;
}

FeatureRead read(const FeatureItem& item, StreamLayout layout) {
  FeatureRead r = roadloop::scene::readFeature(item, layout, "fuzz");
  ROADLOOP_FUZZ_CHECK(r.scene.has_value() == r.error.empty());
  if (!r.scene) {
    ROADLOOP_FUZZ_CHECK(r.error.rfind("fuzz:", 0) == 0);
    ROADLOOP_FUZZ_CHECK(r.error.find('\n') == std::string::npos);
  }
  return r;
}

/// "fuzz:L:C: REST" -> REST, and L.
std::string_view afterPlace(std::string_view error, long* line = nullptr) {
  error.remove_prefix(5);
  if (line) *line = std::atol(std::string(error.substr(0, error.find(':'))).c_str());
  const std::size_t colon = error.find(": ");
  ROADLOOP_FUZZ_CHECK(colon != std::string_view::npos);
  return error.substr(colon + 2);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 13;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);

  const Cut small = cut(text, chunk);
  const Cut whole = cut(text, 1 << 16);
  ROADLOOP_FUZZ_CHECK(small.failure == whole.failure);
  ROADLOOP_FUZZ_CHECK(small.layout == whole.layout);
  ROADLOOP_FUZZ_CHECK(small.items.size() == whole.items.size());
  for (std::size_t i = 0; i < whole.items.size(); ++i) {
    ROADLOOP_FUZZ_CHECK(small.items[i].text == whole.items[i].text);
    ROADLOOP_FUZZ_CHECK(small.items[i].line == whole.items[i].line);
    ROADLOOP_FUZZ_CHECK(small.items[i].column == whole.items[i].column);
  }

  // The items that are JSON, after a first one that fixes the layout of the sequence.
  std::vector<std::string> texts = {R"({"type":"Polygon","coordinates":[[[0,0],[1,0],[0,1]]]})"};
  bool spansLines = false;
  for (const FeatureItem& item : whole.items) {
    read(item, whole.layout);
    // nlohmann's lexer takes a NUL byte for the end of the input ("4\0x" is accepted as 4),
    // and skips a UTF-8 BOM at its start, which inside the rebuilt collection is no JSON.
    const std::size_t first = item.text.find_first_not_of(" \t\r\n");
    const bool bom = first != std::string::npos && item.text.compare(first, 3, "\xEF\xBB\xBF") == 0;
    if (bom || item.text.find('\0') != std::string::npos || !nlohmann::json::accept(item.text))
      continue;
    texts.push_back(item.text);
    spansLines = spansLines || item.text.find('\n') != std::string::npos;
  }
  std::string collection = "{\"type\": \"FeatureCollection\", \"features\": [\n";
  std::string sequence;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    collection += (i ? " ,\n " : "") + texts[i];
    sequence += (spansLines ? "\x1E" : "") + texts[i] + "\n";
  }
  collection += "]}\n";
  const Cut c = cut(collection, chunk);
  const Cut s = cut(sequence, chunk);
  if (!c.failure.empty() || !s.failure.empty())
    std::fprintf(stderr, "rebuilt inputs failed: %s | %s\n", c.failure.c_str(), s.failure.c_str());
  ROADLOOP_FUZZ_CHECK(c.failure.empty());
  ROADLOOP_FUZZ_CHECK(s.failure.empty());
  ROADLOOP_FUZZ_CHECK(c.layout == StreamLayout::Collection);
  ROADLOOP_FUZZ_CHECK(s.layout == (spansLines ? StreamLayout::Records : StreamLayout::Lines));
  ROADLOOP_FUZZ_CHECK(c.items.size() == texts.size());
  ROADLOOP_FUZZ_CHECK(s.items.size() == texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    ROADLOOP_FUZZ_CHECK(c.items[i].text == texts[i]);
    ROADLOOP_FUZZ_CHECK(s.items[i].text == texts[i]);
    const FeatureRead rc = read(c.items[i], c.layout);
    const FeatureRead rs = read(s.items[i], s.layout);
    ROADLOOP_FUZZ_CHECK(rc.scene.has_value() == rs.scene.has_value());
    ROADLOOP_FUZZ_CHECK(rc.id == rs.id);
    if (rc.scene) {
      ROADLOOP_FUZZ_CHECK(*rc.scene == *rs.scene);
      continue;
    }
    // features[i] + the sequence's path, at the sequence's line i + 1.
    long line = 0;
    const std::string_view tail = afterPlace(rs.error, &line);
    if (!spansLines) ROADLOOP_FUZZ_CHECK(line == static_cast<long>(i) + 1);
    std::string expected = "features[" + std::to_string(i) + "]";
    if (tail.rfind("(root): ", 0) == 0) {
      expected += tail.substr(6);
    } else {
      expected += (tail[0] == '[' ? "" : ".") + std::string(tail);
    }
    ROADLOOP_FUZZ_CHECK(afterPlace(rc.error) == expected);
  }
  return 0;
}
