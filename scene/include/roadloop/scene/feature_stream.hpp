#pragma once
// Many roads from one input, one at a time (SPEC section 9): a GeoJSON FeatureCollection, whose
// features a scanner cuts out (it tracks strings, escapes and depth, and never holds more than
// one feature), or a sequence of GeoJSON texts, one per line (NDJSON, GeoJSONSeq) or after RFC
// 8142 record separators. It cuts the input into items; readFeature() parses one as a road.

#include "roadloop/scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace roadloop::scene {

/// How the items of a batch input are laid out; FeatureStream tells them apart by the input.
enum class StreamLayout {
  Collection,  ///< one FeatureCollection: an item is an element of its "features"
  Lines,       ///< one GeoJSON text per line (blank lines skipped, RS at a line's start too)
  Records,     ///< the input starts with RS (0x1E): an item is the text between two RS bytes
};

/// One item as cut from the input: its JSON text and where it starts.
struct FeatureItem {
  std::size_t index = 0;  ///< 0-based position among the items (not counting blank lines)
  std::string text;       ///< its JSON text (surrounding whitespace and RS trimmed)
  int line = 1;           ///< 1-based line of its first byte in the input
  int column = 1;         ///< 1-based column of its first byte, in code points
};

/// Options of a FeatureStream.
struct FeatureStreamOptions {
  /// Bytes asked of each read (default 64 KiB); tests and the fuzzer make it small so items
  /// straddle reads.
  std::size_t chunkBytes = 1 << 16;
};

/// Cuts a batch input into items, reading it front to back once. Memory: the read buffer and
/// the item being read (while the layout is not yet known, the first object: at most 16 MiB).
/// The layout: input starting (after a UTF-8 BOM and whitespace) with RS is Records; with '{'
/// it is Collection when that root object has "type": "FeatureCollection" or a "features"
/// array before another "type", else Lines; anything else is no batch input at all.
/// Not thread-safe: one thread reads.
class FeatureStream {
 public:
  /// Reads the file `path`, "-" for standard input (named "<stdin>" in messages). Throws
  /// FileError(Read) `FILE: cannot read: REASON` when it cannot be opened.
  explicit FeatureStream(const std::string& path, FeatureStreamOptions options = {});
  /// Reads `text`, which must outlive the stream, named `name` in messages.
  FeatureStream(std::string_view text, std::string name, FeatureStreamOptions options = {});
  FeatureStream(const FeatureStream&) = delete;
  FeatureStream& operator=(const FeatureStream&) = delete;
  ~FeatureStream();

  /// Reads the next item into `item`, reusing its buffer; false at the end of the input.
  /// Throws FileError(Read) when reading fails and FileError(Parse) `NAME:LINE:COL: PATH: what`
  /// when the input as a whole cannot be read: not JSON, a collection that does not end or
  /// whose framing between features is broken, no "features", a root "type" that is not
  /// "FeatureCollection", text after the collection. Items before the failure stay valid.
  bool next(FeatureItem& item);

  /// The layout (Lines until the first next() has decided it).
  StreamLayout layout() const;
  /// The input's name in messages: the path, or "<stdin>".
  const std::string& name() const;
  /// Bytes read from the input so far.
  std::uint64_t bytesRead() const;
  /// Whether unread input other than framing (whitespace, RS, a collection's commas and
  /// closing brackets) is already buffered: the next item has begun to arrive, so next() will
  /// not wait long for it (always true for a text in memory). A batch hands on what it has read
  /// before a next() that may wait on a slow pipe.
  bool buffered() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One item read as a road, or why it is not one.
struct FeatureRead {
  std::optional<Scene> scene;  ///< the road (and any cars) when the item reads as a Polygon
  std::optional<nlohmann::ordered_json> id;  ///< the Feature's "id" as written, when it has one
  std::string error;  ///< when scene is empty: `NAME:LINE:COL: PATH: what`, PATH from features[i]
};

/// Reads one item as parseScene reads GeoJSON: a Polygon or a Feature holding one (a
/// FeatureCollection is refused: an item is one feature). LINE:COL in the error are the
/// input's, and in a collection the path starts at `features[i]`. The id is also found for a
/// Feature that is not a Polygon when the item is valid JSON. Never throws FileError.
FeatureRead readFeature(const FeatureItem& item, StreamLayout layout, std::string_view name);

}  // namespace roadloop::scene
