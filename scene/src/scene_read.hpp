#pragma once
// The scene readers' private parts: the value readers the scene v1 reader (io.cpp) and the
// GeoJSON reader (geojson_read.cpp) share (value_reader.cpp), and the two ways each reads a
// text. One pass reads the values in file order, checking each as it goes, and is what a good
// file costs; on any defect parseScene reads again in two passes (validate the whole text, then
// read), whose error is the one reported: a syntax error anywhere before a value error, values
// in the order the readers check them. Both give the same scene for every text they accept.

#include "json_text.hpp"
#include "roadloop/scene/io.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace roadloop::scene::detail {

/// Thrown by a one-pass reader for a text it does not read in one pass (a GeoJSON object
/// whose "type" is not its first member, ...): the two-pass reader reads it instead.
struct NeedsTwoPasses {};

/// Coordinates, speeds and durations must be at most this in magnitude (SPEC section 2).
inline constexpr double kMaxMagnitude = 1e15;

/// How an [a, b] pair reads: a ring point, a car's size, a GeoJSON position.
struct PairShape {
  std::string_view what;     ///< the expectation: "a point [x, y]"
  std::string_view exactly;  ///< "a point must be [x, y]": two numbers; empty: two or more
  std::string_view atLeast;  ///< when not exactly: "a position needs at least 2 numbers [x, y]"
  std::string_view positive[2] = {};  ///< names of the parts that must be > 0 ("length", ...)
};
inline constexpr PairShape kPoint{"a point [x, y]", "a point must be [x, y]", {}};
inline constexpr PairShape kSize{
    "a size [length, width]", "size must be [length, width]", {}, {"length", "width"}};
inline constexpr PairShape kPosition{
    "a position [x, y]", {}, "a position needs at least 2 numbers [x, y]"};

/// An integer literal with where it is.
struct Integer {
  long long value = 0;  ///< saturated at the long long range
  std::string_view text;
  std::size_t offset = 0;
};

/// Appends a member to an object built by the readers (keys are unique: no search).
void addExtra(Extra& extra, const std::string& key, Extra value);

/// The member named `key` of a validated object's members, or nullptr.
const JsonMember* findMember(const std::vector<JsonMember>& members, std::string_view key);

/// The value readers shared by the scene v1 and GeoJSON readers: each reads the value at the
/// JSON reader's place and throws FileError(Parse) at the first defect. Objects refuse
/// duplicate keys themselves, so that they are checked in one pass too.
class ValueReader {
 public:
  explicit ValueReader(JsonReader& json) : json_(json) {}

  /// One corner entry as read, with where its values are for errors found once the road is
  /// known.
  struct CornerEntry {
    geometry::Corner corner;
    std::size_t entryOffset = 0, ringOffset = 0, vertexOffset = 0;
  };

  /// Continues at a member found by JsonReader::validate() or members().
  void seek(const JsonMember& member) { json_.seek(member.valueOffset, member.depth); }
  /// Fails with "required key is missing (hint)" at the object at objectOffset.
  [[noreturn]] void missing(std::size_t objectOffset, const JsonPath& path,
                            std::string_view hint = {});

  /// A number with |v| <= 1e15 (the reader already refuses what a double cannot hold).
  JsonNumber bounded(const JsonPath& path);
  /// An integer literal: "6" but not "6.0" or "6e0".
  Integer integer(const JsonPath& path, std::string_view what);
  /// A string that must be one of a few names: the string and where it starts.
  std::string name(const JsonPath& path, std::string_view what, std::size_t& at);
  /// An [a, b] pair as `shape` says.
  glm::dvec2 pair(const JsonPath& path, const PairShape& shape);
  /// An array of pairs (kPoint or kPosition) as a ring: any count (the validator judges the
  /// ring, not the reader). `what` names the array in "expected WHAT, got ...".
  geometry::Ring points(const JsonPath& path, std::string_view what, const PairShape& shape);

  /// Cars (appended to `cars`), one car, settings: scene v1's top level and GeoJSON's roadloop.
  void readCars(const JsonPath& path, std::vector<Car>& cars);
  Car readCar(const JsonPath& path);
  Settings readSettings(const JsonPath& path);
  /// The array of corner entries at `path` (each {"ring", "vertex", "sharpness"}, all three
  /// required, no other keys); checked against the road by checkCorners() once it is read.
  std::vector<CornerEntry> readCorners(const JsonPath& path);
  /// Checks the entries read at `path` against the road (ring and vertex exist, one entry per
  /// vertex) and stores them in road.corners sorted by (ring, vertex).
  void checkCorners(const JsonPath& path, std::vector<CornerEntry> entries, geometry::Road& road);

 protected:
  JsonReader& json_;

 private:
  void readKeyframes(const JsonPath& path, Car& car);
  anim::Keyframe readKeyframe(const JsonPath& path, Extra& extra);
};

/// Scene v1 (SPEC section 2) after validate(), and in one pass from the start (io.cpp).
Scene readSceneV1(JsonReader& json, const JsonDocument& doc);
Scene readSceneV1OnePass(JsonReader& json);

/// GeoJSON (SPEC section 2) after validate(), and in one pass from the start
/// (geojson_read.cpp); `detect`: the text may be a scene v1 file (InputFormat::Detect), so a
/// root with a "format" member is not read as GeoJSON (NeedsTwoPasses).
Scene readGeoJson(JsonReader& json, const JsonDocument& doc);
Scene readGeoJsonOnePass(JsonReader& json, bool detect);

/// parseScene's two readers, for the tests that hold them to each other: one pass (throws
/// FileError or NeedsTwoPasses on a defect, whose message need not be the reported one) and
/// two passes (the reported errors).
Scene parseSceneOnePass(std::string_view text, std::string_view name, InputFormat format);
Scene parseSceneTwoPasses(std::string_view text, std::string_view name, InputFormat format);

/// How loadScene streams a regular file: it reads `chunk` bytes at a time into memory that
/// does not move and gives back, `page` bytes at a time, what lies more than `slack` bytes
/// behind the reader, so that reading holds the result and a few chunks, not the whole text.
/// The defaults suit large files; the tests make them small.
struct StreamOptions {
  std::size_t chunk = std::size_t{2} << 20;
  std::size_t slack = std::size_t{64} << 10;
  std::size_t page = std::size_t{2} << 20;  ///< a multiple of 4096
};

/// What a streamed read did (for the tests and benchmarks).
struct StreamStats {
  bool streamed = false;    ///< the scene came from the stream, not from reading it all again
  std::size_t reads = 0;    ///< chunks read
  std::size_t maxHeld = 0;  ///< the most bytes of text held at once
};

/// loadScene of the regular file open as `fd` (at its start, `size` bytes by fstat): one pass
/// over the file streamed, and on anything that pass does not read (a defect, a layout for two
/// passes, a token longer than the slack, a file that grew) the whole file read again from its
/// start and parsed by parseScene, whose scene or error is the one given.
Scene loadStreamed(int fd, std::size_t size, const std::string& name, InputFormat format,
                   const StreamOptions& options = {}, StreamStats* stats = nullptr);

}  // namespace roadloop::scene::detail
