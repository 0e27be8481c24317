// Reading: FileError, the scene v1 reader, parseScene and reading files and standard input.
// The value readers are in value_reader.cpp, the GeoJSON reader in geojson_read.cpp; writing
// lives in serialize.cpp and atomic_file.cpp.
//
// A text is read in one pass first (scene_read.hpp): the values in file order, each checked as
// it is read, ring points straight into the Road through the JSON reader's fast path for
// [x, y] arrays, no tree built. Only when that pass meets a defect is the text read again in
// two passes, JsonReader::validate() checking all of it as JSON first (so a syntax error
// anywhere wins over a value error) and the readers then pulling the values in their order:
// that reading's error is the one reported.
//
// A regular file is streamed through that one pass (loadStreamed: memory is the result and a
// few chunks of the file, not its whole text); whatever the stream does not read, a defect
// first of all, has the whole file read again from its start and parsed as a text in memory.

#include "roadloop/scene/io.hpp"

#include "json_text.hpp"
#include "scene_read.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <utility>
#include <vector>

namespace roadloop::scene {
namespace detail {
namespace {

constexpr long long kSupportedVersion = 1;

/// Scene v1 (SPEC section 2).
class SceneReader : public ValueReader {
 public:
  using ValueReader::ValueReader;

  Scene read(const JsonDocument& doc) {
    const JsonPath root;
    if (doc.kind != JsonKind::Object) {
      json_.fail(doc.offset, root,
                 "expected a scene object, got " + std::string(kindName(doc.kind)));
    }
    const JsonPath formatPath = root.key("format");
    const JsonMember* format = findMember(doc.members, "format");
    if (!format) missing(doc.offset, formatPath, "a scene file has \"format\": \"roadloop-scene\"");
    seek(*format);
    checkFormat(formatPath);
    const JsonPath versionPath = root.key("version");
    const JsonMember* version = findMember(doc.members, "version");
    if (!version) missing(doc.offset, versionPath, "a scene file has \"version\": 1");
    seek(*version);
    // One version so far; a later one dispatches here to its reader and a migration.
    checkVersion(versionPath);
    Scene scene;
    bool sawRoad = false;
    for (const JsonMember& member : doc.members) {
      if (member.key == "format" || member.key == "version") continue;
      seek(member);
      sawRoad = readMember(member.key, root.key(member.key), scene) || sawRoad;
    }
    if (!sawRoad) missing(doc.offset, root.key("road"));
    return scene;
  }

  Scene readOnePass() {
    const JsonPath root;
    if (json_.peek(root) != JsonKind::Object) throw NeedsTwoPasses{};
    JsonContainer object = json_.beginObject(root);
    Scene scene;
    bool sawFormat = false, sawVersion = false, sawRoad = false;
    KeySet keys;
    std::string key;
    while (json_.nextMember(object, key, root, keys)) {
      const JsonPath path = root.key(key);
      if (key == "format") {
        checkFormat(path);
        sawFormat = true;
      } else if (key == "version") {
        checkVersion(path);
        sawVersion = true;
      } else {
        sawRoad = readMember(key, path, scene) || sawRoad;
      }
    }
    json_.expectEnd();
    if (!sawFormat || !sawVersion || !sawRoad) throw NeedsTwoPasses{};
    return scene;
  }

 private:
  void checkFormat(const JsonPath& path) {
    std::size_t at = 0;
    const std::string format = name(path, "the string \"roadloop-scene\"", at);
    if (format != "roadloop-scene") {
      json_.fail(at, path, "unknown format " + jsonQuote(format) + "; expected \"roadloop-scene\"");
    }
  }

  void checkVersion(const JsonPath& path) {
    const Integer version = integer(path, "the integer 1");
    if (version.value > kSupportedVersion) {
      json_.fail(version.offset, path,
                 "version " + std::string(version.text) +
                     " is newer than this roadloop supports (" + std::to_string(kSupportedVersion) +
                     ")");
    }
    if (version.value < 1) {
      json_.fail(version.offset, path,
                 "version " + std::string(version.text) + " is not a valid version (expected 1)");
    }
  }

