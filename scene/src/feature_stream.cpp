// The batch input scanner (SPEC section 9) and the reading of one item as a road.
//
// The scanner reads the input in chunks into one buffer that it compacts and reuses; the only
// other memory is the item being cut out (the caller's buffer) and a stack of open brackets.
// It checks structure only (strings, escapes, bracket kinds, the commas between features):
// each item is then checked whole by the GeoJSON reader (parseScene), so a broken feature is
// that item's error and the batch goes on, while broken framing of the collection itself is a
// failure of the whole input.

#include "roadloop/scene/feature_stream.hpp"

#include "json_text.hpp"
#include "roadloop/scene/io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <vector>

namespace roadloop::scene {
namespace {

constexpr char kRs = '\x1E';
/// While the layout is unknown the first object is kept whole to be read again as a line:
/// beyond this it is taken as a line (a collection says what it is long before this).
constexpr std::size_t kSniffLimit = std::size_t{16} << 20;
/// Root member names and the root "type" are compared on their first bytes only.
constexpr std::size_t kNameLimit = 256;
constexpr std::size_t kNone = static_cast<std::size_t>(-1);

bool isSpace(char c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

int clampInt(long long v) {
  return static_cast<int>(std::min<long long>(v, INT_MAX));
}

/// How a structural scan of one value ended.
enum class Scan {
  Ok,        ///< the value is complete
  Empty,     ///< no value here (a delimiter or the end of input)
  Eof,       ///< the input ends inside the value
  Mismatch,  ///< a '}' closes a '[' or a ']' a '{'
  Newline,   ///< a raw line break inside a string (only when asked to stop there)
};

/// How reading the root object's members stopped.
enum class Members {
  Features,       ///< at the first element of the "features" array (its '[' consumed)
  Closed,         ///< after the root object's '}'
  NotCollection,  ///< while sniffing: the object is no collection (or no valid JSON)
};

}  // namespace

struct FeatureStream::Impl {
  // ---- the source and its buffer ----------------------------------------------------------
  std::string name;
  int fd = -1;
  bool closeFd = false;
  std::string_view memory;  // the text of a stream made from memory
  std::size_t memoryPos = 0;
  bool fromMemory = false;
  std::size_t chunk = 1 << 16;
  std::vector<char> buf;
  std::size_t pos = 0, end = 0;  // unread bytes: buf[pos, end)
  bool eof = false;
  std::atomic<std::uint64_t> bytesRead{0};
  std::size_t keepFrom = kNone;  // while sniffing: bytes from here on are kept

  // Line and column of the byte at trackPos.
  long long line = 1, column = 1;
  std::size_t trackPos = 0;

  // ---- what the scanner knows ---------------------------------------------------------------
  enum class Phase { Start, Items, Sequence, Done };
  Phase phase = Phase::Start;
  StreamLayout layout = StreamLayout::Lines;
  bool sniffing = false;
  bool sawType = false, sawFeatures = false;
  std::string type;  // the root "type", when it is a string
  bool typeIsString = false;
  bool expectSeparator = false;  // in the features array: after an element
  bool afterComma = false;
  std::size_t count = 0;  // items so far
  std::string stack;      // open brackets of the value being scanned
  std::string key;

  ~Impl() {
    if (closeFd && fd >= 0) ::close(fd);
  }

  [[noreturn]] void failRead(int error) const {
    throw FileError(FileError::Kind::Read, name, 0, 0, "",
                    std::string("cannot read: ") + std::strerror(error));
  }

  /// Advances line/column from trackPos to `to` (trackPos <= to <= end).
  void track(std::size_t to) {
    const char* p = buf.data() + trackPos;
    const char* e = buf.data() + to;
    const char* lastBreak = nullptr;
    for (const char* q = p;
         (q = static_cast<const char*>(std::memchr(q, '\n', static_cast<std::size_t>(e - q))));
         ++q) {
      ++line;
      lastBreak = q;
    }
    if (lastBreak) {
      column = 1;
      p = lastBreak + 1;
    }
    for (; p < e; ++p) column += (static_cast<unsigned char>(*p) & 0xC0) != 0x80;
    trackPos = to;
  }

