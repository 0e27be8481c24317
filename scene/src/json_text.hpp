#pragma once
// Private JSON text tools of the scene reader and writer: a strict RFC 8259 pull reader that
// keeps the byte offset of every value and turns it into LINE:COL only to report an error,
// JSON paths for error messages, and the string/number formatting the writer shares.
// It builds no document tree and knows nothing of scenes (arrays of [x, y] pairs aside: they
// have a fast path of their own, as they are nearly all of a large file).

#include <glm/vec2.hpp>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace roadloop::scene::detail {

/// Containers may nest this deep (the root object or array counts as level 1).
inline constexpr int kMaxDepth = 64;

/// A JSON path as a chain of steps on the caller's stack, so building one costs nothing
/// until an error turns it into text. A step points to its parent and views its key: both must
/// outlive it (so never `JsonPath().key("a")` as a variable's initialiser).
class JsonPath {
 public:
  /// The root value.
  JsonPath() = default;
  /// The member `name` of this object.
  JsonPath key(std::string_view name) const { return JsonPath(this, name, 0, false); }
  /// Element `i` of this array.
  JsonPath index(std::size_t i) const { return JsonPath(this, {}, i, true); }
  /// `road.loop[3][0]`, `cars[2].keyframes[0].speed`; keys that are not identifiers are
  /// written `["a key"]`; the root is "(root)".
  std::string str() const;

 private:
  JsonPath(const JsonPath* parent, std::string_view key, std::size_t index, bool isIndex)
      : parent_(parent), key_(key), index_(index), isIndex_(isIndex) {}

  const JsonPath* parent_ = nullptr;
  std::string_view key_;
  std::size_t index_ = 0;
  bool isIndex_ = false;
};

/// The six kinds of JSON value.
enum class JsonKind { Null, Boolean, Number, String, Array, Object };

/// "null", "a boolean", "a number", "a string", "an array", "an object".
std::string_view kindName(JsonKind kind);

/// A number as written: its value, its text and whether the text is an integer literal
/// (no fraction, no exponent).
struct JsonNumber {
  double value = 0.0;
  std::string_view text;
  std::size_t offset = 0;
  bool integer = false;
  bool exponent = false;  ///< the text has an exponent part
};

/// A member of an object found by a reading pass: where its key and value start.
struct JsonMember {
  std::string key;
  std::size_t keyOffset = 0;
  std::size_t valueOffset = 0;
  int depth = 0;  ///< open containers around the value (1 for a member of the root object)
};

/// What the validating pass learnt about the document.
struct JsonDocument {
  JsonKind kind = JsonKind::Null;   ///< kind of the root value
  std::size_t offset = 0;           ///< where the root value starts
  std::vector<JsonMember> members;  ///< the root object's members in file order (if an object)
};

/// The keys seen in one object, to refuse a duplicate: kept inline while few (no allocation
/// for short keys), in a hash set when many.
class KeySet {
 public:
  /// False when `key` was already there.
  bool insert(const std::string& key);

 private:
  static constexpr std::size_t kInline = 16;
  std::string small_[kInline];
  std::size_t count_ = 0;
  std::unordered_set<std::string> large_;
};

/// An open object or array being read with JsonReader::nextMember / nextElement.
struct JsonContainer {
  std::size_t offset = 0;     ///< where its '{' or '[' is
  std::size_t index = 0;      ///< index of the current element (arrays)
  std::size_t keyOffset = 0;  ///< where the current member's key starts (objects)
  bool first = true;
};