  /// A root member other than format and version, at its value; true for "road".
  bool readMember(const std::string& key, const JsonPath& path, Scene& scene) {
    if (key == "road") {
      readRoad(path, scene);
      return true;
    }
    if (key == "cars") {
      readCars(path, scene.cars);
    } else if (key == "settings") {
      scene.settings = readSettings(path);
    } else {
      addExtra(scene.extra, key, json_.value(path));
    }
    return false;
  }

  void readRoad(const JsonPath& path, Scene& scene) {
    JsonContainer object = json_.beginObject(path, "a road object");
    std::optional<geometry::Ring> loop;
    std::vector<geometry::Ring> holes;
    std::vector<CornerEntry> corners;
    KeySet keys;
    std::string key;
    while (json_.nextMember(object, key, path, keys)) {
      const JsonPath child = path.key(key);
      if (key == "loop") {
        loop = points(child, "an array of [x, y] points", kPoint);
      } else if (key == "holes") {
        JsonContainer array = json_.beginArray(child, "an array of rings");
        while (json_.nextElement(array, child)) {
          holes.push_back(points(child.index(array.index), "an array of [x, y] points", kPoint));
        }
      } else if (key == "corners") {
        corners = readCorners(child);
      } else {
        addExtra(scene.roadExtra, key, json_.value(child));
      }
    }
    if (!loop) missing(object.offset, path.key("loop"));
    scene.road.rings.clear();
    scene.road.rings.reserve(1 + holes.size());
    scene.road.rings.push_back(std::move(*loop));
    for (geometry::Ring& hole : holes) scene.road.rings.push_back(std::move(hole));
    checkCorners(path.key("corners"), std::move(corners), scene.road);
  }
};

/// Detect (SPEC: GeoJSON when the root object has "type" and no "format"), in one pass: a
/// root whose first member is "type" is tried as GeoJSON (which refuses a "format" member),
/// any other as scene v1 (which needs "format").
bool firstKeyIsType(JsonReader& json) {
  const JsonPath root;
  if (json.peek(root) != JsonKind::Object) return false;
  const std::size_t at = json.offset();
  JsonContainer object = json.beginObject(root);
  std::string key;
  const bool type = json.nextMember(object, key, root) && key == "type";
  json.seek(at, 0);
  return type;
}

}  // namespace

Scene readSceneV1(JsonReader& json, const JsonDocument& doc) {
  return SceneReader(json).read(doc);
}

Scene readSceneV1OnePass(JsonReader& json) {
  return SceneReader(json).readOnePass();
}

namespace {

/// One pass over the text `json` reads, as `format` says.
Scene readOnePass(JsonReader& json, InputFormat format) {
  if (format == InputFormat::Detect) {
    if (firstKeyIsType(json)) return readGeoJsonOnePass(json, /*detect=*/true);
    return readSceneV1OnePass(json);
  }
  if (format == InputFormat::GeoJson) return readGeoJsonOnePass(json, false);
  return readSceneV1OnePass(json);
}

}  // namespace

Scene parseSceneOnePass(std::string_view text, std::string_view name, InputFormat format) {
  JsonReader json(text, std::string(name));
  return readOnePass(json, format);
}

Scene parseSceneTwoPasses(std::string_view text, std::string_view name, InputFormat format) {
  JsonReader json(text, std::string(name));
  const JsonDocument doc = json.validate();
  if (format == InputFormat::Detect) {
    const bool geojson = doc.kind == JsonKind::Object && findMember(doc.members, "type") &&
                         !findMember(doc.members, "format");
    format = geojson ? InputFormat::GeoJson : InputFormat::Scene;
  }
  if (format == InputFormat::GeoJson) return readGeoJson(json, doc);
  return readSceneV1(json, doc);
}

}  // namespace detail

namespace {

std::string composeWhat(const std::string& file, int line, int column, const std::string& path,
                        const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  if (!out.empty()) out += ": ";
  if (!path.empty()) out += path + ": ";
  out += message;
  return out;
}

[[noreturn]] void failRead(const std::string& name, int error) {
  throw FileError(FileError::Kind::Read, name, 0, 0, "",
                  std::string("cannot read: ") + std::strerror(error));
}

/// A file's bytes in anonymous memory, in transparent huge pages where the kernel gives them,
/// prefaulted in one go (MADV_POPULATE_WRITE; older kernels fault as read() fills them): a
/// 4 KiB page fault at a time costs more than reading a large file itself (on the benchmark VM
/// 48 MB took 145 ms in 4 KiB faults, 79 ms with MAP_POPULATE, 4.5 ms in huge pages). The file
/// itself is not mapped: a file truncated while mapped would kill the process with SIGBUS.
class FileBytes {
 public:
  FileBytes() = default;
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  ~FileBytes() { release(); }

