// Reading: FileError, the scene v1 and GeoJSON readers on top of the JSON pull reader, and
// reading files and standard input. Writing lives in serialize.cpp and atomic_file.cpp.
//
// Two passes over the text: JsonReader::validate() checks all of it as JSON first (so a
// syntax error anywhere wins over a value error) and notes where the root object's members
// are; then the readers below pull exactly the values they need, converting ring points
// straight into the Road without building a tree (memory: the text plus the result).

#include "roadloop/scene/io.hpp"

#include "json_text.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace roadloop::scene {
namespace {

using detail::JsonContainer;
using detail::JsonDocument;
using detail::JsonKind;
using detail::JsonMember;
using detail::JsonNumber;
using detail::JsonPath;
using detail::jsonQuote;
using detail::JsonReader;

std::string composeWhat(const std::string& file, int line, int column, const std::string& path,
                        const std::string& message) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  if (!out.empty()) out += ": ";
  if (!path.empty()) out += path + ": ";
  out += message;
  return out;
}

constexpr double kMaxMagnitude = 1e15;
constexpr long long kSupportedVersion = 1;

void addExtra(Extra& extra, const std::string& key, Extra value) {
  // Keys are unique (checked by the reader): append without ordered_map's linear search.
  extra.get_ref<Extra::object_t&>().emplace_back(key, std::move(value));
}

const JsonMember* findMember(const std::vector<JsonMember>& members, std::string_view key) {
  const auto it = std::find_if(members.begin(), members.end(),
                               [&](const JsonMember& m) { return m.key == key; });
  return it == members.end() ? nullptr : &*it;
}

bool isColor(std::string_view s) {
  if (s.size() != 7 || s[0] != '#') return false;
  return std::all_of(s.begin() + 1, s.end(), [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
  });
}

/// An integer literal with where it is.
struct Integer {
  long long value = 0;  ///< saturated at the long long range
  std::string_view text;
  std::size_t offset = 0;
};

/// The value readers shared by the scene and GeoJSON readers.
class ValueReader {
 public:
  explicit ValueReader(JsonReader& json) : json_(json) {}

 protected:
  void seek(const JsonMember& member) { json_.seek(member.valueOffset, member.depth); }

  [[noreturn]] void missing(std::size_t objectOffset, const JsonPath& path,
                            std::string_view hint = {}) {
    std::string message = "required key is missing";
    if (!hint.empty()) message += std::string(" (") + std::string(hint) + ")";
    json_.fail(objectOffset, path, message);
  }

  /// A number with |v| <= 1e15 (the reader already refuses what a double cannot hold).
  JsonNumber bounded(const JsonPath& path) {
    const JsonNumber n = json_.number(path);
    if (std::abs(n.value) > kMaxMagnitude) {
      json_.fail(n.offset, path,
                 "number out of range: magnitude above 1e15 (got " + std::string(n.text) + ")");
    }
    return n;
  }

  /// An integer literal: "6" but not "6.0" or "6e0".
  Integer integer(const JsonPath& path, std::string_view what) {
    if (json_.peek(path) != JsonKind::Number) json_.failKind(path, what);
    const JsonNumber n = json_.number(path);
    if (!n.integer) {
      json_.fail(
          n.offset, path,
          "expected " + std::string(what) + ", got " + std::string(n.text) + " (not an integer)");
    }
    Integer result{0, n.text, n.offset};
    const auto r = std::from_chars(n.text.data(), n.text.data() + n.text.size(), result.value);
    if (r.ec != std::errc()) result.value = n.text[0] == '-' ? LLONG_MIN : LLONG_MAX;
    return result;
  }