  /// Reads more bytes after `end`, discarding those already consumed (unless sniffing keeps
  /// them); false at the end of the input.
  bool more() {
    if (eof) return false;
    const std::size_t keep = std::min(pos, keepFrom);
    if (keep > 0) {
      track(keep);
      std::memmove(buf.data(), buf.data() + keep, end - keep);
      pos -= keep;
      end -= keep;
      trackPos -= keep;
      if (keepFrom != kNone) keepFrom -= keep;
    }
    if (buf.size() < end + chunk) buf.resize(end + chunk);
    std::size_t n = 0;
    if (fromMemory) {
      n = std::min(chunk, memory.size() - memoryPos);
      std::memcpy(buf.data() + end, memory.data() + memoryPos, n);
      memoryPos += n;
    } else {
      for (;;) {
        const ssize_t got = ::read(fd, buf.data() + end, chunk);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) failRead(errno);
        n = static_cast<std::size_t>(got);
        break;
      }
    }
    if (n == 0) {
      eof = true;
      return false;
    }
    end += n;
    bytesRead += n;
    return true;
  }

  /// While sniffing: the kept bytes passed kSniffLimit.
  bool overLimit() const { return sniffing && end - keepFrom > kSniffLimit; }

  int peek() {
    if (pos == end && !more()) return -1;
    return static_cast<unsigned char>(buf[pos]);
  }
  int get() {
    const int c = peek();
    if (c >= 0) ++pos;
    return c;
  }
  void skipSpace() {
    for (;;) {
      while (pos < end && isSpace(buf[pos])) ++pos;
      if (pos < end || overLimit() || !more()) return;
    }
  }

  /// Fails the whole input at the current byte.
  [[noreturn]] void fail(const std::string& path, const std::string& message) {
    track(pos);
    throw FileError(FileError::Kind::Parse, name, clampInt(line), clampInt(column), path, message);
  }

  /// Scans one JSON value structurally from `pos`, appending its bytes to `copy` (if any).
  Scan scanValue(std::string* copy, bool stopAtNewline) {
    stack.clear();
    bool inString = false, escape = false, started = false;
    std::size_t segment = pos;
    const auto done = [&](std::size_t at, Scan result) {
      if (copy) copy->append(buf.data() + segment, at - segment);
      pos = at;
      return result;
    };
    for (;;) {
      if (pos == end) {
        if (copy) copy->append(buf.data() + segment, pos - segment);
        if (overLimit()) return Scan::Eof;
        if (!more()) {
          if (!started) return Scan::Empty;
          return !inString && stack.empty() ? Scan::Ok : Scan::Eof;
        }
        segment = pos;
      }
      const char* b = buf.data();
      std::size_t i = pos;
      const std::size_t e = end;
      for (; i < e; ++i) {
        const char c = b[i];
        if (inString) {
          if (escape) {
            escape = false;
          } else if (c == '\\') {
            escape = true;
          } else if (c == '"') {
            inString = false;
            if (stack.empty()) return done(i + 1, Scan::Ok);
          } else if (c == '\n' && stopAtNewline) {
            return done(i, Scan::Newline);
          }
          continue;
        }
        switch (c) {
          case '"':
            inString = true;
            started = true;
            break;
          case '{':
          case '[':
            stack.push_back(c);
            started = true;
            break;
          case '}':
          case ']':
            if (stack.empty()) return done(i, started ? Scan::Ok : Scan::Empty);
            if ((c == '}') != (stack.back() == '{')) return done(i, Scan::Mismatch);
            stack.pop_back();
            if (stack.empty()) return done(i + 1, Scan::Ok);
            break;
          case ',':
          case ' ':
          case '\n':
          case '\r':
          case '\t':
            if (stack.empty()) return done(i, started ? Scan::Ok : Scan::Empty);
            break;
          default:
            started = true;
        }
      }
      pos = i;
    }
  }

  /// Reads a string's raw bytes (escapes kept as written) after its opening quote, keeping the
  /// first kNameLimit bytes in `out`; false when the input ends or, while sniffing, a line
  /// breaks inside it.
  bool rawString(std::string& out) {
    out.clear();
    bool escape = false;
    for (;;) {
      if (pos == end && overLimit()) return false;
      const int c = get();
      if (c < 0) return false;
      if (escape) {
        escape = false;
      } else if (c == '\\') {
        escape = true;
      } else if (c == '"') {
        return true;
      } else if (c == '\n' && sniffing) {
        return false;
      }
      if (out.size() < kNameLimit) out.push_back(static_cast<char>(c));
    }
  }