  std::string_view view() const { return {data_, size_}; }

  /// Reads all of fd; `sizeHint` (a regular file's size) makes it one buffer and one read.
  void readAll(int fd, const std::string& name, std::size_t sizeHint) {
    grow(std::max<std::size_t>(sizeHint + 1, 1 << 16), name);
    for (;;) {
      if (size_ == capacity_) grow(2 * capacity_, name);  // pipes, files growing meanwhile
      const ssize_t n = ::read(fd, data_ + size_, capacity_ - size_);
      if (n < 0) {
        if (errno == EINTR) continue;
        failRead(name, errno);
      }
      if (n == 0) break;
      size_ += static_cast<std::size_t>(n);
    }
  }

 private:
  void grow(std::size_t capacity, const std::string& name) {
    const bool large = capacity >= (std::size_t{4} << 20);
    void* p = ::mmap(nullptr, capacity, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | (large ? 0 : MAP_POPULATE), -1, 0);
    if (p == MAP_FAILED) failRead(name, errno);
    if (large) {
      // Advice only: a kernel without one or both keeps 4 KiB pages, faulted in by read().
      ::madvise(p, capacity, MADV_HUGEPAGE);
#ifdef MADV_POPULATE_WRITE
      ::madvise(p, capacity, MADV_POPULATE_WRITE);
#endif
    }
    auto* bigger = static_cast<char*>(p);
    if (size_ > 0) std::memcpy(bigger, data_, size_);
    const std::size_t size = size_;
    release();
    data_ = bigger;
    capacity_ = capacity;
    size_ = size;
  }
  void release() {
    if (data_) ::munmap(data_, capacity_);
    data_ = nullptr;
    capacity_ = size_ = 0;
  }

  char* data_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t size_ = 0;
};

/// A regular file streamed for JsonReader: the reservation for the whole file (address space;
/// in transparent huge pages where the kernel gives them), read a chunk at a time, each chunk
/// prefaulted in one go, the chunks the reader has left behind given back.
class StreamedFile final : public detail::JsonSource {
 public:
  StreamedFile(int fd, std::size_t size, const std::string& name,
               const detail::StreamOptions& options, detail::StreamStats* stats)
      : fd_(fd), name_(name), options_(options), stats_(stats) {
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    capacity_ = size + 1;  // one byte more: a file that grew is seen without a probe read
    mapSize_ = capacity_ + kHuge;
    map_ = ::mmap(nullptr, mapSize_, PROT_READ | PROT_WRITE,
                  MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (map_ == MAP_FAILED) failRead(name_, errno);
    const auto at = reinterpret_cast<std::uintptr_t>(map_);
    base_ = reinterpret_cast<char*>((at + kHuge - 1) & ~(kHuge - 1));
    if (capacity_ >= 2 * kHuge) ::madvise(base_, capacity_, MADV_HUGEPAGE);  // advice only
  }
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;
  ~StreamedFile() override { ::munmap(map_, mapSize_); }

  std::string_view more(std::size_t keepFrom) override {
    giveBack(keepFrom);
    if (done_) return {base_, filled_};
    if (filled_ == capacity_) throw detail::StreamLost{};  // the file grew: read it all again
    const std::size_t want = std::min(options_.chunk, capacity_ - filled_);
#ifdef MADV_POPULATE_WRITE
    // One fault for the chunk instead of one a page as read() fills it (advice only).
    constexpr std::uintptr_t kPage = 4096;
    const auto from = reinterpret_cast<std::uintptr_t>(base_ + filled_) & ~(kPage - 1);
    const auto to = reinterpret_cast<std::uintptr_t>(base_ + filled_ + want);
    ::madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE);
#endif
    std::size_t got = 0;
    while (got < want) {
      const ssize_t n = ::read(fd_, base_ + filled_ + got, want - got);
      if (n < 0) {
        if (errno == EINTR) continue;
        failRead(name_, errno);
      }
      if (n == 0) {
        done_ = true;
        break;
      }
      got += static_cast<std::size_t>(n);
    }
    filled_ += got;
    if (stats_) {
      ++stats_->reads;
      stats_->maxHeld = std::max(stats_->maxHeld, filled_ - released_);
    }
    return {base_, filled_};
  }
  bool done() const override {
    return done_;
  }
  std::size_t keptFrom() const override {
    return released_;
  }
  std::size_t expectedSize() const override {
    return capacity_ - 1;
  }
  std::size_t slack() const override {
    return options_.slack;
  }