/// Where a streamed text comes from (JsonReader's second constructor): a file read a chunk at a
/// time into memory that does not move, the part read long ago given back.
class JsonSource {
 public:
  virtual ~JsonSource() = default;
  /// Reads on (at least one more byte, or to the end) and returns all the text read so far: the
  /// same start each time, longer; the bytes before `keepFrom` may be given back (they read as
  /// anything afterwards: the reader does not look at them again).
  virtual std::string_view more(std::size_t keepFrom) = 0;
  /// Whether the whole text has been read.
  virtual bool done() const = 0;
  /// The bytes before this offset may have been given back.
  virtual std::size_t keptFrom() const = 0;
  /// The text's whole size as expected (a regular file's size): a capacity hint.
  virtual std::size_t expectedSize() const = 0;
  /// How close to the end of what has been read the reader reads on: a token at most this long
  /// is never cut by the end of a read.
  virtual std::size_t slack() const = 0;
};

/// Thrown by a reader over a JsonSource for whatever it cannot read as it streams: any defect
/// (its message would need the text before, which may be gone), a seek back to bytes given
/// back, a token longer than the slack cut by the end of what was read. The caller reads the
/// whole text again instead, which gives the same scene or the error to report.
struct StreamLost {};

/// Strict pull reader over JSON text held in memory, or streamed from a JsonSource. It reads
/// either in two passes (validate() first, then seek() to the values wanted: a syntax error
/// anywhere is found before any value error) or in one (the values read in order from the
/// start, each checked as it is read, then expectEnd()); a streamed text in one pass only.
/// Every failure throws FileError(Parse)
/// with the file name, LINE:COL of the offending byte or value, the JSON path and a message.
/// Lines count '\n'; columns are 1-based and count Unicode code points (not bytes), so they
/// match what an editor shows. A leading UTF-8 byte order mark is accepted and skipped (it
/// does not count as a column). Refused: comments, trailing commas, leading zeros, '+',
/// NaN/Infinity, single quotes, control characters in strings, invalid UTF-8 (overlong forms,
/// surrogates, code points above U+10FFFF, stray or missing continuation bytes), unpaired
/// surrogates in \u escapes, numbers that overflow or underflow a double, duplicate keys,
/// nesting deeper than kMaxDepth and any text after the document.
class JsonReader {
 public:
  /// `file` is the name errors give; the text must outlive the reader.
  JsonReader(std::string_view text, std::string file);
  /// One pass over a streamed text: every failure throws StreamLost instead of FileError.
  JsonReader(JsonSource& source, std::string file);

  /// Pass 1: checks that the whole text is exactly one valid JSON value (everything listed
  /// above, without recursing deeper than kMaxDepth) and records the root object's members and
  /// the length of every large array. Leaves the reader at the end.
  JsonDocument validate();

  /// Continues reading at `offset`, inside `depth` open containers (from a JsonMember).
  void seek(std::size_t offset, int depth);
  /// The current byte offset.
  std::size_t offset() const { return pos_; }
  /// The number of elements of the array starting at `offset` when validate() found it
  /// large (>= 1024 elements), else 0: a capacity hint.
  std::size_t sizeHint(std::size_t offset) const;

  /// Skips whitespace and classifies the value starting there; fails at the end of input or
  /// on a byte that starts no value (literals are checked whole: "nan" is no null).
  JsonKind peek(const JsonPath& path);
  /// Fails with "expected WHAT, got KIND" at the value here.
  [[noreturn]] void failKind(const JsonPath& path, std::string_view what);

  /// The number here (fails unless it is one).
  JsonNumber number(const JsonPath& path);
  /// The string here, unescaped (fails unless it is one).
  std::string string(const JsonPath& path);
  /// The boolean here (fails unless it is one).
  bool boolean(const JsonPath& path);
  /// Any value here, as nlohmann::ordered_json (integer literals stay integers).
  nlohmann::ordered_json value(const JsonPath& path);
  /// Skips the value here, checking it as validate() does.
  void skip(const JsonPath& path);