  /// The path of a root member as JsonPath writes it: `name`, or `["a key"]` (escaped, so a
  /// message stays one line whatever the key holds).
  static std::string keyPath(const std::string& name) {
    const bool identifier = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    });
    return identifier ? name : "[" + detail::jsonQuote(name) + "]";
  }

  /// A framing defect of the root object: while sniffing it only means "no collection".
  Members framing(const std::string& path, const std::string& message) {
    if (sniffing) return Members::NotCollection;
    fail(path, message);
  }

  /// Reads the root object's members (after its '{', or after a member's value when
  /// `afterValue`) up to the "features" array or the object's end.
  Members readMembers(bool afterValue) {
    bool first = !afterValue;
    for (;;) {
      if (overLimit()) return Members::NotCollection;
      skipSpace();
      if (afterValue) {
        const int c = get();
        if (c == '}') return Members::Closed;
        if (c != ',') {
          if (c < 0) return framing("(root)", "the input ends inside the root object");
          --pos;
          return framing("(root)", "expected ',' or '}' after a member of the root object");
        }
        skipSpace();
      }
      afterValue = true;
      const int c = get();
      if (c == '}' && first) return Members::Closed;  // {}
      first = false;
      if (c != '"') {
        if (c < 0) return framing("(root)", "the input ends inside the root object");
        --pos;
        return framing("(root)", "expected a member name (a string) in the root object");
      }
      if (!rawString(key)) {
        return framing("(root)", "the input ends inside a member name of the root object");
      }
      skipSpace();
      const int colon = get();
      if (colon != ':') {
        if (colon >= 0) --pos;
        return framing(keyPath(key), "expected ':' after the member name");
      }
      skipSpace();
      if (key == "features") {
        if (sawFeatures) return framing("features", "duplicate key");
        sawFeatures = true;
        if (peek() != '[') return framing("features", "expected an array of features");
        get();
        return Members::Features;
      }
      if (key == "type") {
        if (sawType) return framing("type", "duplicate key");
        sawType = true;
        if (peek() == '"') {
          get();
          if (!rawString(type)) return framing("type", "the input ends inside the root type");
          typeIsString = true;
          if (sniffing) {
            if (type != "FeatureCollection") return Members::NotCollection;
            decideCollection();
          }
          continue;
        }
      }
      const Scan s = scanValue(nullptr, sniffing);
      if (s != Scan::Ok) {
        return framing(keyPath(key), s == Scan::Eof || s == Scan::Empty
                                         ? "the input ends inside this member of the root object"
                                         : "a '}' or ']' closes the wrong bracket in this member");
      }
      if (key == "type" && sniffing) return Members::NotCollection;  // not a string
    }
  }

  void decideCollection() {
    sniffing = false;
    keepFrom = kNone;
    layout = StreamLayout::Collection;
  }

  /// After the root object's '}': a collection must have said what it is, and nothing follows.
  void finishCollection() {
    if (!sawFeatures) fail("features", "required key is missing (a FeatureCollection has one)");
    if (!typeIsString || type != "FeatureCollection") {
      fail("type", "a root object with \"features\" must have \"type\": \"FeatureCollection\"");
    }
    skipSpace();
    if (peek() >= 0) fail("(root)", "text after the FeatureCollection");
    phase = Phase::Done;
  }

  /// Decides the layout at the first byte that is not a BOM or whitespace.
  bool start() {
    while (end - pos < 3 && more()) {
    }
    if (end - pos >= 3 && std::memcmp(buf.data() + pos, "\xEF\xBB\xBF", 3) == 0) {
      pos += 3;
      trackPos = pos;  // the BOM is no column
    }
    skipSpace();
    const int c = peek();
    if (c < 0) {
      phase = Phase::Done;
      return false;
    }
    if (c == kRs) {
      layout = StreamLayout::Records;
      phase = Phase::Sequence;
      return true;
    }
    if (c != '{') {
      fail("(root)", std::string("expected a GeoJSON FeatureCollection, or one GeoJSON object per "
                                 "line; got ") +
                         (c == '[' ? "an array" : "text that is not a JSON object"));
    }
    // Sniff: read the root object's members, keeping its bytes, until it says what it is.
    track(pos);
    const long long line0 = line, column0 = column;
    keepFrom = pos;
    sniffing = true;
    get();
    const Members m = readMembers(false);
    if (m == Members::Features) {
      decideCollection();
      phase = Phase::Items;
      return true;
    }
    if (m == Members::Closed && layout == StreamLayout::Collection) {
      finishCollection();
      return false;
    }
    // A line (or record) after all: read it again from its first byte.
    sniffing = false;
    pos = keepFrom;  // where `at` is now: reading may have moved the kept bytes
    trackPos = keepFrom;
    keepFrom = kNone;
    line = line0;
    column = column0;
    sawType = sawFeatures = typeIsString = false;
    layout = StreamLayout::Lines;
    phase = Phase::Sequence;
    return true;
  }

  /// The next element of the features array, or the rest of the root object at its end.
  bool nextElement(FeatureItem& item) {
    for (;;) {
      skipSpace();
      int c = peek();
      if (c < 0) fail("features", "the input ends inside the features array (unterminated)");
      if (expectSeparator) {
        if (c == ',') {
          get();
          expectSeparator = false;
          afterComma = true;
          continue;
        }
        if (c != ']') {
          fail("features", "expected ',' or ']' after features[" + std::to_string(count - 1) + "]");
        }
      }
      if (c == ']') {
        if (afterComma) fail("features", "a ',' before ']' (no feature follows it)");
        get();
        readMembers(true);  // not sniffing now: a defect fails, so it ends at the '}'
        finishCollection();
        return false;
      }
      track(pos);
      item.line = clampInt(line);
      item.column = clampInt(column);
      item.text.clear();
      const Scan s = scanValue(&item.text, false);
      const std::string here = "features[" + std::to_string(count) + "]";
      if (s == Scan::Eof) fail(here, "the input ends inside this feature (unterminated)");
      if (s == Scan::Mismatch) fail(here, "a '}' or ']' closes the wrong bracket");
      if (s == Scan::Empty) fail(here, "expected a feature");
      expectSeparator = true;
      afterComma = false;
      item.index = count++;
      return true;
    }
  }

  /// The next line (Lines) or record (Records), skipping blank ones.
  bool nextInSequence(FeatureItem& item) {
    const char terminator = layout == StreamLayout::Records ? kRs : '\n';
    for (;;) {
      for (;;) {  // leading whitespace and separators
        while (pos < end && (isSpace(buf[pos]) || buf[pos] == kRs)) ++pos;
        if (pos < end || !more()) break;
      }
      if (pos == end) {
        phase = Phase::Done;
        return false;
      }
      track(pos);
      item.line = clampInt(line);
      item.column = clampInt(column);
      item.text.clear();
      for (;;) {
        const char* at =
            static_cast<const char*>(std::memchr(buf.data() + pos, terminator, end - pos));
        const std::size_t stop = at ? static_cast<std::size_t>(at - buf.data()) : end;
        item.text.append(buf.data() + pos, stop - pos);
        pos = stop;
        if (at || !more()) break;
      }
      while (!item.text.empty() && (isSpace(item.text.back()) || item.text.back() == kRs)) {
        item.text.pop_back();
      }
      if (item.text.empty()) continue;
      item.index = count++;
      return true;
    }
  }

  bool next(FeatureItem& item) {
    if (phase == Phase::Start && !start()) return false;
    switch (phase) {
      case Phase::Items:
        return nextElement(item);
      case Phase::Sequence:
        return nextInSequence(item);
      default:
        return false;
    }
  }
};