  /// [x, y]: exactly two bounded numbers.
  glm::dvec2 point(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "a point [x, y]");
    glm::dvec2 p{0.0, 0.0};
    std::size_t n = 0;
    while (json_.nextElement(array, path)) {
      if (n == 2) json_.fail(array.offset, path, "a point must be [x, y]: got more than 2 numbers");
      const double v = bounded(path.index(n)).value;
      (n == 0 ? p.x : p.y) = v;
      ++n;
    }
    if (n != 2) {
      json_.fail(
          array.offset, path,
          "a point must be [x, y]: got " + std::to_string(n) + (n == 1 ? " number" : " numbers"));
    }
    return p;
  }

  /// An array of [x, y] points (any count: the validator judges the ring, not the reader).
  geometry::Ring ring(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "an array of [x, y] points");
    geometry::Ring ring;
    ring.reserve(json_.sizeHint(array.offset));
    while (json_.nextElement(array, path)) ring.push_back(point(path.index(array.index)));
    return ring;
  }

  // Cars and settings: scene v1's top level, and GeoJSON's `roadloop` member.
  void readCars(const JsonPath& path, std::vector<Car>& cars) {
    JsonContainer array = json_.beginArray(path, "an array of cars");
    while (json_.nextElement(array, path)) cars.push_back(readCar(path.index(array.index)));
  }

  Car readCar(const JsonPath& path) {
    JsonContainer object = json_.beginObject(path, "a car object");
    Car car;
    bool sawKeyframes = false;
    std::string key;
    while (json_.nextMember(object, key, path)) {
      const JsonPath child = path.key(key);
      if (key == "name") {
        car.name = json_.string(child);
      } else if (key == "color") {
        if (json_.peek(child) != JsonKind::String) json_.failKind(child, "a color \"#rrggbb\"");
        const std::size_t at = json_.offset();
        std::string color = json_.string(child);
        if (!isColor(color)) {
          json_.fail(at, child, "expected a color \"#rrggbb\", got " + jsonQuote(color));
        }
        car.color = std::move(color);
      } else if (key == "closed") {
        car.track.closed = json_.boolean(child);
      } else if (key == "size") {
        car.size = readSize(child);
      } else if (key == "keyframes") {
        readKeyframes(child, car);
        sawKeyframes = true;
      } else {
        addExtra(car.extra, key, json_.value(child));
      }
    }
    if (!sawKeyframes)
      missing(object.offset, path.key("keyframes"), "a car has 2 or more keyframes");
    return car;
  }

  glm::dvec2 readSize(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "a size [length, width]");
    glm::dvec2 size{0.0, 0.0};
    std::size_t n = 0;
    while (json_.nextElement(array, path)) {
      if (n == 2)
        json_.fail(array.offset, path, "size must be [length, width]: got more than 2 numbers");
      const JsonPath child = path.index(n);
      const JsonNumber v = bounded(child);
      if (!(v.value > 0.0)) {
        json_.fail(
            v.offset, child,
            std::string(n == 0 ? "length" : "width") + " must be > 0, got " + std::string(v.text));
      }
      (n == 0 ? size.x : size.y) = v.value;
      ++n;
    }
    if (n != 2) {
      json_.fail(array.offset, path,
                 "size must be [length, width]: got " + std::to_string(n) +
                     (n == 1 ? " number" : " numbers"));
    }
    return size;
  }

  void readKeyframes(const JsonPath& path, Car& car) {
    JsonContainer array = json_.beginArray(path, "an array of keyframes");
    car.track.keyframes.clear();
    car.keyframeExtra.clear();
    bool anyExtra = false;
    while (json_.nextElement(array, path)) {
      Extra extra = Extra::object();
      car.track.keyframes.push_back(readKeyframe(path.index(array.index), extra));
      anyExtra = anyExtra || !extra.empty();
      car.keyframeExtra.push_back(std::move(extra));
    }
    if (!anyExtra) car.keyframeExtra.clear();
    const std::size_t n = car.track.keyframes.size();
    if (n < 2) {
      json_.fail(array.offset, path, "a car needs at least 2 keyframes, got " + std::to_string(n));
    }
  }

  anim::Keyframe readKeyframe(const JsonPath& path, Extra& extra) {
    JsonContainer object = json_.beginObject(path, "a keyframe object");
    anim::Keyframe keyframe;
    bool sawPosition = false;
    std::string key;
    while (json_.nextMember(object, key, path)) {
      const JsonPath child = path.key(key);
      if (key == "position") {
        keyframe.position = point(child);
        sawPosition = true;
      } else if (key == "heading_deg") {
        // Any finite value (SPEC section 2: the 1e15 limit does not apply to headings).
        keyframe.headingDeg = json_.number(child).value;
      } else if (key == "speed") {
        const JsonNumber v = bounded(child);
        if (v.value < 0.0) {
          json_.fail(v.offset, child, "speed must be >= 0, got " + std::string(v.text));
        }
        keyframe.speed = v.value;
      } else if (key == "mode") {
        if (json_.peek(child) != JsonKind::String) {
          json_.failKind(child, "\"linear\", \"bezier\" or \"circular\"");
        }
        const std::size_t at = json_.offset();
        const std::string mode = json_.string(child);
        if (mode == "linear") {
          keyframe.mode = anim::Mode::Linear;
        } else if (mode == "bezier") {
          keyframe.mode = anim::Mode::Bezier;
        } else if (mode == "circular") {
          keyframe.mode = anim::Mode::Circular;
        } else {
          json_.fail(at, child,
                     "unknown mode " + jsonQuote(mode) +
                         "; expected \"linear\", \"bezier\" or \"circular\"");
        }
      } else if (key == "duration") {
        const JsonNumber v = bounded(child);
        if (!(v.value > 0.0)) {
          json_.fail(v.offset, child, "duration must be > 0, got " + std::string(v.text));
        }
        keyframe.duration = v.value;
      } else {
        addExtra(extra, key, json_.value(child));
      }
    }
    if (!sawPosition) missing(object.offset, path.key("position"));
    return keyframe;
  }

  Settings readSettings(const JsonPath& path) {
    JsonContainer object = json_.beginObject(path, "a settings object");
    Settings settings;
    std::string key;
    while (json_.nextMember(object, key, path)) {
      const JsonPath child = path.key(key);
      if (key == "cars_shown") {
        const Integer n = integer(child, "an integer >= 0");
        if (n.value < 0 || n.value > INT_MAX) {
          json_.fail(n.offset, child,
                     "cars_shown must be an integer >= 0, got " + std::string(n.text));
        }
        settings.carsShown = static_cast<int>(n.value);
      } else if (key == "preview_level") {
        const Integer n = integer(child, "an integer from 0 to 6");
        if (n.value < 0 || n.value > 6) {
          json_.fail(n.offset, child,
                     "preview_level must be an integer from 0 to 6, got " + std::string(n.text));
        }
        settings.previewLevel = static_cast<int>(n.value);
      } else {
        addExtra(settings.extra, key, json_.value(child));
      }
    }
    return settings;
  }

  // Corners: scene v1's road.corners, and GeoJSON's roadloop.corners.

  /// One corner entry as read, with where its values are for errors found once the road is known.
  struct CornerEntry {
    geometry::Corner corner;
    std::size_t entryOffset = 0, ringOffset = 0, vertexOffset = 0;
  };

  /// The array of corner entries at `path` (each {"ring", "vertex", "sharpness"}, all three
  /// required, no other keys); checked against the road by checkCorners() once it is read.
  std::vector<CornerEntry> readCorners(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "an array of corners");
    std::vector<CornerEntry> entries;
    while (json_.nextElement(array, path)) {
      const JsonPath entryPath = path.index(array.index);
      JsonContainer object =
          json_.beginObject(entryPath, "a corner {\"ring\": r, \"vertex\": i, \"sharpness\": s}");
      CornerEntry entry;
      entry.entryOffset = object.offset;
      bool sawRing = false, sawVertex = false, sawSharpness = false;
      std::string key;
      while (json_.nextMember(object, key, entryPath)) {
        const JsonPath child = entryPath.key(key);
        if (key == "ring" || key == "vertex") {
          const Integer n = integer(child, "an integer >= 0");
          if (n.value < 0) {
            json_.fail(n.offset, child,
                       key + " must be an integer >= 0, got " + std::string(n.text));
          }
          const auto value = static_cast<std::size_t>(n.value);
          if (key == "ring") {
            entry.corner.ring = value;
            entry.ringOffset = n.offset;
            sawRing = true;
          } else {
            entry.corner.vertex = value;
            entry.vertexOffset = n.offset;
            sawVertex = true;
          }
        } else if (key == "sharpness") {
          if (json_.peek(child) != JsonKind::Number) json_.failKind(child, "a number from 0 to 10");
          const JsonNumber v = json_.number(child);
          if (!(v.value >= 0.0 && v.value <= 10.0)) {
            json_.fail(v.offset, child,
                       "sharpness must be a number from 0 to 10, got " + std::string(v.text));
          }
          entry.corner.sharpness = v.value;
          sawSharpness = true;
        } else {
          // A corner is a typed record of the road that follows its vertex through edits; an
          // unknown key inside one could not follow it, so it is refused rather than lost.
          json_.fail(object.keyOffset, child,
                     "unknown key " + jsonQuote(key) +
                         " in a corner (a corner has \"ring\", \"vertex\" and \"sharpness\")");
        }
      }
      if (!sawRing) missing(object.offset, entryPath.key("ring"));
      if (!sawVertex) missing(object.offset, entryPath.key("vertex"));
      if (!sawSharpness) missing(object.offset, entryPath.key("sharpness"), "0 to 10");
      entries.push_back(entry);
    }
    return entries;
  }

  /// Checks the entries read at `path` against the road (ring and vertex exist, one entry per
  /// vertex) and stores them in road.corners sorted by (ring, vertex).
  void checkCorners(const JsonPath& path, std::vector<CornerEntry> entries, geometry::Road& road) {
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const geometry::Corner& c = entries[e].corner;
      const JsonPath entryPath = path.index(e);
      if (c.ring >= road.rings.size()) {
        const std::size_t holes = road.rings.empty() ? 0 : road.rings.size() - 1;
        json_.fail(entries[e].ringOffset, entryPath.key("ring"),
                   "no ring " + std::to_string(c.ring) + " (the road has the loop, ring 0, and " +
                       std::to_string(holes) + (holes == 1 ? " hole)" : " holes)"));
      }
      const std::size_t n = road.rings[c.ring].size();
      if (c.vertex >= n) {
        json_.fail(entries[e].vertexOffset, entryPath.key("vertex"),
                   "no vertex " + std::to_string(c.vertex) + " in ring " + std::to_string(c.ring) +
                       " (it has " + std::to_string(n) + ")");
      }
    }
    std::vector<std::size_t> order(entries.size());
    for (std::size_t e = 0; e < order.size(); ++e) order[e] = e;
    auto place = [&](std::size_t e) {
      return std::make_pair(entries[e].corner.ring, entries[e].corner.vertex);
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return place(a) < place(b); });
    for (std::size_t k = 1; k < order.size(); ++k) {
      if (place(order[k]) != place(order[k - 1])) continue;
      const std::size_t first = order[k - 1], second = order[k];
      json_.fail(entries[second].entryOffset, path.index(second),
                 "a second corner for vertex " + std::to_string(entries[second].corner.vertex) +
                     " of ring " + std::to_string(entries[second].corner.ring) + " (the first is " +
                     path.index(first).str() + ")");
    }
    road.corners.clear();
    road.corners.reserve(order.size());
    for (std::size_t e : order) road.corners.push_back(entries[e].corner);
  }

  JsonReader& json_;
};