  /// Enters the object here; `what` names the expectation in "expected WHAT, got ...".
  JsonContainer beginObject(const JsonPath& path, std::string_view what = "an object");
  /// Reads the next member's key into `key` and leaves the reader at its value; false (and
  /// the object closed) at its '}'. `path` is the object's path.
  bool nextMember(JsonContainer& object, std::string& key, const JsonPath& path);
  /// Same, failing with "duplicate key" at a key already in `keys` (which it adds to).
  bool nextMember(JsonContainer& object, std::string& key, const JsonPath& path, KeySet& keys);
  /// Enters the array here.
  JsonContainer beginArray(const JsonPath& path, std::string_view what = "an array");
  /// Moves to the next element (its index in `array.index`); false (and the array closed) at
  /// its ']'. `path` is the array's path.
  bool nextElement(JsonContainer& array, const JsonPath& path);
  /// The fast path of an array of points: from the reader's place in `array` (entered, any
  /// number of elements read), appends the elements that are plainly `[x, y]` — two numbers,
  /// |x|, |y| <= maxMagnitude, or more numbers when `extraNumbers` (ignored beyond y) — and
  /// stops before the first element that is anything else or at the array's end, leaving
  /// `array` as nextElement() would after the last one it took. The caller reads on with
  /// nextElement() and its own checks, which give any error its message. The values are those
  /// number() gives.
  void appendPoints(JsonContainer& array, std::vector<glm::dvec2>& out, double maxMagnitude,
                    bool extraNumbers);
  /// One pass: fails unless only whitespace follows the document read.
  void expectEnd();
  /// Reads the object here whole, skipping its values: its members in file order.
  std::vector<JsonMember> members(const JsonPath& path, std::size_t* objectOffset = nullptr);

  /// Throws FileError(Parse) for `offset` (LINE:COL), `path` and `message`.
  [[noreturn]] void fail(std::size_t offset, const JsonPath& path, std::string_view message) const;

 private:
  void skipWhitespace() {
    if (pos_ >= refillAt_) refill();
    const std::size_t n = text_.size();
    while (pos_ < n) {
      const char c = text_[pos_];
      if (c != ' ' && c != '\n' && c != '\r' && c != '\t') break;
      ++pos_;
    }
  }
  /// Reads on from the source (streamed texts only).
  void refill();
  /// Sets where to read on: `slack` before the end of what has been read.
  void readOnAt();
  /// The text's whole size as expected: a capacity hint.
  std::size_t expectedSize() const { return source_ ? source_->expectedSize() : text_.size(); }
  void enter(const JsonPath& path);
  bool advance(JsonContainer& container, char close, const JsonPath& path);
  void skipValue(const JsonPath& path, std::vector<JsonMember>* members);
  JsonNumber scanNumber(const JsonPath& path);
  double toDouble(const JsonNumber& number, const JsonPath& path) const;
  void scanString(std::string* out, const JsonPath& path);
  void scanEscape(std::string* out, const JsonPath& path);
  unsigned hex4(std::size_t at, const JsonPath& path) const;
  std::size_t utf8Length(std::size_t at, const JsonPath& path) const;
  [[noreturn]] void failLiteral(std::size_t at, const JsonPath& path) const;

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  bool validated_ = false;  // validate() passed: the whole text is known to be valid JSON
  std::unordered_map<std::size_t, std::size_t> arraySizes_;
  // Streamed: where the text comes from, the offset at which to read on (never without one),
  // and the byte order mark's length (the source's offsets count it, the reader's do not).
  JsonSource* source_ = nullptr;
  std::size_t refillAt_ = static_cast<std::size_t>(-1);
  std::size_t bom_ = 0;
};

/// Appends `s` as a JSON string literal (quotes, escapes; UTF-8 kept as is).
void appendQuoted(std::string& out, std::string_view s);
/// `s` as a JSON string literal.
std::string jsonQuote(std::string_view s);
/// Appends the shortest text that reads back as exactly `v` (locale-independent; "3" for 3.0).
/// Precondition: v is finite.
void appendNumber(std::string& out, double v);
/// Whether `s` is valid UTF-8 (no overlong forms, surrogates or code points above U+10FFFF).
bool isValidUtf8(std::string_view s);

}  // namespace roadloop::scene::detail