FeatureStream::FeatureStream(const std::string& path, FeatureStreamOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->chunk = std::max<std::size_t>(options.chunkBytes, 1);
  if (path == "-") {
    impl_->name = "<stdin>";
    impl_->fd = STDIN_FILENO;
    return;
  }
  impl_->name = path;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) impl_->failRead(errno);
  impl_->fd = fd;
  impl_->closeFd = true;
  struct stat st {};
  if (::fstat(fd, &st) != 0) impl_->failRead(errno);
  if (S_ISDIR(st.st_mode)) impl_->failRead(EISDIR);
}

FeatureStream::FeatureStream(std::string_view text, std::string name, FeatureStreamOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->chunk = std::max<std::size_t>(options.chunkBytes, 1);
  impl_->name = std::move(name);
  impl_->memory = text;
  impl_->fromMemory = true;
}

FeatureStream::~FeatureStream() = default;

bool FeatureStream::next(FeatureItem& item) {
  return impl_->next(item);
}

StreamLayout FeatureStream::layout() const {
  return impl_->layout;
}

const std::string& FeatureStream::name() const {
  return impl_->name;
}

std::uint64_t FeatureStream::bytesRead() const {
  return impl_->bytesRead.load(std::memory_order_relaxed);
}

bool FeatureStream::buffered() const {
  const Impl& s = *impl_;
  if (s.fromMemory) return true;
  // Framing (whitespace, RS, a collection's commas and closing brackets) starts no item.
  for (std::size_t i = s.pos; i < s.end; ++i) {
    const char c = s.buf[i];
    if (!isSpace(c) && c != kRs && c != ',' && c != ']' && c != '}') return true;
  }
  return false;
}