/// Scene v1 (SPEC section 2).
class SceneReader : public ValueReader {
 public:
  using ValueReader::ValueReader;

  Scene read(const JsonDocument& doc) {
    const JsonPath root;
    if (doc.kind != JsonKind::Object) {
      json_.fail(doc.offset, root,
                 "expected a scene object, got " + std::string(detail::kindName(doc.kind)));
    }
    checkFormat(doc);
    const long long version = readVersion(doc);
    // One version so far; a later one dispatches here to its reader and a migration.
    (void)version;
    return readVersion1(doc);
  }

 private:
  const JsonPath root_{};  // steps keep a pointer to their parent: the root must outlive them

  void checkFormat(const JsonDocument& doc) {
    const JsonPath path = root_.key("format");
    const JsonMember* member = findMember(doc.members, "format");
    if (!member) missing(doc.offset, path, "a scene file has \"format\": \"roadloop-scene\"");
    seek(*member);
    if (json_.peek(path) != JsonKind::String) json_.failKind(path, "the string \"roadloop-scene\"");
    const std::size_t at = json_.offset();
    const std::string format = json_.string(path);
    if (format != "roadloop-scene") {
      json_.fail(at, path, "unknown format " + jsonQuote(format) + "; expected \"roadloop-scene\"");
    }
  }