 private:
  /// Gives back the whole pages before `keepFrom` (they read as zeros afterwards).
  void giveBack(std::size_t keepFrom) {
    const std::size_t upto = std::min(keepFrom, filled_) / options_.page * options_.page;
    if (upto <= released_) return;
    ::madvise(base_ + released_, upto - released_, MADV_DONTNEED);
    released_ = upto;
  }

  int fd_;
  const std::string& name_;
  detail::StreamOptions options_;
  detail::StreamStats* stats_;
  void* map_ = nullptr;
  std::size_t mapSize_ = 0;
  char* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t filled_ = 0;
  std::size_t released_ = 0;
  bool done_ = false;
};

}  // namespace

namespace detail {

Scene loadStreamed(int fd, std::size_t size, const std::string& name, InputFormat format,
                   const StreamOptions& options, StreamStats* stats) {
  try {
    StreamedFile file(fd, size, name, options, stats);
    JsonReader json(file, name);
    Scene scene = readOnePass(json, format);
    if (stats) stats->streamed = true;
    return scene;
  } catch (const StreamLost&) {
  } catch (const NeedsTwoPasses&) {
  }
  // Read it all again from the start, as a text that is not a regular file is read.
  if (::lseek(fd, 0, SEEK_SET) != 0) failRead(name, errno);
  FileBytes text;
  text.readAll(fd, name, size);
  return parseScene(text.view(), name, format);
}

}  // namespace detail

bool isGeoJsonPath(std::string_view path) {
  constexpr std::string_view kSuffix = ".geojson";
  if (path.size() < kSuffix.size()) return false;
  const std::string_view tail = path.substr(path.size() - kSuffix.size());
  return std::equal(tail.begin(), tail.end(), kSuffix.begin(), [](char a, char b) {
    return (a >= 'A' && a <= 'Z' ? static_cast<char>(a + 32) : a) == b;
  });
}

FileError::FileError(Kind kind, std::string file, int line, int column, std::string path,
                     std::string message)
    : std::runtime_error(composeWhat(file, line, column, path, message)),
      kind_(kind),
      file_(std::move(file)),
      line_(line),
      column_(column),
      path_(std::move(path)),
      message_(std::move(message)) {}

Scene parseScene(std::string_view text, std::string_view name, InputFormat format) {
  try {
    return detail::parseSceneOnePass(text, name, format);
  } catch (const FileError&) {
  } catch (const detail::NeedsTwoPasses&) {
  }
  // A defect (or a layout the one pass does not read): read again for the error to report.
  return detail::parseSceneTwoPasses(text, name, format);
}

Scene loadScene(const std::string& path) {
  if (path == "-") return loadScene(path, InputFormat::Detect);
  return loadScene(path, isGeoJsonPath(path) ? InputFormat::GeoJson : InputFormat::Scene);
}

Scene loadScene(const std::string& path, InputFormat format) {
  if (path == "-") {
    const std::string name = "<stdin>";
    FileBytes text;
    text.readAll(STDIN_FILENO, name, 0);
    return parseScene(text.view(), name, format);
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) failRead(path, errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) failRead(path, errno);
  if (S_ISDIR(st.st_mode)) failRead(path, EISDIR);
  // A regular file is streamed (memory: the result and a few chunks, not the whole text);
  // anything else (a pipe, a device) is read whole first.
  if (S_ISREG(st.st_mode))
    return detail::loadStreamed(fd, static_cast<std::size_t>(st.st_size), path, format);
  FileBytes text;
  text.readAll(fd, path, 0);
  return parseScene(text.view(), path, format);
}

}  // namespace roadloop::scene