namespace {

/// `prefix` and a JSON path of the item: features[3] + geometry.type.
std::string joinPath(const std::string& prefix, const std::string& path) {
  if (prefix.empty()) return path;
  if (path.empty() || path == "(root)") return prefix;
  return prefix + (path[0] == '[' ? "" : ".") + path;
}

/// The "id" of a Feature that is valid JSON (but no road); none when it is not.
std::optional<nlohmann::ordered_json> featureId(std::string_view text) {
  try {
    detail::JsonReader json(text, "");
    const detail::JsonDocument doc = json.validate();
    if (doc.kind != detail::JsonKind::Object) return std::nullopt;
    const detail::JsonPath root;
    const auto find = [&](std::string_view key) -> const detail::JsonMember* {
      for (const detail::JsonMember& m : doc.members)
        if (m.key == key) return &m;
      return nullptr;
    };
    const detail::JsonMember* type = find("type");
    const detail::JsonMember* id = find("id");
    if (!type || !id) return std::nullopt;
    json.seek(type->valueOffset, type->depth);
    if (json.peek(root) != detail::JsonKind::String || json.string(root) != "Feature") {
      return std::nullopt;
    }
    json.seek(id->valueOffset, id->depth);
    return json.value(root);
  } catch (const FileError&) {
    return std::nullopt;
  }
}

}  // namespace

FeatureRead readFeature(const FeatureItem& item, StreamLayout layout, std::string_view name) {
  FeatureRead read;
  const std::string prefix =
      layout == StreamLayout::Collection ? "features[" + std::to_string(item.index) + "]" : "";
  const auto error = [&](int line, int column, const std::string& path,
                         const std::string& what) -> std::string {
    // A copy: what() points into the temporary FileError.
    return FileError(FileError::Kind::Parse, std::string(name), line, column,
                     joinPath(prefix, path), what)
        .what();
  };
  try {
    Scene scene = parseScene(item.text, name, InputFormat::GeoJson);
    if (scene.geojson && scene.geojson->kind == GeoJsonSource::Kind::FeatureCollection) {
      read.error = error(item.line, item.column, "type",
                         "a FeatureCollection is not one feature; expected a Feature or a Polygon");
      return read;
    }
    if (scene.geojson && scene.geojson->kind == GeoJsonSource::Kind::Feature) {
      const auto it = scene.geojson->feature.find("id");
      if (it != scene.geojson->feature.end()) read.id = *it;
    }
    read.scene = std::move(scene);
  } catch (const FileError& e) {
    int line = item.line, column = item.column;
    if (e.line() == 1) {
      column = clampInt(static_cast<long long>(item.column) + e.column() - 1);
    } else if (e.line() > 1) {
      line = clampInt(static_cast<long long>(item.line) + e.line() - 1);
      column = e.column();
    }
    read.error = error(line, column, e.path(), e.message());
    read.id = featureId(item.text);
  }
  return read;
}

}  // namespace roadloop::scene