  long long readVersion(const JsonDocument& doc) {
    const JsonPath path = root_.key("version");
    const JsonMember* member = findMember(doc.members, "version");
    if (!member) missing(doc.offset, path, "a scene file has \"version\": 1");
    seek(*member);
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
    return version.value;
  }

  Scene readVersion1(const JsonDocument& doc) {
    const JsonPath root;
    Scene scene;
    bool sawRoad = false;
    for (const JsonMember& member : doc.members) {
      const JsonPath path = root.key(member.key);
      seek(member);
      if (member.key == "format" || member.key == "version") {
        continue;
      } else if (member.key == "road") {
        readRoad(path, scene);
        sawRoad = true;
      } else if (member.key == "cars") {
        readCars(path, scene.cars);
      } else if (member.key == "settings") {
        scene.settings = readSettings(path);
      } else {
        addExtra(scene.extra, member.key, json_.value(path));
      }
    }
    if (!sawRoad) missing(doc.offset, root.key("road"));
    return scene;
  }

  void readRoad(const JsonPath& path, Scene& scene) {
    JsonContainer object = json_.beginObject(path, "a road object");
    std::optional<geometry::Ring> loop;
    std::vector<geometry::Ring> holes;
    std::vector<CornerEntry> corners;
    std::string key;
    while (json_.nextMember(object, key, path)) {
      const JsonPath child = path.key(key);
      if (key == "loop") {
        loop = ring(child);
      } else if (key == "holes") {
        JsonContainer array = json_.beginArray(child, "an array of rings");
        while (json_.nextElement(array, child)) holes.push_back(ring(child.index(array.index)));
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

/// GeoJSON: a Polygon, a Feature holding one, or a FeatureCollection of exactly one such
/// Feature. The road comes from the Polygon, cars, settings and corners from the `roadloop`
/// member of the Feature (or of a bare Polygon); every other member is kept, in order, in
/// the scene's GeoJsonSource so that saving writes the same object back.
class GeoJsonReader : public ValueReader {
 public:
  using ValueReader::ValueReader;

  Scene read(const JsonDocument& doc) {
    const JsonPath root;
    if (doc.kind != JsonKind::Object) {
      json_.fail(doc.offset, root,
                 "expected a GeoJSON object, got " + std::string(detail::kindName(doc.kind)));
    }
    Scene scene;
    GeoJsonSource source;
    readObject(doc.members, doc.offset, root, Level::Top, scene, source);
    scene.geojson = std::move(source);
    return scene;
  }

 private:
  enum class Level { Top, InCollection, InFeature };

  void readObject(const std::vector<JsonMember>& members, std::size_t offset, const JsonPath& path,
                  Level level, Scene& scene, GeoJsonSource& source) {
    const JsonPath typePath = path.key("type");
    const JsonMember* type = findMember(members, "type");
    if (!type) missing(offset, typePath, "a GeoJSON object has a \"type\"");
    seek(*type);
    if (json_.peek(typePath) != JsonKind::String) json_.failKind(typePath, "a GeoJSON type name");
    const std::size_t typeAt = json_.offset();
    const std::string name = json_.string(typePath);

    if (name == "Polygon" && level != Level::InCollection) {
      const bool bare = level == Level::Top;
      if (bare) source.kind = GeoJsonSource::Kind::Polygon;
      source.polygon = keep(members, path, "coordinates", /*carriesRoadloop=*/bare);
      const JsonPath coordinates = path.key("coordinates");
      const JsonMember* member = findMember(members, "coordinates");
      if (!member) missing(offset, coordinates);
      seek(*member);
      scene.road = readPolygon(coordinates);
      if (bare) readRoadloop(members, path, scene, source);
      return;
    }
    if (name == "Feature" && level != Level::InFeature) {
      if (level == Level::Top) source.kind = GeoJsonSource::Kind::Feature;
      source.feature = keep(members, path, "geometry", /*carriesRoadloop=*/true);
      const JsonPath geometryPath = path.key("geometry");
      const JsonMember* member = findMember(members, "geometry");
      if (!member) missing(offset, geometryPath);
      seek(*member);
      const JsonKind kind = json_.peek(geometryPath);
      if (kind == JsonKind::Null) {
        json_.fail(json_.offset(), geometryPath,
                   "the feature has no geometry (null); expected a Polygon");
      }
      if (kind != JsonKind::Object) json_.failKind(geometryPath, "a Polygon geometry object");
      std::size_t geometryAt = 0;
      const std::vector<JsonMember> geometry = json_.members(geometryPath, &geometryAt);
      readObject(geometry, geometryAt, geometryPath, Level::InFeature, scene, source);
      readRoadloop(members, path, scene, source);
      return;
    }
    if (name == "FeatureCollection" && level == Level::Top) {
      source.kind = GeoJsonSource::Kind::FeatureCollection;
      source.collection = keep(members, path, "features", /*carriesRoadloop=*/false);
      readCollection(members, offset, path, scene, source);
      return;
    }
    const char* expected = level == Level::Top            ? "a Polygon, or a Feature holding one"
                           : level == Level::InCollection ? "a Feature holding a Polygon"
                                                          : "a Polygon";
    json_.fail(typeAt, typePath, jsonQuote(name) + " is not supported; expected " + expected);
  }

  /// The object's members in order: null placeholders for those the writer fills in (type,
  /// bbox, `child`: features, geometry or coordinates), every other member's value as read,
  /// but not the roadloop member where the object carries it (read into the scene; the
  /// writer puts it last, so a saved file reads back to an equal scene).
  Extra keep(const std::vector<JsonMember>& members, const JsonPath& path, std::string_view child,
             bool carriesRoadloop) {
    Extra kept = Extra::object();
    for (const JsonMember& member : members) {
      const std::string& key = member.key;
      if (carriesRoadloop && key == "roadloop") continue;
      const bool filled = key == "type" || key == "bbox" || key == child;
      if (filled) {
        addExtra(kept, key, nullptr);
      } else {
        seek(member);
        addExtra(kept, key, json_.value(path.key(key)));
      }
    }
    return kept;
  }

  /// The `roadloop` member: cars, settings and the road's corners as in scene v1 (the Polygon
  /// is read by then).
  void readRoadloop(const std::vector<JsonMember>& members, const JsonPath& path, Scene& scene,
                    GeoJsonSource& source) {
    const JsonMember* member = findMember(members, "roadloop");
    if (!member) return;
    const JsonPath roadloop = path.key("roadloop");
    seek(*member);
    JsonContainer object =
        json_.beginObject(roadloop, "the roadloop member, an object with cars and settings");
    std::vector<CornerEntry> corners;
    std::string key;
    while (json_.nextMember(object, key, roadloop)) {
      const JsonPath child = roadloop.key(key);
      if (key == "cars") {
        readCars(child, scene.cars);
      } else if (key == "settings") {
        scene.settings = readSettings(child);
      } else if (key == "corners") {
        corners = readCorners(child);
      } else {
        addExtra(source.roadloop, key, json_.value(child));
      }
    }
    checkCorners(roadloop.key("corners"), std::move(corners), scene.road);
  }

  void readCollection(const std::vector<JsonMember>& members, std::size_t offset,
                      const JsonPath& path, Scene& scene, GeoJsonSource& source) {
    const JsonPath featuresPath = path.key("features");
    const JsonMember* member = findMember(members, "features");
    if (!member) missing(offset, featuresPath);
    seek(*member);
    JsonContainer array = json_.beginArray(featuresPath, "an array of features");
    std::size_t count = 0;
    std::size_t firstAt = 0;
    const int elementDepth = member->depth + 1;
    while (json_.nextElement(array, featuresPath)) {
      const JsonPath element = featuresPath.index(array.index);
      json_.peek(element);
      if (count == 0) firstAt = json_.offset();
      json_.skip(element);
      ++count;
    }
    if (count != 1) {
      json_.fail(array.offset, featuresPath,
                 "a FeatureCollection must hold exactly one Polygon feature, got " +
                     std::to_string(count) + " features");
    }
    json_.seek(firstAt, elementDepth);
    const JsonPath feature = featuresPath.index(0);
    if (json_.peek(feature) != JsonKind::Object) json_.failKind(feature, "a Feature object");
    std::size_t featureAt = 0;
    const std::vector<JsonMember> featureMembers = json_.members(feature, &featureAt);
    readObject(featureMembers, featureAt, feature, Level::InCollection, scene, source);
  }

  geometry::Road readPolygon(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "an array of linear rings");
    geometry::Road road;
    while (json_.nextElement(array, path)) road.rings.push_back(readRing(path.index(array.index)));
    // A scene always has a loop; a Polygon without rings would not read back the same.
    if (road.rings.empty()) road.rings.emplace_back();
    return road;
  }

  geometry::Ring readRing(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "a linear ring (an array of positions)");
    geometry::Ring ring;
    ring.reserve(json_.sizeHint(array.offset));
    while (json_.nextElement(array, path)) ring.push_back(readPosition(path.index(array.index)));
    // GeoJSON repeats the first position at the end; a ring that does not is taken as it is.
    if (ring.size() >= 2 && ring.front() == ring.back()) ring.pop_back();
    return ring;
  }

  glm::dvec2 readPosition(const JsonPath& path) {
    JsonContainer array = json_.beginArray(path, "a position [x, y]");
    glm::dvec2 p{0.0, 0.0};
    std::size_t n = 0;
    while (json_.nextElement(array, path)) {
      const JsonPath child = path.index(n);
      if (n < 2) {
        (n == 0 ? p.x : p.y) = bounded(child).value;
      } else {
        json_.number(child);  // altitude and beyond: any number, ignored
      }
      ++n;
    }
    if (n < 2) {
      json_.fail(array.offset, path,
                 "a position needs at least 2 numbers [x, y], got " + std::to_string(n));
    }
    return p;
  }
};

[[noreturn]] void failRead(const std::string& name, int error) {
  throw FileError(FileError::Kind::Read, name, 0, 0, "",
                  std::string("cannot read: ") + std::strerror(error));
}

/// A file's bytes in anonymous memory mapped with MAP_POPULATE: the pages are allocated in
/// one go instead of one fault at a time as read() fills them (which, for a large file, costs
/// more than the read itself), and they are not zero-filled first. The file itself is not
/// mapped: a file truncated while mapped would kill the process with SIGBUS.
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
    void* p = ::mmap(nullptr, capacity, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (p == MAP_FAILED) failRead(name, errno);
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

}  // namespace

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
  JsonReader json(text, std::string(name));
  const JsonDocument doc = json.validate();
  if (format == InputFormat::Detect) {
    const bool geojson = doc.kind == JsonKind::Object && findMember(doc.members, "type") &&
                         !findMember(doc.members, "format");
    format = geojson ? InputFormat::GeoJson : InputFormat::Scene;
  }
  if (format == InputFormat::GeoJson) return GeoJsonReader(json).read(doc);
  return SceneReader(json).read(doc);
}

Scene parseScene(std::string_view text, std::string_view name, bool geojson) {
  return parseScene(text, name, geojson ? InputFormat::GeoJson : InputFormat::Scene);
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
  FileBytes text;
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) failRead(path, errno);
    if (S_ISDIR(st.st_mode)) failRead(path, EISDIR);
    text.readAll(fd, path, S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) : 0);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return parseScene(text.view(), path, format);
}

}  // namespace roadloop::scene
